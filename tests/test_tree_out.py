"""The final I-RRT tree: ``irrt.plan(..., tree=True)`` and ``irrt plan --tree-out FILE.npz``."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import irrt
from irrt.cli import main
from irrt.tree import ARRAYS, CLASS_NAMES

USER = "-6 -5 1.5707963\n-3 0 0\n3 0 0\n6 5 1.5707963\n"  # through the slot (as in test_cli.py)
IRRT_ARGS = ["--planner", "irrt", "--sampler", "mag", "--sigma", "0.5", "--user-speed", "0.005", "--seed", "1",
             "--max-iterations", "200000"]  # fmt: skip


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "irrt", *args], capture_output=True, text=True, timeout=300
    )


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """``irrt plan slot --planner irrt ... --tree-out``: the file and the user path it followed."""
    d = tmp_path_factory.mktemp("tree")
    (d / "user.path").write_text(USER)
    out = d / "slot-tree.npz"
    p = run("plan", "slot", *IRRT_ARGS, "--user-path", str(d / "user.path"), "--tree-out", str(out))
    assert p.returncode == 0, p.stderr
    return out, d / "user.path"


def test_the_file_round_trips_and_is_the_planners_tree(written, slot):
    out, user_path = written
    with np.load(out, allow_pickle=False) as z:
        assert set(z.files) == {*ARRAYS, "space", "problem"}
        assert str(z["space"]) == "se2" and str(z["problem"]) == "slot"
        arrays = {k: z[k] for k in ARRAYS}
    tree, space, problem = irrt.Tree.load_npz(out)
    assert (space, problem) == ("se2", "slot")
    for k in ARRAYS:
        np.testing.assert_array_equal(getattr(tree, k), arrays[k])
    # The same run in Python (iteration clock: same seed, same tree) gives the same arrays.
    from irrt.io.pathfile import read_path

    user = irrt.SimulatedUser(read_path(str(user_path), "se2"), speed=0.005)
    r = irrt.plan(
        slot,
        irrt.IRRT(sampler="mag", sigma=0.5),
        user=user,
        seed=1,
        max_iterations=200_000,
        tree=True,
    )
    assert r.solved and r.tree is not None and len(r.tree) == r.nodes
    for k in ARRAYS:
        np.testing.assert_array_equal(getattr(r.tree, k), arrays[k])
    assert (
        tree.states.dtype == np.float64
        and tree.parents.dtype == np.int64
        and tree.classes.dtype == np.uint8
    )
    assert tree.states.shape == (len(tree), slot.state_len)


def test_parents_form_a_tree_rooted_at_the_start(written, slot):
    tree, _, _ = irrt.Tree.load_npz(written[0])
    assert tree.parents[0] == -1 and np.array_equal(tree.states[0], slot.start)
    children = np.arange(1, len(tree))
    # every parent was added before its child, so following parents always ends at the root
    assert np.all((tree.parents[1:] >= 0) & (tree.parents[1:] < children))
    assert tree.classes[0] == CLASS_NAMES.index("reached")
    assert set(np.unique(tree.classes)) <= {
        CLASS_NAMES.index("obstacle"),
        CLASS_NAMES.index("reached"),
    }
    assert np.all((tree.collision_labels >= 0) & (tree.collision_labels <= 1))
    # the run was solved: the goal is a node, and its branch is the path
    goal = np.flatnonzero(np.all(tree.states == slot.goal, axis=1))
    assert len(goal) == 1


def test_every_edge_is_a_valid_motion(written, slot):
    tree, _, _ = irrt.Tree.load_npz(written[0])
    for child in range(1, len(tree)):
        edge = np.stack([tree.states[tree.parents[child]], tree.states[child]])
        assert slot.validate_path(edge).valid, child


def _no_planning(monkeypatch):
    """Makes loading the problem or planning fail the test: the checks must come first."""
    import irrt.planning
    import irrt.resolve

    def fail(*_a, **_k):
        raise AssertionError("planning started")

    monkeypatch.setattr(irrt.planning, "plan", fail)
    monkeypatch.setattr(irrt.resolve, "load", fail)


@pytest.mark.parametrize("where", ["missing/tree.npz", "a-file/tree.npz", "."])
def test_an_unwritable_place_is_exit_2_before_planning(tmp_path, monkeypatch, capsys, where):
    (tmp_path / "a-file").write_text("not a folder")
    _no_planning(monkeypatch)
    target = str(tmp_path / where)
    assert (
        main(["plan", "slot", "--planner", "irrt", "--max-iterations", "10", "--tree-out", target])
        == 2
    )
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--tree-out" in err


@pytest.mark.parametrize("planner", [None, "rrt", "rrtconnect"])
def test_tree_out_needs_the_irrt_planner(tmp_path, monkeypatch, capsys, planner):
    _no_planning(monkeypatch)
    out = tmp_path / "tree.npz"
    args = ["plan", "slot", *(["--planner", planner] if planner else []), "--tree-out", str(out)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--tree-out" in err and "irrt planner" in err
    assert not out.exists()


def test_a_failed_write_keeps_the_old_file(tmp_path, monkeypatch, capsys):
    out = tmp_path / "tree.npz"
    out.write_bytes(b"already written")

    def broken_savez(f, **_arrays):
        f.write(b"half a file")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savez", broken_savez)
    assert (
        main(
            ["plan", "slot", "--planner", "irrt", "--max-iterations", "50", "--tree-out", str(out)]
        )
        == 2
    )
    assert "--tree-out" in capsys.readouterr().err
    assert out.read_bytes() == b"already written"
    assert [p.name for p in tmp_path.iterdir()] == ["tree.npz"]  # no temporary file left


def test_a_saved_session_run_writes_its_tree_too(tmp_path, slot):
    out, saved = tmp_path / "tree.npz", tmp_path / "run.irrts"
    p = run("plan", "slot", "--planner", "irrt", "--seed", "3", "--max-iterations", "500", "--save-session", str(saved),
            "--tree-out", str(out))  # fmt: skip
    assert p.returncode == 0, p.stderr
    tree, _, _ = irrt.Tree.load_npz(out)
    r = irrt.plan(slot, irrt.IRRT(), seed=3, max_iterations=500, tree=True)
    assert r.tree is not None
    for k in ARRAYS:
        np.testing.assert_array_equal(getattr(tree, k), getattr(r.tree, k))


def test_the_python_api_refuses_a_tree_for_other_planners(slot):
    with pytest.raises(irrt.InputError, match="irrt planner"):
        irrt.plan(slot, "rrt", max_iterations=10, tree=True)
    assert irrt.plan(slot, irrt.IRRT(), max_iterations=10).tree is None


@pytest.mark.parametrize("content", [b"", b"not a zip file", None])
def test_reading_a_bad_tree_file_is_an_input_error(tmp_path, content):
    bad = tmp_path / "bad.npz"
    if content is None:
        np.savez(bad, states=np.zeros((1, 3)))  # an npz, but not a tree
    else:
        bad.write_bytes(content)
    with pytest.raises(irrt.InputError, match="bad.npz"):
        irrt.Tree.load_npz(bad)
