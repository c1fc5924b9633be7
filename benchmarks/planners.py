"""RRT-Connect and RRT: success rate and median time, irrt vs OMPL + FCL, same problems, same run.

For each problem and planner: `--runs` seeds, `--time-limit` seconds each,
for irrt (in-process, one thread) then the peer (`ompl_fcl_bench`); medians
are over solved runs. Planner options from the cfg (e.g. `rrt.range=10` on
alpha-1.5) apply to both, as OMPL.app applies them.

    .venv/bin/python benchmarks/planners.py [--runs 10] [--time-limit 30] [--planners rrtconnect rrt] [--problems ...]
"""

from __future__ import annotations

import argparse

import irrt
from peer import OMPLAPP, PROBLEMS, peer_benchmark, peer_binary, peer_missing_message, require_omplapp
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
    have_peer = peer_binary() is not None and not args.no_peer
    if not have_peer:
        print(peer_missing_message())
    print(f"{'problem':<22} {'planner':<10} {'irrt ok':>8} {'irrt med s':>10} {'peer ok':>8} {'peer med s':>10} {'ratio':>6}")
    for rel in args.problems:
        cfg = OMPLAPP / rel
        problem = irrt.Problem.from_cfg(cfg)
        for planner in args.planners:
            runs = [irrt.plan(problem, planner, seed=args.seed + r, time_limit=args.time_limit) for r in range(args.runs)]
            for r in runs:
                if r.solved:
                    check = problem.validate_path(r.path)
                    assert check.valid, f"{rel} {planner} seed {r.seed}: reported path invalid: {check.describe()}"
            times = [r.time_s if r.solved else None for r in runs]
            ok, med = solved_count(times), median_solved(times)
            line = f"{cfg.stem:<22} {planner:<10} {f'{ok}/{args.runs}':>8} {fmt(med):>10}"
            if have_peer:
                peer = peer_benchmark(cfg, planner, args.runs, args.time_limit, args.seed)
                ptimes = [p.time_s if p.solved else None for p in peer]
                pok, pmed = solved_count(ptimes), median_solved(ptimes)
                ratio = f"{med / pmed:.2f}" if med is not None and pmed else "-"
                line += f" {f'{pok}/{len(peer)}':>8} {fmt(pmed):>10} {ratio:>6}"
            print(line, flush=True)


if __name__ == "__main__":
    main()
