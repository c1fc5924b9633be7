"""A sweep killed with SIGKILL mid-run loses no finished row, and its restart runs only what is missing."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time

from irrt.experiments.store import DB_NAME

ARGS = ["--samplers", "mag,path", "--sigmas", "0.1,1", "--speeds", "0.002,0.004", "--runs", "3",
        "--time-limit", "60", "--max-iterations", "6000", "--workers", "2", "--no-progress"]  # fmt: skip
TOTAL = 2 * 2 * 2 * 3


def analysis(out, *extra) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "irrt", "analysis", *ARGS, "--out", str(out), *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
    )  # fmt: skip


def stored(out) -> dict[str, tuple]:
    """key -> (iterations, nodes, finished_at), read while the sweep may still be writing (WAL)."""
    db = out / DB_NAME
    if not db.exists():
        return {}
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=10)
    try:
        return {
            k: rest
            for k, *rest in con.execute("SELECT key, iterations, nodes, finished_at FROM runs")
        }
    except sqlite3.OperationalError:  # tables not created yet
        return {}
    finally:
        con.close()


def test_kill_mid_run_then_resume(tmp_path):
    out = tmp_path / "sweep"
    proc = analysis(out)
    deadline = time.monotonic() + 60
    while len(stored(out)) < 4 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its workers: the group this test started
    proc.wait()
    before = stored(out)
    assert 4 <= len(before) < TOTAL, "the sweep was not cut mid-run"
    time.sleep(
        1.1
    )  # finished_at has a one-second resolution: a re-run row would show a later stamp
    done = analysis(out)
    stdout, stderr = done.communicate(timeout=120)
    assert done.returncode == 0, stderr
    after = stored(out)
    assert len(after) == TOTAL
    assert {k: after[k] for k in before} == before  # finished rows neither lost nor recomputed
    assert (
        f"{TOTAL - len(before)} runs in" in stdout
        and f"{len(before)} were already stored" in stdout
    )
    con = sqlite3.connect(out / DB_NAME)
    assert con.execute("SELECT COUNT(*), COUNT(DISTINCT key) FROM runs").fetchone() == (
        TOTAL,
        TOTAL,
    )
    con.close()
    csv_rows = (out / "results.csv").read_text().splitlines()
    assert len(csv_rows) == TOTAL + 1 and len(set(csv_rows)) == TOTAL + 1
    assert (out / "fig9.png").exists() and (out / "summary.md").exists()
