"""examples/05_screenshots.py on a small budget, with the browser tests (skipped like them
without Debian's Chromium or the playwright package)."""

from __future__ import annotations

import pytest
from test_examples import run_example

from irrt.viewer import browser as B

pytestmark = pytest.mark.skipif(B.unavailable() is not None, reason=B.unavailable() or "")

SLOW = 600  # seconds: WebGL in software on a loaded 2-core machine takes minutes per page


def test_screenshots_example_writes_its_first_image(tmp_path):
    run_example("05_screenshots.py", tmp_path, str(tmp_path), timeout=SLOW)  # smoke: 1 of 2 shots
    assert [p.name for p in tmp_path.glob("*.png")] == ["interact-labyrinth.png"]
