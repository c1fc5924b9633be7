"""`irrt plan`: plan a path for a problem."""

from __future__ import annotations

import argparse
import json
import sys

from irrt import _core
from irrt.cli.args import Flag, number
from irrt.cli.args import given as args_given


def add_parser(sub: argparse._SubParsersAction) -> None:
    from irrt.planning import PLANNERS

    p = sub.add_parser(
        "plan",
        help="plan a path for a problem",
        description=(
            "Plan from start to goal. Ctrl-C stops the planner: the result so far is printed (status stopped) "
            "and the exit code is 130."
        ),
    )
    p.add_argument(
        "problem",
        help="a built-in scene name (irrt scene list), a .toml scene file or an OMPL.app .cfg file",
    )
    p.add_argument(
        "--planner",
        choices=PLANNERS,
        default=None,
        help="default rrtconnect (with --resume: the saved session's planner)",
    )
    p.add_argument("--seed", type=number(int), default=0)
    p.add_argument(
        "--time-limit", type=number(float, positive=True), default=None, help="seconds (default 30)"
    )
    p.add_argument("--max-iterations", type=number(int, positive=True), default=None)
    p.add_argument("--max-memory", type=number(float, positive=True), default=None, metavar="MB",
                   help="MiB for the planner's own storage, as a node budget (status memory_limit when reached)")  # fmt: skip
    p.add_argument(
        "--range",
        type=number(float, positive=True),
        default=None,
        help="longest motion added at once",
    )
    p.add_argument("--goal-bias", type=number(float, unit=True), default=None,
                   help=f"RRT only (default {_core.RrtConfig().goal_bias:g})")  # fmt: skip
    p.add_argument("--extend", choices=("to-obstacle", "ompl"), default=None,
                   help="rrt/rrtconnect: keep a blocked motion's free part (to-obstacle, the default) "
                   "or all or nothing as OMPL (ompl)")  # fmt: skip
    p.add_argument("--balance", choices=("balanced", "alternate"), default=None,
                   help="rrtconnect: which tree an iteration extends: the turns alternate, but a tree with fewer than "
                   "half the other's nodes is extended until it has not (balanced, the default), or OMPL's turns (alternate)")  # fmt: skip
    p.add_argument("--simplify", action="store_true", help="shortcut the path (re-validated)")
    p.add_argument("--path-out", metavar="FILE", help="write the path in OMPL's .path layout")
    p.add_argument("--cad-path-out", metavar="FILE.csv|FILE.path",
                   help="a scene made by irrt scene from-cad: the path as the parts' displacement, "
                   "in the assembly's unit and frame (docs/cad.md)")  # fmt: skip
    p.add_argument("--tree-out", metavar="FILE", help="irrt only: write the final tree as a numpy .npz (states, parents, "
                   "collision_labels, distance_labels, classes, space, problem; irrt.Tree.load_npz reads it)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--min-clearance", type=number(float, nonnegative=True), default=None, metavar="D",
                   help="states and motions valid only at clearance >= D from the environment; "
                        "--json then holds the path's clearance profile")  # fmt: skip
    add_irrt_arguments(p)
    from irrt.cli import session_run

    session_run.add_arguments(p, save=True)
    p.set_defaults(run=run)


