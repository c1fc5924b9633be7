"""Argument types shared by the commands."""

from __future__ import annotations

import argparse
import math


def number(kind: type, *, positive: bool = False, unit: bool = False):
    """An argparse type that rejects NaN/inf and, optionally, non-positive or non-[0, 1] values."""

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        if isinstance(value, float) and not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"must be finite, got {text}")
        if positive and value <= 0:
            raise argparse.ArgumentTypeError(f"must be positive, got {text}")
        if unit and not 0 <= value <= 1:
            raise argparse.ArgumentTypeError(f"must be in [0, 1], got {text}")
        if kind is int and value < 0:
            raise argparse.ArgumentTypeError(f"must be non-negative, got {text}")
        return value

    return parse
