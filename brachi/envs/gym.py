"""`brachi.load` as a Gymnasium environment (``pip install 'brachi[gym]'``).

Importing this module registers brachi's ids with Gymnasium (`GYM_IDS`), as Gymnasium's
documentation asks of a package that provides environments; ``gymnasium.make`` can also
import it itself, given ``"brachi.envs.gym:brachi/Overhand-v0"``.

    import gymnasium
    import brachi.envs.gym                            # registers the ids
    env = gymnasium.make("brachi/Overhand-v0")        # or brachi/Sidehand-v0
    env = gymnasium.make("brachi/Scenario-v0", scenario="my.yaml", overrides=["seed=3"])
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

The same episode as `brachi.load`'s (see `brachi.envs.episode`): one physics step per action;
terminated on a fall or the judged held catch (the dm_env discount 0), truncated when the
catch window closes without a catch.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as exc:  # the message says how to get it
    raise ImportError("brachi's Gymnasium environment needs Gymnasium: "
                      "pip install 'brachi[gym]'") from exc

from brachi.assets import shipped_scenario
from brachi.config import BehaviourTree, Scenario
from brachi.envs.dm import load

__all__ = ["GYM_IDS", "BrachiEnv", "register"]

GYM_IDS = {"brachi/Overhand-v0": "overhand", "brachi/Sidehand-v0": "sidehand",
           "brachi/Scenario-v0": None}
"""Gymnasium id -> the shipped scenario it runs (Scenario-v0: give ``scenario=PATH``)."""


def register() -> None:
    """brachi's ids in Gymnasium's registry (done on this module's import; again is
    harmless)."""
    for env_id, name in GYM_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point="brachi.envs.gym:BrachiEnv",
                               kwargs={"scenario": str(shipped_scenario(name))} if name else {})


register()


class BrachiEnv(gymnasium.Env):
    """A scenario file's trial, set-points given step by step.

    Actions: Box of the 20 servo set-points (rad, actuator order `joints`, within the joint
    ranges), float64. Observations: the observables of `brachi.load` (names and shapes in
    `observation_names`), flattened in that order into one float64 Box, or a Dict with
    ``flatten=False``. ``reset(seed=...)`` seeds the environment's random state, which draws
    each episode's tracker noise. info: ``time`` (s), ``catch_time`` (s, None before the free
    hand catches) and at the last step ``trial``: the episode as `brachi trial --json`
    reports a trial.
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, scenario: str | os.PathLike[str], overrides: Sequence[str] = (),
                 coefficients: Mapping[str, float] | None = None, flatten: bool = True) -> None:
        self._env = load(scenario, list(overrides), coefficients=coefficients)
        self.task = self._env.task
        action = self._env.action_spec()
        self.action_space = spaces.Box(action.minimum, action.maximum, dtype=np.float64)
        specs = self._env.observation_spec()
        self.observation_names = {name: spec.shape for name, spec in specs.items()}
        boxes = {name: spaces.Box(-np.inf, np.inf, shape, np.float64)
                 for name, shape in self.observation_names.items()}
        size = sum(int(np.prod(shape)) for shape in self.observation_names.values())
        self._flatten = flatten
        self.observation_space = (spaces.Box(-np.inf, np.inf, (size,), np.float64) if flatten
                                  else spaces.Dict(boxes))

    @property
    def joints(self) -> list[str]:
        """Joint names in actuator order: what each action entry sets."""
        return self.task.runner.joints

    @property
    def scenario(self) -> Scenario:
        return self.task.scenario

    @property
    def tree(self) -> BehaviourTree:
        return self.task.tree

    @property
    def dt(self) -> float:
        """s: one step, the physics step."""
        return self.task.runner.dt

    @property
    def max_steps(self) -> int:
        """The most steps an episode lasts (a catch at the window's end, then the hold)."""
        return self.task.runner.n_steps

    @property
    def dm_env(self):
        """The dm_control Composer environment underneath (`brachi.load`'s)."""
        return self._env

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._env.random_state.seed(int(self.np_random.integers(2**32)))
        step = self._env.reset()
        return self._observation(step.observation), self._info()

    def step(self, action):
        step = self._env.step(np.asarray(action, dtype=np.float64))
        terminated = bool(step.last() and step.discount == 0)
        truncated = bool(step.last() and not terminated)
        info = self._info()
        if step.last():
            info["trial"] = self.task.result.summary()
        return self._observation(step.observation), float(step.reward), terminated, \
            truncated, info

    def close(self) -> None:
        if self._env is not None:
            self._env.close()
            self._env = None

    def _observation(self, observation: Mapping[str, np.ndarray]):
        if self._flatten:
            return np.concatenate([np.ravel(v).astype(np.float64) for v in observation.values()])
        return {name: np.asarray(v, np.float64) for name, v in observation.items()}

    def _info(self) -> dict[str, Any]:
        return {"time": float(self._env.physics.data.time), "catch_time": self.task.catch_time}
