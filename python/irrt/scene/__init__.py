"""Scenes: the editable description of a planning problem, and its file format.

:class:`Scene` (robot and obstacle :class:`Part` lists, space, bounds, start,
goal, named user paths) is loaded from a ``.toml`` scene file or a built-in
name (:meth:`Scene.load`), saved back (:meth:`Scene.save`), exported as an
OMPL.app problem (:meth:`Scene.export_ompl`), rendered to a PNG
(:meth:`Scene.render`) and turned into a native problem
(:meth:`Scene.problem`). One concept per module: :mod:`~irrt.scene.parts`,
:mod:`~irrt.scene.model`, :mod:`~irrt.scene.tomlfile`,
:mod:`~irrt.scene.export`, :mod:`~irrt.scene.render`. The built-in scenes
themselves live in :mod:`irrt.scenes`.
"""

from irrt.scene.model import Scene
from irrt.scene.parts import Part, PartError, box_part, cylinder_part, extrusion_part, sized_box

__all__ = ["Part", "PartError", "Scene", "box_part", "cylinder_part", "extrusion_part", "sized_box"]
