"""Seed inputs for every fuzz target, generated here (nothing is copied from elsewhere).

Each seed is a valid input, small, and together they reach the parser's
features: for ``.cfg`` SE(2), SE(3) with axis-angle, bounds from the
environment mesh, ``[planner]`` options; for scenes every part type, user
paths inline and from a file; for meshes binary and ASCII STL, OBJ, PLY,
GLB and COLLADA documents with normals, polylists, strips, fans, lines,
node transforms, library nodes, up axes and units; for the UDP device POSE
packets with and without ``Fu``. The meshes and paths they name are in the
:class:`~fuzz.targets.Workspace` (``robot.stl``, ``world.stl``, ``user.path``).
"""

from __future__ import annotations

import io
import os
import struct
import tempfile

import numpy as np

# A unit cube (8 corners, 12 outward triangles) and one extra degenerate triangle of each kind.
CUBE_V = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float
)
CUBE_T = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                   [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]])  # fmt: skip
DEGENERATE_T = np.array([[0, 0, 0], [0, 1, 1], [0, 1, 0]])  # a point, a segment, a repeated corner

SE2_CFG = """[problem]
name = fuzz
robot = robot.stl
world = world.stl
start.x = -6.0
start.y = -5.0
start.theta = 1.5707963267948966
goal.x = 6.0
goal.y = 5.0
goal.theta = 1.5707963267948966
volume.min.x = -10.0
volume.min.y = -10.0
volume.max.x = 10.0
volume.max.y = 10.0
threshold = 0.000001
longest_valid_segment_fraction = 0.01

[planner]
rrt=
rrt.range = 2
rrtconnect=
"""

SE3_CFG = """# SE(3): a z or an axis makes the space SE(3); bounds from the world mesh's vertices
[problem]
robot = robot.stl
world = world.stl
start.x = -6.0
start.y = -5.0
start.z = 0.5
start.axis.x = 0.0
start.axis.y = 0.0
start.axis.z = 1.0
start.theta = 1.5707963267948966
goal.x = 6.0
goal.y = 5.0
goal.z = 0.5
goal.axis.x = 1.0
goal.axis.y = 0.0
goal.axis.z = 0.0
goal.theta = 0.0
sampler = uniform
"""

SCENE_TOML = """name = "fuzz"
description = "every part type"
space = "se3"
start = [-6.0, -5.0, 0.5, 0.0, 0.0, 0.0, 1.0]
goal = [6.0, 5.0, 0.5, 0.0, 0.0, 0.7071067811865476, 0.7071067811865476]
rotation_weight = 1.0
resolution = 0.01
goal_threshold = 1e-6

[bounds]
low = [-10.0, -10.0, -10.0]
high = [10.0, 10.0, 10.0]

[[robot]]
type = "box"
size = [0.2, 0.2, 0.2]

[[robot]]
type = "cylinder"
radius = 0.05
length = 0.3
segments = 8
axis = [1.0, 0.0, 0.0]
angle_deg = 90.0

[[obstacles]]
type = "box"
min = [-1.0, -1.0, -1.0]
max = [1.0, 1.0, 1.0]

[[obstacles]]
type = "extrusion"
polygon = [[2.0, 2.0], [3.0, 2.0], [3.0, 3.0], [2.5, 2.2], [2.0, 3.0]]
z = [0.0, 1.0]

[[obstacles]]
type = "cylinder"
radii = [0.3, 0.2]
length = 1.0
position = [-3.0, 3.0, 0.0]

[[obstacles]]
type = "mesh"
file = "world.stl"
scale = [0.1, 0.1, 0.1]
position = [0.0, -8.0, 0.0]

[[obstacles]]
type = "triangles"
vertices = [[4.0, -4.0, 0.0], [5.0, -4.0, 0.0], [4.0, -3.0, 0.0], [4.5, -3.5, 0.0]]
triangles = [[0, 1, 2], [3, 3, 3], [0, 1, 1]]

[user_paths]
inline = [[-6.0, -5.0, 0.5, 0.0, 0.0, 0.0, 1.0], [6.0, 5.0, 0.5, 0.0, 0.0, 0.0, 1.0]]
"""

SE2_SCENE_TOML = """space = "se2"
start = [-6.0, -5.0, 1.5707963267948966]
goal = [6.0, 5.0, 1.5707963267948966]

[bounds]
low = [-10.0, -10.0]
high = [10.0, 10.0]

[[robot]]
type = "mesh"
file = "robot.stl"

[[obstacles]]
type = "mesh"
file = "world.stl"

[user_paths]
file = "user.path"
"""


