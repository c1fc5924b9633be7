"""Mesh loading through assimp: formats, COLLADA's up axis and transforms, errors, and the OMPL.app robot centres.

The OMPL.app table was printed by the peer tool ``ompl_fcl_bench`` (assimp
5.2.5); the loader (assimp 6.0.5) must reproduce it bit for bit. Where the two
assimp versions differ (on files of no shared problem) is
tests/test_assimp_versions.py.
"""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from conftest import omplapp_cfg
from irrt.errors import MeshError
from irrt.io.mesh import assimp_vertex_mean, load_mesh
from mesh_files import dae, export, write

F32 = np.float32

# A unit cube: 8 corners, 12 outward triangles.
CUBE_V = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float
)
CUBE_T = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                   [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]])  # fmt: skip


def same_triangles(v1, t1, v2, t2, tol: float = 1e-5) -> bool:
    """Same triangles, one to one, up to indexing, starting corner and ``tol`` per coordinate."""
    a = np.asarray(v1, float)[np.asarray(t1)]
    b = np.asarray(v2, float)[np.asarray(t2)]
    if a.shape != b.shape:
        return False
    rotations = np.stack([np.roll(b, k, axis=1) for k in range(3)])  # (3, m, 3 corners, 3)
    dist = np.abs(a[None, :, None] - rotations[:, None]).max(axis=(3, 4)).min(axis=0)  # (m, m)
    best = dist.argmin(axis=1)
    return bool((dist.min(axis=1) <= tol).all() and len(set(best.tolist())) == len(best))


# ------------------------------------------------------------------ formats
@pytest.mark.parametrize("ext", ["stl", "obj", "ply", "glb", "dae"])
@pytest.mark.parametrize("shape", ["box", "icosphere", "cylinder"])
def test_each_format_gives_back_the_same_triangles(tmp_path, ext, shape):
    source = {
        "box": lambda: trimesh.creation.box((1.0, 2.0, 3.0)),
        "icosphere": lambda: trimesh.creation.icosphere(subdivisions=2, radius=1.5),
        "cylinder": lambda: trimesh.creation.cylinder(radius=0.5, height=2.0, sections=12),
    }[shape]()
    source.apply_translation((10.0, -3.0, 0.25))
    path = tmp_path / f"mesh.{ext}"
    export(source, path)
    mesh = load_mesh(path)
    assert mesh.vertices.dtype == np.float64 and mesh.triangles.dtype == np.int64
    assert mesh.vertices.shape[1] == 3 and mesh.triangles.shape == (len(source.faces), 3)
    assert same_triangles(mesh.vertices, mesh.triangles, source.vertices, source.faces)
    assert mesh.path == str(path)
    assert mesh.assimp_vertices.dtype == F32 and not mesh.vertices.flags.writeable


def test_binary_stl_is_read_exactly_with_its_own_normals(tmp_path):
    # assimp keeps the facet normals of a binary STL: all-zero normals join every corner at one position
    box = trimesh.creation.box()
    path = tmp_path / "zero_normals.stl"
    box.export(path)
    data = bytearray(path.read_bytes())
    for f in range(len(box.faces)):
        data[84 + 50 * f : 84 + 50 * f + 12] = bytes(12)
    path.write_bytes(bytes(data))
    mesh = load_mesh(path)
    assert len(mesh.assimp_vertices) == 8  # 24 with the real facet normals
    assert np.array_equal(mesh.vertices, box.vertices[box.faces].reshape(-1, 3).astype(F32))


def test_assimp_vertex_counts_of_generated_cubes(tmp_path):
    # assimp 5.2.5: per-corner vertices, flat normals generated when the file has none, then joined
    flat = load_mesh(write(tmp_path, "flat.dae", dae(CUBE_V, CUBE_T)))
    assert len(flat.assimp_vertices) == 24 and len(flat.vertices) == 36
    shared = load_mesh(write(tmp_path, "smooth.dae", dae(CUBE_V, CUBE_T, normals=CUBE_V - 0.5)))
    assert len(shared.assimp_vertices) == 8
    with_lines = load_mesh(
        write(tmp_path, "lines.dae", dae(CUBE_V, CUBE_T, lines=[[0, 6], [1, 7], [0, 6]]))
    )
    assert (
        len(with_lines.assimp_vertices) == 24 + 4 and len(with_lines.triangles) == 12
    )  # lines: vertices only


