"""`irrt plan --min-clearance D` and `irrt validate --clearance D` (issue 14)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from fcl_reference import FclChecker


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "irrt", *args], capture_output=True, text=True, timeout=300
    )


def test_plan_keeps_the_clearance_and_validate_reports_it(tmp_path, keyhole):
    out = tmp_path / "k.path"
    p = run("plan", "keyhole", "--min-clearance", "0.05", "--max-iterations", "20000",
            "--seed", "3", "--json", "--path-out", str(out))  # fmt: skip
    assert p.returncode == 0, p.stderr
    result = json.loads(p.stdout)
    assert result["solved"]
    c = result["clearance"]
    assert c["minimum"] >= 0.05 and c["first_state_closer"] is None
    assert c["first_motion_closer"] is None
    path = np.loadtxt(out, ndmin=2)
    assert len(c["states"]) == len(path) and len(c["motions"]) == len(path) - 1
    # The profile's states are FCL's distances, and the path is valid by FCL.
    ref = FclChecker(keyhole)
    np.testing.assert_allclose(c["states"], [ref.distance(s) for s in path], rtol=1e-9)
    assert ref.path_is_valid(keyhole, path)
    ok = run("validate", "keyhole", str(out), "--clearance", "0.05")
    assert ok.returncode == 0 and "minimum clearance" in ok.stdout, ok.stdout + ok.stderr
    # A margin the path does not keep: exit 1 naming the first state or motion.
    big = 1.01 * max(c["states"])
    bad = run("validate", "keyhole", str(out), "--clearance", f"{big}", "--json")
    assert bad.returncode == 1
    report = json.loads(bad.stdout)["clearance"]
    assert report["first_state_closer"] == int(np.argmin(np.array(c["states"]) >= big))


@pytest.mark.parametrize(
    "args, option",
    [
        (["validate", "keyhole", "nothing.path", "--clearance", "-1"], "--clearance"),
        (["validate", "keyhole", "nothing.path", "--clearance", "nan"], "--clearance"),
        (["plan", "keyhole", "--min-clearance", "-0.5"], "--min-clearance"),
        (["plan", "keyhole", "--min-clearance", "50"], "--min-clearance"),
    ],
)
def test_bad_clearance_is_one_line_and_exit_2(args, option):
    p = run(*args)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and option in lines[0], p.stderr
