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

    env = gymnasium.make("brachi/Overhand-v0", control_hz=50, action_mode="residual")

The same episode as `brachi.load`'s (see `brachi.envs.episode`), each action held for the
physics steps of one control period (`control_hz`, default 50 Hz; None: one physics step),
run in C by default (`brachi.envs.chunked`); terminated on a fall, a divergence or the judged
held catch (the dm_env discount 0), truncated when the catch window closes without a catch.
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
from brachi.envs.agent import OBSERVATIONS
from brachi.envs.chunked import ChunkedEpisode
from brachi.envs.dm import checked_scenario, load
from brachi.envs.options import EnvOptions, env_options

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
    """A scenario file's trial, an action every control period.

    Keyword arguments besides the scenario's (`brachi.envs.options.EnvOptions`):
    ``control_hz`` (default 50; None: every physics step), ``action_mode`` ("setpoints" or
    "residual"), ``residual_scale`` (rad, default 0.2) and ``engine`` ("c", the default, or
    "python": `brachi.load`'s Composer environment stepped once per physics step, the same
    episode more slowly); an unknown or bad one raises `brachi.config.ConfigError`.

    Actions: in "setpoints" mode a Box of the 20 servo set-points (rad, actuator order
    `joints`, within the joint ranges), in "residual" mode a Box of 20 offsets in [-1, 1]
    (times residual_scale rad, added to the tree's set-points at every physics step); float64.
    Observations: the observables of `brachi.load` (names and shapes in `observation_names`),
    flattened in that order into one float64 Box, or a Dict with ``flatten=False``.
    ``reset(seed=...)`` seeds the environment's random state, which draws each episode's
    tracker noise. info: ``time`` (s), ``catch_time`` (s, None before the free hand catches)
    and at the last step ``trial``: the episode as `brachi trial --json` reports a trial.
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, scenario: str | os.PathLike[str], overrides: Sequence[str] = (),
                 coefficients: Mapping[str, float] | None = None, flatten: bool = True,
                 **options: Any) -> None:
        self.options: EnvOptions = env_options(options)
        spec, tree, overrides, coefficients = checked_scenario(scenario, overrides, coefficients)
        self.substeps = self.options.substeps(spec.trial.timestep)
        self._env = self._episode = None
        if self.options.engine == "python":
            self._env = load(scenario, overrides, coefficients=coefficients,
                             action_mode=self.options.action_mode,
                             residual_scale=self.options.residual_scale)
            action = self._env.action_spec()
            low, high = action.minimum, action.maximum
            self.random_state = self._env.random_state
        else:
            self._episode = ChunkedEpisode(spec, tree, self.options, coefficients)
            low, high = self._episode.model.actuator_ctrlrange.T.copy()
            if self.options.residual:
                low, high = -np.ones_like(low), np.ones_like(high)
            self.random_state = np.random.RandomState(spec.seed)
        self.action_space = spaces.Box(low, high, dtype=np.float64)
        shapes = self._episode.shapes if self._episode else {
            name: spec.shape for name, spec in self._env.observation_spec().items()}
        self.observation_names = {name: shapes[name] for name in OBSERVATIONS}
        boxes = {name: spaces.Box(-np.inf, np.inf, shape, np.float64)
                 for name, shape in self.observation_names.items()}
        size = sum(int(np.prod(shape)) for shape in self.observation_names.values())
        self._flatten = flatten
        self.observation_space = (spaces.Box(-np.inf, np.inf, (size,), np.float64) if flatten
                                  else spaces.Dict(boxes))

    @property
    def runner(self):
        """The `TrialRunner` of the episode's compiled model (its joints, markers, steps)."""
        return self._env.task.runner if self._env is not None else self._episode.runner

    @property
    def joints(self) -> list[str]:
        """Joint names in actuator order: what each action entry sets."""
        return self.runner.joints

    @property
    def scenario(self) -> Scenario:
        return self.runner.scenario

    @property
    def tree(self) -> BehaviourTree:
        return self.runner.tree

    @property
    def physics_dt(self) -> float:
        """s: one physics step."""
        return self.runner.dt

    @property
    def dt(self) -> float:
        """s: one step of this environment, `substeps` physics steps."""
        return self.runner.dt * self.substeps

    @property
    def max_steps(self) -> int:
        """The most steps an episode lasts (a catch at the window's end, then the hold)."""
        return -(-self.runner.n_steps // self.substeps)

    @property
    def physics_steps(self) -> int:
        """The physics steps this episode has run."""
        return round(self.runner.data.time / self.runner.dt)

    @property
    def episode(self) -> ChunkedEpisode | None:
        """With the C engine, the episode underneath (`brachi.envs.chunked`); else None."""
        return self._episode

    @property
    def data(self):
        """The MjData the episode steps (read it; writing to it changes the episode)."""
        return self.runner.data

    @property
    def dm_env(self):
        """With engine="python", the dm_control Composer environment underneath
        (`brachi.load`'s); None with the C engine."""
        return self._env

    @property
    def result(self):
        """The last episode as a `TrialResult`, once it ended (None before)."""
        return self._env.task.result if self._env is not None else self._episode.result

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.random_state.seed(int(self.np_random.integers(2**32)))
        if self._env is not None:
            observation = self._observation(self._env.reset().observation)
        else:
            observation = self._shape(self._episode.reset(self.random_state))
        return observation, self._info()

    def step(self, action):
        action = np.asarray(action, dtype=np.float64)
        if self._env is not None:
            observation, reward, last, discount = self._step_python(action)
        else:
            observation, reward, last, discount = self._episode.step(action)
            observation = self._shape(observation)
        terminated = bool(last and discount == 0)
        truncated = bool(last and not terminated)
        info = self._info()
        if last:
            info["trial"] = self.result.summary()
        return observation, float(reward), terminated, truncated, info

    def close(self) -> None:
        if self._env is not None:
            self._env.close()
            self._env = None
        self._episode = None

    def _step_python(self, action: np.ndarray) -> tuple[Any, float, bool, float]:
        reward = 0.0
        for _ in range(self.substeps):
            step = self._env.step(action)
            reward += step.reward
            if step.last():
                break
        return self._observation(step.observation), reward, step.last(), step.discount

    def _observation(self, observation: Mapping[str, np.ndarray]):
        if self._flatten:
            return np.concatenate([np.ravel(observation[k]).astype(np.float64)
                                   for k in OBSERVATIONS])
        return {name: np.asarray(observation[name], np.float64) for name in OBSERVATIONS}

    def _shape(self, flat: np.ndarray):
        if self._flatten:
            return flat
        out, k = {}, 0
        for name, shape in self.observation_names.items():
            size = int(np.prod(shape))
            out[name] = flat[k:k + size].reshape(shape)
            k += size
        return out

    def _info(self) -> dict[str, Any]:
        catch = (self._env.task.catch_time if self._env is not None
                 else self._episode.catch_time)
        return {"time": float(self.runner.data.time), "catch_time": catch}
