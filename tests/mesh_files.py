"""Mesh files for the tests: COLLADA text written directly, the other formats by trimesh.

trimesh writes COLLADA only through pycollada, which irrt does not need (assimp
reads the files), so the tests write their ``.dae`` files themselves.
"""

from __future__ import annotations

import numpy as np
import trimesh


def dae(
    positions,
    triangles=None,
    *,
    up="Y_UP",
    node="",
    normals=None,
    lines=None,
    polylist=None,
    unit=None,
) -> str:
    """A minimal COLLADA document (triangles, optional per-vertex normals, lines or polylist)."""
    pos = " ".join(str(v) for p in positions for v in p)
    vin = '<input semantic="POSITION" source="#p"/>'
    src = f'<source id="p"><float_array id="pa" count="{3 * len(positions)}">{pos}</float_array>'
    src += f'<technique_common><accessor source="#pa" count="{len(positions)}" stride="3">'
    src += (
        '<param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>'
    )
    src += "</accessor></technique_common></source>"
    if normals is not None:
        nrm = " ".join(str(v) for p in normals for v in p)
        src += f'<source id="n"><float_array id="na" count="{3 * len(normals)}">{nrm}</float_array>'
        src += f'<technique_common><accessor source="#na" count="{len(normals)}" stride="3">'
        src += '<param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>'
        src += "</accessor></technique_common></source>"
        vin += '<input semantic="NORMAL" source="#n"/>'
    prims = ""
    vert = '<input semantic="VERTEX" source="#v" offset="0"/>'
    if triangles is not None:
        p = " ".join(str(i) for t in triangles for i in t)
        prims += f'<triangles count="{len(triangles)}">{vert}<p>{p}</p></triangles>'
    if lines is not None:
        p = " ".join(str(i) for t in lines for i in t)
        prims += f'<lines count="{len(lines)}">{vert}<p>{p}</p></lines>'
    if polylist is not None:
        vc = " ".join(str(len(f)) for f in polylist)
        p = " ".join(str(i) for f in polylist for i in f)
        prims += (
            f'<polylist count="{len(polylist)}">{vert}<vcount>{vc}</vcount><p>{p}</p></polylist>'
        )
    asset = (f'<unit meter="{unit}"/>' if unit else "") + f"<up_axis>{up}</up_axis>"
    return (
        '<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">'
        f'<asset>{asset}</asset><library_geometries><geometry id="g"><mesh>{src}'
        f'<vertices id="v">{vin}</vertices>{prims}</mesh></geometry></library_geometries>'
        f'<library_visual_scenes><visual_scene id="s"><node id="n">{node}<instance_geometry url="#g"/></node>'
        '</visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>'
    )


def write(tmp_path, name: str, text: str):
    path = tmp_path / name
    path.write_text(text)
    return path


def export(mesh: trimesh.Trimesh, path) -> None:
    """``mesh`` written to ``path`` in the format of its extension (COLLADA by :func:`dae`)."""
    if str(path).endswith(".dae"):
        path.write_text(dae(np.asarray(mesh.vertices), np.asarray(mesh.faces)))
    else:
        mesh.export(path)


def write_cfg(tmp_path, meshes: dict[str, trimesh.Trimesh], keys: dict[str, object]):
    """An OMPL.app-style ``p.cfg`` in ``tmp_path``: each of ``meshes`` exported under its file
    name, and a [problem] section of ``keys`` (a ``None`` value leaves its key out)."""
    for name, mesh in meshes.items():
        export(mesh, tmp_path / name)
    body = "[problem]\n" + "".join(f"{k} = {v}\n" for k, v in keys.items() if v is not None)
    return write(tmp_path, "p.cfg", body)
