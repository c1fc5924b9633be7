"""Files written by irrt before the seams change (commit 0c7a757) still load, and give what they gave.

The fixtures in tests/fixtures/pre-seams/ were written by that code with the commands recorded in
expected.json, and the old code's own results are recorded beside them: a saved session resumed,
a user trace replayed (both to the same iteration, node count, path length and check count), and an
`irrt analysis` store whose runs are all found again, so the sweep runs none of them anew.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from irrt.cli import main

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "pre-seams"
EXPECTED = json.loads((FIXTURES / "expected.json").read_text())
KEYS = ("solved", "iterations", "nodes", "path_length", "checks")


def run_json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict:
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    return {k: out[k] for k in KEYS}


def test_a_session_saved_before_resumes_to_the_old_codes_result(tmp_path, capsys):
    saved = tmp_path / "old.irrts"
    shutil.copy(FIXTURES / EXPECTED["session"]["file"], saved)
    got = run_json(capsys, ["plan", "labyrinth", "--resume", str(saved)]
                   + ["--max-iterations", "200000", "--json"])  # fmt: skip
    assert got == EXPECTED["session"]["result"]


def test_a_trace_recorded_before_replays_to_the_old_codes_result(capsys):
    trace = FIXTURES / EXPECTED["trace"]["file"]
    got = run_json(capsys, ["plan", "labyrinth", "--planner", "irrt", "--user-trace", str(trace)]
                   + ["--max-iterations", "100000", "--seed", "3", "--json"])  # fmt: skip
    assert got == EXPECTED["trace"]["result"]


def test_an_analysis_store_written_before_is_found_again_and_not_rerun(tmp_path, capsys):
    out = tmp_path / "analysis"
    out.mkdir()
    shutil.copy(FIXTURES / EXPECTED["store"]["file"], out / "results.sqlite")
    argv = ["analysis", "--scene", "labyrinth", "--user-path", "success", "--samplers", "mag,irrt"]
    argv += ["--sigmas", "0.5", "--speeds", "0.01", "--runs", "2", "--max-iterations", "3000"]
    argv += ["--time-limit", "5", "--workers", "1", "--no-progress", "--out", str(out)]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert printed.startswith("0 runs in"), printed
    assert f"; {EXPECTED['store']['runs']} were already stored;" in printed, printed
