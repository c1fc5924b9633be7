"""Every script in examples/ runs to the end on a small budget (IRRT_EXAMPLE_BUDGET=smoke).

Each runs as its reader would run it, in a fresh folder (they write traces there), and fails
the test on a non-zero exit. The UDP driver talks to a real `irrt interact --device udp`. The
screenshots drive a browser for minutes on a loaded machine: tests/test_examples_browser.py runs
them with the browser tests, so `make check` stays quick.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SAFETY = 120  # seconds: a hung example fails instead of stalling the suite
NEEDS_PEER = {"04_udp_driver.py"}  # talks to a running `irrt interact --device udp`
NEEDS_BROWSER = {"05_screenshots.py"}  # tests/test_examples_browser.py


def run_example(name: str, cwd: Path, *args: str, timeout: float = SAFETY) -> None:
    env = {**os.environ, "IRRT_EXAMPLE_BUDGET": "smoke"}
    done = subprocess.run([sys.executable, str(EXAMPLES / name), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)  # fmt: skip
    assert done.returncode == 0, f"{name} exited {done.returncode}:\n{done.stdout}\n{done.stderr}"


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_the_examples_folder_is_covered():
    # A new example is smoke-run without touching this file; this guards the special cases' names.
    names = {p.name for p in EXAMPLES.glob("*.py")}
    assert NEEDS_PEER | NEEDS_BROWSER <= names and len(names) >= 6


@pytest.mark.parametrize(
    "name",
    sorted(p.name for p in EXAMPLES.glob("*.py") if p.name not in NEEDS_PEER | NEEDS_BROWSER),
)
def test_example_runs(name, tmp_path):
    run_example(name, tmp_path)


def test_udp_driver_example_talks_to_irrt_interact(tmp_path):
    port = free_udp_port()
    server = subprocess.Popen([sys.executable, "-m", "irrt", "interact", "labyrinth", "--device", "udp",
                               "--udp-port", str(port), "--port", "0", "--duration", str(SAFETY),
                               "--out", str(tmp_path / "out")],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    try:
        assert server.stdout is not None
        for line in server.stdout:  # the UDP device listens once the viewer prints its URL
            if line.startswith("open "):
                break
        else:
            pytest.fail(f"irrt interact ended before listening:\n{server.stderr.read()}")
        run_example("04_udp_driver.py", tmp_path, str(port))
    finally:
        server.terminate()
        server.wait(SAFETY)
