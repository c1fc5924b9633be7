"""The automatic planners of the claim (`irrt_claim.py`): run, screened, stored and reused.

The automatic set on a problem: irrt's RRT and RRT-Connect, irrt's I-RRT
with no user (the guided runs' own `irrt.IRRT` config), and the OMPL + FCL
peer's RRT, RRT-Connect, KPIECE, BKPIECE, LBKPIECE, EST, SBL and PRM — all on
seeds 1..runs with one time limit. Seed by seed every planner runs once, so
background load falls on all alike. Screening bounds the cost: after the
first `screen` seeds, a peer planner that solved none of them is dropped and
reported as `0/N screened`; irrt's planners always get every seed.

Every run is a `Run`; a `RunStore` holds the runs of earlier `--out` files
(also `planners.py --out` files), looked up by (problem, tool, planner,
seed, config) — `config` tells apart I-RRT runs with other parameters — and
writes them, with the new ones, to `--out`.
"""

from __future__ import annotations

import contextlib
import json
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import irrt
from peer import PEER_PLANNERS, on_all_cores, peer_benchmark
from stats import censored_bound, fmt_bound, solved_count

IRRT_AUTOMATIC = ["rrt", "rrtconnect", "irrt-nouser"]
#: irrt's RRT and RRT-Connect with OMPL's all-or-nothing extension (`extend="ompl"`): the other
#: extension mode, run by `best_vs_peer.py` beside the defaults.
OMPL_EXTEND = {"rrt-ompl": "rrt", "rrtconnect-ompl": "rrtconnect"}
#: irrt's planners beyond the claim's set that are screened as the peer's are (`best_vs_peer.py`):
#: its KPIECE, which always keeps a motion's free part (no extension mode), and the dynamic-domain
#: RRT (`ddrrt`, default extension and domains).
SCREENED_EXTRAS = {"kpiece", "ddrrt"}
#: irrt's RRT-Connect on two threads (`threads=2`, each on its own copy of the trees), in both
#: extension modes: the variant each stands for. `_execute` lifts the one-core pin for them.
TWO_THREADS = {"rrtconnect-2t": "rrtconnect", "rrtconnect-ompl-2t": "rrtconnect-ompl"}
#: irrt's RRT and RRT-Connect run with their default extension (kept in each run's config, so runs of
#: files written before the mode existed, OMPL's all-or-nothing extension, are not reused as these).
EXTEND = irrt._core.RrtConnectConfig().extend
#: ... and RRT-Connect with its default tree balance (runs stored before it existed alternated).
BALANCE = irrt._core.RrtConnectConfig().balance
NAMES = {
    "rrt": "RRT",
    "rrtconnect": "RRT-Connect",
    "irrt-nouser": "I-RRT no user",
    "rrt-ompl": "RRT (ompl ext.)",
    "rrtconnect-ompl": "RRT-Connect (ompl ext.)",
    "rrtconnect-2t": "RRT-Connect, 2 threads",
    "rrtconnect-ompl-2t": "RRT-Connect (ompl ext.), 2 threads",
    "prm": "PRM",
    "kpiece": "KPIECE",
    "ddrrt": "DD-RRT",
    "bkpiece": "BKPIECE",
    "lbkpiece": "LBKPIECE",
    "est": "EST",
    "sbl": "SBL",
}


@dataclass
class Run:
    tool: str  # "irrt" or "peer"
    planner: str  # rrt, rrtconnect, irrt-nouser, irrt-guided, or a peer planner
    problem: (
        str  # as given on the command line: a .cfg relative to the shared folder, or a scene name
    )
    seed: int
    solved: bool
    time_s: float
    checks: int = 0
    config: dict[str, Any] = field(
        default_factory=dict
    )  # I-RRT parameters (and the user's, when guided)

    def key(self) -> tuple:
        return (
            self.problem,
            self.tool,
            self.planner,
            self.seed,
            json.dumps(self.config, sort_keys=True),
        )


def planner_label(tool: str, planner: str) -> str:
    return f"{tool} {NAMES.get(planner, planner)}"


def irrt_config_dict(cfg: irrt.IRRT) -> dict[str, Any]:
    return {k: v for k, v in cfg.to_dict().items() if v is not None}


