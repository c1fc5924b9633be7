"""The interactive session in a browser: the paper's Fig. 1 loop, live (``irrt interact``).

Three loops, each in its own thread, none waiting for another:

- the **planner** (native, :class:`irrt.Session`);
- the **interaction loop** — the device's thread, which submits the user's
  pose through the :class:`UserLink` (and records the trace);
- the **viewer loop** (here) — at most ``update_hz`` frames a second, it
  reads the planner's published feedback and the nodes added since the last
  frame, and updates the viser scene. Its work per frame is bounded (new
  nodes only, in chunks; labels refreshed every few seconds), and viser
  sends to each browser at that browser's pace, so a slow or absent browser
  never slows planning. viser keeps the scene's state on the server, so a
  browser that reconnects gets the current state.
"""

from __future__ import annotations

import contextlib
import io
import threading
import time
from dataclasses import replace
from typing import Any

import viser

from irrt._core import Feedback
from irrt.devices import Metric, UserLink, make_device
from irrt.devices.autopilot import AutopilotDevice
from irrt.devices.viewer import ViewerDevice
from irrt.errors import InputError, IrrtError
from irrt.interactive import IRRT, Session
from irrt.listen import check_host, is_loopback
from irrt.session_file import SUFFIX as SESSION_SUFFIX
from irrt.trace import TraceHeader, TraceWriter
from irrt.viewer.config import AppConfig, check_port
from irrt.viewer.contact import ContactLayer
from irrt.viewer.forces import ForcesLayer
from irrt.viewer.outdir import OutputFolder, safe_name, stamp
from irrt.viewer.panel import Panel, describe
from irrt.viewer.playback import PathLayer, path_text
from irrt.viewer.readout import Readout
from irrt.viewer.remote import TokenGate, new_token
from irrt.viewer.scene import SceneLayer
from irrt.viewer.tree import TreeLayer


