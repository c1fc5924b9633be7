"""Driving the viewer from headless Chromium (Playwright): for the browser tests and the figures.

Uses the system's Chromium (Debian's ``chromium`` package at
``/usr/bin/chromium``), never a browser Playwright downloads. WebGL runs in
software (SwiftShader). :func:`screen_point` projects a world point to page
pixels with the camera the browser reported to the server, so a test can
grab the gizmo's handles where they are drawn.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

CHROMIUM = os.environ.get("IRRT_CHROMIUM", "/usr/bin/chromium")
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking"]


def unavailable() -> str | None:
    """Why a browser cannot be driven here (None when it can)."""
    if not os.path.exists(CHROMIUM):
        return f"no Chromium at {CHROMIUM} (apt-get install chromium)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the playwright package is not installed (pip install playwright)"
    return None


@contextmanager
def chromium() -> Iterator[Any]:
    """A headless Chromium browser (Playwright ``Browser``)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        try:
            yield browser
        finally:
            browser.close()


def wait_for(predicate, timeout: float, what: str, poll: float = 0.05) -> Any:
    """Polls ``predicate`` until truthy; a generous safety net, not a timing assertion."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(poll)
    raise TimeoutError(f"timed out after {timeout:g} s waiting for {what}")


def open_viewer(
    browser: Any, app: Any, *, width: int = 1200, height: int = 800, timeout: float = 20.0
) -> tuple[Any, Any]:
    """A page on ``app``'s viewer, connected and with its camera reported: (page, viser ClientHandle)."""
    before = set(app.server.get_clients())
    page = browser.new_page(viewport={"width": width, "height": height})
    page.goto(app.url)
    new = wait_for(
        lambda: set(app.server.get_clients()) - before, timeout, "the browser to connect"
    )
    client = app.server.get_clients()[next(iter(new))]
    wait_for(
        lambda: client.camera.fov > 0 and client.camera.image_width > 0,
        timeout,
        "the browser's camera",
    )
    page.wait_for_selector("canvas", state="attached", timeout=timeout * 1000)
    return page, client


def rotation(wxyz: np.ndarray) -> np.ndarray:
    """The rotation matrix of viser's (w, x, y, z) quaternion."""
    return Rotation.from_quat(np.asarray(wxyz, dtype=np.float64), scalar_first=True).as_matrix()


def screen_point(client: Any, point: np.ndarray, canvas: dict[str, float]) -> tuple[float, float]:
    """Page pixel of world ``point`` as the client's camera sees it (OpenCV camera frame, vertical fov)."""
    cam = client.camera
    c = rotation(cam.wxyz).T @ (np.asarray(point, dtype=np.float64) - np.asarray(cam.position))
    f = 0.5 * canvas["height"] / np.tan(0.5 * cam.fov)
    return canvas["x"] + 0.5 * canvas["width"] + f * c[0] / c[2], canvas["y"] + 0.5 * canvas[
        "height"
    ] + f * c[1] / c[2]


def camera_settled(client: Any, quiet: float, timeout: float) -> None:
    """Returns once the browser has reported no camera change for ``quiet`` seconds.

    A drag the gizmo missed orbits the camera instead; the next drag must be
    aimed with the camera the browser ends with, not one it reported mid-orbit.
    """
    wait_for(
        lambda: time.time() - client.camera.update_timestamp >= quiet,
        timeout,
        "the camera to settle",
    )


def canvas_box(page: Any) -> dict[str, float]:
    """The 3D canvas's bounding box in page pixels."""
    boxes = [b for b in (el.bounding_box() for el in page.query_selector_all("canvas")) if b]
    return max(boxes, key=lambda b: b["width"] * b["height"])


def next_frames(page: Any, n: int = 2) -> None:
    """Returns once the page has drawn ``n`` more animation frames.

    With WebGL in software a frame can take from tens of milliseconds to
    seconds on a loaded machine; waiting for frames rather than for a fixed
    time lets the gizmo ray-cast the pointer whatever the load.
    """
    page.evaluate(
        "n => new Promise(done => { const step = k => k ? requestAnimationFrame(() => step(k - 1)) : done(); step(n); })",
        n,
    )


def drag(page: Any, a: tuple[float, float], b: tuple[float, float], steps: int = 20) -> None:
    """A left-button drag from page pixel ``a`` to ``b``.

    Hovers first and moves slowly: the gizmo only takes the press once a frame
    has ray-cast the pointer onto its handle (a 10 ms-per-step drag was missed,
    and fixed sleeps were missed under load), so every step waits for frames.
    """
    # Arrive at `a` by a few pointer moves, as a hand does: the gizmo's hover
    # state comes from pointermove events, which a jump straight there may not give.
    page.mouse.move(a[0] - 6, a[1] - 6)
    next_frames(page)
    page.mouse.move(a[0], a[1], steps=6)
    next_frames(page, 3)
    time.sleep(0.2)
    page.mouse.down()
    next_frames(page, 3)
    time.sleep(0.1)
    for i in range(1, steps + 1):
        t = i / steps
        page.mouse.move(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
        next_frames(page, 1)
        time.sleep(0.05)
    next_frames(page, 2)
    page.mouse.up()


def image_spread(png: bytes) -> tuple[int, float]:
    """(distinct colours, pixel std dev) of a screenshot — a blank page has one colour and no spread."""
    import io

    from PIL import Image

    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
    flat = img.reshape(-1, 3)
    distinct = len(np.unique(flat[:: max(1, len(flat) // 20000)], axis=0))
    return distinct, float(img.std())


def dismiss_notices(page: Any) -> None:
    """Closes viser's notifications (e.g. "software WebGL rendering detected") so they are out of pictures."""
    buttons = page.locator(".mantine-Notification-closeButton")
    for i in range(buttons.count()):
        try:
            buttons.nth(i).click(timeout=5000, no_wait_after=True)
        except Exception:  # a busy page: the notice stays, the picture is still right
            pass
