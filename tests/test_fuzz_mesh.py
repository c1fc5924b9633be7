"""Fuzzing mesh loading (irrt.io.mesh: assimp in a child process) and the native mesh checks behind it.

Every file — truncated, empty, corrupted, or written from generated
triangles with NaN/inf, 1e30 and 1e60 coordinates, zero-area, duplicate and
non-manifold triangles — loads or raises a one-line MeshError, and what
loads is accepted by the native problem.
"""

from __future__ import annotations

import numpy as np
import pytest
from fuzz_inputs import FUZZ, mutated, no_hang, run, seeds, ws  # noqa: F401  (fixtures)
from hypothesis import given
from hypothesis import strategies as st

from irrt.errors import MeshError
from irrt.io.mesh import load_mesh
from irrt.limits import MAX_COORDINATE, MIN_COORDINATE

WRITERS = {"stl": seeds.binary_stl, "ascii.stl": seeds.ascii_stl, "obj": seeds.obj, "ply": seeds.ply,
           "dae": lambda v, t: seeds.dae(v, f'<triangles count="{len(t)}"><input semantic="VERTEX" source="#v" '
                                            f'offset="0"/><p>{" ".join(map(str, np.ravel(t)))}</p></triangles>')}  # fmt: skip
#: The precision each file format's coordinates are read in: assimp's float32 (ai_real) for every format.
STORED = dict.fromkeys(WRITERS, np.float32)
SPECIAL = [np.nan, np.inf, -np.inf, 1e30, -1e30, 1e60, 1e-60, 0.0, -0.0, 1.0]


@st.composite
def triangles(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, str]:
    """(vertices, triangles, kind): a cube plus degenerate, duplicate or non-manifold triangles, maybe bad coordinates."""
    v, t = seeds.CUBE_V.copy(), [list(r) for r in seeds.CUBE_T]
    kind = draw(st.sampled_from(["zero-area", "duplicate", "non-manifold", "special"]))
    for _ in range(draw(st.integers(1, 4))):
        if kind == "zero-area":  # a point, a repeated corner, a collinear corner
            i, j = draw(st.integers(0, 7)), draw(st.integers(0, 7))
            t.append(draw(st.sampled_from([[i, i, i], [i, j, j], [i, j, i]])))
        elif kind == "duplicate":
            row = t[draw(st.integers(0, len(t) - 1))]
            t.append(draw(st.sampled_from([row, row[::-1]])))
        elif kind == "non-manifold":  # a fin on an edge already shared by two faces, flipped faces
            v = np.vstack([v, [[draw(st.floats(-2, 3)), draw(st.floats(-2, 3)), 2.0]]])
            t += [[0, 1, len(v) - 1], [2, 1, 0]]
        else:
            v[draw(st.integers(0, 7)), draw(st.integers(0, 2))] = draw(st.sampled_from(SPECIAL))
    return v, np.array(t), kind


@pytest.mark.parametrize("target", [f"mesh_{ext}" for ext in ("stl", "obj", "ply", "glb", "dae")])
@FUZZ
@given(data=st.data())
def test_mutated_mesh_files_load_or_raise_mesh_errors(ws, target, data):
    run(target, ws, data.draw(mutated(target)))


@pytest.mark.parametrize("fmt", sorted(WRITERS))
@FUZZ
@given(mesh=triangles())
def test_generated_triangles_load_or_raise_mesh_errors(ws, fmt, mesh):
    v, t, kind = mesh
    path = ws.write(f"gen.{fmt}", WRITERS[fmt](v, t))
    with np.errstate(all="ignore"):
        stored = v.astype(STORED[fmt]).astype(
            np.float64
        )  # float32 formats: 1e60 is inf, 1e-60 is 0
    in_range = (
        np.isfinite(stored).all()
        and not (
            (np.abs(stored) > 3.4e38) | ((stored != 0) & (np.abs(stored) < MIN_COORDINATE))
        ).any()
    )
    assert MAX_COORDINATE > 3.4e38  # so, past float32's range, the float32 conversion decides
    try:
        m = load_mesh(path)
    except MeshError as e:
        assert e.file == path and "\n" not in str(e)
        assert not in_range, str(e)  # only bad coordinates are refused
        return
    assert in_range, f"{kind}: loaded {v.tolist()}"
    assert len(m.triangles) == len(t) + 2 * (
        fmt == "obj"
    )  # every triangle kept, zero-area ones too (the OBJ writer adds a quad)
    with open(path, "rb") as fh:
        run(f"mesh_{'stl' if 'stl' in fmt else fmt}", ws, fh.read())


@pytest.mark.parametrize("attribute", ['<float_array id="pa" count="99999999999999999999"', '<accessor source="#pa" count="8" stride="99999999999999999999"',
                                       '<float_array id="pa" count="2147483647"'])  # fmt: skip
def test_collada_counts_too_large_for_an_int_are_mesh_errors(ws, attribute):
    """Found by hypothesis: a 20-digit count or stride raised OverflowError (numpy's C long); a 2^31 - 1 one
    would have allocated 8 GB before finding too few values."""
    original = attribute.split(" count=")[0] + (
        ' count="24"' if "float_array" in attribute else ' count="8" stride="3"'
    )
    text = seeds.collada_seeds()[0].decode()
    assert original in text
    with pytest.raises(MeshError, match="cannot read COLLADA mesh"):
        load_mesh(ws.write("count.dae", text.replace(original, attribute).encode()))


def test_nested_instances_that_expand_exponentially_are_refused(ws):
    """Found while reviewing the COLLADA reader after the fuzz findings: each library node instancing the next
    twice doubles the scene at each level; 12 levels took 7 s, 30 would never end. assimp expands them all:
    the memory cap of the import (irrt.io.mesh.IMPORT_MEMORY_BASE) stops it within seconds."""
    depth = 20
    lib = "".join(
        f'<node id="n{i}"><instance_node url="#n{i + 1}"/><instance_node url="#n{i + 1}"/></node>'
        for i in range(depth)
    )
    lib += f'<node id="n{depth}"><instance_geometry url="#g"/></node>'
    text = (
        seeds.collada_seeds()[0]
        .decode()
        .replace(
            "<library_visual_scenes>",
            f"<library_nodes>{lib}</library_nodes><library_visual_scenes>",
        )
    )
    text = text.replace(
        '<instance_geometry url="#g"/></node></visual_scene>',
        '<instance_node url="#n0"/></node></visual_scene>',
    )
    with pytest.raises(
        MeshError, match="cannot read COLLADA mesh: assimp needed more than 512 MiB of memory"
    ):
        load_mesh(ws.write("laughs.dae", text.encode()))


def test_a_nan_collada_vertex_is_refused_not_merged_away(ws):
    """Found by hypothesis (explore run): assimp's vertex joining compares with `> 1e-5`, false for NaN, so a
    NaN corner was merged into a neighbour and the file loaded with moved geometry."""
    v = seeds.CUBE_V.copy()
    v[1, 1] = np.nan
    with pytest.raises(MeshError, match="NaN or infinite"):
        load_mesh(ws.write("nan.dae", WRITERS["dae"](v, seeds.CUBE_T)))


def test_float32_overflow_is_named_as_such(ws):
    """Found by fuzzing: an OBJ at 1e45 (inside the checker's range, past float32's) said 'NaN or infinite'."""
    v = seeds.CUBE_V.copy()
    v[0, 0] = 1e45
    with pytest.raises(MeshError, match="float32"):
        load_mesh(ws.write("f32.obj", seeds.obj(v, seeds.CUBE_T)))
