"""The Ray executor: the same runs as Ray tasks on an existing cluster (``--ray ADDRESS|auto``).

Ray is an optional extra (``pip install 'irrt[ray]'``). Tasks run the very
function the local pool runs and return the same rows; only the parent
writes the database, so a task retried by Ray after a node failure is
stored once. Every node must have irrt installed (the same version: rows
carry no code), and a scene given as a file must exist at the same path
on every node.

A bad address must fail fast and clearly: ``ray.init`` on an unreachable
``host:port`` retries for a long time, so the address is first probed with
a plain TCP connection (5 s).
"""

from __future__ import annotations

import socket
from collections.abc import Callable, Generator, Sequence
from typing import Any, TypeVar
from urllib.parse import urlparse

from irrt import interrupt
from irrt.errors import InputError
from irrt.experiments.pool import _indexed

T = TypeVar("T")
DEFAULT_GCS_PORT = 6379
CLIENT_PORT = 10001


def _host_port(address: str) -> tuple[str, int] | None:
    """``(host, port)`` to probe, or None for ``auto`` (Ray finds the cluster itself)."""
    if address == "auto":
        return None
    url = urlparse(address if "://" in address else f"gcs://{address}")
    if not url.hostname:
        raise InputError(
            f"not a Ray address: {address!r} (expected HOST:PORT, ray://HOST:PORT or auto)",
            field="--ray",
        )
    try:
        port = url.port
    except ValueError:
        raise InputError(f"bad port in Ray address {address!r}", field="--ray") from None
    return url.hostname, port or (CLIENT_PORT if url.scheme == "ray" else DEFAULT_GCS_PORT)


def _probe(address: str, timeout: float = 5.0) -> None:
    target = _host_port(address)
    if target is None:
        return
    try:
        with socket.create_connection(target, timeout=timeout):
            pass
    except OSError as e:
        raise InputError(
            f"unreachable Ray address {address!r}: {e.strerror or e}", field="--ray"
        ) from None


class RayExecutor:
    """``run(fn, items)`` as Ray tasks; yields ``(item, result)`` as tasks finish.

    With ``address=None`` it uses the Ray instance this process already
    initialised (the tests start one with ``ray.init(num_cpus=2)``).
    """

    name = "ray"

    def __init__(self, address: str | None) -> None:
        try:
            import ray
        except ImportError:
            raise InputError(
                "Ray is not installed (pip install 'irrt[ray]')", field="--ray"
            ) from None
        self._ray = ray
        self._owned = False
        if ray.is_initialized():
            return
        if address is None:
            raise InputError("no Ray instance in this process and no address given", field="--ray")
        _probe(address)
        try:
            ray.init(address=address, log_to_driver=False, configure_logging=False)
        except Exception as e:  # noqa: BLE001 - ConnectionError, RuntimeError, ...: one line, whatever Ray raised
            first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            raise InputError(
                f"cannot connect to Ray at {address!r}: {first}", field="--ray"
            ) from None
        self._owned = True

    def describe(self) -> str:
        cpus = self._ray.cluster_resources().get("CPU", 0)
        return f"Ray cluster ({int(cpus)} CPUs)"

    def run(
        self, fn: Callable[[T], Any], items: Sequence[T]
    ) -> Generator[tuple[T, Any], None, None]:
        ray = self._ray
        remote = ray.remote(num_cpus=1, max_retries=3)(_indexed)
        pending = [remote.remote((fn, i, item)) for i, item in enumerate(items)]
        try:
            while (
                pending and not interrupt.requested()
            ):  # Ctrl-C: the tasks in flight are cancelled below
                ready, pending = ray.wait(pending, num_returns=1, timeout=0.2)
                for ref in ready:
                    index, result = ray.get(ref)
                    yield items[index], result
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)

    def close(self) -> None:
        """Disconnects if this executor connected (a cluster itself is never stopped)."""
        if self._owned and self._ray.is_initialized():
            self._ray.shutdown()
            self._owned = False