def test_collada_z_up_is_converted_to_y_up(tmp_path):
    tri = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 10.0]]
    y_up = load_mesh(write(tmp_path, "y.dae", dae(tri, [[0, 1, 2]], up="Y_UP")))
    z_up = load_mesh(write(tmp_path, "z.dae", dae(tri, [[0, 1, 2]], up="Z_UP")))
    assert np.array_equal(y_up.vertices, tri)
    assert np.array_equal(z_up.vertices, [[x, z, -y] for x, y, z in tri])
    x_up = load_mesh(write(tmp_path, "x.dae", dae(tri, [[0, 1, 2]], up="X_UP")))
    assert np.array_equal(x_up.vertices, [[-y, x, z] for x, y, z in tri])
    scaled = load_mesh(write(tmp_path, "u.dae", dae(tri, [[0, 1, 2]], up="Z_UP", unit="0.5")))
    assert np.array_equal(scaled.vertices, [[x / 2, z / 2, -y / 2] for x, y, z in tri])


def test_collada_node_transforms_are_applied(tmp_path):
    tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    node = "<translate>10 20 30</translate><rotate>0 0 1 90</rotate><scale>2 2 2</scale>"
    mesh = load_mesh(write(tmp_path, "t.dae", dae(tri, [[0, 1, 2]], node=node)))
    np.testing.assert_allclose(mesh.vertices, [[10, 20, 30], [10, 22, 30], [8, 20, 30]], atol=1e-5)
    matrix = "<matrix>1 0 0 5  0 -1 0 0  0 0 1 0  0 0 0 1</matrix>"
    mesh = load_mesh(write(tmp_path, "m.dae", dae(tri, [[0, 1, 2]], node=matrix, up="Z_UP")))
    assert np.array_equal(
        mesh.vertices, [[5, 0, 0], [6, 0, 0], [5, 0, 1]]
    )  # node first, then (x, z, -y)


def test_collada_numbers_are_parsed_like_assimp(tmp_path):
    # assimp's fast_atof: float(int part) + float(fraction), not the correctly rounded float
    text = "216.5915909 59.9625416 -43.6580601 3.7799002 1e-3 .5 2,5 -0 1"
    doc = dae([[0, 0, 0]] * 3, [[0, 1, 2]]).replace(" ".join(["0"] * 9), text)
    got = load_mesh(write(tmp_path, "numbers.dae", doc)).vertices.astype(F32).ravel()
    assert got.tolist() == [F32(216.59158), F32(59.96254), F32(-43.65806), F32(3.7799), F32(0.001),
                            0.5, 2.5, 0.0, 1.0]  # fmt: skip
    assert got[0] != F32(216.5915909)  # ".5" and the decimal comma are read too


def test_collada_quads_fan_from_their_concave_corner(tmp_path):
    # an arrow-head quad, concave at corner 2: assimp fans from there (never across the outside)
    quad = [[0.0, 0.0, 0.0], [2.0, 1.0, 0.0], [0.5, 0.5, 0.0], [1.0, 2.0, 0.0]]
    mesh = load_mesh(write(tmp_path, "q.dae", dae(quad, polylist=[[0, 1, 2, 3]])))
    assert same_triangles(mesh.vertices, mesh.triangles, quad, [[2, 3, 0], [2, 0, 1]])
    assert mesh.vertices[mesh.triangles[0]].tolist() == [
        quad[2],
        quad[3],
        quad[0],
    ]  # assimp's corner order
    pentagon = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 2.0, 0.0], [1.0, 0.5, 0.0], [0.0, 2.0, 0.0]]
    mesh = load_mesh(write(tmp_path, "p.dae", dae(pentagon, polylist=[[0, 1, 2, 3, 4]])))
    area = sum(
        0.5 * abs(np.cross(t[1] - t[0], t[2] - t[0])[2]) for t in mesh.vertices[mesh.triangles]
    )
    assert len(mesh.triangles) == 3 and area == pytest.approx(
        2.5
    )  # the triangles tile the concave polygon


def test_assimp_vertex_mean_is_a_float32_running_sum():
    rng = np.random.default_rng(3)
    pts = (rng.normal(size=(5000, 3)) * 1000).astype(F32)

    class _M:
        assimp_vertices = pts
        path = "m"

    total = np.zeros(3, F32)
    for p in pts:
        total = total + p
    expected = total * (F32(1) / F32(len(pts)))
    got = assimp_vertex_mean(_M())
    assert got.dtype == F32 and np.array_equal(got, expected)
    assert not np.array_equal(
        got, pts.astype(np.float64).mean(axis=0).astype(F32)
    )  # order and precision matter


