"""CAD in: STEP and IGES assemblies (through Open CASCADE, the ``irrt[cad]`` extra) become scenes.

:func:`read_cad` reads a file's product tree and tessellates its parts (in a child process, in
metres); :mod:`irrt.cad.demo` builds the demo assemblies with OCP. docs/cad.md has the rules.
"""

from __future__ import annotations

from irrt.cad.reader import Assembly, Deflection, Part, read_cad

__all__ = ["Assembly", "Deflection", "Part", "read_cad"]
