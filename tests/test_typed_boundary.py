"""The typed Rust–Python boundary: configs carry the core's defaults, results are typed classes,
exceptions are the native ones, and a wrong-typed argument is an InputError naming it."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import irrt
from irrt import _core, errors


@pytest.fixture(scope="module")
def slot():
    return irrt.load("slot")


def test_the_irrt_config_is_the_native_one_with_the_core_defaults():
    c = irrt.IRRT()
    assert isinstance(c, _core.IrrtConfig)
    # The paper's (and irrt_core::interactive::IrrtConfig::default()'s) values, read from the core.
    assert (c.sampler, c.alpha, c.p, c.k, c.collision_cost, c.goal_bias) == (
        "irrt",
        0.5,
        10,
        1,
        1.0,
        0.05,
    )
    assert (c.sigma, c.range, c.fa_saturation, c.fu_unit) == (None, None, None, None)
    changed = c.replace(alpha=0.25, sigma=0.5)
    assert changed.alpha == 0.25 and changed.sigma == 0.5 and c.alpha == 0.5
    assert irrt.IRRT(**changed.to_dict()) == changed != c
    assert pickle.loads(pickle.dumps(changed)) == changed
    assert hash(changed) == hash(irrt.IRRT(**changed.to_dict()))


def test_a_bad_config_is_refused_when_built():
    with pytest.raises(irrt.InputError) as e:
        irrt.IRRT(alpha=2.0)
    assert e.value.field == "alpha"
    with pytest.raises(irrt.InputError) as e:
        irrt.IRRT().replace(colour="red")
    assert e.value.field == "colour"


def test_the_rrt_configs_carry_the_core_defaults_and_plan_takes_them(slot):
    assert (_core.RrtConfig().goal_bias, _core.RrtConfig().range) == (0.05, None)
    assert _core.RrtConnectConfig().range is None
    a = _core.plan(slot.native, _core.RrtConfig(range=2.0), seed=3, max_iterations=2000)
    b = _core.plan(slot.native, "rrt", seed=3, max_iterations=2000, range=2.0)
    assert a.planner == b.planner == "rrt" and a.iterations == b.iterations
    np.testing.assert_array_equal(a.path, b.path)


def test_results_and_feedback_are_typed_and_keep_their_keys(slot):
    r = irrt.plan(slot, irrt.IRRT(sampler="mag", sigma=0.5), seed=2, max_iterations=300, tree=True)
    assert isinstance(r, _core.Result) and isinstance(r.tree, _core.NodeBatch)
    assert (r.space, r.seed, r.planner) == ("se2", 2, "irrt")
    assert set(r.extensions) == {"collision", "obstacle", "reached"}
    assert len(r.tree) == r.nodes and r.tree["states"].shape == (r.nodes, 3)
    assert "tree" not in r.to_json() and r.to_json()["path"] == r.path.tolist()
    other = r.replace(path=np.zeros((1, 3)), path_length=None)
    assert (
        other.path.shape == (1, 3) and other.iterations == r.iterations and r.path is not other.path
    )
    with irrt.Session(slot, irrt.IRRT(sampler="mag", sigma=0.5), seed=1, max_iterations=200) as s:
        assert s.wait(60)
        fb = s.feedback()
        assert isinstance(fb, _core.Feedback) and isinstance(fb.adapted, _core.Adapted)
        assert fb["nodes"] == fb.nodes and "adapted" in fb and fb.get("nope", 7) == 7
        assert fb.adapted.to_dict()["alpha"] == fb.adapted.alpha == 0.5
        assert s.result().space == "se2"
    check = slot.validate_path(r.path)
    assert isinstance(check, _core.PathCheck) and check == irrt.PathCheck(valid=True)


def test_the_exceptions_are_native_with_their_hierarchy():
    assert errors.InputError is _core.InputError and irrt.IrrtError is _core.IrrtError
    assert issubclass(errors.InputError, errors.IrrtError) and issubclass(
        errors.InputError, ValueError
    )
    assert issubclass(errors.SessionFileError, errors.InputError)
    assert issubclass(errors.MeshError, errors.InputError)
    assert issubclass(errors.InvalidStateError, errors.InputError)
    assert issubclass(errors.PlannerError, errors.IrrtError) and issubclass(
        errors.PlannerError, RuntimeError
    )
    e = errors.SessionFileError("no\nsession", file="a.irrts", kind="format")
    assert (e.file, e.field, e.message, e.kind, str(e)) == (
        "a.irrts",
        None,
        "no\nsession",
        "format",
        "a.irrts: no\\nsession",
    )
    assert errors.SessionFileError("x").kind == "corrupt"
    assert errors.InputError.__module__ == "irrt.errors"
    back = pickle.loads(pickle.dumps(errors.InputError("bad", file="f", field="k")))
    assert (type(back), back.file, back.field, str(back)) == (
        errors.InputError,
        "f",
        "k",
        "f: k: bad",
    )


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda p: irrt.IRRT(alpha="half"), "alpha"),
        (lambda p: irrt.IRRT(p=2.5), "p"),
        (lambda p: irrt.IRRT(sampler=3), "sampler"),
        (lambda p: irrt.IRRT(adaptive="yes"), "adaptive"),
        (lambda p: _core.RrtConfig(goal_bias=[0.1]), "goal_bias"),
        (lambda p: _core.plan(p.native, "rrt", seed="one", max_iterations=10), "seed"),
        (lambda p: _core.plan(p.native, "rrt", max_iterations="ten"), "max_iterations"),
        (lambda p: _core.plan_irrt(p.native, irrt.IRRT(), time_limit="1s"), "time_limit"),
        (lambda p: _core.plan(p.native, 5, max_iterations=10), "planner"),
    ],
)
def test_a_wrong_typed_argument_is_an_input_error_naming_it(slot, call, field):
    with pytest.raises(irrt.InputError) as e:
        call(slot)
    assert e.value.field == field and "expected" in e.value.message


def test_the_core_constants_are_exported_and_used():
    from irrt import interactive, limits
    from irrt.devices import metric

    assert interactive.SAMPLERS is _core.SAMPLERS and "path-live" in _core.SAMPLERS
    assert interactive.CLOCKS is _core.CLOCKS == ("iterations", "seconds")
    assert interactive.MAX_K == _core.MAX_K == 64
    assert limits.MIN_RESOLUTION is _core.MIN_RESOLUTION == 1e-6
    assert (limits.MAX_COORDINATE, limits.MIN_COORDINATE) == (
        _core.MAX_COORDINATE,
        _core.MIN_COORDINATE,
    )
    assert metric.FU_HORIZON_SECONDS == _core.FU_HORIZON_SECONDS == 0.5


@pytest.mark.parametrize("name", ["slot", "silencer"])
def test_the_device_metric_is_the_native_one_bit_for_bit(name):
    from irrt.devices.metric import Metric

    problem = irrt.load(name)
    m = Metric(problem)
    states = problem.native.sample_uniform(20, 7)
    assert m.rotation_scale == problem.native.metric_scale[-1] == problem.robot_radius
    for a, b in zip(states[:-1], states[1:]):
        v = m.log(a, b)
        np.testing.assert_array_equal(v, problem.native.metric_log(a, b))
        back = m.retract(a, v)
        np.testing.assert_array_equal(back, problem.native.metric_retract(a, v))
        assert problem.native.distance(back, b) < 1e-9


def _imports(module: str) -> set[str]:
    """Every irrt module ``module`` imports, function-local imports included (an ast scan)."""
    import ast
    import importlib.util

    spec = importlib.util.find_spec(module)
    assert spec is not None and spec.origin is not None
    tree = ast.parse(open(spec.origin, encoding="utf-8").read())
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
    return {m for m in out if m.startswith("irrt.")}


def test_sessions_planning_and_users_import_one_way():
    # users <- session_file <- interactive, and planning beside them: no cycle, even through local imports.
    assert not _imports("irrt.users") & {"irrt.interactive", "irrt.session_file", "irrt.planning"}
    assert not _imports("irrt.session_file") & {"irrt.interactive", "irrt.planning"}
    assert not _imports("irrt.planning") & {"irrt.interactive", "irrt.session_file"}
    assert "irrt.session_file" in _imports("irrt.interactive")


def test_quaternions_are_scalar_last_through_scipy():
    from scipy.spatial.transform import Rotation

    from irrt.devices.metric import Metric
    from irrt.geometry import matrix_from_quaternion, quaternion_from_matrix

    q = np.array([0.1, -0.2, 0.3, -0.9]) / np.linalg.norm([0.1, -0.2, 0.3, -0.9])
    np.testing.assert_allclose(
        matrix_from_quaternion(q), Rotation.from_quat(q).as_matrix(), atol=1e-15
    )
    back = quaternion_from_matrix(matrix_from_quaternion(q))
    assert back[3] >= 0 and np.allclose(
        back, -q
    )  # the same rotation, scalar part made non-negative
    se3 = Metric(irrt.load("silencer"))
    state = np.concatenate([[1.0, 2.0, 3.0], q])
    position, wxyz = se3.pose(state)  # viser's scalar-first order at the viewer's edge only
    np.testing.assert_allclose(wxyz, np.roll(Rotation.from_quat(q).as_quat(), 1), atol=1e-15)
    np.testing.assert_allclose(se3.state(position, wxyz), state, atol=1e-15)
    se2 = Metric(irrt.load("slot"))
    np.testing.assert_allclose(
        se2.state(*se2.pose(np.array([1.0, 2.0, 2.5]))), [1.0, 2.0, 2.5], atol=1e-12
    )
