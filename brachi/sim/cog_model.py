"""The tracker's centre-of-gravity model, derived from the compiled robot.

`cog_model` reads the Gorilla Robot II model at its design pose (qpos0: arms straight up, legs
straight down) and returns a `brachi.measure.tracking.CogModel` built on the paper's assumptions:

- the supporting (grasping) arm's elbow is straight: the whole arm (upper arm, forearm, hand)
  is one segment from its hand marker to its shoulder marker;
- the free arm is two segments: upper arm (shoulder -> elbow) and forearm + hand
  (elbow -> hand);
- trunk + head is one segment, pelvis -> neck (both markers sit on the torso);
- both legs move together: the left leg is thigh (pelvis -> knee_l) and shank + foot
  (knee_l -> ankle_l); the right leg is the left translated along shoulder_l -> shoulder_r by
  the hips' lateral spacing.

Hip point: the robot carries no hip marker, so the thigh runs from the pelvis marker (torso
centre line, 2 cm above the hip axes) to the knee. Hip pitch moves the knee in the yz plane
about the hip, and the pelvis -> knee line stays within about 2 cm of the thigh's centre;
the lateral part of the error (the thigh centre lies at 60 % of the way from pelvis to knee,
not on the hip's x) costs about 5 mm of the whole-body estimate at qpos0.

Each segment's mass is the sum of its bodies' `body_mass` (kg), and its `frac` the projection
of their joint centre of mass (`xipos`, mass-weighted) onto the line between its markers at
qpos0, clipped to [0, 1] (a no-op for this robot).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from brachi.assets import cog_layout
from brachi.measure.tracking import DERIVED_POINTS, CogModel, Mirror, Segment

__all__ = ["cog_model", "robot_com"]

def robot_com(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> np.ndarray:
    """True centre of mass (m, world) of the robot: the subtree of its torso body.

    Needs positions computed beyond `mj_kinematics` (`mj_fwdPosition` or `mj_forward`)."""
    return data.subtree_com[model.body(prefix + "torso").id].copy()


def cog_model(model: mujoco.MjModel, free_hand: str, *, prefix: str = "") -> CogModel:
    """The tracker's centre-of-gravity model for the robot in `model`.

    free_hand: "left" or "right", the hand that reaches for the target bar (the other one
    supports the body). prefix: the name prefix of the robot's bodies and sites in `model`
    (e.g. "gorilla_ii/" when dm_control attached it); the returned model uses bare marker
    names. Raises ValueError if a robot body with mass is left out of every segment.
    """
    layout = cog_layout(free_hand)
    pose = _DesignPose(model, prefix)
    segments = tuple(pose.segment(a, b, bodies) for a, b, bodies in layout.segments)
    # Legs: the left leg's markers place both; each copy carries the mean of the two legs.
    legs = tuple(pose.segment(a, b, left, pose.mean_mass((left, right)))
                 for a, b, left, right in layout.legs)
    lateral = pose.site(layout.lateral[1]) - pose.site(layout.lateral[0])
    lateral /= np.linalg.norm(lateral)
    left_leg = pose.com_of([b for leg in layout.legs for b in leg[2]])[1]
    right_leg = pose.com_of([b for leg in layout.legs for b in leg[3]])[1]
    mirror = Mirror(segments=legs, offset=float(np.dot(right_leg - left_leg, lateral)))

    covered = set(pose.body_ids([b for seg in layout.segments for b in seg[2]]))
    covered |= set(pose.body_ids([b for leg in layout.legs for b in (*leg[2], *leg[3])]))
    _check_covered(model, model.body(prefix + "torso").id, covered)
    return CogModel(segments=segments, mirror=mirror)


class _DesignPose:
    """The robot's markers and bodies at qpos0, read for the segments of the model."""

    def __init__(self, model: mujoco.MjModel, prefix: str) -> None:
        self.model, self.prefix = model, prefix
        self.data = mujoco.MjData(model)
        self.data.qpos[:] = model.qpos0
        mujoco.mj_kinematics(model, self.data)

    def site(self, name: str) -> np.ndarray:
        if name in DERIVED_POINTS:
            p, q = DERIVED_POINTS[name]
            return 0.5 * (self.site(p) + self.site(q))
        return self.data.site(self.prefix + name).xpos.copy()

    def body_ids(self, bodies: Sequence[str]) -> list[int]:
        return [self.model.body(self.prefix + b).id for b in bodies]

    def com_of(self, bodies: Sequence[str]) -> tuple[float, np.ndarray]:
        ids = self.body_ids(bodies)
        mass = self.model.body_mass[ids]
        total = float(mass.sum())
        if total <= 0:
            raise ValueError(f"bodies {list(bodies)} have no mass")
        return total, (mass[:, None] * self.data.xipos[ids]).sum(axis=0) / total

    def mean_mass(self, pair: tuple[list[str], list[str]]) -> float:
        return 0.5 * (self.com_of(pair[0])[0] + self.com_of(pair[1])[0])

    def segment(self, a: str, b: str, bodies: Sequence[str],
                mass: float | None = None) -> Segment:
        m, c = self.com_of(bodies)
        pa, pb = self.site(a), self.site(b)
        d = pb - pa
        frac = float(np.clip(np.dot(c - pa, d) / np.dot(d, d), 0.0, 1.0))
        return Segment(a=a, b=b, mass=m if mass is None else mass, frac=frac)


def _check_covered(model: mujoco.MjModel, root: int, covered: set[int]) -> None:
    """Raise ValueError for a body with mass under `root` that no segment covers."""
    for b in range(model.nbody):
        if _in_subtree(model, b, root) and b not in covered and model.body_mass[b] > 0:
            raise ValueError(
                f"body {model.body(b).name!r} ({model.body_mass[b]:.3f} kg) is in no segment "
                "of the centre-of-gravity model"
            )


def _in_subtree(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body != root and body != 0:
        body = int(model.body_parentid[body])
    return body == root