class InteractiveApp:
    """Starts the viewer, the device and the first planner run; ``close()`` ends all three."""

    def __init__(self, config: AppConfig) -> None:
        self.config = c = config
        self.problem = p = c.problem
        self._resumed: Session | None = None
        if c.resume is not None:  # a bad file: SessionFileError before any server
            self._resumed = Session.load(c.resume, p, time_limit=c.time_limit, max_nodes=c.max_nodes,
                                         live_user=True, threads=c.threads)  # fmt: skip
            self.config = c = replace(c, planner=self._resumed.planner, seed=self._resumed.seed)
        self.metric = Metric(p)
        self.planner = c.planner
        sigma, _, _ = c.planner.resolved(p.native)
        check_host(c.host, c.allow_remote, "--host")
        check_port(c.host, c.port)
        self.out = OutputFolder(c.record_dir) if c.record_dir is not None else None
        self.device = make_device(
            c.device, p, self.metric, c.device_options
        )  # bad device: InputError before any server
        # beyond this machine viser stays on loopback behind the token gate (irrt.viewer.remote)
        remote = c.allow_remote and not is_loopback(c.host)
        self.token = (c.token or new_token()) if remote else None
        try:
            # remote: viser's banner would print its inner loopback address, not the one to open
            with contextlib.redirect_stdout(io.StringIO()) if remote else contextlib.nullcontext():
                self.server = viser.ViserServer(
                    host="127.0.0.1" if remote else c.host,
                    port=0 if remote else c.port,
                    verbose=False,
                )
        except OSError as e:
            self.device.stop()
            raise InputError(
                f"cannot start the viewer on {c.host}:{c.port}: {e}", field="--port"
            ) from None
        self.gate: TokenGate | None = None
        if self.token is not None:
            try:
                self.gate = TokenGate(c.host, c.port, self.server.get_port(), self.token)
            except OSError as e:
                self.server.stop()
                self.device.stop()
                raise InputError(
                    f"cannot listen on {c.host}:{c.port}: {e.strerror or e}", field="--port"
                ) from None
        elif c.port and self.server.get_port() != c.port:  # lost a race for the port
            self.server.stop()
            self.device.stop()
            raise InputError(
                f"cannot listen on {c.host}:{c.port}: the port is in use", field="--port"
            )
        self._lock = threading.RLock()
        self.scene = SceneLayer(self.server, p, self.metric, draggable=c.device == "viewer")
        size, z = self.scene.size, self.scene.overlay_z
        self.tree = TreeLayer(self.server, size=size, overlay_z=z, space=p.space)
        self.forces = ForcesLayer(self.server, self.metric, size=size, overlay_z=z)
        self.contact = ContactLayer(
            self.server, p, self.metric, size=size, force_gain=c.device_options.force_gain
        )
        self.path = PathLayer(self.server, p, self.metric, size=size, overlay_z=z)
        autopilot = self.device.speed if isinstance(self.device, AutopilotDevice) else None
        self.panel = Panel(self.server, self, c.planner, sigma, space=p.space, device=c.device, autopilot_speed=autopilot, extent=p.maximum_extent,
                           out_dir=None if self.out is None else str(self.out))  # fmt: skip
        self.readout = Readout()
        if isinstance(viewer_device := self.device, ViewerDevice):
            self.scene.on_pose(viewer_device.set_pose)
            # the browser is this device: a closed last tab is a lost device, a new tab reconnects it
            self.server.on_client_connect(
                lambda client: viewer_device.browser_joined(client.client_id)
            )
            self.server.on_client_disconnect(
                lambda client: viewer_device.browser_left(client.client_id)
            )
        self.link = UserLink(p, self.metric)
        self.session: Session | None = None
        self.recorder: TraceWriter | None = None
        self.trace_paths: list[str] = []
        self.session_paths: list[str] = []
        self.runs = 0
        self.frames = 0
        #: Wall time spent in frames (the viewer's own share of a core is this over the session's time).
        self.frame_seconds = 0.0
        self._closed = threading.Event()
        self._start_run(c.planner)
        self.device.start(self.link)
        self._thread = threading.Thread(target=self._loop, name="irrt-viewer", daemon=True)
        self._thread.start()

    @property
    def url(self) -> str:
        """The viewer's address; beyond loopback with ``?token=`` (print it once: it is the key)."""
        host = self.config.host if self.gate is not None else self.server.get_host()
        host = f"[{host}]" if ":" in host else host
        if self.gate is not None:
            return f"http://{host}:{self.gate.port}/?token={self.token}"
        return f"http://{host}:{self.server.get_port()}"

    # ------------------------------------------------------------ planner runs
    def _start_run(self, planner: IRRT) -> None:
        c = self.config
        sigma = planner.resolved(self.problem.native)[0]
        resumed, self._resumed = self._resumed, None
        session = (
            resumed
            or Session(
                self.problem,
                planner,
                seed=c.seed,
                time_limit=c.time_limit,
                max_nodes=c.max_nodes,
                threads=c.threads,
            )  # fmt: skip
        ).start()
        if c.planner_rate is not None:
            session.set_max_rate(c.planner_rate)
        self.runs += 1
        recorder = None
        saved = resumed.saved if resumed else None  # a resumed session was loaded from a file
        if self.out is not None and c.record:
            path = self.out.file(self._run_name(), ".trace")
            header = TraceHeader(
                problem=self.problem.name,
                source=self.problem.source,
                space=self.problem.space,
                seed=c.seed,
                planner=planner.to_dict(),
                device=c.device,
                rate_hz=self.device.rate_hz,
                fu_source="device" if self.device.gives_force else "velocity",
                extra={
                    "time_limit": c.time_limit,
                    "max_nodes": c.max_nodes,
                    "run": self.runs,
                    **(
                        {"resumed_from": c.resume, "from_iteration": saved.iterations}
                        if saved
                        else {}
                    ),
                },  # fmt: skip
            )
            recorder = TraceWriter(path, header.as_dict())
            self.trace_paths.append(path)
        self.session, self.recorder, self.planner = session, recorder, planner
        self.link.attach(session, recorder)
        self.panel.applied(planner, sigma)
        self.readout.restart(describe(planner, sigma), adaptive=planner.adaptive)
        self.link.record_adapted = planner.adaptive
        self._sigma = sigma
        self._path_shown = False
        self._last_labels = time.monotonic()
        self._shown_paused, self._shown_text, self._shown_status = False, "", ""
        self._pending: dict[str, Any] | None = None

    def _run_name(self) -> str:
        """The panel's file name, else ``PROBLEM-YYYYmmdd-HHMMSS-runN`` (sanitised by the output folder)."""
        return self.panel.file_name.value.strip() or f"{self.problem.name}-{stamp()}-run{self.runs}"

    def _end_run(self) -> None:
        session, recorder = self.session, self.link.detach()
        if session is None:
            return
        session.stop()
        session.wait(5.0)
        if recorder is not None:
            last = self._safe_feedback(session)
            fb: dict[str, Any] = last.to_dict() if last is not None else {}
            recorder.close(
                {
                    k: fb.get(k)
                    for k in ("iteration", "nodes", "solved", "solved_at_iteration", "solved_at_s")
                }
            )

    def reset(self) -> None:
        """Reset tree: a new planner run with the panel's parameters (and a new trace file).

        Parameters the native planner rejects leave the current run going
        and say why in the panel.
        """
        try:
            planner = self.panel.planner()
            planner.resolved(self.problem.native)
        except IrrtError as e:
            self.panel.pending.content = f"**not applied:** {e}"
            return
        with self._lock:
            self._end_run()
            self.tree.reset()
            self.path.clear()
            self.forces.clear_trace()
            self._start_run(planner)

    @staticmethod
    def _safe_feedback(session: Session) -> Feedback | None:
        try:
            return session.feedback()
        except IrrtError:
            return None

    # ------------------------------------------------------------ the viewer loop
    def _loop(self) -> None:
        period = 1.0 / self.config.update_hz
        while not self._closed.is_set():
            t0 = time.monotonic()
            try:
                with self._lock:
                    self.frame()
                self.frame_seconds += time.monotonic() - t0
            except IrrtError as e:  # the planner failed: show it, keep the viewer up
                self.readout.failure = str(e)
            except Exception as e:  # never let a drawing bug end the session
                self.readout.failure = f"viewer: {type(e).__name__}: {e}"
            self._closed.wait(max(0.0, period - (time.monotonic() - t0)))

    def frame(self) -> None:
        """One bounded update of everything the browser shows."""
        session = self.session
        if session is None:
            return
        fb = session.feedback()
        self.tree.add(self._next_nodes(session))
        self.tree.mark_bridge(fb["bridge"])
        now = time.monotonic()
        if now - self._last_labels >= self.config.label_refresh_s and self.tree.count:
            self._last_labels = now
            self.tree.recolor(session.labels())
        sample = self.link.latest
        q = sample.q if sample is not None else None
        self.contact.update(q)
        penetrating = self.scene.show_user(q, self.contact.in_band()) if q is not None else False
        self.forces.update(q, fb, self._sigma, self.planner.sampler)
        if fb["solved"] and fb["finished"] and not self._path_shown:
            result = session.result()
            if result is not None and result.solved:
                self.path.show(result.path)
                self._path_shown = True
                self.panel.set_solved(True)
        self.path.step()
        self.frames += 1
        if (
            fb["paused"] != self._shown_paused
        ):  # however it was paused (button, key, API), the button says so
            self._shown_paused = fb["paused"]
            self.panel.set_paused(fb["paused"])
        text = self.readout.update(
            fb, link=self.link, tree=self.tree, penetrating=penetrating, frames=self.frames,
            contact=self.contact.readout(),
        )  # fmt: skip
        if text is not None and text != self._shown_text:
            self._shown_text = text
            self.panel.readout.content = text
        status = self.device.status()
        if status != self._shown_status:
            self._shown_status = status
            self.panel.device.content = status

    def _next_nodes(self, session: Session) -> dict[str, Any]:
        """At most ``max_frame_nodes`` nodes after the tree layer's, each copied out of the planner once.

        When the planner outgrows the browser the viewer falls behind and
        catches up later; the batch read once is fed over the next frames.
        """
        count, cap = self.tree.count, self.config.max_frame_nodes
        p = self._pending
        if p is None or p["start"] != count or len(p["parents"]) == 0:
            p = session.nodes(since=count).to_dict()
        take = {k: (v if k == "start" else v[:cap]) for k, v in p.items()}
        rest = {k: (v + len(take["parents"]) if k == "start" else v[cap:]) for k, v in p.items()}
        self._pending = rest if len(rest["parents"]) else None
        return take

    # ------------------------------------------------------------ panel actions
    def toggle_pause(self) -> bool:
        with self._lock:
            session = self.session
            if session is None:
                return False
            if session.feedback()["paused"]:
                session.resume()
                return False
            session.pause()
            return True

    def set_color_mode(self, mode: str) -> None:
        with self._lock:
            self.tree.set_mode(mode)

    def set_edges_visible(self, visible: bool) -> None:
        with self._lock:
            self.tree.set_edges_visible(visible)

    def set_ellipse_visible(self, visible: bool) -> None:
        self.forces.show_ellipse = visible

    def play_path(self) -> bool:
        with self._lock:
            return self.path.toggle()

    def simplify_path(self) -> str:
        with self._lock:
            return self.path.simplify(self.config.seed)

    def export_path(self, client: Any) -> str:
        with self._lock:
            if self.path.path is None:
                return "no path yet"
            auto = (
                f"{self.problem.name}-run{self.runs}{'-simplified' if self.path.simplified else ''}"
            )
            name = safe_name(self.panel.file_name.value.strip() or auto) + ".path"
            text, n = path_text(self.path.path), len(self.path.path)
        saved = ""
        if self.out is not None:  # a copy in the output folder, under the same (sanitised) name
            try:
                path = self.out.file(name[: -len(".path")], ".path")
                with open(path, "w", encoding="utf-8") as fh:
                    fh.write(text)
                saved = f", saved `{path}`"
            except (OSError, IrrtError) as e:
                saved = f", **not saved:** {e}"
        if client is not None:
            client.send_file_download(name, text.encode("utf-8"))
        return f"exported {name} ({n} states){saved}"

    def save_session(self) -> str:
        """Save session: the run as it is now (tree, user, parameters; docs/session-format.md) into the trace
        folder, without stopping it; ``irrt interact PROBLEM --resume FILE`` continues it."""
        with self._lock:
            session = self.session
            if session is None:
                return "no session"
            if self.out is None:
                return "**not saved:** no output folder (irrt interact --out DIR)"
        try:  # not under the lock: the viewer goes on drawing meanwhile
            path = self.out.file(self._run_name(), SESSION_SUFFIX)
            info = session.save(path)
        except (OSError, IrrtError) as e:
            return f"**not saved:** {e}"
        self.session_paths.append(path)
        return f"saved `{path}` ({info['nodes']} nodes, iteration {info['iterations']})"

    def set_autopilot_speed(self, speed: float) -> None:
        if isinstance(self.device, AutopilotDevice):
            self.device.speed = speed

    def restart_autopilot(self) -> None:
        if isinstance(self.device, AutopilotDevice):
            self.device.restart()

    def set_authority(self, authority: float) -> str:
        """The running session's authority, at once (its trees kept); the next runs' too."""
        with self._lock:
            self.planner = self.planner.replace(authority=authority)
            session = self.session
            if session is None:
                return ""
            try:
                session.set_authority(authority)
            except IrrtError as e:
                return f"**not applied:** {e}"
            self.readout.active = describe(self.planner, self._sigma)
            return ""

    def nudge(self, axis: str, sign: float) -> None:
        if isinstance(self.device, ViewerDevice):
            q = self.device.nudge(axis, sign)
            self.scene.place(q)

    # ------------------------------------------------------------ lifetime
    def wait(self, timeout: float | None = None) -> bool:
        """Blocks until closed (or ``timeout``); True when closed."""
        return self._closed.wait(timeout)

    def close(self) -> None:
        """Stops the viewer loop, the device, the planner and the server; closes the trace."""
        if self._closed.is_set():
            return
        self._closed.set()
        self._thread.join(timeout=5.0)
        self.device.stop()
        with self._lock:
            self._end_run()
        self.server.stop()
        if self.gate is not None:
            self.gate.stop()

    def __enter__(self) -> InteractiveApp:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
