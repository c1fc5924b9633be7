"""The control panel: planner parameters, pause/resume, reset, save, colours, device, readout, path.

The I-RRT parameters (sampler, α, σ, p) are fixed for a planner run, as in
the paper ("α is fixed and constant"); the panel says so ("applies on Reset
tree"), a change is listed as pending, and "Reset tree" starts a new run
with the panel's values (and a new trace file). The readout, refreshed a
few times a second, shows the values the running planner uses.
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import viser

from irrt.errors import IrrtError
from irrt.interactive import IRRT, SAMPLERS
from irrt.viewer.tree import MODES

APPLIES = "_Changes apply on **Reset tree**._"
APPLIES_CONNECT = "_Authority applies at once; the others on **Reset tree**._"


def describe(planner: IRRT, sigma: float) -> str:
    """The parameters a run uses, one line (``sigma`` resolved to scene units)."""
    mode = " · adaptive" if planner.adaptive else ""
    if planner.connect:
        mode += f" · I-RRT-Connect, authority {planner.authority:g}"
    return f"sampler {planner.sampler} · α {planner.alpha:g} · σ {sigma:.4g} · p {planner.p} · k {planner.k}{mode}"


def _changes(old: IRRT, old_sigma: float, new: IRRT) -> list[str]:
    """``name old → new`` for each I-RRT parameter the panel changed (floats up to rounding)."""
    out = []
    for name, a, b in (("sampler", old.sampler, new.sampler), ("p", old.p, new.p)):
        if a != b:
            out.append(f"{name} {a} → {b}")
    new_sigma = old_sigma if new.sigma is None else new.sigma  # None: the scene's default again
    pairs = (
        ("α", old.alpha, new.alpha),
        ("σ", old_sigma, new_sigma),
    )
    for name, x, y in pairs:
        if not math.isclose(float(x), float(y), rel_tol=1e-9):
            out.append(f"{name} {x:.4g} → {y:.4g}")
    return out


class Actions(Protocol):
    """What the panel's controls do (implemented by the app)."""

    def toggle_pause(self) -> bool: ...
    def reset(self) -> None: ...
    def set_color_mode(self, mode: str) -> None: ...
    def set_edges_visible(self, visible: bool) -> None: ...
    def set_ellipse_visible(self, visible: bool) -> None: ...
    def play_path(self) -> bool: ...
    def simplify_path(self) -> str: ...
    def export_path(self, client: Any) -> str: ...
    def save_session(self) -> str: ...
    def set_autopilot_speed(self, speed: float) -> None: ...
    def restart_autopilot(self) -> None: ...
    def nudge(self, axis: str, sign: float) -> None: ...
    def set_authority(self, authority: float) -> str: ...


