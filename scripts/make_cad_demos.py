"""Writes the demo CAD assemblies into a folder, all built here with OCP (nothing downloaded).

    .venv/bin/python scripts/make_cad_demos.py [DIR]   (default cad-demos/)

gearbox.step (housing, shaft, bearing cover), gearbox.igs (the same, IGES), gearbox_row_50.step
(the housing instanced 50 times with its shaft and cover) and silencer.step (the built-in
silencer underbody; the moving part is named muffler). Then e.g.
``irrt scene from-cad DIR/gearbox.step --part bearing_cover --out cover.toml``.
"""

from __future__ import annotations

import os
import sys

from irrt import scenes
from irrt.cad.demo import write_gearbox, write_gearbox_row
from irrt.cad.fromscene import write_scene_step


def main(folder: str) -> None:
    os.makedirs(folder, exist_ok=True)
    write_gearbox(os.path.join(folder, "gearbox.step"))
    write_gearbox(os.path.join(folder, "gearbox.igs"))
    write_gearbox_row(os.path.join(folder, "gearbox_row_50.step"), 50)
    write_scene_step(
        scenes.scene("silencer"), os.path.join(folder, "silencer.step"), robot_name="muffler"
    )
    for name in sorted(os.listdir(folder)):
        print(f"wrote {os.path.join(folder, name)}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "cad-demos")
