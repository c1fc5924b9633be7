"""Coverage-guided fuzzing of one irrt parser with atheris (libFuzzer for Python).

    .venv/bin/python fuzz/run.py TARGET [--seconds N] [--corpus DIR] [--crashes DIR] [-- LIBFUZZER_ARGS...]
    .venv/bin/python fuzz/run.py --list

TARGET is a key of fuzz.targets.TARGETS (cfg, scene, pathfile, mesh_stl,
mesh_obj, mesh_ply, mesh_glb, mesh_dae, udp). The corpus folder (default
fuzz/corpus/TARGET) is seeded with fuzz.seeds on first use and grows as
libFuzzer finds new coverage (its dictionary, fuzz.seeds.dictionary, holds
the format's keywords and numbers that break arithmetic); an input that raises anything but an irrt
error, crashes the process or runs past --timeout seconds is written to
--crashes (default fuzz/crashes/) as TARGET-crash-<sha1> (or -timeout-).
libFuzzer's last line, "Done N runs in S second(s)", is the execution count.
Replay one input: fuzz/run.py TARGET fuzz/crashes/FILE (libFuzzer runs the
files it is given once each).
"""

from __future__ import annotations

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))  # the repository root: `fuzz` is a package there

import atheris  # noqa: E402  (after the path set-up)

with atheris.instrument_imports(include=["irrt"]):
    import irrt.devices.link  # noqa: F401  (instrumented here; the targets import them lazily)
    import irrt.devices.udp  # noqa: F401
    import irrt.io.cfg  # noqa: F401
    import irrt.io.mesh  # noqa: F401
    import irrt.io.pathfile  # noqa: F401
    import irrt.problem  # noqa: F401
    import irrt.scene.tomlfile  # noqa: F401

from fuzz import seeds, targets  # noqa: E402


def main(argv: list[str]) -> None:
    own, _, passthrough = (
        (argv[: argv.index("--")], None, argv[argv.index("--") + 1 :])
        if "--" in argv
        else (argv, None, [])
    )
    p = argparse.ArgumentParser(prog="fuzz/run.py", description=__doc__.split("\n\n")[0])
    p.add_argument("target", nargs="?", choices=sorted(targets.TARGETS))
    p.add_argument("inputs", nargs="*", help="replay these files once each instead of fuzzing")
    p.add_argument("--list", action="store_true", help="list the targets")
    p.add_argument("--seconds", type=int, default=180, help="fuzzing time (default 180)")
    p.add_argument(
        "--timeout",
        type=int,
        default=30,
        help="seconds one input may take before it counts as a hang (default 30)",
    )
    p.add_argument("--corpus", help="corpus folder (default fuzz/corpus/TARGET)")
    p.add_argument(
        "--crashes",
        default=os.path.join(HERE, "crashes"),
        help="where failing inputs go (default fuzz/crashes)",
    )
    args = p.parse_args(own)
    if args.list or args.target is None:
        print("\n".join(sorted(targets.TARGETS)))
        return
    corpus = args.corpus or os.path.join(HERE, "corpus", args.target)
    if not os.path.isdir(corpus) or not os.listdir(corpus):
        seeds.write_corpus(args.target, corpus)
    os.makedirs(args.crashes, exist_ok=True)
    ws = targets.Workspace()
    words = seeds.write_dictionary(args.target, os.path.join(ws.root, f"{args.target}.dict"))
    name = args.target

    def one_input(data: bytes) -> None:
        targets.run(name, ws, data)

    fuzzer_args = [sys.argv[0], *(args.inputs or [corpus]), f"-timeout={args.timeout}", "-rss_limit_mb=4096",
                   f"-artifact_prefix={os.path.join(args.crashes, name)}-", f"-dict={words}", *passthrough]  # fmt: skip
    if not args.inputs:
        fuzzer_args.insert(2, f"-max_total_time={args.seconds}")
    atheris.Setup(fuzzer_args, one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main(sys.argv[1:])