def add_irrt_arguments(p: argparse.ArgumentParser, *, adaptive: bool = False) -> None:
    """I-RRT's options (also used by other commands that run I-RRT); ``adaptive``: the --adaptive default."""
    from irrt.interactive import CLOCKS, SAMPLERS

    defaults = _core.IrrtConfig()  # the core's defaults, shown in --help
    g = p.add_argument_group("I-RRT (--planner irrt or irrt-connect)")
    g.add_argument(
        "--sampler",
        choices=SAMPLERS,
        default=defaults.sampler,
        help="path: around the simulated user's predefined path; path-live: around the path walked so far",
    )
    g.add_argument(
        "--sigma",
        type=number(float, positive=True),
        help="sampler std dev, a displacement of the robot (default: the least of 2%% of the extent and 5%% of the robot radius)",
    )
    g.add_argument(
        "--sigma-rotation",
        type=number(float, positive=True),
        metavar="RAD",
        help="std dev of the rotation coordinates in radians (default: --sigma as a displacement)",
    )
    g.add_argument(
        "--k",
        type=number(int, positive=True),
        default=defaults.k,
        help=f"q_near: least distance x (1 + collision-cost x collision label) among the k nearest (default {defaults.k}: nearest)",
    )
    g.add_argument(
        "--collision-cost",
        type=number(float),
        default=defaults.collision_cost,
        help=f"weight of the collision label in that cost (default {defaults.collision_cost:g})",
    )
    g.add_argument(
        "--adaptive",
        action=Flag,
        default=adaptive,
        help=f"set sigma, the uniform share and alpha from the measured user (default: {'on' if adaptive else 'off'})",
    )
    g.add_argument("--alpha", type=number(float, unit=True), default=defaults.alpha,
                   help=f"user share of Fr (default {defaults.alpha:g})")  # fmt: skip
    g.add_argument("--p", type=number(int, positive=True), default=defaults.p,
                   help=f"nodes in Fa's centre of mass (default {defaults.p})")  # fmt: skip
    g.add_argument("--threads", type=number(int, positive=True), default=None,
                   help="irrt-connect: 2 grows the computer's share on a thread of its own (default: the cores "
                   "this process may use, at most 2); rrtconnect: 2 grows both trees on two threads (default 1); "
                   "runs repeat exactly only with 1")  # fmt: skip
    g.add_argument("--authority", type=number(float, unit=True), default=defaults.authority,
                   help="irrt-connect: the computer's share of the iterations while the user moves "
                   f"(default {defaults.authority:g}; a still user leaves it all)")  # fmt: skip
    g.add_argument(
        "--user-path", metavar="FILE|NAME", help="a .path file or a scene's named user path"
    )
    g.add_argument(
        "--user-trace",
        metavar="FILE",
        help="replay a user trace recorded by `irrt interact` (docs/trace.md), by --user-clock",
    )
    g.add_argument(
        "--user-speed",
        type=number(float, positive=True),
        help="C-space distance per --user-clock unit",
    )
    g.add_argument("--user-clock", choices=CLOCKS, default="iterations")
    g.add_argument(
        "--user-jitter",
        type=number(float),
        default=0.0,
        help="Gaussian user imprecision (a displacement of the robot)",
    )
    g.add_argument(
        "--user-leash",
        type=number(float, positive=True),
        metavar="D",
        help="the user feels Fa and walks back along the path while |Fa| > D (scene units); default: ignores Fa",
    )


def irrt_from_args(args: argparse.Namespace, problem, *, connect: bool):
    """The IRRT config (I-RRT-Connect's with ``connect``) and the simulated user (or None) the arguments
    describe."""
    from irrt.errors import InputError
    from irrt.interactive import IRRT, MAX_K, SimulatedUser
    from irrt.resolve import user_path

    if args.k > MAX_K:
        raise InputError(f"must be in [1, {MAX_K}], got {args.k}", field="--k")
    if args.collision_cost < 0:
        raise InputError(
            f"must be non-negative, got {args.collision_cost}", field="--collision-cost"
        )
    if args.sampler in ("path", "path+cs") and getattr(args, "user_path", None) is None:
        raise InputError(
            f"'{args.sampler}' samples around a predefined user path: give --user-path, or use path-live",
            field="--sampler",
        )
    config = IRRT(
        sampler=args.sampler,
        alpha=args.alpha,
        p=args.p,
        sigma=args.sigma,
        sigma_rotation=args.sigma_rotation,
        k=args.k,
        collision_cost=args.collision_cost,
        adaptive=args.adaptive,
        connect=connect,
        authority=args.authority,
    )
    for option in ("authority", "threads"):
        if not connect and option in args_given(args):
            raise InputError(f"--{option} is I-RRT-Connect's: add --planner irrt-connect",
                             field=f"--{option}")  # fmt: skip
    if getattr(args, "user_trace", None) is not None:
        from irrt.trace import load_user

        if args.user_path is not None or args.user_speed is not None:
            raise InputError(
                "--user-trace replays a recorded user: drop --user-path/--user-speed",
                field="--user-trace",
            )
        return config, load_user(problem, args.user_trace, args.user_clock)
    if args.user_path is None:
        for given, flag in ((args.user_speed, "--user-speed"), (args.user_leash, "--user-leash")):
            if given is not None:
                raise InputError(f"{flag} needs --user-path", field=flag)
        return config, None
    if args.user_speed is None:
        raise InputError("--user-path needs --user-speed", field="--user-speed")
    return config, SimulatedUser(
        user_path(problem, args.user_path),
        speed=args.user_speed,
        clock=args.user_clock,
        jitter=args.user_jitter,
        leash=args.user_leash,
    )


