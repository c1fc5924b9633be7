"""`irrt analysis` on bad input: one clear line, exit code 2, existing results untouched."""

from __future__ import annotations

import hashlib
import socket

import pytest
from irrt.cli import main
from irrt.experiments.store import DB_NAME

TINY = ["--samplers", "mag", "--sigmas", "0.5", "--speeds", "0.02", "--runs", "2", "--max-iterations", "800",
        "--workers", "1", "--no-progress"]  # fmt: skip


def sweep(out, *args: str) -> int:
    return main(["analysis", *TINY, "--out", str(out), *args])


@pytest.fixture(scope="module")
def existing(tmp_path_factory):
    """A finished tiny sweep and the digest of its database (shared: every test here must leave it as it is)."""
    out = tmp_path_factory.mktemp("cli") / "results"
    assert sweep(out) == 0
    return out, hashlib.sha256((out / DB_NAME).read_bytes()).hexdigest()


def one_error_line(capsys, *needles: str) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    for n in needles:
        assert n in err[0], err[0]
    return err[0]


def closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]  # free once the socket is closed: nothing listens there


@pytest.mark.parametrize(
    "args, needles",
    [
        (["--samplers", "mag,bogus"], ("unknown sampler 'bogus'", "--samplers")),
        (["--sigmas", ","], ("empty grid", "--sigmas")),
        (["--speeds", ""], ("empty grid", "--speeds")),
        (["--samplers", " "], ("empty grid", "--samplers")),
        (["--sigmas", "0.5,abc"], ("not a list of numbers",)),
        (["--scene", "no-such-scene"], ("no such problem file or built-in scene",)),
        (["--user-path", "nope"], ("no such file or named user path",)),
        (["--runs", "3"], ("another grid", "runs 2 ≠ 3")),
    ],
)
def test_bad_input_is_one_line_exit_2_and_leaves_results_untouched(existing, capsys, args, needles):
    out, digest = existing
    capsys.readouterr()
    assert main(["analysis", *TINY, "--out", str(out), *args]) == 2
    one_error_line(capsys, *needles)
    assert hashlib.sha256((out / DB_NAME).read_bytes()).hexdigest() == digest


def test_unreachable_ray_address(existing, capsys):
    pytest.importorskip("ray")
    out, digest = existing
    capsys.readouterr()
    assert sweep(out, "--ray", f"127.0.0.1:{closed_port()}") == 2
    one_error_line(capsys, "unreachable Ray address", "--ray")
    assert sweep(out, "--ray", "not a host:port:") == 2
    one_error_line(capsys, "--ray")
    assert hashlib.sha256((out / DB_NAME).read_bytes()).hexdigest() == digest


def test_same_grid_resumes_to_nothing(existing, capsys, tmp_path):
    import shutil

    out = tmp_path / "copy"
    shutil.copytree(existing[0], out)
    capsys.readouterr()
    assert sweep(out) == 0
    assert "0 runs in" in capsys.readouterr().out


def test_quick_preset_is_small(tmp_path):
    from irrt.cli import build_parser
    from irrt.cli.analysis import grid_from_args

    grid = grid_from_args(build_parser().parse_args(["analysis", "--quick"]))
    # Bounded even if every run hit the limit: < 10 minutes on 2 cores.
    assert grid.size * grid.time_limit / 2 <= 600
    assert len(grid.samplers) == 5 and len(grid.sigmas) == 4 and len(grid.speeds) == 4
    explicit = grid_from_args(build_parser().parse_args(["analysis", "--quick", "--runs", "7"]))
    assert explicit.runs == 7 and explicit.time_limit == grid.time_limit
