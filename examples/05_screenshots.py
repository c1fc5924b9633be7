"""Regenerates the viewer screenshots in docs/ with headless Chromium (python examples/05_screenshots.py).

`python examples/05_screenshots.py DIR` writes them to DIR instead.

Needs Debian's chromium and the playwright package (the test extra).
"""

import os
import sys
import time
from pathlib import Path

import irrt
from irrt.viewer import AppConfig, InteractiveApp
from irrt.viewer import browser as B

SMOKE = os.environ.get("IRRT_EXAMPLE_BUDGET") == "smoke"  # tests/test_examples.py: small budgets
#: How far the autopilot walks before the first shot, and the path plays before the second.
PROGRESS = 0.02 if SMOKE else 0.35
PLAYED = 0.05 if SMOKE else 0.4
SETTLE = 0.2 if SMOKE else 2.0  # seconds for the page to draw what it received
DOCS = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "docs"


def shot(name: str, config: AppConfig, ready, settle: float = SETTLE) -> None:
    app = InteractiveApp(config)
    try:
        with B.chromium() as browser:
            page, _ = B.open_viewer(browser, app, width=1280, height=800, timeout=60)
            B.dismiss_notices(page)
            B.wait_for(lambda: ready(app), 120, f"{name} to be ready")
            app.session.pause()
            time.sleep(settle)
            B.wait_for(
                lambda: app.tree.count == len(app.session.nodes()["parents"]),
                120,
                "the viewer to catch up",
            )
            time.sleep(settle)
            page.screenshot(path=str(DOCS / name), timeout=120_000)
            print("wrote", DOCS / name)
    finally:
        app.close()


if __name__ == "__main__":
    if (why := B.unavailable()) is not None:
        sys.exit(why)
    lab = irrt.load("labyrinth")
    shot(
        "interact-labyrinth.png",
        AppConfig(
            problem=lab,
            planner=irrt.IRRT(sampler="mag"),
            device="autopilot",
            seed=4,
            port=0,
            record_dir=None,
            max_frame_nodes=1024,
            # smoke: a small tree, so software WebGL draws the shot in seconds, not minutes
            planner_rate=2000.0 if SMOKE else None,
        ),
        lambda app: app.device.progress > PROGRESS,
    )
    if SMOKE:  # one browser session shows the script works; each takes minutes on a loaded machine
        sys.exit(0)
    shot(
        "interact-solved.png",
        AppConfig(
            problem=lab,
            planner=irrt.IRRT(sampler="irrt"),
            device="autopilot",
            seed=1,
            port=0,
            record_dir=None,
        ),
        lambda app: app.path.path is not None
        and (app.path.playing or app.play_path())
        and app.path._s > PLAYED * app.path.cursor.length,
    )