def run(args: argparse.Namespace) -> int:
    from irrt import interrupt
    from irrt.cli import session_run
    from irrt.cli.args import EXIT_INTERRUPTED
    from irrt.planning import INTERACTIVE, plan
    from irrt.resolve import load

    session_run.check_resume(args)
    if args.resume is not None:
        args.planner = session_run.resumed_planner(args)
    args.planner = args.planner or "rrtconnect"
    if args.tree_out is not None:  # before loading or planning anything
        _check_tree_out(args)
    problem = load(args.problem)
    if args.min_clearance is not None:
        problem = _with_min_clearance(problem, args.min_clearance)
    cad_frame = None
    if args.cad_path_out:  # checked before planning: a scene made from CAD
        from irrt.cad.pathout import cad_frame_of

        cad_frame = cad_frame_of(args.problem)
    time_limit = args.time_limit
    if time_limit is None and args.max_iterations is None:
        time_limit = 30.0
    planner, user = args.planner, None
    if planner in INTERACTIVE and args.resume is None:
        planner, user = irrt_from_args(args, problem, connect=planner == "irrt-connect")
    elif args.user_path is not None or args.user_trace is not None:
        from irrt.errors import InputError

        field = "--user-path" if args.user_path is not None else "--user-trace"
        raise InputError("a simulated user needs --planner irrt or irrt-connect", field=field)

    def work():  # in a helper thread, the Ctrl-C handler installed (irrt.interrupt)
        if sys.stderr.isatty():
            limit = (
                f"{time_limit:g} s"
                if time_limit is not None
                else f"{args.max_iterations} iterations"
            )
            print(f"irrt: planning with {args.planner} for up to {limit} (Ctrl-C stops it, the result so far is printed)",
                  file=sys.stderr, flush=True)  # fmt: skip
        if args.resume is not None or args.save_session is not None:
            return session_run.plan_session(
                args, problem, planner, user, time_limit, tree=args.tree_out is not None
            )
        return plan(
            problem,
            planner,
            user=user,
            seed=args.seed,
            time_limit=time_limit,
            max_iterations=args.max_iterations,
            range=args.range,
            goal_bias=args.goal_bias,
            extend=args.extend,
            **({"balance": args.balance} if args.balance is not None else {}),
            simplify=args.simplify,
            stop=interrupt.STOP,
            max_memory_mb=args.max_memory,
            tree=args.tree_out is not None,
            **({"threads": args.threads} if args.threads is not None else {}),
        )

    result = interrupt.run(work)
    if args.path_out and result.solved:
        from irrt.io.pathfile import write_path

        write_path(args.path_out, result.path)
    if args.cad_path_out and result.solved:
        from irrt.cad.pathout import write_cad_path

        assert cad_frame is not None
        write_cad_path(args.cad_path_out, cad_frame, result.path)
    if args.json:
        out = result.to_json()
        if args.min_clearance is not None and result.solved:
            from irrt.clearance import path_clearance

            out["clearance"] = path_clearance(problem, result.path).to_json(args.min_clearance)
        print(json.dumps(out))
    else:
        _print_result(problem.name, result)
    if args.tree_out is not None and result.tree is not None:
        _write_tree(args.tree_out, result.tree, problem)
    if result.status == "stopped":
        unwritten = f" (no path for {args.path_out})" if args.path_out else ""
        print(
            f"irrt: interrupted: the planner stopped unsolved after {result.iterations} iterations{unwritten}",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    return 0


def _with_min_clearance(problem, d: float):
    """The problem valid only at clearance >= d; start and goal must have it."""
    from irrt.errors import InputError

    for which, state in (("start", problem.start), ("goal", problem.goal)):
        if not problem.clearance_ok(state, d)[0]:
            have = problem.distance(state)[0][0]
            raise InputError(f"the {which} state's clearance is {have:.6g}, below {d:g}",
                             field="--min-clearance")  # fmt: skip
    return problem.with_min_clearance(d)


def _check_tree_out(args: argparse.Namespace) -> None:
    """``--tree-out`` needs I-RRT and a place where a file can be written."""
    from irrt.errors import InputError
    from irrt.tree import check_writable

    if args.planner not in ("irrt", "irrt-connect"):
        raise InputError(f"the final tree is written for the irrt planner and irrt-connect only (add --planner "
                         f"irrt or irrt-connect, not {args.planner})", field="--tree-out")  # fmt: skip
    check_writable(args.tree_out, "--tree-out")


def _write_tree(path: str, tree, problem) -> None:
    """The tree file, written atomically; a failed write is one line naming ``--tree-out``."""
    from irrt.errors import InputError
    from irrt.tree import Tree

    try:
        Tree.from_batch(tree).save_npz(path, space=problem.space, problem=problem.name)
    except OSError as e:
        raise InputError(
            f"cannot write the tree: {e.strerror or e}", file=path, field="--tree-out"
        ) from None


def _print_result(name: str, result) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{result.planner} on {name}", show_header=False)
    rows = [
        ("solved", str(result.solved)),
        ("status", result.status),
        ("time", f"{result.time_s:.4f} s"),
        ("iterations", str(result.iterations)),
        ("nodes", str(result.nodes)),
        ("validity checks", str(result.checks)),
        *(
            [("extensions", ", ".join(f"{k} {v}" for k, v in result.extensions.items()))]
            if result.extensions
            else []
        ),
        ("path states", str(len(result.path))),
        ("path length", "-" if result.path_length is None else f"{result.path_length:.4f}"),
    ]
    for k, v in rows:
        table.add_row(k, v)
    Console().print(table)
