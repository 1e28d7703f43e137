"""`brachi.load`'s episode with the physics in C: `ChunkedEpisode`, what the Gymnasium
environment steps by default (``engine="c"``).

An action is held for `substeps` physics steps (the control rate's), which the C engine of
`brachi trial` runs (`brachi.sim.chunks.ChunkStepper`: `mujoco.rollout` in chunks between
grip events, the grip check of every physics step evaluated from the sensors, a step where a
jaw may close or a grip slip run again in Python). So a jaw closes at the first physics step
where the bar is in it, as in a trial, whatever the control rate; in residual mode the
tree's set-points change at every physics step. The observations and the reward are computed
once per action, after its last physics step (one `mj_forward`, which changes nothing of what
comes next). Collision detection is skipped where no contact can happen
(`brachi.sim.clearance`) only when an action spans CLEARANCE_STEPS physics steps or more: the
test costs about as much as three steps, and saves an eighth of each (at 50 Hz, 10 steps an
action, the episodes ran 8 % faster without it).

It gives what `brachi.load`'s Composer environment (one Python step per physics step) gives
when each action is repeated for `substeps` of its steps: the same observations and grip
events to the bit, the reward summed over those steps up to rounding.
"""

from __future__ import annotations

from collections.abc import Mapping

import mujoco
import numpy as np

from brachi.config.models import BehaviourTree, Scenario
from brachi.engine.result import TrialResult
from brachi.engine.trial import TrialRunner
from brachi.envs.agent import AgentSchedule, Markers, judge, observation_shapes
from brachi.envs.options import EnvOptions
from brachi.envs.reward import Reward
from brachi.sim.robot import SIDES
from brachi.sim.task import PREFIX

__all__ = ["CLEARANCE_STEPS", "ChunkedEpisode"]

CLEARANCE_STEPS = 32  # physics steps an action spans, at least, for the clearance test


class ChunkedEpisode:
    """A scenario's trial as episodes of actions held for `substeps` physics steps each.

    reset(random_state) -> observation; step(action) -> (observation, reward, last,
    discount); observations flat, float64, in `shapes`' order (`brachi.load`'s observables).
    coefficients: the tree's, as for `brachi.load`.
    """

    def __init__(self, scenario: Scenario, tree: BehaviourTree, options: EnvOptions,
                 coefficients: Mapping[str, float] | None = None) -> None:
        self.runner = runner = TrialRunner(scenario, tree)
        self.model, self.data = model, data = runner.model, runner.data
        self.options = options
        self.substeps = options.substeps(runner.dt)
        self.coefficients = runner.coefficients(dict(coefficients or {}))
        self.desired = runner.set_points(self.coefficients)
        self.posture = dict(zip(runner.joints, self.desired[0], strict=True))
        self.markers = Markers(runner)
        self.reward = Reward(runner)
        self.shapes = observation_shapes(runner)
        self.result: TrialResult | None = None
        self.done = True
        self._scale = options.residual_scale if options.residual else 1.0
        self._qpos = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        self._qvel = model.jnt_dofadr[model.actuator_trnid[:, 0]]
        sensors = [model.sensor(f"{PREFIX}{kind}_{side}")
                   for kind in ("wrist_force", "wrist_torque") for side in SIDES]
        self._sensors = np.concatenate([np.arange(s.adr[0], s.adr[0] + 3) for s in sensors])
        self._free_site = data.site_xpos[runner.grips.site[runner.free]]  # a view
        self._obs = np.zeros(sum(int(np.prod(s)) for s in self.shapes.values()))
        markers = 3 + 3 * len(runner.markers)
        self._at = {"markers": slice(3, markers), "target": slice(markers, markers + 2),
                    "robot": markers + 2}

    @property
    def catch_time(self) -> float | None:
        step = self.schedule.catch_step
        return None if step is None else step * self.runner.dt

    @property
    def failure(self) -> str | None:
        return self.stepper.failure

    def reset(self, random_state: np.random.RandomState) -> np.ndarray:
        """Hang from the start bar in the tree's posture at t = 0 s; the episode's tracker
        noise drawn from random_state as `brachi.load`'s environment draws it."""
        runner = self.runner
        self.stepper = stepper = runner.stepper()
        if self.substeps < CLEARANCE_STEPS:
            stepper.buffers.free = False  # the runner's buffers: for every later episode too
        with stepper:
            self.state = stepper.hang(runner.scenario, self.posture)
        stepper.stop = runner.n_steps
        self.schedule = AgentSchedule(runner, stepper, self.desired, self.options.residual)
        rng = np.random.default_rng(random_state.randint(2**32, dtype=np.uint64))
        self.noise_seed = int(rng.integers(2**32))  # the judged trial's tracker noise
        self.markers.reset(self.data.site_xpos[runner.site_ids], rng)
        self.reward.reset()
        self.step_index, self.result, self.done = 0, None, False
        return self._observe()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, float]:
        if self.done:
            raise RuntimeError("the episode is over: call reset() first")
        runner, stepper, schedule = self.runner, self.stepper, self.schedule
        schedule.act(np.asarray(action, dtype=np.float64) * self._scale)
        start = self.step_index
        with stepper:
            i = stepper.run(runner.n_steps, schedule, start=start, until=start + self.substeps)
        if stepper.paused:
            schedule.record(i)  # as the trial records it, before the observations' forward
        self.step_index = i
        self.markers.feed(schedule)
        forces = schedule.torque[start + 1:i + 1 if stepper.failure is None else i]
        reward = self.reward.step(schedule.nearest, self.state, forces)
        observation = self._observe()
        self.done = not stepper.paused
        discount = 1.0
        if self.done:
            self.result = judge(runner, self.coefficients if self.options.residual else {},
                                schedule, self.state, stepper.failure, self.noise_seed, i)
            reward += Reward.end(self.result)
            if stepper.none_held or schedule.catch_step is not None or stepper.failure:
                discount = 0.0
        return observation, reward, self.done, discount

    def _observe(self) -> np.ndarray:
        mujoco.mj_forward(self.model, self.data)
        data, obs, at = self.data, self._obs, self._at
        holding = self.state.holding
        obs[0] = data.time
        obs[1], obs[2] = holding[SIDES[0]], holding[SIDES[1]]
        obs[at["markers"]] = self.markers.latest.ravel()
        bar_y, bar_z = self.runner.target_bar
        site = self._free_site
        target = at["target"]
        obs[target.start], obs[target.start + 1] = bar_y - site[1], bar_z - site[2]
        nu, k = self.model.nu, at["robot"]
        obs[k:k + nu] = data.qpos[self._qpos]
        obs[k + nu:k + 2 * nu] = data.qvel[self._qvel]
        obs[k + 2 * nu:k + 3 * nu] = data.ctrl
        obs[k + 3 * nu:] = data.sensordata[self._sensors]
        return obs.copy()
