"""assimp 6.0.5 (the loader's, cmeel-assimp) against 5.2.5 (OMPL.app 1.5.2's and the peer tool's).

irrt replaced its hand-written re-implementation of assimp 5.2.5's COLLADA
path with assimp itself on the evidence of the first test: on every mesh of
the shared OMPL.app problems the two versions give the same triangle corners
and vertex lists, bit for bit. The other tests pin the differences found on
other files (docs/meshes.md), so that a new pin that changes them is noticed.
The 5.2.5 side needs Debian's libassimp5 (installed with the peer tool by
scripts/build_peer.sh; ``$IRRT_ASSIMP5`` names another copy) and is skipped
without it.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from conftest import OMPLAPP, omplapp_cfg
from irrt.io import assimp
from irrt.io.mesh import load_mesh
from mesh_files import dae, write

ASSIMP5 = os.environ.get("IRRT_ASSIMP5", "libassimp.so.5")


@pytest.fixture(scope="module")
def assimp5() -> str:
    try:
        found = assimp.version(ASSIMP5)
    except assimp.AssimpError:
        pytest.skip(f"assimp 5.2.5 not found as {ASSIMP5} (apt-get install libassimp5)")
    if not found.startswith("5.2."):  # Debian's 5.2.5~ds0 reports itself as 5.2.4
        pytest.skip(f"{ASSIMP5} is assimp {found}, not 5.2.5")
    return ASSIMP5


def test_the_pinned_library_is_assimp_6_0_5():
    assert assimp.version() == "6.0.5"


def bits(a: np.ndarray) -> np.ndarray:
    return np.asarray(a, np.float32).view(np.uint32)


@pytest.mark.parametrize("rel", ["2D", "3D"])
def test_every_shared_mesh_is_bit_identical_under_both_versions(assimp5, rel):
    omplapp_cfg(rel)  # skips when the shared folder is absent
    files = sorted((OMPLAPP / rel).glob("*.dae"))
    assert len(files) >= 9
    for f in files:
        new, old = load_mesh(f), load_mesh(f, assimp_library=assimp5)
        assert np.array_equal(bits(new.vertices), bits(old.vertices)), f.name
        assert np.array_equal(bits(new.assimp_vertices), bits(old.assimp_vertices)), f.name


# A concave pentagon: both versions tile it with 3 triangles, but not the same 3.
PENTAGON = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 2.0, 0.0], [1.0, 0.5, 0.0], [0.0, 2.0, 0.0]]
CORNERS = {"6.0.5": (3, 4, 0, 1, 2, 3, 3, 0, 1), "5.2.5": (1, 2, 3, 3, 4, 0, 0, 1, 3)}


def test_concave_polygons_are_cut_into_other_ears_than_5_2_5(tmp_path):
    mesh = load_mesh(write(tmp_path, "p.dae", dae(PENTAGON, polylist=[[0, 1, 2, 3, 4]])))
    assert mesh.vertices.tolist() == [PENTAGON[i] for i in CORNERS["6.0.5"]]


def test_5_2_5_cuts_the_pentagon_as_recorded(assimp5, tmp_path):
    mesh = load_mesh(
        write(tmp_path, "p.dae", dae(PENTAGON, polylist=[[0, 1, 2, 3, 4]])), assimp_library=assimp5
    )
    assert mesh.vertices.tolist() == [PENTAGON[i] for i in CORNERS["5.2.5"]]


# Two triangles, the second's corners 1e-6 to 2e-6 off the first's, all with one normal.
NEAR = dae([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1e-06], [1.0, 2e-06, 0.0], [0.0, 1.0, 1e-06]],
           [[0, 1, 2], [3, 4, 5]], normals=[[0, 0, 1]] * 6)  # fmt: skip


def test_vertices_closer_than_1e_5_are_not_joined(tmp_path):
    mesh = load_mesh(write(tmp_path, "near.dae", NEAR))
    assert len(mesh.assimp_vertices) == 6
    assert mesh.vertices[3].tolist() == [0.0, 0.0, np.float32(1e-06)]


def test_5_2_5_joins_some_of_them_by_hash_bucket(assimp5, tmp_path):
    # 5.2.5 merges positions closer than 1e-5 only when libstdc++ puts them in one bucket: one of three here
    mesh = load_mesh(write(tmp_path, "near.dae", NEAR), assimp_library=assimp5)
    assert len(mesh.assimp_vertices) == 5
    assert mesh.vertices[3].tolist() == [
        0.0,
        0.0,
        0.0,
    ]  # the merged corner takes the kept vertex's position
