"""Ctrl-C for long native work: SIGINT becomes a request to stop, answered at once.

The planners run natively with the GIL released, so a Python signal handler
cannot run in a thread that is planning until the planner returns. The
long commands (``irrt plan``, ``bench``, ``analysis``) therefore do their
work through :func:`run`, which executes it in a helper thread while the
main thread only waits. The first Ctrl-C runs the handler there at once:
it sets :data:`STOP`, this process's native :class:`irrt.StopFlag`, which
every planner started with ``stop=STOP`` reads at each iteration (it
returns with status ``"stopped"``) and which loops between runs check with
:func:`requested`; the work then finishes what it must (write the rows and
files done so far) and returns. A second Ctrl-C raises
:class:`KeyboardInterrupt` at once, for a user who will not wait.

The terminal sends SIGINT to the whole process group, so pool workers
ignore it (:func:`ignore_in_worker`, their initializer): the parent decides,
and terminates them, instead of each printing a traceback.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from typing import Any, TypeVar

from irrt._core import StopFlag

T = TypeVar("T")

#: The process's interrupt flag: set by the first Ctrl-C during :func:`run`.
STOP = StopFlag()


def requested() -> bool:
    """True once Ctrl-C asked the work to stop."""
    return STOP.is_set


def ignore_in_worker() -> None:
    """A worker process's initializer: SIGINT is the parent's to handle."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _handle(signum: int, frame: Any) -> None:
    if STOP.is_set:
        raise KeyboardInterrupt
    STOP.set()


def run(fn: Callable[..., T], *args: Any) -> T:
    """``fn(*args)`` in a helper thread, with the first Ctrl-C setting :data:`STOP`.

    Returns what ``fn`` returns and re-raises what it raises; :data:`STOP`
    stays set afterwards, for the caller to see (:func:`requested`), and is
    cleared when the next :func:`run` starts. Outside the main thread (no
    signal can be handled there) it simply calls ``fn``.
    """
    if threading.current_thread() is not threading.main_thread():
        return fn(*args)
    STOP.clear()  # an earlier Ctrl-C in this process (an in-process caller of the CLI) is not this work's
    box: dict[str, Any] = {}

    def work() -> None:
        try:
            box["value"] = fn(*args)
        except BaseException as e:  # noqa: BLE001 - handed to the main thread as is
            box["error"] = e

    thread = threading.Thread(target=work, name="irrt-work", daemon=True)
    previous = signal.signal(signal.SIGINT, _handle)
    try:
        thread.start()
        while (
            thread.is_alive()
        ):  # a signal the kernel gave another thread is handled at the next wake-up
            thread.join(0.1)
    finally:
        signal.signal(signal.SIGINT, previous)
    if "error" in box:
        raise box["error"]
    return box["value"]
