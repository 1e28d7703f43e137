"""What the commands draw, kept apart from the commands: the behaviour tree (`tree`), two
trees side by side (`diff`), and a trial played back in MuJoCo's viewer (`player`)."""

from __future__ import annotations

import math

__all__ = ["num"]


def num(value: float | None, signed: bool = True) -> str:
    """Three decimals, '-' for a missing or non-finite value."""
    if value is None or not math.isfinite(value):
        return "-"
    return f"{value:+.3f}" if signed else f"{value:.3f}"
