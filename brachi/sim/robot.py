"""The robot as a dm_control Composer entity."""

from __future__ import annotations

from dm_control import composer, mjcf
from dm_control.composer.observation import observable

from brachi.assets import ROBOT_XML

SIDES = ("l", "r")
HAND_OF = {"left": "l", "right": "r"}
GRIP_HALF_WIDTH = 0.025  # m: the two pin points sit this far either side of the grip site
PALM_DEPTH = 0.025  # m from the grip site back to the palm's surface, along the palm normal


class GorillaII(composer.Entity):
    """Gorilla-Robot-II-class body: 20 PD-servoed hinge joints, wrist F/T sensors, markers."""

    def _build(self, mass_scale: float = 1.0, name: str = "gorilla_ii") -> None:
        self._mjcf_root = mjcf.from_path(str(ROBOT_XML))
        self._mjcf_root.model = name
        if mass_scale != 1.0:
            for geom in self._mjcf_root.find_all("geom"):
                if geom.mass is not None:
                    geom.mass = geom.mass * mass_scale

    def _build_observables(self) -> GorillaIIObservables:
        return GorillaIIObservables(self)

    @property
    def mjcf_model(self) -> mjcf.RootElement:
        return self._mjcf_root

    @property
    def actuators(self) -> list:
        return list(self._mjcf_root.find_all("actuator"))

    @property
    def root_body(self):
        return self._mjcf_root.find("body", "torso")

    def hand(self, side: str):
        """The hand body of side 'l' or 'r'."""
        return self._mjcf_root.find("body", f"hand_{side}")

    def grip_site(self, side: str):
        return self._mjcf_root.find("site", f"grip_{side}")

    def markers(self) -> list:
        return [s for s in self._mjcf_root.find_all("site") if s.dclass is not None
                and s.dclass.dclass == "marker"]


class GorillaIIObservables(composer.Observables):
    """What the robot's own sensors give, joints in actuator order: joints_pos (20,) rad,
    joints_vel (20,) rad/s, servo_setpoints (20,) rad (the last action), and each wrist's
    force/torque sensor in its wrist frame: wrist_force_l/_r (3,) N, wrist_torque_l/_r (3,)
    N m."""

    def _joints(self) -> list:
        return [a.joint for a in self._entity.actuators]

    @composer.observable
    def joints_pos(self):
        return observable.MJCFFeature("qpos", self._joints())

    @composer.observable
    def joints_vel(self):
        return observable.MJCFFeature("qvel", self._joints())

    @composer.observable
    def servo_setpoints(self):
        return observable.MJCFFeature("ctrl", self._entity.actuators)

    def _sensor(self, kind: str, side: str):
        return observable.MJCFFeature("sensordata",
                                      self._entity.mjcf_model.find("sensor", f"{kind}_{side}"))

    @composer.observable
    def wrist_force_l(self):
        return self._sensor("wrist_force", "l")

    @composer.observable
    def wrist_force_r(self):
        return self._sensor("wrist_force", "r")

    @composer.observable
    def wrist_torque_l(self):
        return self._sensor("wrist_torque", "l")

    @composer.observable
    def wrist_torque_r(self):
        return self._sensor("wrist_torque", "r")
