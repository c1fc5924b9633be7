"""The interactive viewer (viser, in a browser): ``irrt interact``.

:class:`InteractiveApp` runs a live I-RRT session with a device and shows
it: the scene, the user's object and gizmo, the tree, ``Fa``, the sampling
ellipse, the user's trace, the goal and, once solved, the path. One concept
per module: :mod:`.scene`, :mod:`.tree`, :mod:`.forces`, :mod:`.panel`,
:mod:`.readout`, :mod:`.playback`, :mod:`.app`, and :mod:`.browser` (driving
the viewer from headless Chromium, for the tests and :mod:`.measure`).
"""

from __future__ import annotations

from irrt.viewer.app import InteractiveApp
from irrt.viewer.config import AppConfig, check_port

__all__ = ["AppConfig", "InteractiveApp", "check_port"]
