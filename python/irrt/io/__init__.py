"""Reading and writing irrt's input files: meshes, OMPL.app ``.cfg`` problems, ``.path`` files.

Each concept is its own module, imported on use (so that, e.g., reading a path
file does not import trimesh): :mod:`irrt.io.mesh` (:func:`~irrt.io.mesh.load_mesh`),
:mod:`irrt.io.collada` (COLLADA as assimp imports it), :mod:`irrt.io.cfg`
(:func:`~irrt.io.cfg.read_cfg`, :func:`~irrt.io.cfg.load_cfg_geometry`) and
:mod:`irrt.io.pathfile` (:func:`~irrt.io.pathfile.read_path`, :func:`~irrt.io.pathfile.write_path`).

The modules behind :mod:`~irrt.io.mesh` and :mod:`~irrt.io.collada` each
reproduce one part of assimp: :mod:`~irrt.io.collada_xml` (XML access and
fast_atof numbers), :mod:`~irrt.io.collada_geometry` (sources, per-corner
vertices), :mod:`~irrt.io.assimp_scene` (aiScene/aiMesh/aiNode),
:mod:`~irrt.io.assimp_math` (float32 libm, matrices, vectors) and the
post-processing steps :mod:`~irrt.io.assimp_graph` (OptimizeGraph,
SortByPType), :mod:`~irrt.io.assimp_triangulate` (Triangulate) and
:mod:`~irrt.io.assimp_vertices` (GenNormals, JoinIdenticalVertices).
"""
