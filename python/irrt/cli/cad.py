"""`irrt scene from-cad`: a STEP or IGES assembly becomes a scene (docs/cad.md)."""

from __future__ import annotations

import argparse
import os

from irrt.cli.args import number


def add_parser(ss: argparse._SubParsersAction) -> None:
    from irrt.cad.reader import DEFAULT_ANGULAR_DEG, DEFAULT_LINEAR
    from irrt.cad.toscene import DEFAULT_LEAVE_CONTACT

    p = ss.add_parser(
        "from-cad",
        help="a scene from a STEP or IGES assembly: the named parts move, the others are the world",
        description="Read FILE's product tree (pip install 'irrt[cad]'), tessellate its parts and "
        "write a scene in which the --part parts, rigidly joined, go from their assembly pose to "
        "--goal. Lengths become metres. --list prints the product tree.",
    )
    p.add_argument("file", metavar="FILE", help="a STEP (.step, .stp) or IGES (.iges, .igs) file")
    p.add_argument("--list", action="store_true", help="print the product tree and stop")
    p.add_argument("--part", action="append", dest="parts", metavar="NAME", default=[],
                   help="the part to move: its path, instance or product name (repeatable)")  # fmt: skip
    p.add_argument("--goal", default="out:+z", metavar="out:AXIS[:MARGIN] | dx,dy,dz[,qx,qy,qz,qw]",
                   help="out:+z (default): out of the assembly's bounding box along an axis by MARGIN "
                   "(the file's unit, default a tenth of its diagonal); or a displacement")  # fmt: skip
    p.add_argument("--deflection", default=None, metavar="L[,A]",
                   help=f"tessellation: linear deflection L in the file's unit (default {DEFAULT_LINEAR:g}), "
                   f"angular A in degrees (default {DEFAULT_ANGULAR_DEG:g})")  # fmt: skip
    p.add_argument("--leave-contact", type=number(float), default=DEFAULT_LEAVE_CONTACT, metavar="D",
                   help="a start in contact moves up to D (the file's unit) along the goal's direction "
                   f"(default {DEFAULT_LEAVE_CONTACT:g})")  # fmt: skip
    p.add_argument("--out", metavar="SCENE.toml", help="the scene file to write")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from irrt.cad.goal import parse_goal
    from irrt.cad.reader import Deflection, read_cad, sniff
    from irrt.cad.toscene import scene_from_cad
    from irrt.errors import InputError
    from irrt.scene import write_scene

    file = args.file
    fmt = sniff(file)
    if not args.list:
        if not args.parts:
            raise InputError(
                "give the part to move with --part NAME (see --list)", file=file, field="--part"
            )
        if not args.out:
            raise InputError(
                "give the scene file to write with --out SCENE.toml", file=file, field="--out"
            )
        if not args.out.endswith(".toml"):
            raise InputError(
                "the scene file's name must end in .toml", file=args.out, field="--out"
            )
        folder = os.path.dirname(os.path.abspath(args.out))
        if not os.path.isdir(folder):
            raise InputError("no such folder", file=folder, field="--out")
    try:
        deflection = Deflection.parse(args.deflection) if args.deflection else Deflection()
    except ValueError as e:
        raise InputError(str(e), file=file, field="--deflection") from None
    try:
        goal = parse_goal(args.goal)
    except ValueError as e:
        raise InputError(str(e), file=file, field="--goal") from None
    if args.leave_contact < 0:
        raise InputError(
            f"must be >= 0, got {args.leave_contact:g}", file=file, field="--leave-contact"
        )
    asm = read_cad(file, deflection)
    print(f"read {file}: {fmt}, {len(asm.parts)} part instance(s), unit {asm.unit} "
          f"(lengths x {asm.metres_per_unit:g} -> metres), in {asm.read_s:.3f} s")  # fmt: skip
    print(f"tessellated {asm.triangle_count} triangles in {asm.tessellation_s:.3f} s "
          f"(deflection {deflection.linear:g} {asm.unit}, {deflection.angular_deg:g} deg)")  # fmt: skip
    if args.list:
        print("\n".join(asm.describe_tree()))
        return 0
    made = scene_from_cad(asm, args.parts, goal, args.leave_contact)
    made.scene.problem()  # start and goal checked as any scene's
    if made.lifted:
        print(f"start: in contact at the assembly pose; moved {made.lifted:g} {asm.unit} along the "
              "goal's direction (the leave-contact rule, docs/cad.md)")  # fmt: skip
    for path in made.skipped:
        print(f"note: {path} has no triangles and is left out of the world")
    write_scene(made.scene, args.out)
    print(f"wrote {args.out}")
    return 0
