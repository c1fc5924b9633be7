"""CAD import: read and tessellation time and triangles against the deflection; the checker on it.

The assemblies are generated here (irrt.cad.demo): the gearbox (housing, shaft, bearing cover),
the same housing instanced ``--row`` times (default 50, each with its shaft and cover), and the
silencer underbody (irrt.cad.fromscene on the built-in scene). For each linear and angular deflection (the file's unit,
mm; degrees) the table gives the whole read (wall clock: the forked OCCT child's read, walk and
tessellation, and the pickling back), OCCT's tessellation alone, and the triangles. Then, on the
default deflection's scene (the bearing cover, or the silencer's muffler, taken out along +z):
the time to make the scene, the collision checker's build time (irrt: the native problem from
the merged triangles; the peer: its whole run on one state) and checks/s on the same uniform
states: irrt on the imported scene, and irrt against the OMPL + FCL peer on the exported .cfg
(ratio and agreement of those two). Disassembly planning on ``--seeds`` seeds: automatic (RRT,
goal bias 0.05) and I-RRT with a simulated user pulling the part straight out.

    .venv/bin/python benchmarks/cad_import.py [--row 50] [--states 20000] [--seeds 10]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import irrt
from irrt.cad import Deflection, read_cad
from irrt import scenes
from irrt.cad.demo import write_gearbox, write_gearbox_row
from irrt.cad.fromscene import write_scene_step
from irrt.cad.goal import parse_goal
from irrt.cad.toscene import scene_from_cad
from irrt.io.pathfile import write_path
from irrt.scene import export_ompl
from peer import peer_states, use_peer

DEFLECTIONS = ((1.0, 30.0), (0.3, 20.0), (0.1, 10.0), (0.03, 5.0))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--row", type=int, default=50, help="housings in the large assembly")
    ap.add_argument("--states", type=int, default=20_000)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    have_peer = use_peer()
    print(f"load: {os.getloadavg()[0]:.2f} (1 min)")
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        row = f"gearbox x{args.row}"
        files = {"gearbox": (d / "gearbox.step", "bearing_cover"),
                 row: (d / "row.step", f"gearbox_row_{args.row}/bearing_cover:3")}  # fmt: skip
        write_gearbox(files["gearbox"][0])
        write_gearbox_row(files[row][0], args.row)
        write_scene_step(scenes.scene("silencer"), d / "silencer.step", robot_name="muffler")
        files["silencer"] = (d / "silencer.step", "muffler")
        read_cad(files["gearbox"][0])  # OCP loaded once, outside the timings
        print(
            f"\n{'assembly':<14} {'deflection':>14} {'parts':>5} {'triangles':>10} {'read s':>8} {'tessellate s':>12}"
        )
        for name, (path, _) in files.items():
            for lin, ang in DEFLECTIONS:
                t0 = time.perf_counter()
                asm = read_cad(path, Deflection(lin, ang))
                wall = time.perf_counter() - t0
                print(f"{name:<14} {lin:>5g} mm {ang:>3g}° {len(asm.parts):>5} {asm.triangle_count:>10,} {wall:>8.3f} {asm.tessellation_s:>12.3f}",
                      flush=True)  # fmt: skip
        print(f"\n{'assembly':<14} {'part':<16} {'scene s':>8} {'build s':>8} {'peer build s':>12} {'irrt checks/s':>14} "
              f"{'irrt on .cfg':>14} {'peer checks/s':>14} {'ratio':>6} {'agree':>7} {'rrt: solved, mean s':>19} {'irrt+user: solved, mean s':>25}")  # fmt: skip
        for name, (path, part) in files.items():
            asm = read_cad(path)
            t0 = time.perf_counter()
            made = scene_from_cad(asm, [part], parse_goal("out:+z"))
            made.scene.robot_mesh(), made.scene.environment_mesh()  # the parts' triangles merged
            to_scene = time.perf_counter() - t0
            t0 = time.perf_counter()
            problem = made.scene.problem()  # the native checker: OBB trees of robot and world
            build = time.perf_counter() - t0
            states = problem.sample_uniform(args.states, 1)
            problem.is_valid(states[:200], threads=1)
            best = min(_timed(problem, states) for _ in range(args.repeats))
            line = f"{name:<14} {part.split('/')[-1]:<16} {to_scene:>8.3f} {build:>8.3f}"
            if have_peer:
                # the same states in the exported problem's frame; irrt on that .cfg too, since the
                # frame shift moves states near the bounds in or out of them (the only difference)
                out = export_ompl(made.scene, d / f"ompl_{name.replace(' ', '_')}")
                cfg = irrt.Problem.from_cfg(out.cfg)
                shifted = out.to_ompl(states)
                sf, vf = d / "states.path", d / "verdicts.txt"
                write_path(sf, shifted[:1])
                t0 = time.perf_counter()
                peer_states(Path(out.cfg), sf, vf)  # one state: the run is the load and the build
                peer_wall = time.perf_counter() - t0
                write_path(sf, shifted)
                runs = [peer_states(Path(out.cfg), sf, vf) for _ in range(args.repeats)]
                peer = max(runs, key=lambda r: r.checks_per_s)
                cfg_best = min(_timed(cfg, shifted) for _ in range(args.repeats))
                agree = float(np.mean(np.asarray(peer.valid) == cfg.is_valid(shifted, threads=1)))
                line += (f" {peer_wall:>12.3f} {len(states) / best:>14,.0f} {len(states) / cfg_best:>14,.0f} "
                         f"{peer.checks_per_s:>14,.0f} {len(states) / cfg_best / peer.checks_per_s:>6.2f} "
                         f"{100 * agree:>6.2f}%")  # fmt: skip
            else:
                line += (
                    f" {'-':>12} {len(states) / best:>14,.0f} {'-':>14} {'-':>14} {'-':>6} {'-':>7}"
                )
            auto = _plans(problem, args.seeds, None)
            user = _plans(problem, args.seeds, _user_path(problem))
            print(f"{line} {auto} {user}", flush=True)
    print("\n(scene s: scene_from_cad, the goal and leave-contact checks included; build s: irrt's native "
          "checker from the merged triangles; peer build s: the peer's whole run on one state: process "
          "start, STL loading, BVH build; rrt: automatic, goal bias 0.05; irrt+user: I-RRT with a simulated "
          "user pulling the part straight out, start to goal, in about 3000 iterations; both at most "
          "50,000 iterations a seed)")  # fmt: skip


def _user_path(problem: irrt.Problem) -> np.ndarray:
    """The engineer's gesture: the part pulled straight from its start to the out: goal (same
    orientation), 50 states; where it collides the user penetrates, as I-RRT allows."""
    return np.linspace(problem.start, problem.goal, 50)


def _plans(problem: irrt.Problem, seeds: int, user_path: np.ndarray | None) -> str:
    times, solved = [], 0
    for seed in range(seeds):
        if user_path is None:
            r = irrt.plan(problem, planner="rrt", seed=seed, max_iterations=50_000)
        else:
            size = problem.robot_radius
            user = irrt.SimulatedUser(user_path, speed=problem.path_length(user_path) / 3000,
                                      jitter=0.01 * size, leash=size)  # fmt: skip
            r = irrt.plan(problem, irrt.IRRT(), user=user, seed=seed, max_iterations=50_000)
        solved += r.solved
        times.append(r.time_s)
    return f"{solved:>4}/{seeds:<2} {np.mean(times):>9.4f}"


def _timed(problem: irrt.Problem, states: np.ndarray) -> float:
    t0 = time.perf_counter()
    problem.is_valid(states, threads=1)
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
