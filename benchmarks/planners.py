"""RRT-Connect and RRT: success rate and median time, irrt vs OMPL + FCL, same problems, same run.

For each problem and planner: `--runs` seeds, `--time-limit` seconds each;
each seed runs irrt (in-process, one thread) and then the peer
(`ompl_fcl_bench`, one run with that seed), so background load falls on both
alike; medians are over solved runs. Planner options from the cfg (e.g. `rrt.range=10` on
alpha-1.5) apply to both, as OMPL.app applies them.

    .venv/bin/python benchmarks/planners.py [--runs 10] [--time-limit 30] [--planners rrtconnect rrt] [--problems ...]
"""

from __future__ import annotations

import argparse

import irrt
from peer import OMPLAPP, PROBLEMS, peer_benchmark, require_omplapp, use_peer
from stats import fmt, median_solved, solved_count


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--planners", nargs="*", default=["rrtconnect", "rrt"])
    ap.add_argument("--problems", nargs="*", default=PROBLEMS)
    ap.add_argument("--seed", type=int, default=1, help="first seed; run r uses seed + r")
    ap.add_argument("--no-peer", action="store_true")
    args = ap.parse_args()
    require_omplapp()
    have_peer = use_peer(args.no_peer)
    print(f"{'problem':<22} {'planner':<10} {'irrt ok':>8} {'irrt med s':>10} {'peer ok':>8} {'peer med s':>10} {'ratio':>6}")
    for rel in args.problems:
        cfg = OMPLAPP / rel
        problem = irrt.Problem.from_cfg(cfg)
        for planner in args.planners:
            ours, theirs = [], []
            for r in range(args.runs):
                res = irrt.plan(problem, planner, seed=args.seed + r, time_limit=args.time_limit)
                if res.solved:
                    check = problem.validate_path(res.path)
                    assert check.valid, f"{rel} {planner} seed {res.seed}: reported path invalid: {check.describe()}"
                ours.append(res.time_s if res.solved else None)
                if have_peer:
                    (p,) = peer_benchmark(cfg, planner, 1, args.time_limit, args.seed + r)
                    theirs.append(p.time_s if p.solved else None)
            ok, med = solved_count(ours), median_solved(ours)
            line = f"{cfg.stem:<22} {planner:<10} {f'{ok}/{args.runs}':>8} {fmt(med):>10}"
            if have_peer:
                pok, pmed = solved_count(theirs), median_solved(theirs)
                ratio = f"{med / pmed:.2f}" if med is not None and pmed else "-"
                line += f" {f'{pok}/{len(theirs)}':>8} {fmt(pmed):>10} {ratio:>6}"
            print(line, flush=True)


if __name__ == "__main__":
    main()
