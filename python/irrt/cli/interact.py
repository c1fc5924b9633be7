"""`irrt interact`: the interactive session in a browser (the paper's Fig. 1 loop, live)."""

from __future__ import annotations

import argparse
import sys

from irrt.cli.args import number, port


def add_parser(sub: argparse._SubParsersAction) -> None:
    from irrt.devices import DEVICES

    p = sub.add_parser(
        "interact",
        help="plan with a user in the loop, in a browser",
        description="Run I-RRT live with a user device and show it in a browser (viser). "
        "Every planner run records the user's trace (docs/trace.md) for `irrt plan --user-trace`.",
    )
    p.add_argument(
        "problem", help="an OMPL.app .cfg file, a .toml scene file or a built-in scene name"
    )
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1: this machine only; "
                   "another needs --allow-remote)")  # fmt: skip
    p.add_argument("--allow-remote", action="store_true", help="let --host and --udp-host be addresses other machines "
                   "reach: the viewer then asks for a random access token (in the URL it prints once); the UDP "
                   "device has no authentication")  # fmt: skip
    p.add_argument("--token", metavar="TOKEN", help="with --allow-remote and a remote --host: the viewer's access "
                   "token (16-128 of A-Z a-z 0-9 _ -; default a random one, printed once in the URL)")  # fmt: skip
    p.add_argument(
        "--port",
        type=port,
        default=8080,
        help="HTTP port of the viewer (default 8080; 0: any free port)",
    )
    p.add_argument(
        "--device", default="viewer", help=f"user input: {', '.join(DEVICES)} (default viewer)"
    )
    p.add_argument("--planner", choices=("irrt-connect", "irrt"), default=None,
                   help="irrt-connect (the default: start and goal trees, the computer's share set by --authority "
                   "and the viewer's slider) or irrt (the paper's one tree)")  # fmt: skip
    p.add_argument("--seed", type=number(int), default=0)
    p.add_argument(
        "--time-limit",
        type=number(float, positive=True),
        default=None,
        help="seconds per planner run (default: until stopped)",
    )
    p.add_argument(
        "--max-nodes",
        type=number(int, positive=True),
        default=None,
        help="stop a run at this many nodes",
    )
    p.add_argument("--out", "--record-dir", dest="out", metavar="DIR", help="the session's output folder: each run's "
                   "trace, saved sessions, exported paths; the viewer writes nowhere else (default "
                   "sessions/PROBLEM-YYYYmmdd-HHMMSS, new for each session)")  # fmt: skip
    p.add_argument(
        "--no-record",
        action="store_true",
        help="do not record the user's trace (saves and exports still go to --out)",
    )
    p.add_argument(
        "--duration",
        type=number(float, positive=True),
        default=None,
        help="close the session after this many seconds",
    )
    p.add_argument(
        "--planner-rate",
        type=number(float, positive=True),
        metavar="IT_PER_S",
        help="at most this many planner iterations per second (default: no cap); for demonstrations, so the tree "
        "grows at the pace of the hand instead of solving the scene alone before the user moves",
    )
    d = p.add_argument_group("devices")
    d.add_argument(
        "--autopilot-path",
        metavar="NAME",
        help="autopilot: the scene's user path to follow (default: its first)",
    )
    d.add_argument(
        "--autopilot-speed",
        type=number(float, positive=True),
        help="autopilot: C-space distance per second (default 2%% of the extent)",
    )
    d.add_argument(
        "--autopilot-leash",
        type=number(float, positive=True),
        metavar="D",
        help="autopilot: feel Fa and walk back along the path while |Fa| > D (default: ignore Fa)",
    )
    d.add_argument(
        "--udp-host",
        default="127.0.0.1",
        help="udp: address to listen on (default 127.0.0.1; another needs --allow-remote)",
    )
    d.add_argument(
        "--udp-port", type=port, default=5005, help="udp: port to listen on (default 5005)"
    )
    d.add_argument(
        "--force-gain",
        type=number(float),
        default=1.0,
        help="udp: force sent = gain · Fa; also the contact spring's gain (default 1.0)",
    )
    d.add_argument(
        "--spacemouse-speed",
        type=number(float, positive=True),
        help="spacemouse: full-deflection speed, units/s",
    )
    d.add_argument(
        "--spacemouse-turn",
        type=number(float, positive=True),
        default=1.0,
        help="spacemouse: full-deflection turn rate, rad/s",
    )
    from irrt.cli.plan import add_irrt_arguments

    add_irrt_arguments(p, adaptive=True)
    from irrt.cli import session_run

    session_run.add_arguments(p, save=False)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from irrt.cli import session_run
    from irrt.cli.plan import irrt_from_args
    from irrt.devices import DEVICES, DeviceOptions
    from irrt.errors import InputError
    from irrt.listen import check_host
    from irrt.resolve import load
    from irrt.viewer import AppConfig, InteractiveApp
    from irrt.viewer.outdir import default_folder

    if args.device not in DEVICES:  # before loading anything: one line, exit 2
        raise InputError(
            f"unknown device {args.device!r} (known: {', '.join(DEVICES)})", field="--device"
        )
    if args.user_path is not None or getattr(args, "user_trace", None) is not None:
        raise InputError(
            "interact takes its user from --device (use --device autopilot --autopilot-path NAME)",
            field="--user-path",
        )
    if args.user_leash is not None:
        raise InputError(
            "interact's simulated user is the autopilot: use --device autopilot --autopilot-leash D",
            field="--user-leash",
        )
    session_run.check_resume(args)
    if args.resume is not None:
        args.planner = session_run.resumed_planner(args)
    args.planner = args.planner or "irrt-connect"
    if args.token is not None:
        from irrt.viewer.remote import TOKEN_PATTERN

        if not TOKEN_PATTERN.fullmatch(args.token):
            raise InputError("must be 16 to 128 of A-Z a-z 0-9 _ -", field="--token")
        if not args.allow_remote:
            raise InputError(
                "a token is for a remote viewer: add --allow-remote and a --host", field="--token"
            )
    hosts = [("--host", args.host)] + (
        [("--udp-host", args.udp_host)] if args.device == "udp" else []
    )
    for warning in [
        check_host(host, args.allow_remote, option) for option, host in hosts
    ]:  # before loading anything
        if warning:
            print(f"irrt: warning: {warning}", file=sys.stderr, flush=True)
    problem = load(args.problem)
    out = args.out or default_folder(problem.name)
    planner, _ = irrt_from_args(args, problem, connect=args.planner == "irrt-connect")
    config = AppConfig(
        problem=problem,
        planner=planner,
        seed=args.seed,
        device=args.device,
        device_options=DeviceOptions(
            autopilot_path=args.autopilot_path,
            autopilot_speed=args.autopilot_speed,
            autopilot_leash=args.autopilot_leash,
            udp_host=args.udp_host,
            allow_remote=args.allow_remote,
            udp_port=args.udp_port,
            force_gain=args.force_gain,
            spacemouse_speed=args.spacemouse_speed,
            spacemouse_turn=args.spacemouse_turn,
        ),
        host=args.host,
        port=args.port,
        record_dir=out,
        record=not args.no_record,
        allow_remote=args.allow_remote,
        token=args.token,
        time_limit=args.time_limit,
        max_nodes=args.max_nodes,
        planner_rate=args.planner_rate,
        threads=args.threads,
        resume=args.resume,
    )
    app = InteractiveApp(config)
    try:
        print(
            f"irrt interact: {problem.name} ({problem.space}) with the {args.device} device",
            flush=True,
        )
        saved = app.session.saved if app.session is not None else None
        if saved is not None:  # --resume: the session continues a saved one
            print(
                f"continuing {args.resume} (saved at iteration {saved.iterations}, {saved.nodes} nodes)",
                flush=True,
            )
        print(f"open {app.url}  (Ctrl-C to stop)", flush=True)
        print(
            f"files go to {app.out}/" + ("" if config.record else " (user traces not recorded)"),
            flush=True,
        )
        app.wait(args.duration)
    except KeyboardInterrupt:
        pass
    finally:
        app.close()
        if app.trace_paths:
            print(f"traces: {', '.join(app.trace_paths)}", file=sys.stderr)
        if app.session_paths:
            print(f"saved sessions: {', '.join(app.session_paths)}", file=sys.stderr)
    return 0
