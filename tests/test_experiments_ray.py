"""The Ray executor gives the local pool's rows for the same seeds (skipped without the `ray` extra)."""

from __future__ import annotations

import sqlite3

import pytest

ray = pytest.importorskip("ray")

# After the skip: these import Ray.
from irrt.errors import InputError  # noqa: E402
from irrt.experiments import Grid, LocalPool, prepare, run_sweep  # noqa: E402
from irrt.experiments.ray_cluster import RayExecutor, _host_port  # noqa: E402
from irrt.experiments.store import DB_NAME  # noqa: E402

COLUMNS = "key, seed, solved, status, iterations, nodes, checks, path_length, ext_collision, ext_obstacle, ext_reached"


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield
    ray.shutdown()


def rows(out) -> list[tuple]:
    con = sqlite3.connect(out / DB_NAME)
    try:
        return con.execute(f"SELECT {COLUMNS} FROM runs ORDER BY key").fetchall()
    finally:
        con.close()


def test_ray_tasks_give_the_local_rows(local_ray, tmp_path):
    grid = prepare(Grid(samplers=("mag", "irrt"), sigmas=(0.5,), speeds=(0.01, 0.03), runs=2,
                        time_limit=60.0, max_iterations=1500))  # fmt: skip
    executor = RayExecutor(None)  # the instance this process started
    assert "Ray cluster (2 CPUs)" == executor.describe()
    report = run_sweep(grid, tmp_path / "ray", executor, progress=False)
    executor.close()
    assert ray.is_initialized()  # not ours to stop
    run_sweep(grid, tmp_path / "local", LocalPool(1), progress=False)
    assert report.ran == grid.size == 8
    assert rows(tmp_path / "ray") == rows(tmp_path / "local")
    workers = {
        w for (w,) in sqlite3.connect(tmp_path / "ray" / DB_NAME).execute("SELECT worker FROM runs")
    }
    assert workers  # rows carry where they ran


def test_addresses():
    assert _host_port("auto") is None
    assert _host_port("10.0.0.2:6380") == ("10.0.0.2", 6380)
    assert _host_port("head") == ("head", 6379)
    assert _host_port("ray://head") == ("head", 10001)
    with pytest.raises(InputError, match="bad port"):
        _host_port("head:notaport")
