"""The local executor: a pool of worker processes, results yielded as they finish.

Runs are independent and each holds a core for its whole duration (the
planner is native and releases the GIL, but one run is single-threaded), so
one process per core is the right unit; ``workers=1`` runs in-process, which
is what the tests and a debugger want. Processes are *spawned*, not forked:
the parent may hold threads (the progress bar, Ray's client) that a fork
would copy in an undefined state. Leaving the iteration early (an error, a
Ctrl-C) terminates the pool's own workers instead of waiting for their runs
to reach the time limit. After a Ctrl-C (:mod:`irrt.interrupt`) the
iteration ends by itself: workers ignore SIGINT, the runs in flight are
abandoned, and an in-process run cut short by the stop flag is not yielded
(it did not finish).
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Generator, Sequence
from typing import Any, TypeVar

from irrt import interrupt
from irrt.errors import InputError

T = TypeVar("T")


def default_workers() -> int:
    """The cores this process may use (the affinity mask, not the machine's total)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def _indexed(job: tuple[Callable[[Any], Any], int, Any]) -> tuple[int, Any]:
    fn, index, item = job
    return index, fn(item)


def _next(results: Any) -> tuple[Any, Any]:
    """The next finished ``(index, result)``, or ``(None, None)`` once Ctrl-C was pressed."""
    while not interrupt.requested():
        try:
            return results.next(timeout=0.1)
        except multiprocessing.TimeoutError:
            continue
    return None, None


class LocalPool:
    """``run(fn, items)`` yields ``(item, fn(item))`` in completion order, on ``workers`` processes."""

    name = "local"

    def __init__(self, workers: int | None = None) -> None:
        if workers is not None and workers <= 0:
            raise InputError(f"must be positive, got {workers}", field="--workers")
        self.workers = workers or default_workers()

    def describe(self) -> str:
        return f"{self.workers} local worker{'s' if self.workers != 1 else ''}"

    def run(
        self, fn: Callable[[T], Any], items: Sequence[T]
    ) -> Generator[tuple[T, Any], None, None]:
        if not items:
            return
        if self.workers == 1 or len(items) == 1:
            for item in items:
                if interrupt.requested():
                    return
                result = fn(item)
                if interrupt.requested():
                    return
                yield item, result
            return
        ctx = multiprocessing.get_context("spawn")
        pool = ctx.Pool(min(self.workers, len(items)), initializer=interrupt.ignore_in_worker)
        try:
            jobs = [(fn, i, item) for i, item in enumerate(items)]
            results = pool.imap_unordered(_indexed, jobs, chunksize=1)
            for _ in items:
                index, result = _next(results)
                if index is None:
                    return
                yield items[index], result
            pool.close()
            pool.join()
        finally:
            pool.terminate()

    def close(self) -> None:
        """Nothing is kept between runs (each :meth:`run` has its own pool)."""
