"""The sensors the C trial engine reads instead of MuJoCo's internals between steps.

`mujoco.rollout` gives, for each step, the state after it and the sensor data of the forward
pass inside it (the state before it). Everything a trial reads from `MjData` between steps is
made a sensor here, each a plain copy of the field the Python loop reads (so the two are the
same to the bit): every robot site's position (markers and grip sites: `site_xpos`), each
grip site's x and z axes (columns of `site_xmat`) and linear velocity (`mj_objectVelocity`),
the torso subtree's centre of mass (`subtree_com`), every actuator's force
(`actuator_force`), and every robot geom's position and z axis (`geom_xpos`, `geom_xmat`: what
`brachi.sim.clearance` needs to rule contacts out). Sensors only read the physics, so adding
them changes no trajectory.
"""

from __future__ import annotations

import mujoco
import numpy as np

from brachi.sim.robot import SIDES

POS, XAXIS, ZAXIS, LINVEL = "engine_pos_", "engine_xaxis_", "engine_zaxis_", "engine_linvel_"
COM, FORCE = "engine_com", "engine_force_"
GEOM_POS, GEOM_ZAXIS = "engine_geom_pos_", "engine_geom_zaxis_"


def add_engine_sensors(arena_root, robot) -> None:
    """Add the engine's sensors (see the module's docstring) to the arena's MJCF."""
    sensor = arena_root.sensor
    for site in robot.mjcf_model.find_all("site"):
        if site.name:
            sensor.add("framepos", name=f"{POS}{site.name}", objtype="site", objname=site)
    for side in SIDES:
        site = robot.grip_site(side)
        sensor.add("framexaxis", name=f"{XAXIS}{side}", objtype="site", objname=site)
        sensor.add("framezaxis", name=f"{ZAXIS}{side}", objtype="site", objname=site)
        sensor.add("framelinvel", name=f"{LINVEL}{side}", objtype="site", objname=site)
    sensor.add("subtreecom", name=COM, body=robot.root_body)
    for actuator in robot.actuators:
        sensor.add("actuatorfrc", name=f"{FORCE}{actuator.name}", actuator=actuator)
    geoms = [g for g in robot.mjcf_model.find_all("geom") if g.name]
    for kind, prefix in (("framepos", GEOM_POS), ("framezaxis", GEOM_ZAXIS)):  # two blocks
        for geom in geoms:
            sensor.add(kind, name=f"{prefix}{geom.name}", objtype="geom", objname=geom)


def columns(model: mujoco.MjModel, name: str) -> np.ndarray:
    """The sensordata indices of the sensor `name` (its full name in the compiled model)."""
    sid = model.sensor(name).id
    adr, dim = int(model.sensor_adr[sid]), int(model.sensor_dim[sid])
    return np.arange(adr, adr + dim)


def block(columns: np.ndarray) -> slice | np.ndarray:
    """1-D `columns` as a slice when they are one block (indexing with it takes a view, not a
    copy: the same values); else as they are."""
    flat = np.asarray(columns)
    if flat.ndim == 1 and flat.size and np.array_equal(flat, np.arange(flat[0],
                                                                       flat[0] + flat.size)):
        return slice(int(flat[0]), int(flat[-1]) + 1)
    return columns


def site_columns(model: mujoco.MjModel, prefix: str, sites: list[str]) -> np.ndarray:
    """(len(sites), 3): the sensordata indices of each site's `prefix` sensor; sites named
    without the robot's prefix (the names the MJCF gives them)."""
    return np.array([columns(model, f"{prefix}{s}") for s in sites])
