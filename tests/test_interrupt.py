"""Ctrl-C (SIGINT to the process group, as a terminal sends it) on the long commands stops them cleanly.

Each command is started as a subprocess in its own session and sent SIGINT
once it has demonstrably started working (a line it prints, a row it
stored); it must exit with 130, without a traceback, having written what
it had finished. Timeouts here are safety nets, never the assertion.
"""

from __future__ import annotations

import importlib.util
import json
import os
import pty
import select
import signal
import sqlite3
import subprocess
import sys
import threading
import time

import irrt
import numpy as np
import pytest
import trimesh
from irrt.experiments.store import DB_NAME
from mesh_files import write_cfg

SAFETY = 120.0  # seconds


def irrt_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "irrt", *args]


def ctrl_c(proc: subprocess.Popen) -> None:
    os.killpg(proc.pid, signal.SIGINT)  # the whole group, as a terminal's Ctrl-C


class Lines:
    """Lines of a child's stream, collected by a thread; ``wait`` polls for a predicate."""

    def __init__(self, read) -> None:
        self.lines: list[str] = []
        self._thread = threading.Thread(target=self._pump, args=(read,), daemon=True)
        self._thread.start()

    def _pump(self, read) -> None:
        buf = ""
        while True:
            chunk = read()
            if not chunk:
                break
            buf += chunk
            *done, buf = buf.split("\n")
            self.lines += [ln.rstrip("\r") for ln in done]
        if buf:
            self.lines.append(buf)

    def wait(self, predicate, what: str) -> str:
        deadline = time.monotonic() + SAFETY
        while time.monotonic() < deadline:
            hit = next((ln for ln in list(self.lines) if predicate(ln)), None)
            if hit is not None:
                return hit
            time.sleep(0.02)
        raise TimeoutError(f"no {what} in {self.lines}")

    def text(self) -> str:
        self._thread.join(SAFETY)
        return "\n".join(self.lines)


def pty_reader(master: int):
    def read() -> str:
        while True:
            ready, _, _ = select.select([master], [], [], 0.1)
            if ready:
                try:
                    return os.read(master, 4096).decode("utf-8", "replace")
                except OSError:  # EIO: the child closed its end
                    return ""

    return read


def caged_goal_cfg(tmp_path) -> str:
    """An SE(2) OMPL.app-style problem whose goal sits inside a closed box surface that is
    taller than the robot (collision is between surfaces, so the inside is free but no motion
    leaves it): no planner solves it, however fast the machine."""
    cage = trimesh.creation.box((3.0, 3.0, 3.0))
    cage.apply_translation((7.0, 7.0, 0.0))
    keys = {"robot": "robot.stl", "world": "cage.stl", "start.x": -7, "start.y": -7, "start.theta": 0,
            "goal.x": 7, "goal.y": 7, "goal.theta": 0, "volume.min.x": -10, "volume.min.y": -10,
            "volume.max.x": 10, "volume.max.y": 10}  # fmt: skip
    meshes = {"robot.stl": trimesh.creation.box((0.5, 0.5, 0.5)), "cage.stl": cage}
    return str(write_cfg(tmp_path, meshes, keys))


def test_caged_goal_cfg_is_unsolvable(tmp_path):
    problem = irrt.Problem.from_cfg(caged_goal_cfg(tmp_path))
    assert problem.is_valid(np.array([problem.start, problem.goal])).all()
    result = irrt.plan(problem, "rrt", seed=0, max_iterations=100_000)
    assert not result.solved and result.nodes > 1_000


def test_plan_is_stopped_through_its_stop_flag_and_prints_the_result(tmp_path):
    master, slave = pty.openpty()  # stderr on a terminal: `irrt plan` says it is planning there
    out = tmp_path / "never.path"
    # An unsolvable problem: the labyrinth, solved by RRT in about 0.4 s, raced the signal.
    cfg = caged_goal_cfg(tmp_path)
    proc = subprocess.Popen(irrt_cmd("plan", cfg, "--planner", "rrt", "--time-limit", "600", "--json",
                                     "--path-out", str(out)),
                            stdout=subprocess.PIPE, stderr=slave, stdin=subprocess.DEVNULL, text=True,
                            start_new_session=True)  # fmt: skip
    os.close(slave)
    err = Lines(pty_reader(master))
    try:
        err.wait(lambda ln: "planning with rrt" in ln, "planning line")
        ctrl_c(proc)
        stdout, _ = proc.communicate(timeout=SAFETY)
    finally:
        if proc.poll() is None:
            proc.kill()
    text = err.text()
    os.close(master)
    assert proc.returncode == 130, text
    doc = json.loads(stdout)
    assert (
        doc["status"] == "stopped"
        and not doc["solved"]
        and doc["iterations"] > 0
        and doc["nodes"] > 0
    )
    assert doc["path"] == [] and not out.exists()  # unsolved: no path, as after a timeout
    assert "interrupted" in text and "no path for" in text and "Traceback" not in text


def test_a_stop_flag_ends_plan_and_plan_irrt_from_another_thread(caged):
    # An unsolvable problem: on one the planners can solve, a fast machine
    # solved before the flag was set (the labyrinth, with I-RRT, in 0.28 s).
    flag = irrt.StopFlag()
    flag.set()
    before = irrt.plan(caged, "rrt", time_limit=600, stop=flag)
    assert (before.status, before.iterations) == ("stopped", 0)
    flag.clear()
    for planner in ("rrt", irrt.IRRT(sampler="uniform")):
        flag.clear()
        timer = threading.Timer(0.3, flag.set)
        timer.start()
        r = irrt.plan(caged, planner, time_limit=600, stop=flag)
        timer.join()
        assert r.status == "stopped" and r.iterations > 0 and not r.solved


