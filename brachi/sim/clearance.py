"""Steps in which no contact can happen: where a rollout may skip collision detection.

Collision detection costs about an eighth of a step of this model, and in almost every step
of a trial no geom of the robot is near a bar or the floor (a held palm is 10 mm off its bar).
`Clearance` proves, from the positions and z axes of the robot's collidable geoms, that every
collidable pair is farther apart than its contact margin (by EPS):

- a moving capsule or cylinder as its axis segment and radius (a cylinder lies inside the
  capsule of its radius and half-length), any other moving geom as its bounding sphere;
- a static capsule or cylinder as the infinite line of its axis and its radius, a static
  plane as its half-space, any other static geom as its bounding sphere;
- first for all the rows at once, each moving geom's segment as the box round it over the
  rows (its distance across a line along a world axis, or to a plane or a point; the ball
  round the box for any other line); then row by row for the pairs that box leaves near.

Where that holds, MuJoCo's narrow phase finds no contact, so a step with contacts disabled
(`mjDSBL_CONTACT`) computes the same bits as one with them. It applies to a model whose
collidable pairs are each a moving geom against a static one, with no explicit pairs or
exclusions and no mocap bodies (`usable`); the engine never skips collision detection
otherwise.
"""

from __future__ import annotations

import mujoco
import numpy as np

from brachi.sim.sensors import block

EPS = 1e-6  # m: how much farther apart than its margin a pair must be to count as clear
_LINE, _PLANE, _BALL = 0, 1, 2
_GEOM = mujoco.mjtGeom
_SEGMENTS = (int(_GEOM.mjGEOM_CAPSULE), int(_GEOM.mjGEOM_CYLINDER))


