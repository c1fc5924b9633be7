"""A function run in a forked child process, so that native code crashing on bad input cannot end the caller.

assimp is a C++ library, and malformed mesh files break it: 6.0.5 segfaults
on some (tests/test_isolated.py), and a 2 KB COLLADA file whose nodes
instance each other exponentially makes it allocate without end. The loader
therefore imports in a child: :func:`call` forks, runs the function there
with its output silenced, its address space capped (``memory_bytes`` above
the parent's) and a time limit (``time_limit_s``), and sends the result (or
the exception) back pickled through a pipe. A child that dies (a signal, the
cap, the limit) becomes :class:`ChildFailed` in the caller, which stays
alive. A fork per call (about 10 ms of CPU for a small mesh, against 1 ms
in-process) rather than a long-lived worker, so that a file that corrupts
the library's heap without crashing cannot spoil the next one; where
``os.fork`` is missing the function runs in-process.
"""

from __future__ import annotations

import faulthandler
import os
import pickle
import select
import signal
import sys
import time
import warnings
from collections.abc import Callable
from typing import TypeVar

__all__ = ["MEMORY_BYTES", "TIME_LIMIT_S", "ChildFailed", "call"]

T = TypeVar("T")

#: Default address space the child may add to what it inherits.
MEMORY_BYTES = 1 << 30
#: Default wall-clock seconds the child may run.
TIME_LIMIT_S = 300.0


class ChildFailed(Exception):
    """The child died without a result: a crash (signal), the memory cap or the time limit (message says which)."""


def call(
    fn: Callable[..., T],
    *args: object,
    memory_bytes: int = MEMORY_BYTES,
    time_limit_s: float = TIME_LIMIT_S,
) -> T:
    """``fn(*args)`` computed in a forked child: its value, or the exception it raised, re-raised here.

    The child may allocate ``memory_bytes`` of address space beyond the parent's
    and run ``time_limit_s`` seconds.
    """
    if not hasattr(os, "fork"):
        return fn(*args)
    read_end, write_end = os.pipe()
    # Python >= 3.12 warns on fork with threads; the child uses none of them
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        pid = os.fork()
    if pid == 0:  # the child: never returns
        os.close(read_end)
        _child(write_end, fn, args, memory_bytes)
    os.close(write_end)
    try:
        data = _read_all(read_end, time.monotonic() + time_limit_s)
        if data is None:
            os.kill(pid, signal.SIGKILL)
    except BaseException:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        raise
    finally:
        os.close(read_end)
    _, status = os.waitpid(pid, 0)
    if data is None:
        raise ChildFailed(f"ran longer than {time_limit_s:g} s")
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        try:
            name = signal.Signals(sig).name
        except ValueError:
            name = f"signal {sig}"
        raise ChildFailed(f"crashed ({name})")
    if not data:
        raise ChildFailed(f"exited with status {os.waitstatus_to_exitcode(status)} and no result")
    ok, value = pickle.loads(data)
    if ok:
        return value
    raise value


def _child(
    write_end: int, fn: Callable[..., object], args: tuple[object, ...], memory_bytes: int
) -> None:
    """Run in the child: quiet, capped, result pickled to ``write_end``; exits without Python's teardown."""
    code = 1
    try:
        faulthandler.disable()  # a crash here is reported by the parent, not dumped on the terminal
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)  # the library's output
        os.dup2(devnull, 2)
        sys.stdout = sys.stderr = open(devnull, "w")  # noqa: SIM115 - Python's, until os._exit
        _cap_memory(memory_bytes)
        try:
            payload: tuple[bool, object] = (True, fn(*args))
        except MemoryError:
            payload = (False, ChildFailed(f"needed more than {memory_bytes >> 20} MiB"))
        except Exception as e:  # noqa: BLE001 - sent to the parent, which re-raises it
            payload = (False, e)
        try:
            data = pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as e:  # noqa: BLE001 - an unpicklable exception still gets its message through
            data = pickle.dumps((False, ChildFailed(f"{type(e).__name__}: {e}")))
        with os.fdopen(write_end, "wb") as fh:
            fh.write(data)
        code = 0
    finally:
        os._exit(code)


def _cap_memory(memory_bytes: int) -> None:
    try:
        import resource

        with open("/proc/self/statm") as fh:
            current = int(fh.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
        _, hard = resource.getrlimit(resource.RLIMIT_AS)
        cap = current + memory_bytes
        if hard == resource.RLIM_INFINITY or cap < hard:
            resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
    except (ImportError, OSError, ValueError):
        pass  # no /proc or no rlimits: the time limit still applies


def _read_all(fd: int, deadline: float) -> bytes | None:
    """Everything written to ``fd`` until the writer closes it; None at the deadline."""
    chunks: list[bytes] = []
    while True:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            return None
        chunk = os.read(fd, 1 << 20)
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)