def cfg_seeds() -> list[bytes]:
    return [SE2_CFG.encode(), SE3_CFG.encode()]


def scene_seeds() -> list[bytes]:
    return [SCENE_TOML.encode(), SE2_SCENE_TOML.encode()]


def path_seeds() -> list[bytes]:
    se2 = "-6.0 -5.0 1.5707963267948966\n0.0 0.0 0.5\n\n6.0 5.0 1.5707963267948966\n"
    se3 = "-3 0 2 0 0 0 1\n0 0 2 0.0 0.0 0.7071067811865476 0.7071067811865476\n3 0 2 0 0 0 1\n"
    return [se2.encode(), se3.encode()]


# ------------------------------------------------------------------ meshes
def binary_stl(vertices: np.ndarray, triangles: np.ndarray) -> bytes:
    """A binary STL (80-byte header, count, 50-byte facets with zero normals)."""
    with np.errstate(
        over="ignore"
    ):  # generated coordinates past float32's range become inf, as in a real file
        corners = np.asarray(vertices, dtype="<f4")[np.asarray(triangles)]
    out = io.BytesIO()
    out.write(b"irrt fuzz seed".ljust(80, b" ") + struct.pack("<I", len(corners)))
    for tri in corners:
        out.write(struct.pack("<3f", 0.0, 0.0, 0.0) + tri.tobytes() + b"\0\0")
    return out.getvalue()


def ascii_stl(vertices: np.ndarray, triangles: np.ndarray) -> bytes:
    lines = ["solid fuzz"]
    for tri in np.asarray(vertices)[np.asarray(triangles)]:
        lines += ["facet normal 0 0 0", " outer loop", *(f"  vertex {x!r} {y!r} {z!r}" for x, y, z in tri.tolist()),
                  " endloop", "endfacet"]  # fmt: skip
    return ("\n".join(lines + ["endsolid fuzz"]) + "\n").encode()


def obj(vertices: np.ndarray, triangles: np.ndarray) -> bytes:
    """A Wavefront OBJ (1-based indices), with one quad face besides the triangles."""
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in np.asarray(vertices).tolist()]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in np.asarray(triangles).tolist()]
    return ("\n".join(lines + ["f 1 2 3 4"]) + "\n").encode()


def ply(vertices: np.ndarray, triangles: np.ndarray) -> bytes:
    """An ASCII PLY."""
    v, t = np.asarray(vertices).tolist(), np.asarray(triangles).tolist()
    head = ["ply", "format ascii 1.0", f"element vertex {len(v)}", "property float x", "property float y",
            "property float z", f"element face {len(t)}", "property list uchar int vertex_indices", "end_header"]  # fmt: skip
    return (
        "\n".join(
            head + [f"{x!r} {y!r} {z!r}" for x, y, z in v] + [f"3 {a} {b} {c}" for a, b, c in t]
        )
        + "\n"
    ).encode()


def glb(vertices: np.ndarray, triangles: np.ndarray) -> bytes:
    import trimesh

    return trimesh.Trimesh(vertices, triangles, process=False).export(file_type="glb")


def dae(positions: np.ndarray, primitives: str, *, up: str = "Y_UP", unit: str = "", node: str = "", normals: bool = False,
        library: str = "") -> bytes:  # fmt: skip
    """A COLLADA document: geometry ``g`` with sources ``p`` (positions) and ``n``, ``primitives`` as given.

    ``node`` holds transform elements of the node instancing the geometry;
    ``library`` extra ``<library_nodes>`` content, instanced from the scene.
    """

    def source(sid: str, rows: np.ndarray) -> str:
        text = " ".join(repr(float(x)) for x in np.asarray(rows).ravel())
        return (f'<source id="{sid}"><float_array id="{sid}a" count="{np.asarray(rows).size}">{text}</float_array>'
                f'<technique_common><accessor source="#{sid}a" count="{len(rows)}" stride="3"><param name="X" type="float"/>'
                '<param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>')  # fmt: skip

    sources = source("p", positions) + (source("n", np.asarray(positions) - 0.5) if normals else "")
    vin = '<input semantic="POSITION" source="#p"/>' + (
        '<input semantic="NORMAL" source="#n"/>' if normals else ""
    )
    asset = (f'<unit meter="{unit}"/>' if unit else "") + f"<up_axis>{up}</up_axis>"
    lib = f"<library_nodes>{library}</library_nodes>" if library else ""
    inst = '<instance_node url="#lib"/>' if library else ""
    return (
        '<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">'
        f'<asset>{asset}</asset><library_geometries><geometry id="g"><mesh>{sources}<vertices id="v">{vin}</vertices>'
        f"{primitives}</mesh></geometry></library_geometries>{lib}"
        f'<library_visual_scenes><visual_scene id="s"><node id="n">{node}<instance_geometry url="#g"/>{inst}</node>'
        '</visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>'
    ).encode()