class Clearance:
    """The contact-free test of one compiled model; see the module's docstring. It reads
    each moving collidable geom's position and z axis from the sensor data (the engine's
    `framepos` and `framezaxis` sensors)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.usable = False
        self.why = ""
        static = model.body_weldid[model.geom_bodyid] == 0
        moving = [g for g in range(model.ngeom) if not static[g] and _collides(model, g)]
        pairs = [(g, s) for g in moving for s in range(model.ngeom)
                 if static[s] and _compatible(model, g, s)]
        if reason := _unsupported(model, moving):
            self.why = reason
            return
        columns = _sensor_columns(model)
        if any(g not in columns for g in moving):
            self.why = "a collidable geom has no position and z-axis sensors"
            return
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)  # where the static geoms are
        index = {g: k for k, g in enumerate(moving)}
        # where each geom's 3 values are in a row of sensor data: a slice for one block
        pos = np.array([columns[g][0] for g in moving], dtype=int).ravel()
        zaxis = np.array([columns[g][1] for g in moving], dtype=int).ravel()
        self._pos, self._zaxis = block(pos), block(zaxis)
        # the rough stage reads each geom's 3 position then 3 z-axis columns, a column a row
        self._columns = block(np.concatenate([pos, zaxis]))
        self.radius = np.array([_moving_radius(model, g) for g in moving])
        self.half = np.array([_half_length(model, g) for g in moving])
        shapes = [_static_shape(model, s) for _, s in pairs]
        for (_, s), (kind, _) in zip(pairs, shapes, strict=True):
            if kind is None:
                self.why = f"geom {model.geom(s).name or s} has no bound the test can use"
                return
        # one row per pair: the moving geom's index, the static geom's kind, point, axis or
        # normal and radius, and the pair's contact margin
        self.geom = np.array([index[g] for g, _ in pairs], dtype=int)
        self.kind = np.array([k for k, _ in shapes], dtype=int)
        self.point = data.geom_xpos[[s for _, s in pairs]].reshape(-1, 3).copy()
        self.axis = data.geom_xmat[[s for _, s in pairs]].reshape(-1, 9)[:, 2::3].copy()
        self.static_radius = np.array([r for _, r in shapes])
        self.margin = np.array([_margin(model, g, s) for g, s in pairs])
        frames = [_across(a) for a in self.axis]  # for the lines' pairs
        self.across_e = np.array([e for e, _ in frames]).reshape(-1, 3)
        self.across_f = np.array([f for _, f in frames]).reshape(-1, 3)
        self.point_e = np.einsum("ij,ij->i", self.point, self.across_e)
        self.point_f = np.einsum("ij,ij->i", self.point, self.across_f)
        self.point_n = np.einsum("ij,ij->i", self.point, self.axis)
        # clear: the distance between a pair's cores (segment or point; line, plane or point)
        # beyond both radii, the margin and EPS
        self.clear_at = self.radius[self.geom] + self.static_radius + self.margin + EPS
        self._half = np.repeat(self.half, 3)[:, None]  # a geom's half-length, its 3 columns
        # a line along a world axis is bounded by the box's distance across it, a point by the
        # box's distance; any other line by the ball round the box
        along = np.isclose(np.abs(self.axis), 1.0, rtol=0.0, atol=1e-12)
        self._boxed = (self.kind == _BALL) | ((self.kind == _LINE) & along.any(axis=1))
        self._box_axes = np.where((self.kind == _LINE)[:, None], ~along, True).astype(float)
        self.usable = True

    def first_touch(self, sensors: np.ndarray) -> int:
        """The first row (step) of sensor data in whose geometry a contact is not ruled out;
        len(sensors) if none (a NaN is never clear)."""
        k = len(sensors)
        if not k or not len(self.geom):
            return k
        # every pair at once, each moving geom as the box round its segment in all the rows,
        # from one copy of the columns a row each (long contiguous rows: fast arithmetic)
        rows = sensors[:, self._columns].T.copy()
        centres, reach = rows[:self._half.size], rows[self._half.size:]
        np.abs(reach, out=reach)
        reach *= self._half
        low = np.subtract(centres, reach).min(axis=1)
        high = np.add(centres, reach, out=centres).max(axis=1)
        lo, hi = low.reshape(-1, 3)[self.geom], high.reshape(-1, 3)[self.geom]
        outside = np.maximum(np.maximum(lo - self.point, self.point - hi), 0.0)
        box = np.sqrt((outside * outside * self._box_axes).sum(axis=1))
        centre, extent = (lo + hi) / 2, (hi - lo) / 2
        tilted = np.hypot((centre * self.across_e).sum(axis=1) - self.point_e,
                          (centre * self.across_f).sum(axis=1) - self.point_f) \
            - np.linalg.norm(extent, axis=1)
        plane = (centre * self.axis).sum(axis=1) - (extent * np.abs(self.axis)).sum(axis=1) \
            - self.point_n
        core = np.where(self.kind == _PLANE, plane, np.where(self._boxed, box, tilted))
        near = np.flatnonzero(~(core > self.clear_at))
        if not near.size:
            return k
        pos, zaxes = _view(sensors, self._pos), _view(sensors, self._zaxis)
        for p in near:
            g = self.geom[p]
            kind, half = self.kind[p], self.half[g]
            if kind == _LINE:
                touching = self._line(p, pos[:k, g], zaxes[:k, g], half)
            else:
                touching = ~(_core(kind, pos[:k, g], zaxes[:k, g], half, self.point[p],
                                   self.axis[p]) > self.clear_at[p])
            if touching.any():
                k = int(np.argmax(touching))
                if not k:
                    return 0
        return k

    def _line(self, p: int, centre: np.ndarray, axis: np.ndarray, half: float) -> np.ndarray:
        """Rows where pair p's segment is not clear of its static line: the least distance,
        in the plane across the line, compared squared."""
        e, f = self.across_e[p], self.across_f[p]
        we, wf = centre @ e - self.point_e[p], centre @ f - self.point_f[p]
        if half > 0:
            ve, vf = axis @ e, axis @ f
            vv = ve * ve + vf * vf
            s = np.divide(we * ve + wf * vf, vv, out=np.zeros_like(vv), where=vv > 0)
            s = np.minimum(np.maximum(-s, -half), half)
            we, wf = we + s * ve, wf + s * vf
        return ~(we * we + wf * wf > self.clear_at[p] ** 2)


def _core(kind: int, centre: np.ndarray, axis: np.ndarray, half: float, point: np.ndarray,
          direction: np.ndarray) -> np.ndarray:
    """Rows' least distance (m) from a segment (centre +- half * axis) to a static plane
    (`point`, normal `direction`; signed) or point."""
    w = centre - point
    if kind == _PLANE:
        return w @ direction - half * np.abs(axis @ direction)
    s = np.clip(-np.einsum("ij,ij->i", w, axis), -half, half)
    w = w + s[:, None] * axis
    return np.sqrt(np.einsum("ij,ij->i", w, w))


def _view(rows: np.ndarray, columns: slice | np.ndarray) -> np.ndarray:
    """rows' columns (3 a geom) as (k, G, 3): a view for a block."""
    return rows[:, columns].reshape(len(rows), -1, 3)


