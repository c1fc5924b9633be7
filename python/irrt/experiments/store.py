"""The results store: ``DIR/results.sqlite`` (one row per finished run) and ``DIR/results.csv``.

Only the parent process writes, one committed transaction per row, in WAL
mode: a ``kill -9`` at any moment loses at most the runs still in flight,
never a finished row. A row's primary key is its run key (sampler, σ,
speed, run index), so a run delivered twice (a retried Ray task, a resume
racing a late result) is stored once. The grid's identity is kept in the
``meta`` table; opening the store for a different grid is refused before
anything is written, so the existing results stay untouched. The CSV is a
view of the database: appended as rows arrive and rewritten from the
database whenever a sweep starts or ends, so it always catches up.
"""

from __future__ import annotations

import csv
import json
import os
import sqlite3
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any, Self

from irrt.errors import InputError
from irrt.experiments.grid import Grid, RunSpec, differences

DB_NAME = "results.sqlite"
CSV_NAME = "results.csv"
SCHEMA_VERSION = "1"

#: (column, SQL type), in table and CSV order.
COLUMNS: tuple[tuple[str, str], ...] = (
    ("key", "TEXT PRIMARY KEY"),
    ("scene", "TEXT NOT NULL"),
    ("user_path", "TEXT NOT NULL"),
    ("sampler", "TEXT NOT NULL"),
    ("sigma", "REAL NOT NULL"),
    ("speed", "REAL NOT NULL"),
    ("run", "INTEGER NOT NULL"),
    ("seed", "INTEGER NOT NULL"),
    ("time_limit", "REAL NOT NULL"),
    ("max_iterations", "INTEGER"),
    ("alpha", "REAL NOT NULL"),
    ("p", "INTEGER NOT NULL"),
    ("clock", "TEXT NOT NULL"),
    ("solved", "INTEGER NOT NULL"),
    ("status", "TEXT NOT NULL"),
    ("time_s", "REAL NOT NULL"),
    ("iterations", "INTEGER NOT NULL"),
    ("nodes", "INTEGER NOT NULL"),
    ("checks", "INTEGER NOT NULL"),
    ("path_length", "REAL"),
    ("ext_collision", "INTEGER NOT NULL"),
    ("ext_obstacle", "INTEGER NOT NULL"),
    ("ext_reached", "INTEGER NOT NULL"),
    ("worker", "TEXT"),
    ("finished_at", "TEXT NOT NULL"),
)
NAMES = tuple(name for name, _ in COLUMNS)

SCHEMA = (
    "CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);\n"
    f"CREATE TABLE IF NOT EXISTS runs ({', '.join(f'{n} {t}' for n, t in COLUMNS)});\n"
    "CREATE INDEX IF NOT EXISTS runs_point ON runs (sigma, sampler, speed);\n"
)


def read_grid(db: Path) -> Grid:
    """The grid stored in an existing database (read-only; an InputError if it is not one of ours)."""
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
        try:
            row = con.execute("SELECT value FROM meta WHERE key = 'grid'").fetchone()
        finally:
            con.close()
    except sqlite3.DatabaseError as e:
        raise InputError(f"not an irrt analysis results database ({e})", file=str(db)) from None
    if row is None:
        raise InputError("not an irrt analysis results database (no grid recorded)", file=str(db))
    return Grid.from_json(row[0])


def check_compatible(out: Path, grid: Grid) -> None:
    """Refuses, reading only, an ``--out`` that is a file or holds the results of another grid."""
    db = out / DB_NAME
    if out.exists() and not out.is_dir():
        raise InputError("not a directory", file=str(out), field="--out")
    if db.exists():
        diff = differences(read_grid(db).identity(), grid.identity())
        if diff:
            raise InputError(
                f"holds the results of another grid ({'; '.join(diff)}); "
                "use another --out, or the stored grid's parameters to resume it",
                file=str(db),
            )


