"""The panel's "file name" field in a real browser (headless Debian Chromium): a crafted name typed there
cannot make Save session write outside the session's output folder. Skipped without /usr/bin/chromium
or the playwright package."""

from __future__ import annotations

import os

import pytest

from irrt.viewer import browser as B

pytestmark = pytest.mark.skipif(B.unavailable() is not None, reason=B.unavailable() or "")

import irrt  # noqa: E402
from irrt.session_file import SUFFIX  # noqa: E402

SLOW = 30.0  # seconds: safety nets for a loaded 2-core machine rendering WebGL in software


def test_a_name_typed_in_the_panel_stays_in_the_output_folder(slot, tmp_path):
    from irrt.viewer import AppConfig, InteractiveApp

    out = tmp_path / "session" / "out"
    app = InteractiveApp(
        AppConfig(
            problem=slot, planner=irrt.IRRT(sampler="mag", sigma=0.5), port=0, record_dir=str(out)
        )
    )
    try:
        app.toggle_pause()  # a small tree for the software renderer
        with B.chromium() as browser:
            page, _ = B.open_viewer(browser, app, width=900, height=650, timeout=SLOW)
            page.set_default_timeout(SLOW * 1000)
            B.dismiss_notices(page)
            for typed, stem in (
                ("../../../../etc/irrt-x", "etc_irrt-x"),
                (str(tmp_path / "outside"), None),
            ):
                # viser's label does not point at its input: the input in the label's row
                field = (
                    page.locator(
                        "div.mantine-Flex-root", has=page.get_by_text("file name", exact=True)
                    )
                    .locator("input")
                    .first
                )
                field.fill(typed)
                field.press("Enter")
                B.wait_for(
                    lambda t=typed: app.panel.file_name.value == t,
                    SLOW,
                    "the typed name to reach the server",
                )
                page.get_by_role("button", name="Save session").click()
                B.wait_for(
                    lambda: app.panel.save_note.content.startswith("saved"), SLOW, "the save"
                )
                app.panel.save_note.content = ""
                expected = stem or irrt.viewer.outdir.safe_name(typed)
                assert os.path.isfile(out / f"{expected}{SUFFIX}")
            page.close()
    finally:
        app.close()
    written = {
        os.path.relpath(os.path.join(d, f), tmp_path) for d, _, fs in os.walk(tmp_path) for f in fs
    }
    assert written and all(
        f.startswith(os.path.join("session", "out") + os.sep) for f in written
    ), written
    assert not os.path.exists("/etc/irrt-x" + SUFFIX) and not os.path.exists(
        str(tmp_path / "outside") + SUFFIX
    )
