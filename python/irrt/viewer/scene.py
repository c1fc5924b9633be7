"""The scene layer: obstacles, the user's object and its gizmo, start and goal.

The user's object is drawn at the device's latest pose and turns red while
it penetrates an obstacle — penetration is allowed, as in the paper, and
shown instead of blocked. The gizmo is the ``viewer`` device's input (for
SE(2) scenes only x, y and yaw: ``active_axes=(x, y)`` leaves exactly the
two translations and the rotation about z); with another device it follows
the device's pose and cannot be dragged.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal, TypedDict

import numpy as np
import viser

from irrt.devices.metric import Metric
from irrt.errors import InputError
from irrt.problem import Problem

OBSTACLE = (170, 176, 186)
FREE = (255, 153, 0)
PENETRATING = (230, 30, 30)
IN_BAND = (240, 210, 0)
GOAL = (40, 190, 90)
START = (70, 130, 230)


#: Mesh look: a toon material without shadows renders an order of magnitude
#: faster than the standard (PBR) one in software WebGL, at no loss of meaning.
class MeshLook(TypedDict):
    """The keywords of ``add_mesh_simple`` that :data:`MESH` sets."""

    material: Literal["standard", "toon3", "toon5"]
    cast_shadow: bool
    receive_shadow: bool
    side: Literal["front", "back", "double"]


MESH: MeshLook = {
    "material": "toon3",
    "cast_shadow": False,
    "receive_shadow": False,
    "side": "front",
}

Mesh = tuple[np.ndarray, np.ndarray]  # vertices (n, 3), triangles (m, 3)


def problem_meshes(problem: Problem) -> tuple[Mesh, Mesh]:
    """The robot's and the environment's meshes (a problem loaded from a file has both)."""
    if problem.robot_mesh is None or problem.env_mesh is None:
        raise InputError("the problem has no meshes to show", field=problem.name)
    return problem.robot_mesh, problem.env_mesh


def scene_extent(problem: Problem) -> tuple[np.ndarray, float]:
    """Centre and size (largest side) of the bounds, the viewer's length scale."""
    low, high = (np.array(b, dtype=np.float64) for b in problem.bounds)
    if len(low) == 2:
        low, high = np.append(low, 0.0), np.append(high, 0.0)
    return 0.5 * (low + high), float(np.max(high - low))


class SceneLayer:
    """Meshes and the user's object; call :meth:`show_user` from the update thread."""

    def __init__(
        self, server: viser.ViserServer, problem: Problem, metric: Metric, *, draggable: bool
    ) -> None:
        self.server = server
        self.problem = problem
        self.metric = metric
        self.centre, self.size = scene_extent(problem)
        (rv, rt), (ev, et) = problem_meshes(problem)
        #: The height at which SE(2) overlays (tree, forces) are drawn: just above the obstacles.
        self.overlay_z = (
            float(ev[:, 2].max()) + 0.02 * self.size if problem.space == "se2" and len(ev) else 0.0
        )
        scene = server.scene
        scene.set_up_direction("+z")
        scene.add_mesh_simple("/obstacles", ev, et, color=OBSTACLE, **MESH)
        self._ghost("/goal", problem.goal, GOAL)
        self._ghost("/start", problem.start, START)
        self.gizmo = scene.add_transform_controls(
            "/user",
            scale=0.12 * self.size,
            active_axes=(True, True, problem.space != "se2"),
            disable_sliders=problem.space != "se2",
            depth_test=False,
            opacity=1.0 if draggable else 0.35,
        )
        self.user_mesh = scene.add_mesh_simple("/user/object", rv, rt, color=FREE, **MESH)
        self.penetrating = False
        self._color = FREE
        self.dragging = False
        self._on_pose: Callable[[np.ndarray], None] | None = None
        self._draggable = draggable
        self._placed: tuple | None = None
        self.place(problem.start)
        self.gizmo.on_update(self._gizmo_event)
        self._set_camera()

    def _ghost(self, name: str, q: np.ndarray, color: tuple[int, int, int]) -> None:
        (rv, rt), _ = problem_meshes(self.problem)
        pos, wxyz = self.metric.pose(q)
        self.server.scene.add_mesh_simple(
            name, rv, rt, color=color, opacity=0.45, position=pos, wxyz=wxyz, **MESH
        )
        self.server.scene.add_label(
            f"{name}/label", name[1:], position=(0.0, 0.0, 0.06 * self.size)
        )

    def _set_camera(self) -> None:
        c, s = self.centre, self.size
        cam = self.server.initial_camera
        if self.problem.space == "se2":  # from above, slightly tilted so the extrusions read as 3D
            cam.position = np.array((c[0], c[1] - 0.35 * s, c[2] + 1.05 * s))
        else:
            cam.position = np.array((c[0] + 1.1 * s, c[1] - 1.3 * s, c[2] + 0.9 * s))
        cam.look_at = c.copy()
        cam.up = np.array((0.0, 0.0, 1.0))

    # ------------------------------------------------------------- input
    def on_pose(self, callback: Callable[[np.ndarray], None]) -> None:
        """``callback(q)`` on every gizmo move (the viewer device's input)."""
        self._on_pose = callback

    def _gizmo_event(self, event: viser.TransformControlsEvent) -> None:
        phase = getattr(event, "phase", "update")
        self.dragging = phase != "end"
        if not self._draggable or self._on_pose is None:
            return
        q = self.metric.state(self.gizmo.position, self.gizmo.wxyz)
        if self.problem.space == "se2" and abs(float(self.gizmo.position[2])) > 1e-9:
            self.gizmo.position = np.array(
                (float(q[0]), float(q[1]), 0.0)
            )  # keep the plane (an SE(2) object has no z)
        self._on_pose(q)

    # ------------------------------------------------------------ output
    def place(self, q: np.ndarray) -> None:
        """Moves the gizmo (and the object in it) to ``q`` unless the user is dragging it."""
        if self.dragging and self._draggable:
            return
        pos, wxyz = self.metric.pose(q)
        key = (pos.tobytes(), wxyz.tobytes())
        if key == self._placed:
            return
        self._placed = key
        with self.server.atomic():
            self.gizmo.position = pos
            self.gizmo.wxyz = wxyz

    def show_user(self, q: np.ndarray, in_band: bool = False) -> bool:
        """Places the object and colours it: penetrating, within the contact band, or free;
        returns whether it penetrates."""
        self.place(q)
        inside = not bool(self.problem.native.is_collision_free(q.reshape(1, -1), threads=1)[0])
        color = PENETRATING if inside else IN_BAND if in_band else FREE
        if color != self._color:
            self._color = color
            self.user_mesh.color = color
        self.penetrating = inside
        return inside
