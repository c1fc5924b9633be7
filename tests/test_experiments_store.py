"""The results store: one committed row per run, no duplicates, another grid refused untouched, CSV = database."""

from __future__ import annotations

import csv
import hashlib
import sqlite3

import pytest
from irrt.errors import InputError
from irrt.experiments.grid import Grid
from irrt.experiments.store import DB_NAME, NAMES, Store


def grid(**kw) -> Grid:
    return Grid(
        **(
            {
                "samplers": ("mag",),
                "sigmas": (0.1, 1.0),
                "speeds": (0.01,),
                "runs": 2,
                "scene_hash": "h",
            }
            | kw
        )
    )


def fake_result(spec, iterations=10) -> dict:
    return {"key": spec.key, "solved": True, "status": "exact_solution", "time_s": 0.5, "iterations": iterations,
            "nodes": 5, "checks": 7, "path_length": 1.5, "ext_collision": 1, "ext_obstacle": 2, "ext_reached": 3,
            "worker": "w"}  # fmt: skip


def digest(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_rows_are_committed_once_and_resume_sees_them(tmp_path):
    g = grid()
    specs = g.runs_list()
    with Store.open(tmp_path, g) as store:
        assert store.add(specs[0], fake_result(specs[0]))
        assert not store.add(
            specs[0], fake_result(specs[0], iterations=99)
        )  # a duplicate delivery is ignored
        # Committed at once: another connection sees it while the store is open.
        other = sqlite3.connect(tmp_path / DB_NAME)
        assert other.execute("SELECT iterations FROM runs").fetchall() == [(10,)]
        other.close()
        assert store.con.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    with Store.open(tmp_path, g) as store:
        assert [s.key for s in store.missing(specs)] == [s.key for s in specs[1:]]
        with pytest.raises(ValueError):
            store.add(specs[1], fake_result(specs[2]))


def test_csv_follows_the_database(tmp_path):
    g = grid()
    with Store.open(tmp_path, g) as store:
        store.export_csv()
        for s in g.runs_list():
            store.add(s, fake_result(s))
        with open(store.csv_path) as f:
            rows = list(csv.DictReader(f))
        assert [r["key"] for r in rows] == [s.key for s in g.runs_list()]
        assert list(rows[0]) == list(NAMES)
        store.csv_path.unlink()  # a lost CSV is rebuilt from the database
        store.export_csv()
        with open(store.csv_path) as f:
            assert len(list(csv.DictReader(f))) == g.size


def test_another_grid_is_refused_and_left_untouched(tmp_path):
    g = grid()
    with Store.open(tmp_path, g) as store:
        s = g.runs_list()[0]
        store.add(s, fake_result(s))
    before = digest(tmp_path / DB_NAME)
    for other in (
        grid(runs=3),
        grid(sigmas=(0.5,)),
        grid(scene_hash="edited"),
        grid(time_limit=10.0),
    ):
        with pytest.raises(InputError, match="another grid"):
            Store.open(tmp_path, other)
    assert digest(tmp_path / DB_NAME) == before
    with Store.open(tmp_path, g) as store:
        assert [r["key"] for r in store.rows()] == [s.key]


def test_a_foreign_file_is_refused(tmp_path):
    (tmp_path / DB_NAME).write_text("not sqlite at all")
    with pytest.raises(InputError, match="not an irrt analysis results database"):
        Store.open(tmp_path, grid())
    assert (tmp_path / DB_NAME).read_text() == "not sqlite at all"
    con = sqlite3.connect(tmp_path / "other.sqlite")
    con.execute("CREATE TABLE t (x)")
    con.close()
    (tmp_path / "other.sqlite").replace(tmp_path / DB_NAME)
    with pytest.raises(InputError, match="not an irrt analysis results database"):
        Store.open(tmp_path, grid())
    file = tmp_path / "file"
    file.write_text("")
    with pytest.raises(InputError, match="not a directory"):
        Store.open(file, grid())
