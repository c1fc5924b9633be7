"""The package's layers (ARCHITECTURE.md), enforced: no import cycle, no import up a layer.

Every import statement counts — function-local and ``TYPE_CHECKING`` ones too — read with ``ast``,
since the interpreter does not see a function-local import until it runs. An import names the
module it imports (``from irrt.cli import plan`` imports ``irrt.cli.plan``; ``from irrt import
Problem`` imports the façade ``irrt``), not the parent packages Python runs on the way.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "python" / "irrt"

#: The layers, bottom to top: a module may import its own layer and the ones below. A name covers
#: the module and its submodules (``irrt`` alone is the façade ``irrt/__init__.py``); ``|``
#: separates independent siblings, which may not import each other. This table is the one
#: definition of the layering (ARCHITECTURE.md draws it).
LAYERS = (
    ("data types", "irrt._core irrt.errors irrt.limits irrt.geometry irrt.io irrt.tree"),
    ("problem", "irrt.problem irrt.clearance"),
    (
        "planning",
        "irrt.planning irrt.users irrt.interactive irrt.session_file irrt.trace irrt.interrupt",
    ),
    ("scene", "irrt.scene irrt.cad"),
    ("built-in scenes", "irrt.scenes"),
    ("resolver and façade", "irrt.resolve irrt"),
    ("devices", "irrt.devices irrt.listen"),
    ("viewer | experiments", "irrt.viewer | irrt.experiments"),
    ("command line", "irrt.cli irrt.__main__"),
)

#: Cycles tolerated for now (none): the test fails on any other, and on a listed one that is gone.
KNOWN_CYCLES: tuple[frozenset[str], ...] = ()


def modules(root: Path) -> dict[str, Path]:
    """Module name -> file: every ``.py`` under ``root``, and a ``.pyi`` for an extension module."""
    found: dict[str, Path] = {}
    for f in sorted(root.rglob("*.py*")):
        if f.suffix not in (".py", ".pyi"):
            continue
        parts = list(f.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        name = ".".join(parts)
        if f.suffix == ".py" or name not in found:
            found[name] = f
    return found


def imports(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    """The package's modules that ``name`` (the file ``path``) imports, by any import statement."""
    is_package = path.stem == "__init__"
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module != "__future__":
            base = node.module or ""
            if node.level:
                here = name.split(".") if is_package else name.split(".")[:-1]
                here = here[: len(here) - (node.level - 1)]
                base = ".".join(here + ([node.module] if node.module else []))
            for a in node.names:
                out.add(f"{base}.{a.name}" if f"{base}.{a.name}" in known else base)
    return {m for m in out if m in known and m != name}


def graph(root: Path) -> dict[str, set[str]]:
    known = modules(root)
    return {m: imports(m, f, known) for m, f in known.items()}


def cycles(edges: dict[str, set[str]]) -> list[frozenset[str]]:
    """The strongly connected sets of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = {stack.pop()}
            while v not in component:
                component.add(stack.pop())
            if len(component) > 1:
                found.append(frozenset(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def place(module: str) -> tuple[int, int] | None:
    """(layer, group) of ``module`` by its longest listed name, or None when the table lacks it."""
    best: tuple[int, int, int] | None = None
    for layer, (_, groups) in enumerate(LAYERS):
        for group, names in enumerate(groups.split("|")):
            for n in names.split():
                covers = module == n or (n != "irrt" and module.startswith(n + "."))
                if covers and (best is None or len(n) > best[0]):
                    best = (len(n), layer, group)
    return None if best is None else best[1:]


def violations(edges: dict[str, set[str]]) -> list[str]:
    """One line per import that goes up a layer or across to a sibling."""
    out = []
    for a in sorted(edges):
        for b in sorted(edges[a]):
            pa, pb = place(a), place(b)
            if pa is None or pb is None:
                continue  # test_every_module_has_a_layer names it
            (la, ga), (lb, gb) = pa, pb
            if lb > la:
                out.append(
                    f"{a} ({LAYERS[la][0]}) imports {b} from the higher layer {LAYERS[lb][0]}"
                )
            elif lb == la and ga != gb:
                out.append(f"{a} imports its independent sibling {b} ({LAYERS[la][0]})")
    return out


def test_every_module_has_a_layer():
    missing = sorted(m for m in modules(PACKAGE) if place(m) is None)
    assert not missing, f"add these modules to LAYERS in tests/test_layers.py: {missing}"


def test_no_import_goes_up_a_layer_or_across_to_a_sibling():
    problems = violations(graph(PACKAGE))
    assert not problems, "\n".join(problems)


def test_there_is_no_import_cycle_but_the_known_one():
    found = cycles(graph(PACKAGE))
    unexpected = [sorted(c) for c in found if c not in KNOWN_CYCLES]
    assert not unexpected, f"import cycles: {unexpected}"
    stale = [sorted(c) for c in KNOWN_CYCLES if c not in found]
    assert not stale, f"these cycles are gone: delete them from KNOWN_CYCLES: {stale}"


def test_the_scan_sees_function_local_and_relative_imports(tmp_path):
    pkg = tmp_path / "irrt"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "errors.py").write_text(
        "def f():\n    from irrt.cli import main\n"
    )  # up, hidden in a function
    (pkg / "problem.py").write_text("from . import errors\n")
    (pkg / "cli").mkdir()
    (pkg / "cli" / "__init__.py").write_text("from irrt.problem import *\nmain = 1\n")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "a.py").write_text("from .. import problem\nfrom irrt import Thing\n")
    edges = graph(pkg)
    assert edges["irrt.errors"] == {"irrt.cli"}
    assert edges["irrt.problem"] == {"irrt.errors"}
    assert edges["irrt.sub.a"] == {"irrt.problem", "irrt"}  # a name from the façade is the façade
    assert cycles(edges) == [frozenset({"irrt.errors", "irrt.problem", "irrt.cli"})]
    assert violations({"irrt.errors": {"irrt.cli"}, "irrt.cli": set()}) == [
        "irrt.errors (data types) imports irrt.cli from the higher layer command line"
    ]
    assert violations(
        {"irrt.viewer.app": {"irrt.experiments.grid"}, "irrt.experiments.grid": set()}
    )


@pytest.mark.parametrize(
    ("module", "layer"),
    [("irrt", "resolver and façade"), ("irrt.scene.model", "scene"), ("irrt.scenes.slot", "built-in scenes"),
     ("irrt.io.cfg", "data types"), ("irrt.cli.plan", "command line")],
)  # fmt: skip
def test_the_table_places_a_module_by_its_longest_name(module, layer):
    assert LAYERS[place(module)[0]][0] == layer  # type: ignore[index]