def _across(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors square to `axis` and to each other."""
    helper = np.eye(3)[int(np.argmin(np.abs(axis)))]
    e = np.cross(axis, helper)
    e /= np.linalg.norm(e)
    return e, np.cross(axis, e)


def _collides(model: mujoco.MjModel, g: int) -> bool:
    return bool(model.geom_contype[g] or model.geom_conaffinity[g])


def _compatible(model: mujoco.MjModel, a: int, b: int) -> bool:
    return bool((model.geom_contype[a] & model.geom_conaffinity[b])
                or (model.geom_contype[b] & model.geom_conaffinity[a]))


def _unsupported(model: mujoco.MjModel, moving: list[int]) -> str:
    """Why the test cannot vouch for this model ('' if it can)."""
    if model.npair or model.nexclude:
        return "the model has explicit contact pairs or exclusions"
    if model.nmocap:
        return "the model has mocap bodies"
    weld = model.body_weldid[model.geom_bodyid]
    for i, a in enumerate(moving):
        for b in moving[i + 1:]:
            if weld[a] != weld[b] and _compatible(model, a, b):
                return f"geoms {model.geom(a).name} and {model.geom(b).name} may touch"
    return ""


def _sensor_columns(model: mujoco.MjModel) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """geom id -> (its framepos sensor's columns, its framezaxis sensor's columns)."""
    found: dict[int, dict[int, np.ndarray]] = {}
    geom = int(mujoco.mjtObj.mjOBJ_GEOM)
    # in the world frame, every step, unclipped
    plain = ((model.sensor_reftype == int(mujoco.mjtObj.mjOBJ_UNKNOWN))
             & (model.sensor_cutoff == 0) & (model.sensor_delay == 0)
             & np.array([not np.any(model.sensor_interval[i]) for i in range(model.nsensor)],
                        dtype=bool))
    for kind in (mujoco.mjtSensor.mjSENS_FRAMEPOS, mujoco.mjtSensor.mjSENS_FRAMEZAXIS):
        for sid in np.flatnonzero((model.sensor_type == kind) & (model.sensor_objtype == geom)
                                  & plain):
            adr = int(model.sensor_adr[sid])
            found.setdefault(int(model.sensor_objid[sid]), {})[int(kind)] = np.arange(adr, adr + 3)
    pos, zaxis = int(mujoco.mjtSensor.mjSENS_FRAMEPOS), int(mujoco.mjtSensor.mjSENS_FRAMEZAXIS)
    return {g: (c[pos], c[zaxis]) for g, c in found.items() if pos in c and zaxis in c}


def _margin(model: mujoco.MjModel, a: int, b: int) -> float:
    """The contact margin MuJoCo gives a pair of geoms (m)."""
    if model.opt.enableflags & mujoco.mjtEnableBit.mjENBL_OVERRIDE:
        return float(model.opt.o_margin)
    return max(float(model.geom_margin[a]), float(model.geom_margin[b]))


def _moving_radius(model: mujoco.MjModel, g: int) -> float:
    if int(model.geom_type[g]) in _SEGMENTS or model.geom_type[g] == _GEOM.mjGEOM_SPHERE:
        return float(model.geom_size[g, 0])
    return float(model.geom_rbound[g])


def _half_length(model: mujoco.MjModel, g: int) -> float:
    return float(model.geom_size[g, 1]) if int(model.geom_type[g]) in _SEGMENTS else 0.0


def _static_shape(model: mujoco.MjModel, s: int) -> tuple[int | None, float]:
    kind = int(model.geom_type[s])
    if kind in _SEGMENTS:
        return _LINE, float(model.geom_size[s, 0])
    if kind == _GEOM.mjGEOM_PLANE:
        return _PLANE, 0.0
    if model.geom_rbound[s] > 0:
        return _BALL, float(model.geom_rbound[s])
    return None, 0.0
