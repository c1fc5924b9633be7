"""Bad files through the command line: ``irrt validate`` and ``irrt plan`` exit with code 2 and one line on stderr.

The cases are the defects the fuzzing found (and a few classics) written to
files, plus a few generated ones; each runs ``irrt`` in a subprocess, as a
user would.
"""

from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest
from fuzz_inputs import mutated, no_hang, seeds, targets, ws  # noqa: F401  (fixtures)
from hypothesis import given, settings

from irrt.errors import InputError

CFG = seeds.SE2_CFG
TOML = seeds.SE2_SCENE_TOML


def cfg(*lines: str) -> bytes:
    return CFG.replace("[planner]", "\n".join(lines) + "\n\n[planner]").encode()


def toml_with_part(table: str) -> bytes:
    return TOML.replace("[user_paths]", table + "\n\n[user_paths]").encode()


# (name, file contents, extra files, command template): {f} is the bad file, {ok} the good cfg.
CASES = {
    "nul-in-mesh-name.cfg": (cfg("world = world.stl\0"), {}, "validate {f} {path}"),
    "infinite-extent.cfg": (cfg("volume.min.x = -1e308", "volume.max.x = 1e308"), {}, "plan {f}"),
    "tiny-resolution.cfg": (cfg("longest_valid_segment_fraction = 1e-300"), {}, "validate {f} {path}"),
    "not-a-number.cfg": (cfg("start.x = 10abc"), {}, "plan {f}"),
    "no-goal.cfg": (CFG.replace("goal.x = 6.0\n", "").encode(), {}, "validate {f} {path}"),
    "latin1.toml": ("name = 'caf\xe9'\n".encode("latin-1") + TOML.encode(), {}, "plan {f}"),
    "tiny-resolution.toml": (b"resolution = 1e-300\n" + TOML.encode(), {}, "plan {f}"),
    "huge-box.toml": (toml_with_part('[[obstacles]]\ntype = "box"\nsize = [1e60, 1.0, 1.0]'), {}, "plan {f}"),
    "truncated-stl.toml": (toml_with_part('[[obstacles]]\ntype = "mesh"\nfile = "cut.stl"'),
                           {"cut.stl": seeds.binary_stl(seeds.CUBE_V, seeds.CUBE_T)[:150]}, "plan {f}"),
    "nan-obj.toml": (toml_with_part('[[obstacles]]\ntype = "mesh"\nfile = "nan.obj"'),
                     {"nan.obj": b"v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"}, "plan {f}"),
    "garbage-dae.toml": (toml_with_part('[[obstacles]]\ntype = "mesh"\nfile = "bad.dae"'),
                         {"bad.dae": seeds.collada_seeds()[0][:300]}, "plan {f}"),
    "overflowing.path": (b"1e400 0 0\n", {}, "validate {ok} {f}"),
    "wrong-width.path": (b"0 0 0\n1 2\n", {}, "validate {ok} {f}"),
}  # fmt: skip


def irrt(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "irrt", *args], capture_output=True, text=True, timeout=300
    )


def check_one_line(result: subprocess.CompletedProcess, name: str) -> None:
    assert result.returncode == 2, (result.returncode, result.stdout, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("irrt: error: "), result.stderr
    assert name in lines[0], lines[0]  # the line names the file


def test_bad_files_exit_2_with_one_line_naming_the_file(ws):
    folder = os.path.join(ws.root, "cli")
    os.makedirs(folder, exist_ok=True)
    for extra in ("robot.stl", "world.stl", "user.path"):
        os.link(os.path.join(ws.root, extra), os.path.join(folder, extra)) if not os.path.exists(
            os.path.join(folder, extra)
        ) else None
    ok = os.path.join(folder, "ok.cfg")
    with open(ok, "wb") as fh:
        fh.write(CFG.encode())
    commands = {}
    for name, (data, others, command) in CASES.items():
        for other, content in {name: data, **others}.items():
            with open(os.path.join(folder, other), "wb") as fh:
                fh.write(content)
        f = os.path.join(folder, name)
        commands[name] = command.format(f=f, ok=ok, path=os.path.join(folder, "user.path")).split()
    with ThreadPoolExecutor(2) as pool:
        results = dict(zip(commands, pool.map(lambda c: irrt(*c), commands.values())))
    for name, result in results.items():
        check_one_line(result, os.path.join(folder, name))


@settings(max_examples=6, deadline=None, database=None)
@given(data=mutated("cfg"))
def test_generated_bad_cfg_files_exit_2_with_one_line(ws, data):
    path = ws.write("generated.cfg", data)
    try:
        targets.cfg(ws, data)
    except InputError:
        pass
    else:
        return  # a valid (or merely odd) problem: not this test's case
    check_one_line(irrt("validate", path, os.path.join(ws.root, "user.path")), path)


def test_the_good_cfg_validates(ws):
    """The baseline the bad cases differ from: exit 1 (the straight path hits the wall), nothing on stderr."""
    path = ws.write("ok.cfg", CFG.encode())
    result = irrt("validate", path, os.path.join(ws.root, "user.path"))
    assert (
        result.returncode == 1 and result.stderr == "" and "motion 0 -> 1 collides" in result.stdout
    )


@pytest.mark.parametrize("name", sorted(CASES))
def test_each_case_is_an_input_error_in_process(ws, name):
    """The same files through the Python API: an InputError (what the CLI turns into exit 2)."""
    from irrt.io.pathfile import read_path
    from irrt.resolve import load

    data, others, command = CASES[name]
    for other, content in others.items():
        ws.write(other, content)
    path = ws.write(name, data)
    with pytest.raises(InputError):
        if name.endswith(".path"):
            read_path(path, "se2")
        else:
            problem = load(path)
            read_path(os.path.join(ws.root, "user.path"), problem.space)
