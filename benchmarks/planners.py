"""RRT-Connect and RRT: success rate and median time, irrt vs OMPL + FCL, same problems, same run.

For each problem and planner: `--runs` seeds, `--time-limit` seconds each;
each seed runs irrt (in-process, one thread) and then the peer
(`ompl_fcl_bench`, one run with that seed), so background load falls on both
alike. A cheap row keeps adding seeds (up to `--max-runs`, within
`--budget` wall seconds), as its heavy-tailed median needs them. Printed per row: successes, median time over solved runs, the
censored median (unsolved = time limit; `>x` when half or more are unsolved,
then only a lower bound, and the ratio an upper bound `<r`), median validity
checks, and the ratios irrt/peer of both medians and of the time per check.
Planner options from the cfg (e.g. `rrt.range=10` on alpha-1.5) apply to
both, as OMPL.app applies them. `--jobs 2` runs two (problem, planner) rows
at once, each still interleaving the two tools; `--out F.json` keeps every run.

    .venv/bin/python benchmarks/planners.py [--runs 10] [--time-limit 30] [--planners rrtconnect rrt]
        [--problems 3D/Easy.cfg ...] [--jobs 1] [--max-runs 100] [--budget 20] [--out runs.json]
    .venv/bin/python benchmarks/planners.py --table-from runs.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass

import irrt
from peer import OMPLAPP, PROBLEMS, peer_benchmark, require_omplapp, use_peer
from stats import bound_ratio, censored_bound, fmt, fmt_bound, median_solved, ratio, solved_count


@dataclass
class Run:
    tool: str
    seed: int
    solved: bool
    time_s: float
    checks: int


def run_row(
    rel: str,
    planner: str,
    runs: int,
    time_limit: float,
    seed: int,
    have_peer: bool,
    max_runs: int,
    budget_s: float,
) -> list[Run]:
    cfg = OMPLAPP / rel
    problem = irrt.Problem.from_cfg(cfg)
    out: list[Run] = []
    start = time.monotonic()
    r = 0
    # Cheap rows get more seeds (up to max_runs, within budget_s of wall time):
    # planning times are heavy-tailed, and a median of 10 such runs is noisy.
    while r < runs or (r < max_runs and time.monotonic() - start < budget_s):
        res = irrt.plan(problem, planner, seed=seed + r, time_limit=time_limit)
        if res.solved:
            check = problem.validate_path(res.path)
            assert (
                check.valid
            ), f"{rel} {planner} seed {res.seed}: reported path invalid: {check.describe()}"
        out.append(Run("irrt", seed + r, res.solved, res.time_s, res.checks))
        if have_peer:
            (p,) = peer_benchmark(cfg, planner, 1, time_limit, seed + r)
            out.append(Run("peer", seed + r, p.solved, p.time_s, p.checks))
        r += 1
    return out


def summary(rel: str, planner: str, runs: list[Run], limit: float, have_peer: bool) -> str:
    def cols(tool: str):
        rs = [r for r in runs if r.tool == tool]
        times = [r.time_s if r.solved else None for r in rs]
        checks = [r.checks for r in rs if r.solved]
        per_check = sum(r.time_s for r in rs) / max(1, sum(r.checks for r in rs))
        ok = f"{solved_count(times)}/{len(rs)}"
        med_checks = statistics.median(checks) if checks else None
        med, cens = median_solved(times), censored_bound(times, limit)
        s = f"{ok:>7} {fmt(med):>8} {fmt_bound(cens):>8} "
        s += f"{'-' if med_checks is None else f'{med_checks:.0f}':>9}"
        return s, med, cens, per_check

    name = rel.rsplit("/", 1)[-1].removesuffix(".cfg")
    ours, om, oc, opc = cols("irrt")
    line = f"{name:<22} {planner:<10} {ours}"
    if have_peer:
        theirs, pm, pc, ppc = cols("peer")
        line += f" | {theirs} | {ratio(om, pm):>6} {bound_ratio(oc, pc):>6} {ratio(opc, ppc):>6}"
    return line


def print_head(have_peer: bool) -> None:
    head = f"{'ok':>7} {'med s':>8} {'cens s':>8} {'checks':>9}"
    print(
        f"{'':<22} {'':<10} {'irrt':^33}"
        + (f" | {'OMPL + FCL':^33} | {'irrt / peer':^20}" if have_peer else "")
    )
    print(
        f"{'problem':<22} {'planner':<10} {head}"
        + (f" | {head} | {'med':>6} {'cens':>6} {'/check':>6}" if have_peer else "")
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--planners", nargs="*", default=["rrtconnect", "rrt"])
    ap.add_argument("--problems", nargs="*", default=PROBLEMS)
    ap.add_argument("--seed", type=int, default=1, help="first seed; run r uses seed + r")
    ap.add_argument("--max-runs", type=int, default=100, help="seeds a cheap row may grow to")
    ap.add_argument(
        "--budget", type=float, default=20.0, help="wall seconds a row may spend on extra seeds"
    )
    ap.add_argument("--jobs", type=int, default=1, help="(problem, planner) rows run at once")
    ap.add_argument("--out", help="write every run to this JSON file")
    ap.add_argument("--no-peer", action="store_true")
    ap.add_argument("--table-from", help="print the table of a saved --out file and exit")
    args = ap.parse_args()
    if args.table_from:
        saved = json.loads(open(args.table_from).read())
        have_peer = any(r["tool"] == "peer" for rs in saved["runs"].values() for r in rs)
        print_head(have_peer)
        for key, rs in saved["runs"].items():
            rel, planner = key.rsplit(" ", 1)
            print(summary(rel, planner, [Run(**r) for r in rs], saved["time_limit"], have_peer))
        return
    require_omplapp()
    have_peer = use_peer(args.no_peer)
    print_head(have_peer)
    rows = [(rel, planner) for rel in args.problems for planner in args.planners]
    everything = {}
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [
            pool.submit(
                run_row,
                rel,
                pl,
                args.runs,
                args.time_limit,
                args.seed,
                have_peer,
                args.max_runs,
                args.budget,
            )
            for rel, pl in rows
        ]
        for (rel, planner), fut in zip(rows, futures):
            runs = fut.result()
            everything[f"{rel} {planner}"] = [asdict(r) for r in runs]
            print(summary(rel, planner, runs, args.time_limit, have_peer), flush=True)
            if args.out:
                with open(args.out, "w") as f:
                    json.dump({"time_limit": args.time_limit, "runs": everything}, f, indent=1)


if __name__ == "__main__":
    main()
