"""Regenerates the viewer screenshots in docs/ with headless Chromium (python examples/05_screenshots.py).

`python examples/05_screenshots.py DIR` writes them to DIR instead.

Needs Debian's chromium and the playwright package (the test extra).
"""

import sys
import time
from pathlib import Path

import irrt
from irrt.viewer import AppConfig, InteractiveApp
from irrt.viewer import browser as B

DOCS = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "docs"


def shot(name: str, config: AppConfig, ready, settle: float = 2.0) -> None:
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
    lab = irrt.Problem.load("labyrinth")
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
        ),
        lambda app: app.device.progress > 0.35,
    )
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
        and app.path._s > 0.4 * app.path.cursor.length,
    )