def _vertex_input() -> str:
    return '<input semantic="VERTEX" source="#v" offset="0"/>'


def collada_seeds() -> list[bytes]:
    v = CUBE_V
    tris = " ".join(str(i) for i in np.vstack([CUBE_T, DEGENERATE_T]).ravel())
    triangles = f'<triangles count="{len(CUBE_T) + len(DEGENERATE_T)}">{_vertex_input()}<p>{tris}</p></triangles>'
    polylist = f'<polylist count="3">{_vertex_input()}<vcount>4 5 3</vcount><p>0 1 2 3 4 5 6 7 0 1 2 3</p></polylist>'
    strips = (f'<tristrips count="1">{_vertex_input()}<p>0 1 3 2 7 6</p></tristrips>'
              f'<trifans count="1">{_vertex_input()}<p>4 5 6 7</p></trifans>'
              f'<polygons count="1">{_vertex_input()}<p>0 1 5 4</p></polygons>'
              f'<lines count="2">{_vertex_input()}<p>0 6 1 7</p></lines>'
              f'<linestrips count="1">{_vertex_input()}<p>0 1 2</p></linestrips>')  # fmt: skip
    node = ('<translate>1 2 3</translate><rotate>0 0 1 30</rotate><scale>2 2 2</scale>'
            '<matrix>1 0 0 0 0 1 0 0 0 0 1 0.5 0 0 0 1</matrix>')  # fmt: skip
    library = (
        '<node id="lib"><lookat>0 0 5 0 0 0 0 1 0</lookat><instance_geometry url="#g"/></node>'
    )
    return [
        dae(v, triangles),
        dae(v, triangles, up="Z_UP", unit="0.001", normals=True),
        dae(v, polylist, up="X_UP", node=node),
        dae(v, strips + triangles, library=library),
    ]


def mesh_seeds(ext: str) -> list[bytes]:
    """Valid files of one format: the cube, and the cube with degenerate triangles."""
    both = [(CUBE_V, CUBE_T), (CUBE_V, np.vstack([CUBE_T, DEGENERATE_T]))]
    if ext == "stl":
        return [binary_stl(*m) for m in both] + [ascii_stl(*m) for m in both]
    if ext == "dae":
        return collada_seeds()
    writer = {"obj": obj, "ply": ply, "glb": glb}[ext]
    return [writer(*m) for m in both]


# ------------------------------------------------------------------ UDP
def udp_seeds() -> list[bytes]:
    from irrt.devices.udp import pack_pose

    q = np.array([-3.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0])
    return [
        pack_pose(q, seq=1, t=0.5),
        pack_pose(q, np.array([0.1, 0, 0, 0, 0, 0.2]), seq=2, t=1.0),
        pack_pose(q, seq=3, version=2, fa=True, contact=True),  # protocol 2: Fa and the contact
        pack_pose(q, np.zeros(6), seq=4, version=2, fa=False, contact=True),
    ]


# ------------------------------------------------------------------ CAD
_STEP_SEEDS: list[bytes] = []


def step_seeds() -> list[bytes]:
    """The gearbox STEP (irrt.cad.demo), built once with OCP."""
    if not _STEP_SEEDS:
        from irrt.cad.demo import write_gearbox

        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "gearbox.step")
            write_gearbox(path)
            with open(path, "rb") as fh:
                _STEP_SEEDS.append(fh.read())
    return list(_STEP_SEEDS)


def seeds(target: str) -> list[bytes]:
    """The seed inputs of ``target`` (a key of :data:`fuzz.targets.TARGETS`)."""
    if target.startswith("mesh_"):
        return mesh_seeds(target[5:])
    return {"cfg": cfg_seeds, "scene": scene_seeds, "pathfile": path_seeds, "udp": udp_seeds,
            "step": step_seeds}[target]()  # fmt: skip


def write_corpus(target: str, folder: str) -> list[str]:
    """Writes ``target``'s seeds into ``folder`` (created), one file each; returns the paths."""
    os.makedirs(folder, exist_ok=True)
    paths = []
    for i, data in enumerate(seeds(target)):
        path = os.path.join(folder, f"seed-{i}")
        with open(path, "wb") as fh:
            fh.write(data)
        paths.append(path)
    return paths


