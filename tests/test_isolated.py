"""A function run in a forked child (irrt.io.isolated): values and exceptions come back, crashes do not spread.

assimp 6.0.5 segfaults on some malformed files (two of the unreadable-file
cases of test_io_mesh.py); the loader survives them because it imports there.
"""

from __future__ import annotations

import ctypes
import os
import time

import pytest
import trimesh

from irrt.errors import MeshError
from irrt.io import isolated
from irrt.io.mesh import load_mesh


def _segfault() -> None:
    ctypes.string_at(0)  # reads address 0


def _sleep(seconds: float) -> None:
    time.sleep(seconds)


def _allocate(n: int) -> int:
    return len(bytearray(n))


def _noisy() -> int:
    print("to stdout")
    os.write(2, b"to stderr\n")
    return 3


def test_the_value_and_the_exception_come_back():
    assert isolated.call(divmod, 17, 5) == (3, 2)
    with pytest.raises(ZeroDivisionError):
        isolated.call(divmod, 1, 0)


def test_a_crash_is_child_failed_and_the_caller_lives_on():
    with pytest.raises(isolated.ChildFailed, match=r"crashed \(SIGSEGV\)"):
        isolated.call(_segfault)
    assert isolated.call(divmod, 9, 2) == (4, 1)


def test_the_time_limit_and_the_memory_cap():
    start = time.monotonic()
    with pytest.raises(isolated.ChildFailed, match="ran longer than 0.5 s"):
        isolated.call(_sleep, 30, time_limit_s=0.5)
    assert time.monotonic() - start < 10
    with pytest.raises(isolated.ChildFailed, match="needed more than 64 MiB"):
        isolated.call(_allocate, 1 << 30, memory_bytes=64 << 20)
    assert isolated.call(_allocate, 1 << 20, memory_bytes=64 << 20) == 1 << 20


def test_the_child_prints_nothing(capfd):
    assert isolated.call(_noisy) == 3
    assert capfd.readouterr() == ("", "")


@pytest.mark.parametrize("ext", ["obj", "ply"])
def test_files_that_crash_assimp_are_mesh_errors(tmp_path, ext):
    # the two files of test_unreadable_files_raise_one_line_mesh_errors that crash assimp 6.0.5
    if ext == "obj":
        data = bytes(range(256)) * 3
    else:
        trimesh.creation.box().export(tmp_path / "good.ply")
        whole = (tmp_path / "good.ply").read_bytes()
        data = whole[: len(whole) // 2]
    path = tmp_path / f"bad.{ext}"
    path.write_bytes(data)
    with pytest.raises(MeshError, match=r"assimp crashed \(SIGSEGV\)") as err:
        load_mesh(path)
    assert err.value.file == str(path) and "\n" not in str(err.value)
