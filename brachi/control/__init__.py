"""Feed-forward control: primitive splines and the trajectory equations (numpy/scipy only)."""

from brachi.control.coefficients import resolve_coefficients
from brachi.control.spline import Primitive
from brachi.control.trajectory import (
    ONSET_MARGIN,
    SetPoints,
    amplitude,
    behaviour_primitive,
    behaviour_trajectory,
    coefficient_product,
    desired_trajectories,
    joint_sources,
    moved_onset,
    timing_range,
    timing_warp,
)

__all__ = [
    "ONSET_MARGIN",
    "Primitive",
    "SetPoints",
    "amplitude",
    "behaviour_primitive",
    "behaviour_trajectory",
    "coefficient_product",
    "desired_trajectories",
    "joint_sources",
    "moved_onset",
    "resolve_coefficients",
    "timing_range",
    "timing_warp",
]
