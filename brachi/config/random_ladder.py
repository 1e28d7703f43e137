"""Random ladders: seeded irregular ladders within an envelope of gaps and rises.

`random_ladder(seed)` is a pure function of its arguments (numpy's default generator seeded
with `seed`): bar 0 at (y, z) = (0, height); each next bar a gap ~ U(gaps) further along y
and a rise ~ U(max(-rise, -band - h), min(rise, band - h)) up, where h is the current bar's
height above the first's, so every bar stays within +-band of the first; y and z rounded to
the mm. The gap is drawn before the rise, bar after bar.

    brachi ladder random --seed 3 --bars 12 --gaps 0.30:0.50 --rise 0.08 --out ladder.yaml

writes a ladder file (`ladder:` alone, `ladder_yaml`) that `brachi learn SCENARIO --ladder
FILE` learns in place and `brachi replay --ladder FILE` crosses. Units: m.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from brachi.config.ladder import GAP_RANGE, LadderSpec

__all__ = ["HEIGHT_RANGE", "ladder_yaml", "random_ladder"]

HEIGHT_RANGE = (1.2, 10.0)  # m: LadderSpec's bar heights (above 1.2, at most 10)


def _number(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{name}: a finite number (m), got {value!r}")
    return float(value)


def random_ladder(seed: int, bars: int = 12, gaps: tuple[float, float] = (0.30, 0.50),
                  rise: float = 0.08, band: float = 0.08, height: float = 2.0) -> LadderSpec:
    """A random ladder of `bars` bars (see the module's doc): gaps (m) ~ U(gaps), each rise
    (m) within +-`rise` and every bar within +-`band` of the first, at `height` (m); the
    robot starts at bar 0 and the first move's target is bar 1. ValueError for arguments
    out of range."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed: a whole number >= 0, got {seed!r}")
    if isinstance(bars, bool) or not isinstance(bars, int | np.integer) or not 2 <= bars <= 64:
        raise ValueError(f"bars: a whole number of bars from 2 to 64, got {bars!r}")
    if not isinstance(gaps, Sequence) or len(gaps) != 2:
        raise ValueError(f"gaps: (low, high) in m, got {gaps!r}")
    low, high = (_number(f"gaps[{i}]", g) for i, g in enumerate(gaps))
    if not GAP_RANGE[0] <= low <= high <= GAP_RANGE[1]:
        raise ValueError(f"gaps: ({low:g}, {high:g}) m must have low <= high, both within "
                         f"{GAP_RANGE[0]:g}-{GAP_RANGE[1]:g} m (a ladder's gaps)")
    rise, band, height = (_number(n, v) for n, v in
                          (("rise", rise), ("band", band), ("height", height)))
    if rise < 0 or band < 0:
        raise ValueError(f"rise and band: m, at least 0, got rise {rise:g}, band {band:g}")
    if not HEIGHT_RANGE[0] < height - band and height + band <= HEIGHT_RANGE[1]:
        raise ValueError(f"height +- band: {height - band:g}-{height + band:g} m must lie "
                         f"above {HEIGHT_RANGE[0]:g} and at most {HEIGHT_RANGE[1]:g} m")
    rng = np.random.default_rng(int(seed))
    y, z = 0.0, round(height, 3)
    axes = [(y, z)]
    for _ in range(int(bars) - 1):
        gap = rng.uniform(low, high)
        h = z - height
        up = rng.uniform(max(-rise, -band - h), min(rise, band - h))
        y = round(y + gap, 3)
        # held within the band (rounding can cross it only when height or band is not whole mm)
        z = round(min(max(z + up, height - band), height + band), 3)
        axes.append((y, z))
    return LadderSpec(bars=[{"y": a, "z": b} for a, b in axes], start=0, target=1)


def ladder_yaml(ladder: LadderSpec, comment: str = "") -> str:
    """A ladder file (`ladder:` alone) of a bar-by-bar ladder, one bar a line, each with its
    gap and rise from the bar before as a comment."""
    lines = [f"# {line}" for line in comment.splitlines()]
    lines += ["ladder:", "  bars:"]
    axes = ladder.axes
    for i, (y, z) in enumerate(axes):
        note = "" if i == 0 else (f"    # gap {y - axes[i - 1][0]:.3f}, "
                                  f"rise {z - axes[i - 1][1]:+.3f}")
        lines.append(f"    - {{y: {y:.3f}, z: {z:.3f}}}{note}")
    lines += [f"  radius: {ladder.radius:g}", f"  start: {ladder.start}",
              f"  target: {ladder.target}"]
    return "\n".join(lines) + "\n"
