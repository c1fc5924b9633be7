"""The viewer's figures, measured with a real browser: ``python -m irrt.viewer.measure``.

With headless Chromium connected and a tree grown to ``--nodes`` (100k):

1. **updates reaching the browser per second** — batches of scene updates
   handed to the page by viser's WebSocket worker, per second (each is one
   viewer frame or more);
2. **planner iterations/s with the viewer vs headless** — the same session
   (scene, sampler, seed, a still user fed by the same device loop) without
   any viewer, over the same window of tree sizes;
3. **gizmo move → first node grown near it** — from the move reaching the
   server (where a drag enters: the gizmo callback feeding the viewer
   device) to the first node created after it within ``2σ`` of the new
   position, with the planner running on the 100k tree; median of repeats.

Prints one table. The machine's load average is printed too: these are
wall-clock figures and a shared machine moves them.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

import irrt
from irrt.devices import Metric, UserLink
from irrt.devices.viewer import ViewerDevice
from irrt.viewer import AppConfig, InteractiveApp
from irrt.viewer import browser as B


COUNT_WORKER_MESSAGES = """
(() => {
  const Native = window.Worker;
  window.Worker = function (...args) {
    const w = new Native(...args);
    w.addEventListener("message", () => { window.irrtUpdates = (window.irrtUpdates || 0) + 1; });
    return w;
  };
  window.Worker.prototype = Native.prototype;
})();
"""


def rate_between(session, low: int, high: int, timeout: float) -> tuple[float, float]:
    """(iterations/s, nodes/s) while the tree grows from ``low`` to ``high`` nodes."""
    B.wait_for(lambda: session.feedback()["nodes"] >= low, timeout, f"{low} nodes", poll=0.01)
    a = session.feedback()
    t0 = time.monotonic()
    B.wait_for(lambda: session.feedback()["nodes"] >= high, timeout, f"{high} nodes", poll=0.01)
    b = session.feedback()
    dt = time.monotonic() - t0
    return (b["iteration"] - a["iteration"]) / dt, (b["nodes"] - a["nodes"]) / dt


def headless(problem, planner, seed: int, low: int, high: int, timeout: float) -> float:
    """Iterations/s of the same session and device loop, with no viewer at all."""
    metric = Metric(problem)
    device, link = ViewerDevice(metric, problem.start), UserLink(problem, metric)
    with irrt.Session(problem, planner, seed=seed, time_limit=timeout + 60).start() as s:
        link.attach(s)
        device.start(link)
        try:
            return rate_between(s, low, high, timeout)[0]
        finally:
            device.stop()


def latency(app: InteractiveApp, repeats: int, sigma: float, timeout: float) -> list[float]:
    """Seconds from a gizmo move reaching the server to the first new node within 2σ of it.

    The move enters where a browser's drag does (the gizmo's callback feeds
    the viewer device); the browser's own input latency is not included: on
    a loaded machine rendering WebGL in software it dominates and says
    nothing about irrt.
    """
    session, device = app.session, app.device
    assert session is not None and isinstance(device, ViewerDevice)  # main's app: started, viewer
    out = []
    for r in range(repeats):
        start = device.pose
        target = start.copy()
        target[0] += 4.0 if r % 2 == 0 else -4.0
        k = session.feedback()["nodes"]
        session.resume()
        t_move = time.monotonic()
        device.set_pose(target)  # what SceneLayer._gizmo_event does on a drag

        def first_near() -> float | None:
            new = session.nodes(since=k)["states"]
            if len(new) and np.any(
                np.hypot(new[:, 0] - target[0], new[:, 1] - target[1]) < 2.0 * sigma
            ):
                return time.monotonic()
            return None

        t_node = B.wait_for(first_near, timeout, "a node near the new position", poll=0.0005)
        session.pause()
        out.append(t_node - t_move)
        time.sleep(0.3)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--problem", default="labyrinth")
    ap.add_argument("--sampler", default="mag")
    ap.add_argument("--seed", type=int, default=4)
    ap.add_argument(
        "--nodes", type=int, default=100_000, help="tree size of the measurement window's end"
    )
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--timeout", type=float, default=300.0)
    args = ap.parse_args()
    if (why := B.unavailable()) is not None:
        raise SystemExit(f"cannot measure with a browser: {why}")
    problem = irrt.load(args.problem)
    planner = irrt.IRRT(sampler=args.sampler)
    sigma = planner.resolved(problem.native)[0]
    low, high = int(0.8 * args.nodes), args.nodes
    say = lambda *a: print(f"[{time.strftime('%H:%M:%S')}]", *a, flush=True)  # noqa: E731
    say(f"headless: growing to {high:,} nodes")
    ref = headless(problem, planner, args.seed, low, high, args.timeout)
    say(f"headless: {ref:,.0f} iterations/s; now with the viewer and a browser")

    app = InteractiveApp(
        AppConfig(problem=problem, planner=planner, seed=args.seed, port=0, record_dir=None)
    )
    session = app.session
    assert session is not None  # the app starts its first run
    session.pause()  # the page loads on a small tree, as a user would have it
    try:
        with B.chromium() as browser:
            page = browser.new_page(viewport={"width": 1000, "height": 700})
            # viser's WebSocket lives in a Web Worker, which hands each batch of decoded updates to the page:
            # count those messages in the page (the updates that reached it).
            page.add_init_script(COUNT_WORKER_MESSAGES)
            updates = lambda: int(page.evaluate("window.irrtUpdates || 0"))  # noqa: E731
            page.goto(app.url)
            client = B.wait_for(
                lambda: next(iter(app.server.get_clients().values()), None),
                args.timeout,
                "the browser",
            )
            B.wait_for(lambda: client.camera.fov > 0, args.timeout, "the camera")
            u0 = updates()  # read while the page is idle (an evaluate waits for a busy page)
            t0 = time.monotonic()
            f0, fs0 = app.frames, app.frame_seconds
            session.resume()
            say("browser connected; growing")
            viewer_rate, _ = rate_between(session, low, high, args.timeout)
            session.pause()  # keep the tree at ~N nodes for the latency runs
            t1, u1 = time.monotonic(), updates()
            frame_ms = 1000 * (app.frame_seconds - fs0) / max(app.frames - f0, 1)
            frame_share = (app.frame_seconds - fs0) / (t1 - t0)
            fps_window = (u1 - u0) / (t1 - t0)
            time.sleep(1.0)
            ta, ua = time.monotonic(), updates()
            time.sleep(2.0)
            fps_late = (updates() - ua) / (
                time.monotonic() - ta
            )  # the planner paused: the viewer catching up
            say(f"with viewer: {viewer_rate:,.0f} iterations/s; latency runs")
            from_server = latency(app, args.repeats, sigma, args.timeout)
            nodes = session.feedback()["nodes"]
            shown = app.tree.count
    finally:
        app.close()
    load = os.getloadavg()
    rows = [
        (
            "tree",
            f"{args.problem}, sampler {args.sampler}, seed {args.seed}: window {low:,}–{high:,} nodes; {nodes:,} at the end ({shown:,} in the viewer)",
        ),
        (
            "updates reaching the browser",
            f"{fps_window:.1f} update batches/s reached the page while growing to {high:,}; {fps_late:.1f}/s catching up after",
        ),
        (
            "planner iterations/s",
            f"with viewer + browser {viewer_rate:,.0f}; headless {ref:,.0f}; ratio {100 * viewer_rate / ref:.0f} %",
        ),
        (
            "viewer's own work",
            f"{frame_ms:.1f} ms a frame, {100 * frame_share:.0f} % of a core (the rest is the browser's software WebGL)",
        ),
        (
            "gizmo move → first node near it",
            f"median {1000 * statistics.median(from_server):.1f} ms from the move reaching the server "
            f"(runs: {', '.join(f'{1000 * v:.1f}' for v in from_server)} ms)",
        ),  # fmt: skip
        (
            "machine",
            f"{os.cpu_count()} cores, load average {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}",
        ),
    ]
    for k, v in rows:
        print(f"{k:34s} {v}")


if __name__ == "__main__":
    main()
