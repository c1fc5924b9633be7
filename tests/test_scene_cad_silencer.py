"""The silencer underbody as a STEP assembly (irrt.cad.fromscene), imported and planned out.

The built-in scene's parts become true solids (round cylinders, not the scene's 48-gons); the
muffler taken out with the built-in goal as a displacement, guided by the built-in user path
(mapped into the imported scene's robot frame), every path checked by FCL.
"""

from __future__ import annotations

import numpy as np
import pytest
from fcl_reference import FclChecker
from scipy.spatial.transform import Rotation

import irrt
from irrt import scenes
from irrt.cad import read_cad
from irrt.cad.fromscene import write_scene_step
from irrt.cad.goal import parse_goal
from irrt.cad.toscene import scene_from_cad
from irrt.scene.model import state_pose


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    builtin = scenes.scene("silencer")
    path = tmp_path_factory.mktemp("silencer") / "silencer.step"
    write_scene_step(builtin, path, robot_name="muffler")
    return builtin, read_cad(path)


def test_every_part_is_a_named_solid_where_the_scene_has_it(imported):
    builtin, asm = imported
    names = [p.product for p in asm.parts]
    assert names[0] == "muffler" and "heat shield" in names and "spare-wheel well#5" in names
    assert len(asm.parts) == 1 + len(builtin.obstacles)
    muffler = asm.find("muffler")
    assert muffler.solids == len(builtin.robot)
    r, t = state_pose(builtin.start, "se3")
    ref = builtin.robot_mesh()[0] @ r.T + t
    # both tessellate the same ellipses and circles: the boxes agree to the linear deflection
    tol = asm.deflection.linear * asm.metres_per_unit
    np.testing.assert_allclose(muffler.vertices.min(axis=0), ref.min(axis=0), atol=tol)
    np.testing.assert_allclose(muffler.vertices.max(axis=0), ref.max(axis=0), atol=tol)
    world = np.concatenate([p.vertices for p in asm.parts[1:]])
    env = builtin.environment_mesh()[0]
    np.testing.assert_allclose(world.min(axis=0), env.min(axis=0), atol=1e-9)
    np.testing.assert_allclose(world.max(axis=0), env.max(axis=0), atol=1e-9)


def test_the_muffler_comes_out_with_a_user_validated_by_fcl(imported):
    builtin, asm = imported
    ts = builtin.start[:3]
    rg = Rotation.from_quat(builtin.goal[3:])
    d = (builtin.goal[:3] - rg.apply(ts)) * 1000  # the goal as a displacement, mm
    goal = ",".join(repr(float(v)) for v in [*d, *builtin.goal[3:]])
    made = scene_from_cad(asm, ["muffler"], parse_goal(goal))
    problem = made.scene.problem()
    c = np.asarray(made.scene.cad.origin)
    user_path = np.array([[*(s[:3] + Rotation.from_quat(s[3:]).apply(c - ts)), *s[3:]]
                          for s in builtin.user_paths["success"]])  # fmt: skip
    np.testing.assert_allclose(user_path[-1], problem.goal, atol=1e-12)
    fcl = FclChecker(problem)
    assert fcl.path_is_valid(problem, user_path)
    for seed in (1, 2):
        user = irrt.SimulatedUser(user_path, speed=problem.path_length(user_path) / 3000,
                                  jitter=0.01 * problem.robot_radius, leash=problem.robot_radius)  # fmt: skip
        r = irrt.plan(problem, irrt.IRRT(), user=user, seed=seed, max_iterations=20_000)
        assert r.solved and fcl.path_is_valid(problem, r.path)