class Panel:
    """Builds the GUI once; :meth:`planner` reads the parameters for the next run."""

    def __init__(self, server: viser.ViserServer, actions: Actions, planner: IRRT, sigma: float, *, space: str, device: str, autopilot_speed: float | None, extent: float,
                 out_dir: str | None = None) -> None:  # fmt: skip
        gui = server.gui
        self.server = server
        self.actions = actions
        self._planner, self._sigma = planner, float(sigma)
        gui.configure_theme(control_width="medium", dark_mode=False, show_logo=False)
        gui.set_panel_label("irrt interact")
        with gui.add_folder("Planner (I-RRT-Connect)" if planner.connect else "Planner (I-RRT)"):
            self.sampler = gui.add_dropdown("sampler", SAMPLERS, initial_value=planner.sampler)
            # I-RRT-Connect's share of the computer while the user moves (a still user leaves it all).
            self.authority = gui.add_slider("authority (computer share)", 0.0, 1.0, 0.05,
                                            float(planner.authority), visible=planner.connect)  # fmt: skip
            self.alpha = gui.add_slider("α (user share)", 0.0, 1.0, 0.05, float(planner.alpha))
            self.sigma = gui.add_number(
                "σ", float(sigma), min=1e-6, step=round(sigma / 10, 6) or 1e-6
            )
            self.p = gui.add_slider("p (COM nodes)", 1, 50, 1, int(planner.p))
            self.pending = gui.add_markdown(APPLIES_CONNECT if planner.connect else APPLIES)
            self.pause = gui.add_button(
                "Pause", icon=viser.Icon.PLAYER_PAUSE, hint="pause or resume the planner (space)"
            )
            self.reset = gui.add_button(
                "Reset tree",
                icon=viser.Icon.REFRESH,
                color="red",
                hint="start a new run with these parameters",
            )
            where = (
                f"files go to `{out_dir}`" if out_dir else "_no output folder: nothing is saved_"
            )
            self.file_name = gui.add_text(
                "file name",
                "",
                hint=f"for Save session and Export .path ({where.strip('_')}); empty: automatic",
            )
            self.files = gui.add_markdown(where)
            self.save = gui.add_button(
                "Save session",
                icon=viser.Icon.DEVICE_FLOPPY,
                hint="save this run to continue it later (irrt interact --resume FILE)",
            )
            self.save_note = gui.add_markdown("")
        with gui.add_folder("Readout"):
            self.readout = gui.add_markdown("starting…")
        with gui.add_folder("View"):
            self.color = gui.add_dropdown(
                "colour nodes by",
                tuple(f"{m} label" for m in MODES),
                initial_value="tree label" if planner.connect else "collision label",
            )
            self.edges = gui.add_checkbox("edges", True)
            self.ellipse = gui.add_checkbox("sampling ellipse", True)
        with gui.add_folder("Device"):
            self.device = gui.add_markdown(device)
            self.speed = None
            if autopilot_speed is not None:
                self.speed = speed = gui.add_slider(
                    "autopilot speed (/s)",
                    0.0,
                    round(0.2 * extent, 3),
                    round(extent / 1000, 4) or 0.001,
                    float(autopilot_speed),
                )
                self.restart = gui.add_button(
                    "Restart autopilot", icon=viser.Icon.PLAYER_TRACK_PREV
                )
                self.speed.on_update(lambda e: actions.set_autopilot_speed(float(speed.value)))
                self.restart.on_click(lambda e: actions.restart_autopilot())
            if device == "viewer":
                keys = "arrows x/y" + (
                    ", PageUp/PageDown z, Q/E yaw, R/F pitch, Z/C roll"
                    if space == "se3"
                    else ", Q/E yaw"
                )
                gui.add_markdown(f"Drag the gizmo, or keys: {keys}; space pauses.")
        with gui.add_folder("Path"):
            self.play = gui.add_button("Play path", icon=viser.Icon.PLAYER_PLAY, disabled=True)
            self.simplify = gui.add_button("Simplify", icon=viser.Icon.SCISSORS, disabled=True)
            self.export = gui.add_button("Export .path", icon=viser.Icon.DOWNLOAD, disabled=True)
            self.path_note = gui.add_markdown("")
        self._wire(space, device)

    def _wire(self, space: str, device: str) -> None:
        a = self.actions
        for h in (self.sampler, self.alpha, self.sigma, self.p):
            h.on_update(lambda e: self._mark_pending())
        # The authority is live (`Session.set_authority`): a person tunes how autonomous the
        # computer is while it plans, without losing the trees.
        self.authority.on_update(lambda e: self._set_authority())

        self.pause.on_click(lambda e: self.set_paused(a.toggle_pause()))

        self.reset.on_click(lambda e: a.reset())
        self.save.on_click(lambda e: setattr(self.save_note, "content", a.save_session()))
        self.color.on_update(lambda e: a.set_color_mode(self.color.value.split()[0]))
        self.edges.on_update(lambda e: a.set_edges_visible(bool(self.edges.value)))
        self.ellipse.on_update(lambda e: a.set_ellipse_visible(bool(self.ellipse.value)))

        @self.play.on_click
        def _(e: viser.GuiEvent) -> None:
            self.play.label = "Pause path" if a.play_path() else "Play path"

        self.simplify.on_click(lambda e: setattr(self.path_note, "content", a.simplify_path()))
        self.export.on_click(lambda e: setattr(self.path_note, "content", a.export_path(e.client)))
        gui = self.server.gui
        gui.add_command("Pause / resume the planner", hotkey="space").on_trigger(
            lambda e: self.set_paused(a.toggle_pause())
        )
        if device != "viewer":
            return
        keys: list[tuple[str, str, float]] = [
            ("arrowright", "x", 1),
            ("arrowleft", "x", -1),
            ("arrowup", "y", 1),
            ("arrowdown", "y", -1),
            ("Q", "yaw", 1),
            ("E", "yaw", -1),
        ]
        if space == "se3":
            keys += [
                ("pageup", "z", 1),
                ("pagedown", "z", -1),
                ("R", "pitch", 1),
                ("F", "pitch", -1),
                ("Z", "roll", 1),
                ("C", "roll", -1),
            ]
        for key, axis, sign in keys:
            cmd = gui.add_command(f"Move the object: {'+' if sign > 0 else '−'}{axis}", hotkey=key)  # type: ignore[arg-type]

            def nudge(_event: object, axis: str = axis, sign: float = sign) -> None:
                a.nudge(axis, sign)

            cmd.on_trigger(nudge)

    def _set_authority(self) -> None:
        value = float(self.authority.value)
        note = self.actions.set_authority(value)
        self._planner = self._planner.replace(authority=value)
        self._mark_pending()
        if note:
            self.pending.content = note

    def _mark_pending(self) -> None:
        try:
            shown = self.planner()
        except IrrtError as e:  # a value the core refuses (the config is checked when built)
            self.pending.content = f"**not applied:** {e}"
            return
        changes = _changes(self._planner, self._sigma, shown)
        self.pending.content = (
            f"**pending:** {', '.join(changes)} — press **Reset tree** to apply"
            if changes
            else APPLIES_CONNECT
            if self._planner.connect
            else APPLIES
        )

    def planner(self) -> IRRT:
        """The I-RRT parameters the panel shows (what the next run uses)."""
        return self._planner.replace(
            sampler=str(self.sampler.value),
            alpha=float(self.alpha.value),
            sigma=float(self.sigma.value),
            p=int(self.p.value),
            authority=float(self.authority.value),
        )

    def applied(self, planner: IRRT, sigma: float) -> None:
        """A new run started with ``planner`` (``sigma`` resolved): nothing is pending any more."""
        self._planner, self._sigma = planner, float(sigma)
        self._mark_pending()
        self.set_paused(False)
        self.set_solved(False)

    def set_paused(self, paused: bool) -> None:
        self.pause.label = "Resume" if paused else "Pause"
        self.pause.icon = viser.Icon.PLAYER_PLAY if paused else viser.Icon.PLAYER_PAUSE

    def set_solved(self, solved: bool) -> None:
        self.play.disabled = not solved
        self.export.disabled = not solved
        self.simplify.disabled = not solved
        if not solved:
            self.play.label = "Play path"
            self.path_note.content = ""
