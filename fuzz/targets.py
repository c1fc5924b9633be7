"""The fuzz targets: one per parser, bytes in, a result or an irrt error out.

Shared by the coverage-guided runs (``fuzz/run.py``, atheris) and the
property tests (``tests/test_fuzz_*.py``, hypothesis). A target writes its
input to a file in a :class:`Workspace` — a scratch folder holding what a
valid input refers to (the meshes a ``.cfg`` names, a ``.path`` file a
scene names) — and reads it the way the CLI does. The property every
target checks: the input yields a result or an :class:`irrt.errors.IrrtError`
whose message is one line. Any other exception escapes (a finding), as
would a crash or a hang of the process.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable

import numpy as np

from irrt.errors import IrrtError

#: Mesh formats load_mesh reads.
MESH_EXTS = ("stl", "obj", "ply", "glb", "dae")


class Finding(AssertionError):
    """A target broke the property in a way that is not an exception of its own (e.g. a two-line error)."""


class Workspace:
    """A scratch folder with the files valid inputs refer to: ``robot.stl``, ``world.stl``, ``user.path``.

    The meshes are the built-in ``slot`` scene's (SE(2)); small native
    problems for both spaces are built once, to validate parsed paths.
    """

    def __init__(self, root: str | None = None) -> None:
        from irrt.resolve import load_scene
        from irrt.scene import export_ompl

        self.owned = root is None
        self.root = root or tempfile.mkdtemp(prefix="irrt-fuzz-")
        os.makedirs(self.root, exist_ok=True)
        scene = load_scene("slot")
        exported = export_ompl(scene, os.path.join(self.root, "export"))
        shutil.copy(exported.robot_mesh, os.path.join(self.root, "robot.stl"))
        shutil.copy(exported.world_mesh, os.path.join(self.root, "world.stl"))
        with open(os.path.join(self.root, "user.path"), "w", encoding="utf-8") as fh:
            fh.write(
                f"{' '.join(map(repr, scene.start.tolist()))}\n{' '.join(map(repr, scene.goal.tolist()))}\n"
            )
        self.se2 = scene.problem()
        self.se3 = _small_se3_problem()
        self._udp = None

    def write(self, name: str, data: bytes) -> str:
        path = os.path.join(self.root, name)
        with open(path, "wb") as fh:
            fh.write(data)
        return path

    def udp(self):
        """(device, link) of a UDP device fed by a paused SE(3) session (built on first use)."""
        if self._udp is None:
            import irrt
            from irrt.devices import UserLink
            from irrt.devices.udp import UdpDevice

            link = UserLink(self.se3)
            session = irrt.Session(
                self.se3, irrt.IRRT(sampler="mag", sigma=0.5), seed=1, max_iterations=10**12
            ).start()
            session.pause()
            link.attach(session)
            device = UdpDevice(7, 6, port=0)
            self._udp = (device, link, session)
        return self._udp[:2]

    def close(self) -> None:
        if self._udp is not None:
            device, _, session = self._udp
            device.stop()
            session.stop()
            session.wait(5.0)
            self._udp = None
        if self.owned:
            shutil.rmtree(self.root, ignore_errors=True)


def _small_se3_problem():
    """A unit cube robot beside a slab, in a 10 m box: cheap to build, start and goal free."""
    from irrt.geometry import box
    from irrt.problem import Problem

    return Problem.from_arrays(space="se3", bounds_low=[-5, -5, -5], bounds_high=[5, 5, 5],
                               robot=box((-0.5, -0.5, -0.5), (0.5, 0.5, 0.5)), environment=box((-5, -5, -1), (5, 5, -0.8)),
                               start=[-3, 0, 2, 0, 0, 0, 1], goal=[3, 0, 2, 0, 0, 0, 1], name="fuzz-se3")  # fmt: skip


# ------------------------------------------------------------------ the targets
def cfg(ws: Workspace, data: bytes) -> object:
    """An OMPL.app ``.cfg`` problem, built and its start-goal motion validated (``irrt validate``'s path)."""
    from irrt.problem import Problem

    problem = check_problem(Problem.from_cfg(ws.write("fuzz.cfg", data)))
    return problem.validate_path(np.stack([problem.start, problem.goal]))


def scene(ws: Workspace, data: bytes) -> object:
    """A ``.toml`` scene file, read and turned into its problem."""
    from irrt.scene.tomlfile import read_scene

    return check_problem(read_scene(ws.write("fuzz.toml", data)).problem())


def pathfile(ws: Workspace, data: bytes) -> object:
    """A ``.path`` file read for SE(2) and for SE(3), each then validated as ``irrt validate`` does."""
    from irrt.io.pathfile import read_path

    path = ws.write("fuzz.path", data)
    out = []
    for space, problem in (("se2", ws.se2), ("se3", ws.se3)):
        try:
            states = read_path(path, space)
        except IrrtError as e:
            out.append(check_error(e))
            continue
        out.append(problem.validate_path(states) if len(states) else None)
    return out


def mesh(ext: str) -> Callable[[Workspace, bytes], object]:
    """A mesh file of format ``ext``, loaded and used as the robot of a problem (as a scene's mesh part is)."""

    def target(ws: Workspace, data: bytes) -> object:
        from irrt.geometry import box
        from irrt.io.mesh import load_mesh
        from irrt.problem import Problem

        m = load_mesh(ws.write(f"fuzz.{ext}", data))
        problem = Problem.from_arrays(space="se3", bounds_low=[-1e3] * 3, bounds_high=[1e3] * 3, robot=(m.vertices, m.triangles),
                                   environment=box((-1, -1, -1), (1, 1, 1)), start=[0, 0, 0, 0, 0, 0, 1], goal=[0, 0, 0, 0, 0, 0, 1])  # fmt: skip
        return problem.is_valid(np.array([[0, 0, 0, 0, 0, 0, 1], [0, 0, 500, 0, 0.6, 0, 0.8]]))

    target.__name__ = f"mesh_{ext}"
    return target


def udp(ws: Workspace, data: bytes) -> object:
    """One datagram handled by the UDP device: answered, or dropped and counted — never raised."""
    device, link = ws.udp()
    dropped = sum(device.dropped.values())
    reply = device.handle(data, ("127.0.0.1", 9), link)
    if (reply is None) == (sum(device.dropped.values()) == dropped):
        raise Finding(f"packet neither answered nor counted as dropped: {data[:40]!r}")
    return reply


def step(ws: Workspace, data: bytes) -> object:
    """A STEP assembly read (OCCT in a child), its product tree walked and listed, and its first
    part made the robot of a scene whose problem is built (``irrt scene from-cad``'s path)."""
    from irrt.cad import read_cad
    from irrt.cad.goal import parse_goal
    from irrt.cad.toscene import scene_from_cad

    asm = read_cad(ws.write("fuzz.step", data))
    asm.describe_tree()
    made = scene_from_cad(asm, [asm.parts[0].path], parse_goal("out:+z"))
    return check_problem(made.scene.problem())


TARGETS: dict[str, Callable[[Workspace, bytes], object]] = {
    "cfg": cfg,
    "scene": scene,
    "pathfile": pathfile,
    **{f"mesh_{ext}": mesh(ext) for ext in MESH_EXTS},
    "udp": udp,
    "step": step,
}


def check_problem(problem):
    """A problem the parser accepted must be checkable: a finite extent and a positive validation step.

    (An infinite extent or a zero step made motion validation look at the
    motion's end points only, so a path through walls passed.)
    """
    step = problem.native.longest_valid_segment
    if not (np.isfinite(problem.maximum_extent) and np.isfinite(step) and step > 0):
        raise Finding(
            f"accepted a problem with extent {problem.maximum_extent} and validation step {step}"
        )
    return problem


def check_error(e: IrrtError) -> IrrtError:
    """An irrt error is an accepted outcome when its message is one line (the CLI prints it as is)."""
    if "\n" in str(e):
        raise Finding(f"{type(e).__name__} message spans lines: {str(e)!r}")
    return e


def run(name: str, ws: Workspace, data: bytes) -> object:
    """Runs target ``name`` on ``data``: its result, or the irrt error it raised; anything else propagates."""
    try:
        return TARGETS[name](ws, data)
    except IrrtError as e:
        return check_error(e)
