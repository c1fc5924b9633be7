"""Saved sessions on the command line: ``irrt plan --planner irrt --resume FILE / --save-session FILE`` and
``irrt interact --resume FILE`` (docs/session-format.md).

A resumed session takes its I-RRT parameters, seed, tree, random stream and simulated user from the file, so
options that would set them again are refused rather than silently ignored.
"""

from __future__ import annotations

import argparse
import sys

from irrt.cli.args import given as args_given
from irrt._core import Result
from irrt.errors import InputError, IrrtError

#: Options whose values a resumed session takes from the file (dest names).
FROM_FILE = ("seed", "sampler", "sigma", "sigma_rotation", "alpha", "p", "k", "collision_cost", "adaptive",
             "user_path", "user_trace", "user_speed", "user_clock", "user_jitter", "user_leash", "range",
             "goal_bias", "authority")  # fmt: skip


def add_arguments(p: argparse.ArgumentParser, *, save: bool) -> None:
    g = p.add_argument_group("saved sessions (docs/session-format.md)")
    g.add_argument("--resume", metavar="FILE", help="continue a saved session exactly where it was saved "
                   "(its parameters, seed and simulated user come from the file; the limits count from there)")  # fmt: skip
    if save:
        g.add_argument("--save-session", metavar="FILE", help="save the session when the run ends (also on Ctrl-C), "
                       "to continue it with --resume or `irrt interact --resume`")  # fmt: skip


def check_resume(args: argparse.Namespace) -> None:
    """Refuses options a resumed session would ignore, given on the command line even with their default
    values (one InputError naming them)."""
    if getattr(args, "resume", None) is None:
        return
    given = [d for d in FROM_FILE if d in args_given(args)]
    if given:
        names = ", ".join("--" + d.replace("_", "-") for d in given)
        raise InputError(
            f"the saved session sets its own parameters, seed and user: drop {names}",
            field="--resume",
        )


def resumed_planner(args: argparse.Namespace) -> str:
    """The planner of the session in ``--resume`` (``irrt`` or ``irrt-connect``); a ``--planner`` naming another
    one is refused (InputError naming the file)."""
    from irrt import session_file

    saved = session_file.read(args.resume)
    name = "irrt-connect" if saved.config().connect else "irrt"
    if args.planner is not None and args.planner != name:
        raise InputError(f"saved by {name}, not {args.planner}: drop --planner", file=args.resume,
                         field="--planner")  # fmt: skip
    return name


def plan_session(
    args: argparse.Namespace,
    problem,
    planner,
    user,
    time_limit: float | None,
    *,
    tree: bool = False,
):
    """``irrt plan`` through a session (to resume or save one); Ctrl-C stops it and still saves. Returns a Result
    (with ``tree``: holding the session's final tree)."""
    from irrt import interrupt
    from irrt.interactive import Session

    if args.planner not in ("irrt", "irrt-connect"):
        raise InputError(
            "saved sessions are interactive sessions: add --planner irrt or irrt-connect",
            field="--resume" if args.resume else "--save-session",
        )
    if args.max_memory is not None:
        raise InputError("not available with --resume / --save-session", field="--max-memory")
    limits = {"time_limit": time_limit, "max_iterations": args.max_iterations}
    threads = {"threads": args.threads} if getattr(args, "threads", None) is not None else {}
    if args.resume is not None:
        session = Session.load(args.resume, problem, **limits, **threads)
    else:
        overrides = {
            k: v for k, v in (("range", args.range), ("goal_bias", args.goal_bias)) if v is not None
        }
        session = Session(
            problem, planner.replace(**overrides), user=user, seed=args.seed, **limits, **threads
        )
    session.start()
    while not session.wait(0.1):
        if interrupt.requested():
            session.stop()
    done = session.result()
    if done is None:  # a finished session always has one; say so rather than crash on None
        raise IrrtError("the session finished without a result")
    result: Result = done
    if tree:
        result = result.replace(tree=session.nodes(0))
    if args.save_session is not None:
        info = session.save(args.save_session)
        print(f"irrt: saved session {args.save_session} ({info['nodes']} nodes at iteration {info['iterations']}, "
              f"{info['bytes'] / 1e6:.3g} MB)", file=sys.stderr)  # fmt: skip
    if args.simplify and result.solved:
        from irrt.planning import simplify

        path = simplify(problem, result.path, seed=session.seed)
        result = result.replace(path=path, path_length=problem.path_length(path))
    return result
