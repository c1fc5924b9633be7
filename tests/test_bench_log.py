"""`irrt bench` writes OMPL's benchmark log: OMPL's own statistics script reads it back, Planner Arena opens it."""

from __future__ import annotations

import importlib.util
import sqlite3
import subprocess
import sys

import pytest
from irrt.cli import main
from irrt.experiments.omplog import STATUS_NAMES, Experiment, PlannerRuns, render

PLANNERS = "rrt,rrtconnect:range=4,irrt:sampler=mag,sigma=0.1,speed=0.002,path=user"
NAMES = [
    "geometric_RRT",
    "geometric_RRTConnect[range=4.0]",
    "geometric_IRRT[sampler=mag,sigma=0.1,speed=0.002,path=user]",
]


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    """A 3-planner, 3-run log on the analysis scene (iteration budgets: deterministic)."""
    path = tmp_path_factory.mktemp("bench") / "bench.log"
    code = main(["bench", "analysis", "--planners", PLANNERS, "--runs", "3", "--max-iterations", "20000",
                 "--time-limit", "60", "--seed", "5", "--log", str(path)])  # fmt: skip
    assert code == 0
    return path


def statistics_db(log, tmp_path):
    if importlib.util.find_spec("ompl") is None:
        pytest.skip("the `ompl` package (test extra) is not installed")
    db = tmp_path / "benchmark.db"
    subprocess.run([sys.executable, "-m", "ompl.ompl_benchmark_statistics", "-d", str(db), str(log)],
                   check=True, capture_output=True, text=True, timeout=120)  # fmt: skip
    return db


def test_ompl_statistics_script_reads_back_every_run(log, tmp_path):
    import irrt

    con = sqlite3.connect(statistics_db(log, tmp_path))
    con.row_factory = sqlite3.Row
    (exp,) = con.execute("SELECT * FROM experiments").fetchall()
    assert exp["name"] == "analysis" and exp["runcount"] == 3 and exp["timelimit"] == 60.0
    assert exp["version"] == f"irrt {irrt.__version__}" and exp["seed"] == "5"
    assert "Properties of benchmarked planners" in exp["setup"]
    configs = {r["name"]: r["settings"] for r in con.execute("SELECT * FROM plannerConfigs")}
    assert list(configs) == NAMES
    assert "sampler = mag" in configs[NAMES[2]] and "range = 4" in configs[NAMES[1]]
    enums = [
        r["description"]
        for r in con.execute("SELECT * FROM enums WHERE name = 'status' ORDER BY value")
    ]
    assert enums == list(STATUS_NAMES)
    runs = con.execute(
        "SELECT p.name, r.* FROM runs r JOIN plannerConfigs p ON p.id = r.plannerid ORDER BY r.id"
    ).fetchall()
    assert [r["name"] for r in runs] == [n for n in NAMES for _ in range(3)]
    # Each run is the run `irrt plan` makes with the same seed (the log's values round-trip exactly).
    problem = irrt.load("analysis")
    user = irrt.SimulatedUser(problem.user_paths["user"], speed=0.002)
    planners = {
        NAMES[0]: {"planner": "rrt"},
        NAMES[1]: {"planner": "rrtconnect", "range": 4.0},
        NAMES[2]: {"planner": irrt.IRRT(sampler="mag", sigma=0.1), "user": user},
    }
    for i, run in enumerate(runs):
        kwargs = planners[run["name"]]
        result = irrt.plan(problem, seed=5 + i % 3, max_iterations=20000, time_limit=60, **kwargs)
        assert run["seed"] == 5 + i % 3
        assert run["iterations"] == result.iterations and run["graph_states"] == result.nodes
        assert run["collision_checks"] == result.checks
        assert bool(run["solved"]) == result.solved
        assert run["status"] == (6 if result.solved else 4)
        if result.solved:
            assert run["solution_length"] == result.path_length and run["correct_solution"] == 1
            assert run["solution_segments"] == len(result.path) - 1
        else:
            assert run["solution_length"] is None
        assert run["time"] > 0
        if run["name"] == NAMES[2]:
            assert (
                run["extensions_reached"] == result.extensions["reached"]
                and run["user_speed"] == 0.002
            )
        else:
            assert run["extensions_reached"] is None
    # The views the script computes for Planner Arena's "best planner" pages exist.
    assert con.execute("SELECT COUNT(*) FROM bestPlannerConfigs").fetchone()[0] == 3
    con.close()


def test_planner_arena_opens_the_database(log, tmp_path):
    if importlib.util.find_spec("plannerarena") is None:
        pytest.skip("the `plannerarena` package (test extra) is not installed")
    from plannerarena.database import load_database

    data = load_database(statistics_db(log, tmp_path))
    assert data["problem_names"] == ["analysis"]
    assert {"time", "solved", "status", "solution length", "graph states"} <= set(
        data["attributes"]
    )
    assert sorted(set(data["runs"]["planner"].cast(str).to_list())) == sorted(
        n.removeprefix("geometric_") for n in NAMES
    )
    assert data["runs"].height == 9


def test_layout_matches_ompl_benchmark():
    """The exact lines OMPL's Benchmark::saveResultsToStream writes, for a hand-made experiment."""
    exp = Experiment(
        name="demo", host="host", start_time="2024-Jan-01 00:00:00", setup="setup\n", cpu_info="cpu\n", seed=7,
        time_limit=1.5, run_count=2, total_time=3.25, version="9.9",
        planners=[PlannerRuns("geometric_RRT", {"range": "2"}, [
            {"time REAL": 0.5, "solved BOOLEAN": True, "solution length REAL": 1.25},
            {"time REAL": 1.5, "solved BOOLEAN": False},
        ])],
    )  # fmt: skip
    assert render(exp).splitlines() == [
        "irrt version 9.9", "Experiment demo", "0 experiment properties", "Running on host",
        "Starting at 2024-Jan-01 00:00:00", "<<<|", "setup", "|>>>", "<<<|", "cpu", "|>>>",
        "7 is the random seed", "1.5 seconds per run", "0 MB per run", "2 runs per planner",
        "3.25 seconds spent to collect the data", "1 enum type", "status|" + "|".join(STATUS_NAMES),
        "1 planners", "geometric_RRT", "1 common properties", "range = 2", "3 properties for each run",
        "solution length REAL", "solved BOOLEAN", "time REAL", "2 runs", "1.25; 1; 0.5; ", "; 0; 1.5; ", ".",
    ]  # fmt: skip
