"""Reading and writing irrt's input files: meshes, OMPL.app ``.cfg`` problems, ``.path`` files.

Each concept is its own module, imported on use (so that, e.g., reading a path
file does not import trimesh): :mod:`irrt.io.mesh` (:func:`~irrt.io.mesh.load_mesh`),
:mod:`irrt.io.collada` (COLLADA as assimp imports it), :mod:`irrt.io.cfg`
(:func:`~irrt.io.cfg.read_cfg`, :func:`~irrt.io.cfg.load_cfg_geometry`) and
:mod:`irrt.io.pathfile` (:func:`~irrt.io.pathfile.read_path`, :func:`~irrt.io.pathfile.write_path`).
"""
