"""The panel's live readout: the run's I-RRT parameters, nodes, iterations/s, extension classes, time, solved at.

Rates are measured over the last second of the planner's own counters (not
the viewer's frame rate), so they say how fast the planner runs; the text is
rebuilt at most ``hz`` times a second.
"""

from __future__ import annotations

import time
from collections import deque
from typing import Any

from irrt._core import Feedback


def adapted_line(a: dict[str, Any]) -> str:
    """The adaptive mode's line: what it set (σ, uniform every ≤ x, α) from what it measured."""
    return (
        f"adaptive: σ {a['sigma']:.3g} · uniform ≤ 1/{a['uniform_period_max']} · α {a['alpha']:.2f} "
        f"← precision {a['precision']:.2f} (wobble {a['user_wobble']:.3g}, penetrating {100 * a['user_penetration']:.0f} %) "
        f"· speed {a['user_speed']:.3g}/it · lead {a['user_lead']:.3g}"
    )


class Readout:
    """Formats feedback as markdown; ``update`` returns None when it is not time to redraw."""

    def __init__(self, hz: float = 4.0) -> None:
        self.period = 1.0 / hz
        self.failure: str | None = None
        self.restart()

    def restart(self, active: str = "", adaptive: bool = False) -> None:
        """A new run; ``active``: the parameters it runs with (one line, shown first);
        ``adaptive``: also show what the adaptive mode measured and set."""
        self.active = active
        self.adaptive = adaptive
        self._history: deque[tuple[float, int, int]] = deque()
        self._last_text = -1e9
        self.iterations_per_s = 0.0
        self.nodes_per_s = 0.0
        self.failure = None

    def _rates(self, now: float, fb: Feedback) -> None:
        h = self._history
        h.append((now, int(fb["iteration"]), int(fb["nodes"])))
        while len(h) > 2 and now - h[1][0] >= 1.0:
            h.popleft()
        t0, i0, n0 = h[0]
        if now > t0:
            self.iterations_per_s = (h[-1][1] - i0) / (now - t0)
            self.nodes_per_s = (h[-1][2] - n0) / (now - t0)

    def update(
        self,
        fb: Feedback,
        *,
        link: Any,
        tree: Any,
        penetrating: bool,
        frames: int,
        contact: str = "",
    ) -> str | None:
        now = time.monotonic()
        self._rates(now, fb)
        if now - self._last_text < self.period:
            return None
        self._last_text = now
        ext = fb["extensions"]
        if fb["solved"]:
            solved = (
                f"**solved** at iteration {fb['solved_at_iteration']:,} ({fb['solved_at_s']:.2f} s)"
            )
        else:
            solved = "not yet solved"
        state = "paused" if fb["paused"] else ("finished" if fb["finished"] else "running")
        fa = fb["fa"]
        fa_norm = float(sum(v * v for v in fa) ** 0.5) if len(fa) else 0.0
        lines = [
            *([f"I-RRT: {self.active}"] if self.active else []),
            f"**{fb['nodes']:,}** nodes · **{self.iterations_per_s:,.0f}** it/s · {state}",
            f"Collision {ext['collision']:,} · Obstacle {ext['obstacle']:,} · Reached {ext['reached']:,}",
            f"time {fb['elapsed_s']:.1f} s · iteration {fb['iteration']:,}",
            solved,
            f"user {link.rate_hz():.0f} Hz · |Fa| {fa_norm:.3g}"
            + (" · **penetrating**" if penetrating else ""),
            *([contact] if contact else []),
            *([adapted_line(fb["adapted"])] if self.adaptive and "adapted" in fb else []),
            f"viewer: {tree.sent_nodes:,} nodes sent · {tree.scene_objects()} tree objects · frame {frames:,}",
        ]
        failure = self.failure or link.failure
        if failure:
            lines.append(f"**error:** {failure}")
        return "  \n".join(lines)
