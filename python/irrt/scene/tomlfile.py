"""The ``.toml`` scene file: reading (strict, one-line errors) and writing (exact round trip).

The format is documented with a complete example in ``docs/scenes.md``.
Reading rejects what a typo would silently change: an unknown key, a
missing required key, a value of the wrong type or size, a degenerate
primitive, a missing or unreadable mesh, start or goal outside the bounds
or in collision, a user path of the wrong width. Each raises
:class:`~irrt.errors.InputError` naming the scene file and the key
(``obstacles[2].radius``). Writing emits exactly what reading accepts, with
floats in shortest round-trip form, so save-then-load gives equal states.
"""

from __future__ import annotations

import json
import math
import os
import tomllib
from typing import Any

import numpy as np

from irrt.errors import InputError, MeshError
from irrt.geometry import merge
from irrt.limits import MAX_COORDINATE, MIN_COORDINATE, coordinates_in_range
from irrt.scene.cadframe import CadFrame
from irrt.scene.model import LAYOUT, STATE_LEN, Scene
from irrt.scene.parts import Part, PartError

TOP_KEYS = ("name", "description", "space", "start", "goal", "rotation_weight", "resolution", "goal_threshold",
            "bounds", "robot", "obstacles", "user_paths", "cad")  # fmt: skip
DEFAULT_RESOLUTION = 0.01
DEFAULT_GOAL_THRESHOLD = 1e-6


# ------------------------------------------------------------------ reading
def read_scene(path: str | os.PathLike[str]) -> Scene:
    """Read, check and return the scene in ``path`` (its native problem is built to check start and goal)."""
    name = os.fspath(path)
    try:
        with open(name, "rb") as fh:
            doc = tomllib.load(fh)
    except FileNotFoundError:
        raise InputError("no such scene file", file=name) from None
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"not valid TOML: {e}", file=name) from None
    except UnicodeDecodeError as e:
        raise InputError(f"not UTF-8 text: {e}", file=name) from None
    except (OSError, ValueError) as e:  # ValueError: a NUL in the name
        raise InputError(
            f"cannot read scene file: {getattr(e, 'strerror', None) or e}", file=name
        ) from None
    base = os.path.dirname(os.path.abspath(name))

    def fail(field: str, message: str) -> InputError:
        return InputError(message, file=name, field=field)

    for key in doc:
        if key not in TOP_KEYS:
            raise fail(key, f"unknown key (allowed: {', '.join(TOP_KEYS)})")
    space = doc.get("space")
    if (
        not isinstance(space, str) or space not in STATE_LEN
    ):  # a table or an array is no space (nor hashable)
        raise fail(
            "space",
            f'must be "se2" or "se3", got {space!r}'
            if "space" in doc
            else 'missing ("se2" or "se3")',
        )
    dims = 2 if space == "se2" else 3
    bounds = doc.get("bounds")
    if not isinstance(bounds, dict):
        raise fail("bounds", "missing table [bounds] with low = [...] and high = [...]")
    for key in bounds:
        if key not in ("low", "high"):
            raise fail(f"bounds.{key}", "unknown key (allowed: low, high)")
    low = _numbers(bounds.get("low"), dims, "bounds.low", fail)
    high = _numbers(bounds.get("high"), dims, "bounds.high", fail)
    start = np.array(_numbers(doc.get("start"), STATE_LEN[space], "start", fail, LAYOUT[space]))
    goal = np.array(_numbers(doc.get("goal"), STATE_LEN[space], "goal", fail, LAYOUT[space]))

    robot = _parts(doc.get("robot"), "robot", base, fail, required=True)
    obstacles = _parts(doc.get("obstacles", []), "obstacles", base, fail, required=False)
    user_paths = _user_paths(doc.get("user_paths", {}), space, base, fail)
    cad = None
    if "cad" in doc:
        try:
            cad = CadFrame.from_table(doc["cad"])
        except ValueError as e:
            raise fail(e.args[1], e.args[0]) from None
    scene = Scene(
        name=_string(doc.get("name", os.path.splitext(os.path.basename(name))[0]), "name", fail),
        space=space,
        bounds_low=low,
        bounds_high=high,
        start=start,
        goal=goal,
        robot=robot,
        obstacles=obstacles,
        user_paths=user_paths,
        description=_string(doc.get("description", ""), "description", fail),
        rotation_weight=_optional_number(doc, "rotation_weight", fail),
        resolution=_number(doc, "resolution", fail, DEFAULT_RESOLUTION),
        goal_threshold=_number(doc, "goal_threshold", fail, DEFAULT_GOAL_THRESHOLD),
        source=name,
        cad=cad,
    )
    scene._cache["robot"] = _meshes(robot, "robot", fail)
    scene._cache["env"] = _meshes(obstacles, "obstacles", fail)
    scene.problem()  # start/goal in bounds and free, user-path widths: InputError naming the field
    return scene


