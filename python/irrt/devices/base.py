"""The one interface of every user input device: pose (and optional force) in, ``Fa`` out.

A device runs its own thread at its own rate (the paper's interaction loop,
DESIGN.md §1) and hands each sample to :meth:`UserLink.submit`, which gives
it to the planner and returns the algorithm's pseudo-force ``Fa``; the
device renders ``Fa`` as it can (an arrow in the viewer, a force on a haptic
arm). Nothing a device does can stall the planner: ``submit`` only writes
the planner's user slot and reads its latest published feedback.
"""

from __future__ import annotations

import sys
import threading
import time
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from irrt.devices.link import UserLink


_PRESENCE_LOCK = threading.Lock()


class Presence:
    """Whether a device is still delivering; each change is one line on stderr and a note in the status.

    A device that stops delivering (a silent UDP driver, an unplugged
    SpaceMouse, the last browser tab closed) calls :meth:`lost`: the session
    goes on with the last user state the planner has, and says so;
    :meth:`back` when samples arrive again ("reconnected").
    """

    def __init__(self, name: str) -> None:
        self.name = name
        self.why: str | None = None
        self.losses = 0
        self.reconnections = 0

    @property
    def is_lost(self) -> bool:
        return self.why is not None

    def _log(self, message: str) -> None:
        print(f"irrt: {self.name}: {message}", file=sys.stderr, flush=True)

    def lost(self, why: str) -> None:
        if self.why is None:
            self.why = why
            self.losses += 1
            self._log(f"{why}; the session goes on with the last user state")

    def back(self, how: str = "reconnected") -> None:
        if self.why is not None:
            self.why = None
            self.reconnections += 1
            self._log(how)

    def describe(self) -> str:
        """For the status line: the loss while lost, ``reconnected`` after one, else nothing."""
        if self.why is not None:
            return f" · **lost**: {self.why}; holding the last user state"
        return f" · reconnected (lost {self.losses}×)" if self.reconnections else ""


class Device(ABC):
    """A source of ``q_user`` (and maybe ``Fu``) that accepts ``Fa`` back.

    ``name``: as on the command line; ``rate_hz``: its nominal sample rate;
    ``gives_force``: True when it sends its own ``Fu`` (else the link derives
    ``Fu`` from the velocity).
    """

    name: str = "device"
    rate_hz: float = 60.0
    gives_force: bool = False

    @abstractmethod
    def start(self, link: UserLink) -> None:
        """Starts the device's thread, submitting samples to ``link``."""

    @abstractmethod
    def stop(self) -> None:
        """Stops the thread and releases the hardware or socket; idempotent."""

    @property
    def presence(self) -> Presence:
        """Lost / reconnected bookkeeping (created on first use)."""
        with _PRESENCE_LOCK:  # the device thread and the viewer's must see the same one
            p = self.__dict__.get("_presence")
            if p is None:
                p = self.__dict__["_presence"] = Presence(self.name)
            return p

    def status(self) -> str:
        """One line for the viewer's panel."""
        return self.name + self.presence.describe()


class TickerDevice(Device):
    """A device polled at a fixed rate: subclasses implement :meth:`tick`.

    Polling (rather than submitting only on change) matters for position
    devices: ``Fu`` is their velocity, and it must fall to zero when the
    user stops, which only a new sample can tell the planner.
    """

    def __init__(self, rate_hz: float = 60.0) -> None:
        self.rate_hz = float(rate_hz)
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.fa = np.zeros(0)
        self.errors = 0
        self.last_error: str | None = None

    @abstractmethod
    def tick(self, now: float) -> tuple[np.ndarray, np.ndarray | None] | None:
        """The sample at ``now`` (monotonic seconds): ``(q, fu or None)``, or None to skip."""

    def on_fa(self, fa: np.ndarray) -> None:
        """``Fa`` after each sample (a haptic device would render it)."""
        self.fa = fa

    def start(self, link: UserLink) -> None:
        if self._thread is not None:
            return
        self._stop.clear()
        self._thread = threading.Thread(
            target=self._run, args=(link,), name=f"irrt-device-{self.name}", daemon=True
        )
        self._thread.start()

    def _run(self, link: UserLink) -> None:
        period = 1.0 / self.rate_hz
        next_t = time.monotonic()
        while not self._stop.is_set():
            now = time.monotonic()
            try:
                sample = self.tick(now)
                if sample is not None:
                    self.on_fa(link.submit(sample[0], sample[1], now=now))
            except Exception as e:  # a device fault must not end the session: count, show, go on
                self.errors += 1
                self.last_error = f"{type(e).__name__}: {e}"
            next_t += period
            delay = next_t - time.monotonic()
            if delay < -period:  # fell behind (a stall): resynchronise instead of bursting
                next_t = time.monotonic()
                delay = 0.0
            self._stop.wait(max(delay, 0.0))

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)
        self._thread = None
