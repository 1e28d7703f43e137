"""A run's first steps, kept to start the next run where they end when its first steps are
the same.

MuJoCo is deterministic: the same model, the same state and the same controls give the same
steps to the bit. Every trial of a learning run hangs the robot the same way and, up to the
free hand's release, follows set-points no learned coefficient changes, so its steps up to
the release are the previous trial's. A `Prefix` holds what a run is at a step P (the whole
`MjData`, derived quantities included; the grips' state; what the schedule recorded) with
what made it: the compiled model's bytes after `hang` and the controls of steps 0 .. P - 1.
A run with the same bytes and controls continues from there; any other run starts afresh.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from brachi.sim.chunks import ChunkStepper


def fingerprint(model: mujoco.MjModel) -> np.ndarray:
    """The compiled model's bytes (`mj_saveModel`): equal bytes, equal physics."""
    out = np.empty(mujoco.mj_sizeModel(model), np.uint8)
    mujoco.mj_saveModel(model, None, out)
    return out


@dataclass
class Prefix:
    step: int
    model: np.ndarray  # fingerprint after hang
    controls: np.ndarray  # (step, nu): the controls of steps 0 .. step - 1
    data: mujoco.MjData
    grips: Any  # GripState
    schedule: dict  # the schedule's own (`save_prefix`)

    @classmethod
    def save(cls, step: int, model_bytes: np.ndarray, controls: np.ndarray,
             stepper: ChunkStepper, schedule) -> Prefix:
        """What `stepper` and `schedule` are now, paused at `step` (before its record)."""
        data = mujoco.MjData(stepper.model)
        mujoco.mj_copyData(data, stepper.model, stepper.data)
        return cls(step, model_bytes, controls[:step].copy(), data,
                   copy.deepcopy(stepper.state), schedule.save_prefix())

    def matches(self, model_bytes: np.ndarray, controls: np.ndarray) -> bool:
        return (len(controls) >= self.step and np.array_equal(self.model, model_bytes)
                and np.array_equal(self.controls, controls[:self.step]))

    def restore(self, stepper: ChunkStepper, schedule) -> None:
        """Put `stepper` (just hung) and `schedule` (new) where this prefix ends."""
        mujoco.mj_copyData(stepper.data, stepper.model, self.data)
        state = stepper.state  # the same object the schedule and the check hold
        state.holding.update(self.grips.holding)
        state.released.update(self.grips.released)
        state.load.update(self.grips.load)
        state.events[:] = self.grips.events
        stepper.check.changed()
        schedule.load_prefix(self.schedule)
