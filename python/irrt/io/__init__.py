"""Reading and writing irrt's input files: meshes, OMPL.app ``.cfg`` problems, ``.path`` files.

Each concept is its own module, imported on use: :mod:`irrt.io.mesh`
(:func:`~irrt.io.mesh.load_mesh`: meshes as OMPL.app's loader sees them),
:mod:`irrt.io.assimp` (the ctypes binding to the pinned libassimp),
:mod:`irrt.io.isolated` (a function run in a forked child, so a crash of
native code on a bad file cannot end the caller), :mod:`irrt.io.cfg`
(:func:`~irrt.io.cfg.read_cfg`, :func:`~irrt.io.cfg.load_cfg_geometry`) and
:mod:`irrt.io.pathfile` (:func:`~irrt.io.pathfile.read_path`, :func:`~irrt.io.pathfile.write_path`).
docs/meshes.md describes the mesh pipeline and how assimp 6.0.5 compares with OMPL.app's 5.2.5.
"""