class RunStore:
    """Runs of earlier `--out` files (`files`, merged) plus the ones made now."""

    def __init__(self, time_limit: float, files: list[str] = ()) -> None:
        self.time_limit = time_limit
        self.runs: dict[tuple, Run] = {}
        for f in files:
            saved = json.loads(Path(f).read_text())
            assert (
                saved["time_limit"] == time_limit
            ), f"{f} was run with a {saved['time_limit']} s limit, not {time_limit}"
            for r in _saved_runs(saved["runs"]):
                self.runs[r.key()] = r

    def get(
        self,
        problem: str,
        tool: str,
        planner: str,
        seed: int,
        config: dict | None = None,
    ) -> Run | None:
        return self.runs.get(Run(tool, planner, problem, seed, False, 0.0, 0, config or {}).key())

    def add(self, run: Run) -> Run:
        self.runs[run.key()] = run
        return run

    def write(self, path: str | None) -> None:
        if path:
            runs = sorted(self.runs.values(), key=lambda r: r.key())
            tmp = Path(f"{path}.tmp")
            tmp.write_text(
                json.dumps(
                    {"time_limit": self.time_limit, "runs": [asdict(r) for r in runs]},
                    indent=0,
                )
            )
            tmp.replace(path)  # a run stopped while writing keeps the previous file whole


def _saved_runs(runs: list | dict) -> list[Run]:
    if isinstance(runs, list):  # an --out of irrt_claim.py
        return [Run(**r) for r in runs]
    out = []  # planners.py --out: {"PROBLEM PLANNER": [{tool, seed, solved, time_s, checks}]}
    for key, rs in runs.items():
        problem, planner = key.rsplit(" ", 1)
        out += [
            Run(
                r["tool"],
                planner,
                problem,
                r["seed"],
                r["solved"],
                r["time_s"],
                r.get("checks", 0),
            )
            for r in rs
        ]
    return out


@dataclass
class Automatic:
    """Times (None = unsolved) per (tool, planner), seeds 1..n; `screened` ran `screen` seeds only."""

    times: dict[tuple[str, str], list[float | None]]
    screened: set[tuple[str, str]]
    limit: float

    def bound(self, planner: tuple[str, str]) -> tuple[float, bool] | None:
        return censored_bound(self.times[planner], self.limit)

    def best(self) -> tuple[str, str] | None:
        """The planner with the lowest censored median (more solved runs break ties)."""
        ranked = [
            (b[0], -solved_count(self.times[p]), p)
            for p in self.times
            if (b := self.bound(p)) is not None
        ]
        return min(ranked)[2] if ranked else None

    def best_label(self) -> str:
        """The best planner's name, or "none solves" when the best solved no run (all tie at the limit)."""
        best = self.best()
        if best is None:
            return "-"
        return planner_label(*best) if solved_count(self.times[best]) else "none solves"

    def cell(self, planner: tuple[str, str]) -> str:
        return run_cell(self.times[planner], self.limit, planner in self.screened)


def run_cell(times: list[float | None], limit: float, screened: bool = False) -> str:
    """`solved/runs median`: the censored median, `>x` a lower bound when half or more are unsolved."""
    ok = f"{solved_count(times)}/{len(times)}"
    return f"{ok} screened" if screened else f"{ok} {fmt_bound(censored_bound(times, limit))}"