def _numbers(
    value: Any, n: int, field: str, fail: Any, layout: str | None = None
) -> tuple[float, ...]:
    what = f"{n} numbers" + (f" ({layout})" if layout else "")
    if value is None:
        raise fail(field, f"missing ({what})")
    if not isinstance(value, list) or len(value) != n:
        raise fail(field, f"must be a list of {what}, got {value!r}")
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise fail(field, f"must be a list of {what}, all finite, got {value!r}")
    return tuple(float(v) for v in value)


def _string(value: Any, field: str, fail: Any) -> str:
    if not isinstance(value, str):
        raise fail(field, f"must be a string, got {value!r}")
    return value


def _number(doc: dict[str, Any], key: str, fail: Any, default: float) -> float:
    v = _optional_number(doc, key, fail)
    return default if v is None else v


def _optional_number(doc: dict[str, Any], key: str, fail: Any) -> float | None:
    if key not in doc:
        return None
    v = doc[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise fail(key, f"must be a finite number, got {v!r}")
    return float(v)


def _parts(value: Any, key: str, base: str, fail: Any, required: bool) -> list[Part]:
    if value is None and required:
        raise fail(key, f"missing: at least one [[{key}]] table (a primitive or a mesh file)")
    if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
        raise fail(key, f"must be an array of tables ([[{key}]])")
    if required and not value:
        raise fail(key, f"needs at least one [[{key}]] table")
    parts = []
    for i, table in enumerate(value):
        try:
            parts.append(Part.make(table, base))
        except PartError as e:
            raise fail(f"{key}[{i}].{e.key}", e.message) from None
    return parts


def _meshes(parts: list[Part], key: str, fail: Any) -> tuple[np.ndarray, np.ndarray]:
    """Every part's triangles (mesh files read once, here), or the error naming the part."""
    meshes = []
    for i, part in enumerate(parts):
        try:
            meshes.append(part.mesh())
        except MeshError as e:
            raise fail(f"{key}[{i}].file", f"{e.message}: {e.file}") from None
        except PartError as e:
            raise fail(f"{key}[{i}].{e.key}", e.message) from None
        if not coordinates_in_range(
            meshes[-1][0]
        ):  # sized, scaled or placed out of the collision checker's range
            raise fail(f"{key}[{i}]", f"its vertices reach {np.abs(meshes[-1][0]).max():g}, or a nonzero coordinate below "
                                      f"{MIN_COORDINATE:g}: coordinates must be within ±{MAX_COORDINATE:g}")  # fmt: skip
    return merge(meshes)


def _user_paths(value: Any, space: str, base: str, fail: Any) -> dict[str, np.ndarray]:
    from irrt.io.pathfile import read_path

    if not isinstance(value, dict):
        raise fail("user_paths", 'must be a table: NAME = "file.path" or NAME = [[state], ...]')
    out: dict[str, np.ndarray] = {}
    n = STATE_LEN[space]
    for key, v in value.items():
        field = f"user_paths.{key}"
        if isinstance(v, str):
            file = v if os.path.isabs(v) else os.path.join(base, v)
            try:
                out[key] = read_path(file, space)
            except InputError as e:
                where = f" ({e.field})" if e.field else ""
                raise fail(field, f"{e.message}{where}: {e.file or file}") from None
        elif isinstance(v, list) and v and all(isinstance(row, list) for row in v):
            out[key] = np.array([_numbers(row, n, field, fail, LAYOUT[space]) for row in v])
        else:
            raise fail(
                field, f"must be a .path file name or a non-empty list of states ({LAYOUT[space]})"
            )
    return out


# ------------------------------------------------------------------ writing
def write_scene(
    scene: Scene, path: str | os.PathLike[str], *, user_path_files: bool = False
) -> None:
    """Write ``scene`` as a ``.toml`` file that :func:`read_scene` reads back (see docs/scenes.md).

    With ``user_path_files`` each user path goes to ``STEM_<path>.path``
    beside it instead of inline. Mesh parts keep their file names,
    rewritten relative to the new file's folder.
    """
    name = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(name))
    stem = os.path.splitext(os.path.basename(name))[0]
    lines = [f"# irrt scene file (docs/scenes.md). States: {LAYOUT[scene.space]}; angles in radians.",
             f"name = {_value(scene.name)}"]  # fmt: skip
    if scene.description:
        lines.append(f"description = {_value(scene.description)}")
    lines += [
        f"space = {_value(scene.space)}",
        f"start = {_value(scene.start)}",
        f"goal = {_value(scene.goal)}",
    ]
    if scene.rotation_weight is not None:
        lines.append(f"rotation_weight = {_value(scene.rotation_weight)}")
    if scene.resolution != DEFAULT_RESOLUTION:
        lines.append(f"resolution = {_value(scene.resolution)}")
    if scene.goal_threshold != DEFAULT_GOAL_THRESHOLD:
        lines.append(f"goal_threshold = {_value(scene.goal_threshold)}")
    lines += [
        "",
        "[bounds]",
        f"low = {_value(scene.bounds_low)}",
        f"high = {_value(scene.bounds_high)}",
    ]
    for key, parts in (("robot", scene.robot), ("obstacles", scene.obstacles)):
        for part in parts:
            lines += ["", f"[[{key}]]"]
            table = part.to_table()
            if part.kind == "mesh":
                table["file"] = os.path.relpath(part.mesh_path(), folder)
            lines += [f"{k} = {_value(v)}" for k, v in table.items()]
    if scene.cad is not None:
        lines += ["", "[cad]"] + [f"{k} = {_value(v)}" for k, v in scene.cad.to_table().items()]
    if scene.user_paths:
        lines += ["", "[user_paths]"]
        for key, states in scene.user_paths.items():
            if user_path_files:
                from irrt.io.pathfile import write_path

                from irrt.scene.export import file_stem

                file = f"{stem}_{file_stem(key)}.path"
                write_path(os.path.join(folder, file), states)
                lines.append(f"{_key(key)} = {_value(file)}")
            else:
                lines.append(f"{_key(key)} = {_value(np.asarray(states))}")
    try:
        with open(name, "w", encoding="utf-8") as fh:
            fh.write("\n".join(lines) + "\n")
    except OSError as e:
        raise InputError(f"cannot write scene file: {e.strerror or e}", file=name) from None


def _key(key: str) -> str:
    bare = key.replace("_", "").replace("-", "").isalnum() and key.isascii()
    return key if bare else json.dumps(key)


def _value(v: Any) -> str:
    """A TOML value: strings JSON-escaped (a subset of TOML's), floats in shortest round-trip form."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(
        v, str
    ):  # JSON's escapes are TOML's; DEL is the one control character JSON leaves bare
        return json.dumps(v, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"cannot write a non-finite number ({v}) to a scene file")
        return repr(v)
    if isinstance(v, (list, tuple)):
        items = [_value(x) for x in v]
        if len(items) > 8 and isinstance(v[0], (list, tuple)):
            return "[\n    " + ",\n    ".join(items) + ",\n]"  # one row a line: polygons, paths
        return "[" + ", ".join(items) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to a scene file")
