"""A fake HID device under the real pyspacemouse, for the SpaceMouse tests."""

from __future__ import annotations

from types import SimpleNamespace


def x_report(value: int) -> bytes:
    """A SpaceNavigator report on channel 1 (translation x, y, z as int16 little-endian): x = ``value``, 350 full scale."""
    return bytes([1]) + value.to_bytes(2, "little", signed=True) + bytes(4)


class FakeHid:
    """An easyhid device that plays raw 3Dconnexion HID reports (SpaceNavigator layout): ``reports`` in turn,
    then ``idle`` forever (b"": no new data); ``unplugged`` makes reads fail as hidapi's do for a device that is gone."""

    vendor_id, product_id = 0x46D, 0xC626
    product_string, manufacturer_string, release_number, serial_number, path = (
        "SpaceNavigator",
        "3Dconnexion",
        1,
        "",
        "/dev/hidraw-fake",
    )

    def __init__(self, reports=(), idle: bytes = b"") -> None:
        self.reports, self.idle, self.unplugged = list(reports), idle, False

    def open(self):
        pass

    def close(self):
        pass

    def set_nonblocking(self, flag):
        pass

    def read(self, size):
        if self.unplugged:
            raise OSError("read error (device disconnected)")
        return self.reports.pop(0) if self.reports else self.idle


def plug(monkeypatch, devices: list[FakeHid]) -> None:
    """pyspacemouse finds the fake devices in ``devices`` (a list the test may change: unplug, plug back in)."""
    import pyspacemouse.api as api

    monkeypatch.setattr(
        api, "Enumeration", lambda: SimpleNamespace(find=lambda: devices, device_list=devices)
    )