def run_automatic(
    case,
    cfg_irrt: irrt.IRRT | None,
    store: RunStore,
    runs: int,
    screen: int,
    have_peer: bool,
    out: str | None = None,
    progress: bool = False,
    irrt_planners: list[str] = IRRT_AUTOMATIC,
) -> Automatic:
    """The automatic set on `case` (an irrt_claim.Case): reused from `store` where it has the run, else run.

    `cfg_irrt` None skips the no-user I-RRT. `irrt_planners` may add the
    `OMPL_EXTEND` variants, which are screened as the peer's planners are (the
    defaults always get every seed). Every new run is added to `store`
    (written to `out` after each seed)."""
    planners = [("irrt", p) for p in irrt_planners if p != "irrt-nouser" or cfg_irrt is not None]
    planners += [("peer", p) for p in PEER_PLANNERS] if have_peer else []
    times: dict[tuple[str, str], list[float | None]] = {p: [] for p in planners}
    screened: set[tuple[str, str]] = set()
    limit = store.time_limit
    for seed in range(1, runs + 1):
        for tool, planner in planners:
            if (tool, planner) in screened:
                continue
            config = _irrt_config(tool, planner, cfg_irrt)
            run = store.get(case.rel, tool, planner, seed, config)
            if run is None:
                run = store.add(_execute(case, tool, planner, seed, limit, cfg_irrt, config))
                if progress:
                    print(
                        f"# {case.name} seed {seed} {planner_label(tool, planner)}: "
                        f"{'solved' if run.solved else 'unsolved'} {run.time_s:.3f} s",
                        file=sys.stderr,
                        flush=True,
                    )
            times[tool, planner].append(run.time_s if run.solved else None)
        if seed == screen and screen < runs:
            screened = {
                p
                for p in planners
                if (
                    p[0] == "peer"
                    or TWO_THREADS.get(p[1], p[1]) in OMPL_EXTEND
                    or p[1] in SCREENED_EXTRAS
                )
                and solved_count(times[p]) == 0
            }
        store.write(out)
    return Automatic(times, screened, limit)


def _irrt_config(tool: str, planner: str, cfg_irrt: irrt.IRRT | None) -> dict:
    """What tells a stored run of this planner apart: the extension mode (and RRT-Connect's balance)."""
    if tool != "irrt":
        return {}
    if planner in TWO_THREADS:
        return _irrt_config(tool, TWO_THREADS[planner], cfg_irrt) | {"threads": 2}
    if planner == "irrt-nouser":
        assert cfg_irrt is not None
        return irrt_config_dict(cfg_irrt)
    if planner == "kpiece":
        return {}
    extend = "ompl" if planner in OMPL_EXTEND else EXTEND
    base = OMPL_EXTEND.get(planner, planner)
    return {"extend": extend, "balance": BALANCE} if base == "rrtconnect" else {"extend": extend}


def _execute(
    case,
    tool: str,
    planner: str,
    seed: int,
    limit: float,
    cfg_irrt: irrt.IRRT | None,
    config: dict,
) -> Run:
    if tool == "peer":
        (p,) = peer_benchmark(case.cfg, planner, 1, limit, seed)
        return Run(tool, planner, case.rel, seed, p.solved, p.time_s, p.checks)
    base = TWO_THREADS.get(planner, planner)
    threads = config.get("threads", 1)
    with on_all_cores() if threads > 1 else contextlib.nullcontext():
        r = irrt.plan(
            case.problem,
            cfg_irrt if planner == "irrt-nouser" else OMPL_EXTEND.get(base, base),
            seed=seed,
            time_limit=limit,
            extend=config.get("extend"),
            **({"balance": config["balance"]} if "balance" in config else {}),
            **({"threads": threads} if threads > 1 else {}),
        )
    check_solution(case, r, f"{planner} seed {seed}")
    return Run(tool, planner, case.rel, seed, r.solved, r.time_s, r.checks, config)


def check_solution(case, result, what: str) -> None:
    """A solved irrt result's path must pass `validate_path` (the problem's own check)."""
    if result.solved:
        check = case.problem.validate_path(result.path)
        assert check.valid, f"{case.name} {what}: reported path invalid: {check.describe()}"


def print_automatic_head(have_peer: bool, nouser: bool) -> list[tuple[str, str]]:
    """The automatic table's columns (printed, with a legend) in order."""
    cols = [("irrt", p) for p in IRRT_AUTOMATIC if p != "irrt-nouser" or nouser]
    cols += [("peer", p) for p in PEER_PLANNERS] if have_peer else []
    short = {"rrtconnect": "RRTC", "irrt-nouser": "I-RRT0"}
    heads = [f"{t} {short.get(p, NAMES[p])}" for t, p in cols]
    print("RRTC = RRT-Connect, I-RRT0 = I-RRT with no user (the guided runs' config)")
    print(f"{'problem':<12} " + " ".join(f"{h:>13}" for h in heads) + "  best")
    return cols


def print_automatic_row(name: str, auto: Automatic, cols: list[tuple[str, str]]) -> None:
    cells = " ".join(f"{auto.cell(p) if p in auto.times else '-':>13}" for p in cols)
    print(f"{name:<12} {cells}  {auto.best_label()}", flush=True)