# ------------------------------------------------------------------ errors
@pytest.mark.parametrize("ext", ["stl", "obj", "ply", "glb", "dae"])
@pytest.mark.parametrize("kind", ["missing", "empty", "truncated", "garbage"])
def test_unreadable_files_raise_one_line_mesh_errors(tmp_path, ext, kind):
    good = tmp_path / f"good.{ext}"
    export(trimesh.creation.box(), good)
    path = tmp_path / f"bad_{kind}.{ext}"
    data = good.read_bytes()
    contents = {"empty": b"", "truncated": data[: len(data) // 2], "garbage": bytes(range(256)) * 3}
    if kind != "missing":
        path.write_bytes(contents[kind])
    with pytest.raises(MeshError) as err:
        load_mesh(path)
    assert (
        str(path) in str(err.value) and err.value.file == str(path) and "\n" not in str(err.value)
    )


@pytest.mark.parametrize("ext", ["stl", "obj", "dae"])
def test_nan_vertices_raise_mesh_errors(tmp_path, ext):
    v = CUBE_V.copy()
    v[3] = [np.nan, 0.0, 1.0]
    path = tmp_path / f"nan.{ext}"
    if ext == "dae":
        path.write_text(dae(v, CUBE_T))
    else:
        trimesh.Trimesh(v, CUBE_T, process=False).export(path)
    with pytest.raises(MeshError, match="NaN") as err:
        load_mesh(path)
    assert err.value.file == str(path)


def test_files_without_triangles_raise_mesh_errors(tmp_path):
    only_lines = write(tmp_path, "lines.dae", dae(CUBE_V, lines=[[0, 1], [2, 3]]))
    with pytest.raises(MeshError, match="no triangles"):
        load_mesh(only_lines)
    no_geometry = write(
        tmp_path, "nodes.dae", dae(CUBE_V, CUBE_T).replace('<instance_geometry url="#g"/>', "")
    )
    with pytest.raises(MeshError, match="no geometry"):  # not the skeleton mesh assimp stands in
        load_mesh(no_geometry)
    with pytest.raises(MeshError, match="unsupported mesh format"):
        load_mesh(write(tmp_path, "mesh.xyz", "1 2 3\n"))
    broken = dae(CUBE_V, CUBE_T).replace('<triangles count="12">', '<triangles count="13">')
    with pytest.raises(MeshError, match="index count"):
        load_mesh(write(tmp_path, "count.dae", broken))


def test_zero_area_triangles_are_kept(tmp_path):
    v = np.vstack([CUBE_V, [[0.5, 0.5, 0.5]]])
    t = np.vstack([CUBE_T, [[8, 8, 8], [0, 1, 0]]])
    for ext in ("stl", "dae"):
        path = tmp_path / f"degenerate.{ext}"
        path.write_text(dae(v, t)) if ext == "dae" else trimesh.Trimesh(v, t, process=False).export(
            path
        )
        assert len(load_mesh(path).triangles) == 14


# ------------------------------------------------------------------ OMPL.app problems
# The peer tool's "robot centre X Y Z (mean of N vertices)" for each shared problem.
TOOL_CENTRES = {
    "2D/Barriers.cfg": ("35.202652", "-169.415878", "0", 178),
    "2D/BugTrap_planar.cfg": ("0.0249997806", "0", "0", 56),
    "2D/Maze_planar.cfg": ("0.0100001572", "-0.150000006", "0", 80),
    "2D/RandomPolygons_planar.cfg": ("0.0100001572", "-0.150000006", "0", 80),
    "2D/UniqueSolutionMaze.cfg": ("-43.9540634", "-42.7485886", "0", 800),
    "3D/Abstract.cfg": ("-8.0194416", "1.70298993e-08", "-7.83529949", 112),
    "3D/Apartment.cfg": ("-31.1927185", "-99.8490295", "36.4595146", 4338),
    "3D/Easy.cfg": ("270.404297", "160.65625", "-297.823425", 112),
    "3D/Home.cfg": ("-0.0460193641", "0.051141385", "9.19262218", 280),
    "3D/Twistycool.cfg": ("270.404297", "160.65625", "-297.823425", 112),
    "3D/alpha-1.5.cfg": ("-21.9096794", "-11.1069813", "-14.1354809", 10248),
    "3D/bugtrap.cfg": ("17.1813622", "0.894111812", "-4.61829996", 180),
    "3D/cubicles.cfg": ("-4.95801163", "-40.6201134", "70.5650101", 72),
}


@pytest.mark.parametrize("rel", sorted(TOOL_CENTRES))
def test_robot_centre_and_vertex_count_match_the_peer_tool(rel):
    from irrt.io.cfg import read_cfg

    path = omplapp_cfg(rel)  # skips when the shared folder is absent
    *centre, n = TOOL_CENTRES[rel]
    robot = load_mesh(read_cfg(path).robot_mesh_path)
    assert len(robot.assimp_vertices) == n
    k = 2 if rel.startswith("2D") else 3  # the tool prints z = 0 for SE(2)
    got, tool = assimp_vertex_mean(robot)[:k], np.array([float(c) for c in centre[:k]])
    assert np.abs(got - tool).max() <= 1e-5 * np.abs(tool).max()
    assert np.array_equal(got, tool.astype(F32))  # %.9g round-trips a float32: even bit-exact