# ------------------------------------------------------------------ libFuzzer dictionaries
_NUMBERS = ["nan", "inf", "-inf", "1e308", "-1e308", "1e400", "1e-300", "5e-324", "1e30", "1e60", "-0", "0", "-1",
            "99999999999999999999"]  # fmt: skip
_WORDS = {
    "cfg": ["[problem]", "[planner]", "start.x", "start.y", "start.z", "start.theta", "start.axis.x", "goal.x", "goal.z",
            "goal.axis.z", "goal.theta", "volume.min.x", "volume.max.x", "volume.min.z", "volume.max.z", "robot", "world",
            "threshold", "longest_valid_segment_fraction", "robot.stl", "world.stl", "=", "#", "\0", "../", "/"],
    "scene": ["space", '"se2"', '"se3"', "start", "goal", "[bounds]", "low", "high", "[[robot]]", "[[obstacles]]", "type",
              '"box"', '"cylinder"', '"extrusion"', '"mesh"', '"triangles"', "size", "min", "max", "radius", "radii",
              "length", "segments", "polygon", "z", "file", "scale", "vertices", "triangles", "position", "axis",
              "angle_deg", "[user_paths]", "resolution", "rotation_weight", "goal_threshold", '"robot.stl"', '"user.path"',
              "[]", "[[", "]]", " = ", "true"],
    "pathfile": ["\n", " ", "\t", "0x1p3", "1_0", "+.5", "1e", "."],
    "step": ["#1", "=", "(", ")", ",", ";", "'", "$", "*", ".T.", ".F.", "PRODUCT", "NEXT_ASSEMBLY_USAGE_OCCURRENCE",
             "AXIS2_PLACEMENT_3D", "CARTESIAN_POINT", "DIRECTION", "ITEM_DEFINED_TRANSFORMATION", "MANIFOLD_SOLID_BREP",
             "SI_UNIT(.MILLI.,.METRE.)", "SI_UNIT($,.METRE.)", "CONVERSION_BASED_UNIT('INCH',#1)", "ENDSEC;", "DATA;"],
    "mesh_stl": ["solid", "facet normal", "outer loop", "vertex", "endloop", "endfacet", "endsolid"],
    "mesh_obj": ["v ", "f ", "vn ", "vt ", "o ", "g ", "usemtl ", "mtllib ", "/", "//", "l "],
    "mesh_ply": ["ply", "format ascii 1.0", "format binary_little_endian 1.0", "element vertex ", "element face ",
                 "property float x", "property double y", "property list uchar int vertex_indices", "end_header"],
    "mesh_glb": ["glTF", "JSON", "BIN\0", '"accessors"', '"bufferViews"', '"buffers"', '"meshes"', '"primitives"',
                 '"componentType"', "5126", "5125", '"count"', '"byteLength"', '"byteOffset"', '"POSITION"', '"indices"'],
    "mesh_dae": ["<triangles", "<polylist", "<tristrips", "<trifans", "<polygons", "<lines", "<linestrips", "<vcount>",
                 "<p>", "</p>", "<node", "<instance_node", "<instance_geometry", "<matrix>", "<rotate>", "<lookat>",
                 "<skew>", "<library_controllers><controller/>", "count=\"", "offset=\"", "stride=\"", 'url="#',
                 'source="#', 'semantic="TEXCOORD"', 'semantic="NORMAL"', 'semantic="TANGENT"', 'set="', "Z_UP", "X_UP",
                 'meter="', "<library_nodes>", "<library_animations><channel target=\"n/x\"/></library_animations>"],
}  # fmt: skip


def dictionary(target: str) -> list[bytes]:
    """libFuzzer dictionary words for ``target``: its syntax and the numbers that break arithmetic."""
    if target == "udp":
        import struct as s

        values = [float("nan"), float("inf"), 1e300, -1e300, 5e-324, 0.0, 1.0]
        return [
            b"IRRT",
            b"\x01",
            b"\x02",
            b"\x04",  # version 2's "reply with the contact force"
            b"\x07",
            b"\x06",
            *(s.pack("<d", v) for v in values),
            s.pack("<I", 0xFFFFFFFF),
        ]
    return [w.encode() for w in _WORDS[target] + _NUMBERS]


def write_dictionary(target: str, path: str) -> str:
    """Writes ``target``'s dictionary in libFuzzer's format; returns ``path``."""
    with open(path, "w", encoding="ascii") as fh:
        for i, word in enumerate(dictionary(target)):
            fh.write(f'w{i}="' + "".join(f"\\x{b:02x}" for b in word) + '"\n')
    return path
