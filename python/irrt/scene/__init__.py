"""Scenes: the editable description of a planning problem, and its file format.

:class:`Scene` (robot and obstacle :class:`Part` lists, space, bounds, start,
goal, named user paths) is read from a ``.toml`` scene file
(:func:`read_scene`), written back (:func:`write_scene`), exported as an
OMPL.app problem (:func:`export_ompl`), rendered to a PNG
(:func:`render_scene`) and turned into a native problem
(:meth:`Scene.problem`). One concept per module, each above the model:
:mod:`~irrt.scene.parts`, :mod:`~irrt.scene.model`,
:mod:`~irrt.scene.tomlfile`, :mod:`~irrt.scene.export`,
:mod:`~irrt.scene.render`. The built-in scenes live in :mod:`irrt.scenes`;
:func:`irrt.load_scene` resolves a name or a file to a scene.
"""

from irrt.scene.export import export_ompl
from irrt.scene.model import Scene
from irrt.scene.parts import Part, PartError, box_part, cylinder_part, extrusion_part, sized_box
from irrt.scene.render import render_scene
from irrt.scene.tomlfile import read_scene, write_scene

__all__ = [
    "Part",
    "PartError",
    "Scene",
    "box_part",
    "cylinder_part",
    "export_ompl",
    "extrusion_part",
    "read_scene",
    "render_scene",
    "sized_box",
    "write_scene",
]
