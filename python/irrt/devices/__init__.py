"""User input devices for interactive sessions (DESIGN.md §3; docs/devices.md).

One interface (:class:`Device`): pose and optional force in, ``Fa`` out,
through a :class:`UserLink` to the running planner. Four devices:

- ``viewer`` — the browser's transform gizmo and keys (:mod:`.viewer`);
- ``autopilot`` — a simulated user on one of the scene's named paths (:mod:`.autopilot`);
- ``spacemouse`` — a 3Dconnexion SpaceMouse via ``pyspacemouse`` (:mod:`.spacemouse`);
- ``udp`` — a local binary protocol for external drivers such as a haptic arm (:mod:`.udp`).
"""

from __future__ import annotations

from dataclasses import dataclass

from irrt.devices.base import Device, TickerDevice
from irrt.devices.link import LinkSample, UserLink
from irrt.devices.metric import Metric, VelocityForce
from irrt.errors import InputError
from irrt.problem import Problem

DEVICES = ("viewer", "autopilot", "spacemouse", "udp")


@dataclass(frozen=True)
class DeviceOptions:
    """The command line's device settings (``irrt interact --help``); ``None``: a scene-scaled default."""

    autopilot_path: str | None = None
    autopilot_speed: float | None = None
    autopilot_leash: float | None = None
    udp_host: str = "127.0.0.1"
    #: Let ``udp_host`` be an address other machines reach (``--allow-remote``; see :mod:`irrt.listen`).
    allow_remote: bool = False
    udp_port: int = 5005
    force_gain: float = 1.0
    spacemouse_speed: float | None = None
    spacemouse_turn: float = 1.0


def default_speed(problem: Problem) -> float:
    """2 % of the space's extent per second: a careful user's pace in the scene's units."""
    return 0.02 * problem.maximum_extent


def make_device(
    name: str, problem: Problem, metric: Metric, options: DeviceOptions = DeviceOptions()
) -> Device:
    """The device called ``name`` for ``problem``, or one clear InputError."""
    if name == "viewer":
        from irrt.devices.viewer import ViewerDevice

        return ViewerDevice(metric, problem.start, step=0.01 * problem.maximum_extent)
    if name == "autopilot":
        from irrt.devices.autopilot import AutopilotDevice

        if not problem.user_paths:
            raise InputError(
                f"problem {problem.name!r} has no named user path to follow",
                field="--device autopilot",
            )
        path_name = options.autopilot_path or next(iter(problem.user_paths))
        if path_name not in problem.user_paths:
            raise InputError(
                f"no user path {path_name!r} (this problem's: {', '.join(problem.user_paths)})",
                field="--autopilot-path",
            )
        speed = (
            options.autopilot_speed
            if options.autopilot_speed is not None
            else default_speed(problem)
        )
        return AutopilotDevice(
            problem,
            problem.user_paths[path_name],
            speed,
            path_name=path_name,
            leash=options.autopilot_leash,
        )
    if name == "spacemouse":
        from irrt.devices.spacemouse import SpaceMouseDevice

        speed = (
            options.spacemouse_speed
            if options.spacemouse_speed is not None
            else 2.0 * default_speed(problem)
        )
        return SpaceMouseDevice(
            metric, problem.start, problem.bounds, max_speed=speed, max_turn=options.spacemouse_turn
        )
    if name == "udp":
        from irrt.devices.udp import UdpDevice

        return UdpDevice(metric.state_len, metric.dimension, host=options.udp_host, port=options.udp_port, gain=options.force_gain,
                         allow_remote=options.allow_remote)  # fmt: skip
    raise InputError(f"unknown device {name!r} (known: {', '.join(DEVICES)})", field="--device")


__all__ = [
    "DEVICES",
    "Device",
    "DeviceOptions",
    "LinkSample",
    "Metric",
    "TickerDevice",
    "UserLink",
    "VelocityForce",
    "default_speed",
    "make_device",
]
