"""`irrt export-gltf`: a path as a glTF animation (.glb) of the robot among the obstacles."""

from __future__ import annotations

import argparse
import os

from irrt.cli.args import number


def add_parser(sub: argparse._SubParsersAction) -> None:
    from irrt.cad.gltf import DEFAULT_DURATION_S

    p = sub.add_parser(
        "export-gltf",
        help="a path as a glTF animation (.glb): the environment and the robot moving along it",
        description="Write SCENE with the robot animated along PATH (a .path file of the scene's "
        "states, e.g. irrt plan --path-out) as one binary glTF file, playable in any glTF viewer "
        "(pip install 'irrt[cad]').",
    )
    p.add_argument(
        "scene", help="a built-in scene name, a .toml scene file or an OMPL.app .cfg file"
    )
    p.add_argument("path", metavar="PATH", help="the path (.path: one state a line)")
    p.add_argument("--out", required=True, metavar="ANIM.glb")
    p.add_argument("--duration", type=number(float, positive=True), default=DEFAULT_DURATION_S,
                   metavar="S", help=f"seconds the animation takes (default {DEFAULT_DURATION_S:g})")  # fmt: skip
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from irrt.cad.gltf import write_gltf
    from irrt.errors import InputError
    from irrt.io.pathfile import read_path
    from irrt.resolve import load_scene

    if not args.out.lower().endswith(".glb"):
        raise InputError(
            "the animation is a binary glTF: give a name ending in .glb",
            file=args.out,
            field="--out",
        )
    folder = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(folder):
        raise InputError("no such folder", file=folder, field="--out")
    scene = load_scene(args.scene)
    states = read_path(args.path, scene.space)
    if not len(states):
        raise InputError("the path has no state", file=args.path)
    problem = scene.problem()
    check = problem.validate_path(states)
    if not check.valid:  # an animation of an invalid path would show what irrt refuses
        raise InputError(f"state or motion {check.index} is invalid ({check.kind})", file=args.path)
    keys = write_gltf(scene, states, args.out, args.duration)
    print(f"wrote {args.out} ({keys} keys, {args.duration:g} s)")
    return 0