class Store:
    """The SQLite results of one grid in ``out_dir``; use :meth:`open`."""

    def __init__(self, out_dir: Path, grid: Grid, con: sqlite3.Connection) -> None:
        self.out_dir = out_dir
        self.grid = grid
        self.con = con
        self._csv: Any | None = None
        self._writer: Any | None = None

    # ------------------------------------------------------------ opening
    @classmethod
    def open(cls, out_dir: str | os.PathLike[str], grid: Grid) -> Store:
        """Opens (or creates) the store for ``grid``; refuses, untouched, one made for another grid."""
        out = Path(out_dir)
        db = out / DB_NAME
        check_compatible(out, grid)
        out.mkdir(parents=True, exist_ok=True)
        con = sqlite3.connect(db, timeout=30.0, isolation_level=None)
        con.execute("PRAGMA journal_mode=WAL")
        con.execute("PRAGMA synchronous=NORMAL")
        con.executescript(SCHEMA)
        with con:
            con.execute("BEGIN")
            for k, v in (("grid", grid.to_json()), ("schema", SCHEMA_VERSION)):
                con.execute("INSERT OR IGNORE INTO meta VALUES (?, ?)", (k, v))
        return cls(out, grid, con)

    def close(self) -> None:
        if self._csv is not None:
            self._csv.close()
            self._csv = None
        self.con.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------ rows
    def done_keys(self) -> set[str]:
        return {k for (k,) in self.con.execute("SELECT key FROM runs")}

    def missing(self, specs: Iterable[RunSpec]) -> list[RunSpec]:
        """The runs not yet stored, in the given order."""
        done = self.done_keys()
        return [s for s in specs if s.key not in done]

    def add(self, spec: RunSpec, result: dict[str, Any]) -> bool:
        """Stores one finished run and commits it; False if it was already there."""
        if result.get("key") not in (None, spec.key):
            raise ValueError(f"result for {result.get('key')} delivered for {spec.key}")
        row = {
            "key": spec.key,
            "scene": spec.scene,
            "user_path": spec.user_path,
            "sampler": spec.sampler,
            "sigma": spec.sigma,
            "speed": spec.speed,
            "run": spec.run,
            "seed": spec.seed,
            "time_limit": spec.time_limit,
            "max_iterations": spec.max_iterations,
            "alpha": spec.alpha,
            "p": spec.p,
            "clock": "iterations",
            **{k: result[k] for k in NAMES if k in result and k != "key"},
            "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S"),
        }
        row["solved"] = int(bool(row["solved"]))
        values = tuple(row.get(n) for n in NAMES)
        cur = self.con.execute(
            f"INSERT OR IGNORE INTO runs ({', '.join(NAMES)}) VALUES ({', '.join('?' * len(NAMES))})",
            values,
        )
        if cur.rowcount != 1:
            return False
        self._append_csv(values)
        return True

    def rows(self) -> list[dict[str, Any]]:
        cur = self.con.execute(
            f"SELECT {', '.join(NAMES)} FROM runs ORDER BY sigma, sampler, speed, run"
        )
        return [dict(zip(NAMES, r)) for r in cur]

    def count(self) -> int:
        return int(self.con.execute("SELECT COUNT(*) FROM runs").fetchone()[0])

    # ------------------------------------------------------------ CSV
    @property
    def csv_path(self) -> Path:
        return self.out_dir / CSV_NAME

    def export_csv(self) -> Path:
        """Rewrites ``results.csv`` from the database (atomically: write, then rename)."""
        if self._csv is not None:
            self._csv.close()
            self._csv = None
        tmp = self.csv_path.with_suffix(".csv.tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(NAMES)
            for row in self.rows():
                w.writerow([row[n] for n in NAMES])
        os.replace(tmp, self.csv_path)
        return self.csv_path

    def _append_csv(self, values: tuple[Any, ...]) -> None:
        if self._csv is None:
            if not self.csv_path.exists():
                self.export_csv()  # already holds the row just committed
                return
            self._csv = open(self.csv_path, "a", newline="")  # noqa: SIM115 - kept open across rows, closed in close()
            self._writer = csv.writer(self._csv)
        assert self._writer is not None
        self._writer.writerow(values)
        self._csv.flush()

    def meta(self) -> dict[str, str]:
        return dict(self.con.execute("SELECT key, value FROM meta"))

    def set_meta(self, key: str, value: Any) -> None:
        self.con.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, json.dumps(value)))
