"""Triangle-mesh primitives irrt builds its own scenes from."""

from irrt.geometry.primitives import TriangleMesh, box, merge, transformed

__all__ = ["TriangleMesh", "box", "merge", "transformed"]
