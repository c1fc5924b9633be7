"""`irrt scene`: list, export, render and save scenes (built-in names or ``.toml`` scene files)."""

from __future__ import annotations

import argparse
import os

SCENE_HELP = "a built-in scene name (irrt scene list), a .toml scene file or an OMPL.app .cfg file"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("scene", help="list, export, render or save scenes",
                       description="Built-in scenes and .toml scene files (docs/scenes.md).")  # fmt: skip
    ss = p.add_subparsers(dest="scene_command", required=True)

    ls = ss.add_parser("list", help="name, space, dof and a description of each built-in scene")
    ls.set_defaults(run=run_list)

    ex = ss.add_parser("export", help="write an OMPL.app problem (NAME.cfg, STL meshes, NAME_<path>.path)",
                       description="Write SCENE as an OMPL.app problem into DIR: NAME.cfg, NAME_robot.stl, "
                       "NAME_env.stl and one NAME_<path>.path per user path, with states moved into "
                       "OMPL.app's robot frame (the cfg's header says how).")  # fmt: skip
    ex.add_argument("scene", help=SCENE_HELP)
    ex.add_argument("directory", metavar="DIR")
    ex.set_defaults(run=run_export)

    rd = ss.add_parser(
        "render", help="a PNG: top view (SE(2)) or 3D view (SE(3)) with start, goal, user paths"
    )
    rd.add_argument("scene", help=SCENE_HELP)
    rd.add_argument("--out", required=True, metavar="FILE.png")
    rd.add_argument("--path", action="append", dest="paths", metavar="NAME",
                    help="draw only this user path (repeatable; default: all)")  # fmt: skip
    rd.set_defaults(run=run_render)

    sv = ss.add_parser(
        "save", help="write a scene as a .toml scene file (e.g. to start a new one from a built-in)"
    )
    sv.add_argument("scene", help=SCENE_HELP)
    sv.add_argument("out", metavar="FILE.toml")
    sv.add_argument(
        "--path-files", action="store_true", help="user paths as .path files beside it, not inline"
    )
    sv.set_defaults(run=run_save)

    from irrt.cli import cad

    cad.add_parser(ss)


def run_list(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from irrt import scenes

    table = Table("name", "space", "dof", "description")
    for name, space, text in scenes.describe():
        table.add_row(name, space, "3" if space == "se2" else "6", text)
    Console().print(table)
    return 0


def run_export(args: argparse.Namespace) -> int:
    from irrt.resolve import load_scene
    from irrt.scene import export_ompl

    out = export_ompl(load_scene(args.scene), args.directory)
    print(f"wrote {out.cfg}")
    for path in (out.robot_mesh, out.world_mesh, *out.paths.values()):
        print(f"wrote {path}")
    print(
        f"robot frame shift s = {' '.join(f'{v:.9g}' for v in out.shift)} (states mapped (R, t) -> (R, t + R s))"
    )
    return 0


def run_render(args: argparse.Namespace) -> int:
    from irrt.errors import InputError
    from irrt.resolve import load_scene
    from irrt.scene import render_scene

    if not args.out.lower().endswith(".png"):
        raise InputError("the picture is a PNG: give a file name ending in .png", field="--out")
    folder = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(folder):
        raise InputError("no such folder", file=folder, field="--out")
    render_scene(load_scene(args.scene), args.out, paths=args.paths)
    print(f"wrote {args.out}")
    return 0


def run_save(args: argparse.Namespace) -> int:
    from irrt.resolve import load_scene
    from irrt.scene import write_scene

    write_scene(load_scene(args.scene), args.out, user_path_files=args.path_files)
    print(f"wrote {args.out}")
    return 0
