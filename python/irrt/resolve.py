"""The one resolver: what a problem spec (a built-in scene name, a ``.cfg`` or a ``.toml`` file) names.

Every command, the experiments, the viewer and saved sessions resolve a spec here, with one
precedence (docs/scenes.md):

1. a spec ending in ``.cfg`` is an OMPL.app problem file, one ending in ``.toml`` a scene file;
2. otherwise a built-in scene name (``irrt scene list``) is that scene — a file of the same name
   in the working directory does not shadow it;
3. anything else is an :class:`~irrt.errors.InputError`: an existing file of another kind is
   refused as unsupported, a missing one is named together with the built-in scenes.

:func:`load` gives the :class:`~irrt.problem.Problem`, :func:`load_scene` the editable
:class:`~irrt.scene.Scene` of the same spec; :func:`load_session` a saved session on the problem
its file names; :func:`user_path` a user path given by name or as a ``.path`` file.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Literal

import numpy as np

from irrt import scenes
from irrt.errors import InputError
from irrt.interactive import Session
from irrt.problem import Problem
from irrt.scene import Scene, read_scene
from irrt.session_file import problem_source
from irrt.session_file import read as read_session

Kind = Literal["cfg", "toml", "builtin"]


@dataclass(frozen=True)
class Source:
    """What a spec names: ``kind`` and the file path or built-in name ``spec``."""

    kind: Kind
    spec: str


def resolve(spec: str | os.PathLike[str]) -> Source:
    """The source ``spec`` names, by the precedence above (InputError naming it when none)."""
    text = os.fspath(spec)
    if text.endswith(".cfg"):
        return Source("cfg", text)
    if text.endswith(".toml"):
        return Source("toml", text)
    if text in scenes.names():
        return Source("builtin", text)
    if os.path.exists(text):
        raise InputError("unsupported problem file (expected a .cfg or .toml file)", file=text)
    raise InputError(
        f"no such problem file or built-in scene (built-in: {', '.join(scenes.names())})",
        file=text,
    )


def load(spec: str | os.PathLike[str]) -> Problem:
    """The problem ``spec`` names: a ``.cfg`` (OMPL.app's semantics), a ``.toml`` scene, a built-in."""
    source = resolve(spec)
    if source.kind == "cfg":
        return Problem.from_cfg(source.spec)
    if source.kind == "toml":
        return read_scene(source.spec).problem()
    return scenes.build(source.spec)


def load_scene(spec: str | os.PathLike[str]) -> Scene:
    """The editable scene ``spec`` names (to render, save or export); a ``.cfg`` gives mesh parts."""
    source = resolve(spec)
    if source.kind == "cfg":
        return Scene.from_cfg(source.spec)
    if source.kind == "toml":
        return read_scene(source.spec)
    return scenes.scene(source.spec)


def load_session(
    path: str | os.PathLike[str],
    problem: Problem | None = None,
    *,
    time_limit: float | None = None,
    max_iterations: int | None = None,
    max_nodes: int | None = None,
    live_user: bool = False,
    threads: int | None = None,
) -> Session:
    """:meth:`irrt.Session.load`, on the problem the file names (its built-in scene or problem file)
    unless ``problem`` is given; a file whose problem cannot be found raises SessionFileError."""
    saved = read_session(path)  # once: it names the problem, and it is the session
    if problem is None:
        problem = load(problem_source(saved))
    return Session.from_saved(
        saved,
        problem,
        time_limit=time_limit,
        max_iterations=max_iterations,
        max_nodes=max_nodes,
        live_user=live_user,
        threads=threads,
    )


def user_path(problem: Problem, spec: str) -> np.ndarray:
    """The problem's user path named ``spec``, else the ``.path`` file ``spec``."""
    from irrt.io.pathfile import read_path

    if spec in problem.user_paths:
        return problem.user_paths[spec]
    if os.path.exists(spec):
        return read_path(spec, problem.space)
    known = ", ".join(problem.user_paths) or "none"
    raise InputError(
        f"no such file or named user path (this problem's: {known})", file=spec, field="--user-path"
    )
