"""The viewer in a real browser: headless Debian Chromium driven by Playwright.

The page loads and shows the scene; a drag of the gizmo moves the user's
object in the session and new nodes grow near it; the panel's Pause stops
the growth; a browser that leaves while the planner runs does not stop it,
and one that comes back gets the current state. The tree is
kept small (the planner is paused while the browser loads) because WebGL
runs in software here. Skipped, with the reason, without /usr/bin/chromium
or the playwright package.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from irrt.viewer import browser as B

pytestmark = pytest.mark.skipif(B.unavailable() is not None, reason=B.unavailable() or "")

import irrt  # noqa: E402

SLOW = 30.0  # seconds: safety nets for a loaded 2-core machine rendering WebGL in software


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    from irrt.viewer import AppConfig, InteractiveApp

    problem = irrt.load("labyrinth")
    # At most 500 iterations/s: at full speed the tree had some 40,000 nodes by the pause below,
    # and a page drawing that many in software missed every press of the gizmo drag (about one
    # run in four) or took more than 30 s to catch up.
    a = InteractiveApp(AppConfig(problem=problem, planner=irrt.IRRT(sampler="mag"), seed=4, port=0,
                                 record_dir=str(tmp_path_factory.mktemp("traces")), max_frame_nodes=256,
                                 planner_rate=500.0))  # fmt: skip
    B.wait_for(lambda: a.tree.count > 300, SLOW, "a first tree")
    a.toggle_pause()  # the browser loads a small tree
    # ... all at once when it connects: a browser still receiving the tree frame by frame
    # (WebGL in software) missed the gizmo drag's presses.
    B.wait_for(lambda: a.session.feedback()["paused"], SLOW, "the pause")
    a.session.wait(0.2)  # the planner publishes its last iteration as it parks
    B.wait_for(
        lambda: a.tree.count == len(a.session.nodes()["parents"]), SLOW, "the viewer to catch up"
    )
    yield a
    a.close()


@pytest.fixture(scope="module")
def browser():
    with B.chromium() as b:
        yield b


@pytest.fixture(scope="module")
def page(app, browser):
    page, client = B.open_viewer(browser, app, width=900, height=650, timeout=SLOW)
    page.set_default_timeout(SLOW * 1000)
    B.dismiss_notices(page)
    yield page, client
    if not page.is_closed():
        page.close()


def test_the_page_loads_and_shows_the_scene(app, page, tmp_path):
    p, client = page
    assert p.title() is not None and app.server.get_clients()
    B.wait_for(lambda: B.image_spread(p.screenshot())[0] > 50, SLOW, "a picture that is not blank")
    png = p.screenshot(path=str(tmp_path / "scene.png"))
    distinct, spread = B.image_spread(png)
    assert distinct > 50 and spread > 10, (distinct, spread)
    assert p.get_by_text("irrt interact").count() >= 1 and p.get_by_text("Readout").count() >= 1


def test_a_gizmo_drag_moves_the_user_and_grows_nodes_there(app, page):
    p, client = page
    box = B.canvas_box(p)
    before = app.link.latest.q.copy()
    arrow = 0.6 * 0.12 * app.scene.size  # on the gizmo's x arrow (its length is 0.12 of the scene)
    # Software WebGL may miss a press while it renders a frame: a person tries again, and so does
    # this test (three drags at most); each must start on the handle where it is drawn now, as
    # seen by the camera a missed drag may have orbited.
    for attempt in range(3):
        B.camera_settled(client, 1.0, SLOW)
        at = np.asarray(app.scene.gizmo.position)
        a = B.screen_point(client, at + [arrow, 0, 0], box)
        b = B.screen_point(client, at + [arrow + 5.0, 0, 0], box)
        B.drag(p, a, b, steps=10)
        try:
            B.wait_for(lambda: app.link.latest.q[0] > before[0] + 2.0, SLOW / 3, "the drag")
            break
        except TimeoutError:
            if attempt == 2:
                raise
    target = app.link.latest.q.copy()
    assert abs(target[1] - before[1]) < 0.5  # along x only
    k = app.session.feedback()["nodes"]
    app.toggle_pause()  # resume: the planner reads the new q_user
    try:

        def user_moved() -> dict | None:
            f = app.session.feedback()
            return f if f["q_user"] is not None and f["q_user"][0] > before[0] + 2.0 else None

        fb = B.wait_for(user_moved, SLOW, "q_user in the session")
        np.testing.assert_allclose(fb["q_user"][:2], target[:2], atol=1e-6)

        def near() -> int:
            new = app.session.nodes(since=k)["states"]
            return int(np.sum(np.hypot(new[:, 0] - target[0], new[:, 1] - target[1]) < 3.0))

        assert B.wait_for(lambda: near() >= 20, SLOW, "new nodes near the new position")
    finally:
        app.session.pause()


def test_the_panel_pause_stops_growth_and_resume_restarts_it(app, page):
    p, _ = page
    app.session.resume()
    B.wait_for(lambda: not app.session.feedback()["paused"], SLOW, "the planner to run")
    B.wait_for(lambda: app.panel.pause.label == "Pause", SLOW, "the button to say Pause")
    p.get_by_role("button", name="Pause").wait_for()
    p.get_by_role("button", name="Pause").click()
    B.wait_for(lambda: app.session.feedback()["paused"], SLOW, "the pause")
    app.session.wait(0.3)
    n = app.session.feedback()["nodes"]
    app.session.wait(0.5)
    assert app.session.feedback()["nodes"] == n
    B.wait_for(lambda: app.panel.pause.label == "Resume", SLOW, "the button to say Resume")
    p.get_by_role("button", name="Resume").click()
    B.wait_for(lambda: app.session.feedback()["nodes"] > n, SLOW, "growth after resume")
    app.session.pause()


def displayed_nodes(page) -> int | None:
    """The node count the page's readout shows ("**12,345** nodes · ..."), or None before it is drawn."""
    readout = page.get_by_text(re.compile(r"nodes · .* it/s"))
    if readout.count() == 0:
        return None
    m = re.search(r"([\d,]+)\s+nodes · ", readout.first.inner_text())
    return int(m.group(1).replace(",", "")) if m else None