def test_run_turns_the_first_ctrl_c_into_the_stop_flag_and_the_second_into_keyboard_interrupt():
    from irrt import interrupt

    previous = signal.getsignal(signal.SIGINT)
    released = threading.Event()

    def ctrl_c_then_wait(times: int):
        def work():
            for _ in range(times):
                signal.raise_signal(signal.SIGINT)  # handled by the main thread, waiting in run()
                deadline = time.monotonic() + SAFETY
                while not interrupt.requested() and time.monotonic() < deadline:
                    time.sleep(0.01)
            if times > 1:
                released.wait(SAFETY)
            return interrupt.requested()

        return work

    assert interrupt.run(ctrl_c_then_wait(1)) is True and interrupt.requested()
    assert interrupt.run(lambda: interrupt.requested()) is False  # each run starts un-interrupted
    with pytest.raises(KeyboardInterrupt):
        interrupt.run(ctrl_c_then_wait(2))
    released.set()
    assert (
        signal.getsignal(signal.SIGINT) is previous
    )  # the handler is only installed while work runs


def parse_ompl_log(text: str) -> dict[str, list[list[str]]]:
    """Planner name -> run rows, read with the layout OMPL's statistics script expects (asserting it)."""
    lines = text.splitlines()
    assert lines[0].startswith("irrt version ") and lines[-1] == "."
    i = next(k for k, ln in enumerate(lines) if ln.endswith(" planners"))
    planners: dict[str, list[list[str]]] = {}
    i += 1
    for _ in range(int(lines[i - 1].split()[0])):
        name = lines[i]
        n_common = int(lines[i + 1].split()[0])
        i += 2 + n_common
        n_props = int(lines[i].split()[0])
        assert lines[i].endswith("properties for each run")
        i += 1 + n_props
        n_runs = int(lines[i].split()[0])
        assert lines[i].endswith(" runs")
        rows = [ln.split("; ")[:-1] for ln in lines[i + 1 : i + 1 + n_runs]]
        assert all(len(r) == n_props for r in rows), rows
        i += 1 + n_runs
        assert lines[i] == "."
        i += 1
        planners[name] = rows
    assert i == len(lines)
    return planners


@pytest.mark.parametrize("workers", [1, 2])
def test_bench_writes_the_finished_runs_and_exits_130(tmp_path, workers):
    log = tmp_path / "bench.log"
    proc = subprocess.Popen(irrt_cmd("bench", "labyrinth", "--planners", "rrt", "--runs", "40", "--time-limit", "0.5",
                                     "--workers", str(workers), "--log", str(log)),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True,
                            start_new_session=True)  # fmt: skip
    err = Lines(proc.stderr.readline)
    try:
        err.wait(lambda ln: ln.startswith("[2/40] labyrinth rrt run"), "second finished run")
        ctrl_c(proc)
        stdout = proc.stdout.read()
        proc.wait(timeout=SAFETY)
    finally:
        if proc.poll() is None:
            proc.kill()
    text = err.text()
    assert proc.returncode == 130, text
    assert "Traceback" not in text and "of 40 runs finished and are in the log" in text
    finished = sum(1 for ln in text.splitlines() if ln.startswith("["))
    runs = parse_ompl_log(log.read_text())["geometric_RRT"]
    assert 2 <= len(runs) == finished < 40  # every finished run, only those
    assert f"wrote {log}" in stdout and "irrt bench" in stdout
    if importlib.util.find_spec("ompl") is not None:  # OMPL's own script reads the cut log too
        db = tmp_path / "b.db"
        subprocess.run([sys.executable, "-m", "ompl.ompl_benchmark_statistics", "-d", str(db), str(log)],
                       check=True, capture_output=True, timeout=SAFETY)  # fmt: skip
        con = sqlite3.connect(db)
        assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == len(runs)
        con.close()


ANALYSIS = ["--samplers", "mag", "--sigmas", "0.1,1", "--speeds", "0.002", "--runs", "3", "--time-limit", "60",
            "--max-iterations", "6000", "--workers", "2", "--no-progress"]  # fmt: skip
ANALYSIS_TOTAL = 6


def stored(out) -> int:
    db = out / DB_NAME
    if not db.exists():
        return 0
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=10)
    try:
        return con.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    except sqlite3.OperationalError:  # tables not created yet
        return 0
    finally:
        con.close()


def test_analysis_keeps_the_stored_rows_says_how_to_resume_and_resumes(tmp_path):
    out = tmp_path / "sweep"
    proc = subprocess.Popen(irrt_cmd("analysis", *ANALYSIS, "--out", str(out)), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True, start_new_session=True)  # fmt: skip
    try:
        deadline = time.monotonic() + SAFETY
        while stored(out) < 2 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        ctrl_c(proc)
        _, stderr = proc.communicate(timeout=SAFETY)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, stderr
    done = stored(out)
    assert 2 <= done < ANALYSIS_TOTAL
    assert "Traceback" not in stderr and "run the same command again to resume" in stderr
    assert f"{done}/{ANALYSIS_TOTAL} runs are stored" in stderr
    assert len((out / "results.csv").read_text().splitlines()) == done + 1
    assert (out / "fig9.png").exists() and (out / "summary.md").exists()
    again = subprocess.run(irrt_cmd("analysis", *ANALYSIS, "--out", str(out)), capture_output=True, text=True,
                           timeout=SAFETY)  # fmt: skip
    assert again.returncode == 0, again.stderr
    assert (
        f"{ANALYSIS_TOTAL - done} runs in" in again.stdout
        and f"{done} were already stored" in again.stdout
    )
    assert stored(out) == ANALYSIS_TOTAL
