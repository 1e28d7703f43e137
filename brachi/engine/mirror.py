"""The left/right mirror image of a move: joint and marker names, and the indices' specs.

A move by the right hand is the left-hand move mirrored across x = 0: the sides swap and
x components change sign.
"""

from __future__ import annotations

from brachi.config.models import IndexSpec

__all__ = ["OTHER", "mirror_flips", "mirror_spec", "mirrored"]

OTHER = {"l": "r", "r": "l"}


def mirrored(name: str) -> str:
    """The left/right twin of a joint or marker name (unchanged when it has no side)."""
    for a, b in (("_l", "_r"), ("_r", "_l")):
        if name.endswith(a):
            return name[: -len(a)] + b
    return name



def mirror_flips(spec: IndexSpec) -> bool:
    """Whether the left/right mirror image of a motion has this index's sign flipped."""
    return (spec.kind == "angle" and "x" in spec.axes) or (
        spec.kind == "deviation" and spec.axes == "x")


def mirror_spec(spec: IndexSpec) -> IndexSpec:
    """The index of the left/right mirror image: a mirror across x = 0 swaps the sides'
    markers, flips x components (a reference's too) and the sense of angles in planes
    containing x (not of a normal_angle: a line angle, it keeps its value)."""
    of = [mirrored(o) for o in spec.of] if isinstance(spec.of, list) else mirrored(spec.of)
    update: dict = {"of": of}
    if spec.kind in ("angle", "normal_angle") and "x" in spec.axes:
        x, y, z = spec.reference
        update["reference"] = [-x, y, z]
    if mirror_flips(spec):
        update["target"] = -spec.target
    return spec.model_copy(update=update)