def test_a_browser_that_leaves_mid_run_comes_back_to_the_current_state(app, browser, page):
    p, _ = page
    app.session.resume()  # the planner runs while the browser goes away
    B.wait_for(lambda: not app.session.feedback()["paused"], SLOW, "the planner to run")
    shown = B.wait_for(lambda: displayed_nodes(p), SLOW, "the node count in the readout")
    p.close()  # the browser goes away ...
    B.wait_for(lambda: not app.server.get_clients(), SLOW, "the disconnect")
    B.wait_for(
        lambda: app.device.presence.is_lost, SLOW, "the viewer device to report its browser lost"
    )
    it = app.session.feedback()["iteration"]
    B.wait_for(
        lambda: app.session.feedback()["iteration"] > it + 1000,
        SLOW,
        "the planner to go on without a browser",
    )
    assert not app.session.finished and app.readout.failure is None  # ... the session went on
    app.session.pause()  # a small tree for the software-rendered page
    B.wait_for(lambda: app.session.feedback()["paused"], SLOW, "the pause")
    nodes = app.session.feedback()["nodes"]
    again, _ = B.open_viewer(
        browser, app, width=700, height=500, timeout=SLOW
    )  # ... and comes back
    again.set_default_timeout(2 * SLOW * 1000)  # it draws the whole tree in software first
    try:
        B.wait_for(
            lambda: B.image_spread(again.screenshot())[0] > 50, SLOW, "the scene in the new page"
        )
        count = B.wait_for(
            lambda: (n := displayed_nodes(again)) is not None and n >= nodes and n,
            SLOW,
            "the current count",
        )
        assert count >= shown > 0
        again.get_by_text("reconnected").first.wait_for()  # the device status in the panel
        assert not app.device.presence.is_lost and app.device.presence.losses == 1
    finally:
        again.close()
