"""One run of `benchmarks/rl.py`: an RL algorithm of Stable-Baselines3 trained on
`brachi/Overhand-v0` (50 Hz, 2 mm tracker noise) to a budget of episodes or of seconds,
checkpointed, and its policy evaluated. Needs ``pip install -e '.[rl]'``.

A run lives in its folder (`run_dir`): `state.json` (episodes, environment steps, training
wall time, the first episode with a held catch and with a success, the evaluations done, the
checkpoint it goes with) and `checkpoint-<episodes>/` (the model with its optimiser, the
observation normaliser, SAC's replay buffer). Both are written at each budget and every
`checkpoint_s` seconds of training; the state last, after its checkpoint is complete, so a
run killed at any moment goes on from its last checkpoint (the episodes after it are run
again; the random streams are not those of an unbroken run).
"""

from __future__ import annotations

import json
import math
import os
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

NOISE = 0.002  # m: the tracker noise of `brachi compare`'s "on" setting
CONTROL_HZ = 50
EVAL_SEED = 10_000  # evaluation episode j draws its tracker noise from reset(seed=EVAL_SEED + j)
RUNS = (("ppo", "setpoints"), ("ppo", "residual"), ("sac", "residual"))

# Stable-Baselines3's defaults, but for what is named here (why: docs/rl.md): SAC's replay
# buffer (SB3's 1e6 transitions would be 0.9 GB a run to keep for resuming) and its hidden
# layers, PPO's default size instead of [256, 256] (a gradient step a physics step: 3.5 ms of
# CPU here instead of 11.5, which would need about 4 core-hours for 3 seeds of 1,000 episodes)
SAC_NET = (64, 64)
HYPERPARAMETERS = {
    "ppo": {},
    "sac": {"buffer_size": 300_000},
}
SMOKE = {"ppo": {"n_steps": 128, "batch_size": 64, "n_epochs": 2},
         "sac": {"buffer_size": 5_000, "learning_starts": 100}}
NORMALISE_REWARD = {"ppo": True, "sac": False}  # as RL Baselines3 Zoo does for MuJoCo tasks


@dataclass(frozen=True)
class Settings:
    """What the study fixes for each run."""

    out: Path
    eval_episodes: int = 10
    checkpoint_s: float = 600.0
    smoke: bool = False
    sac_net: tuple[int, ...] = SAC_NET


def run_name(algorithm: str, mode: str, seed: int) -> str:
    return f"{algorithm}-{mode}-seed{seed}"


def make_env(mode: str):
    """The environment every run trains and is evaluated on: observations as float32, and in
    set-point mode the joint ranges as [-1, 1] (as Stable-Baselines3 asks of a Box: the
    residual mode's already is)."""
    import gymnasium
    from gymnasium.wrappers import DtypeObservation, RescaleAction

    import brachi.envs.gym  # noqa: F401  (registers the ids)

    env = gymnasium.make("brachi/Overhand-v0", control_hz=CONTROL_HZ, action_mode=mode,
                         overrides=[f"tracker.noise={NOISE}"])
    if mode == "setpoints":
        env = RescaleAction(env, -1.0, 1.0)
    return DtypeObservation(env, np.float32)


def read_state(run_dir: Path) -> dict | None:
    path = run_dir / "state.json"
    return json.loads(path.read_text()) if path.exists() else None


def write_json(path: Path, doc: dict) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(doc, indent=1) + "\n")
    os.replace(tmp, path)


class _Run:
    """A run's model, environment and counters, new or from its last checkpoint."""

    def __init__(self, algorithm: str, mode: str, seed: int, settings: Settings) -> None:
        import torch
        from stable_baselines3 import PPO, SAC
        from stable_baselines3.common.monitor import Monitor
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        torch.set_num_threads(1)  # one core a run: the study runs `--workers` runs at once
        self.algorithm, self.mode, self.seed, self.settings = algorithm, mode, seed, settings
        self.dir = settings.out / run_name(algorithm, mode, seed)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.cls = {"ppo": PPO, "sac": SAC}[algorithm]
        venv = DummyVecEnv([lambda: Monitor(make_env(mode))])
        self.state = read_state(self.dir) or {
            "algorithm": algorithm, "mode": mode, "seed": seed, "episodes": 0, "env_steps": 0,
            "train_wall_s": 0.0, "max_train_s": 0.0, "first_held_episode": None,
            "first_success_episode": None, "evaluations": [], "checkpoint": None,
            "hyperparameters": self.hyperparameters()}
        checkpoint = self.state["checkpoint"]
        if checkpoint is None:
            self.venv = VecNormalize(venv, norm_obs=True, norm_reward=NORMALISE_REWARD[algorithm])
            self.model = self.cls("MlpPolicy", self.venv, seed=seed, device="cpu", verbose=0,
                                  **self.hyperparameters())
        else:
            where = self.dir / checkpoint
            self.venv = VecNormalize.load(str(where / "vecnormalize.pkl"), venv)
            self.model = self.cls.load(where / "model.zip", env=self.venv, device="cpu")
            if algorithm == "sac":
                self.model.load_replay_buffer(where / "replay.pkl")
            self.model.set_random_seed(seed + self.state["episodes"])

    def hyperparameters(self) -> dict:
        extra = ({"policy_kwargs": {"net_arch": list(self.settings.sac_net)}}
                 if self.algorithm == "sac" else {})
        return {**HYPERPARAMETERS[self.algorithm], **extra,
                **(SMOKE[self.algorithm] if self.settings.smoke else {})}

    def save(self) -> None:
        """A checkpoint of the model and the counters, then the state naming it."""
        if hasattr(self, "_mark"):
            self._account()
        name = f"checkpoint-{self.state['episodes']}"
        where = self.dir / f"{name}.partial"
        shutil.rmtree(where, ignore_errors=True)
        where.mkdir()
        self.model.save(where / "model.zip")
        self.venv.save(str(where / "vecnormalize.pkl"))
        if self.algorithm == "sac":
            self.model.save_replay_buffer(where / "replay.pkl")
        shutil.rmtree(self.dir / name, ignore_errors=True)
        os.replace(where, self.dir / name)
        self.state["checkpoint"] = name
        write_json(self.dir / "state.json", self.state)
        for old in self.dir.glob("checkpoint-*"):
            if old.name != name:
                shutil.rmtree(old, ignore_errors=True)
        if hasattr(self, "_mark"):
            self._mark = time.monotonic()

    def train(self, episodes: int | None = None, share: float | None = None) -> None:
        """Until the run has `episodes` episodes, or until its training in the study's last
        phase reaches `share` s; checkpointed every `checkpoint_s` s and at the end (the
        checkpoints' own time not counted as training)."""
        from stable_baselines3.common.callbacks import BaseCallback

        run, state = self, self.state
        self._mark, self._phase = time.monotonic(), share is not None

        class Counter(BaseCallback):
            def _on_step(self) -> bool:
                for done, info in zip(self.locals["dones"], self.locals["infos"], strict=True):
                    if done and "trial" in info:
                        run.count(info["trial"])
                state["env_steps"] += 1
                now = time.monotonic()
                if now - run._mark >= run.settings.checkpoint_s:
                    run.save()
                if episodes is not None:
                    return state["episodes"] < episodes
                return state["max_train_s"] + now - run._mark < share

        if (state["episodes"] < episodes) if episodes is not None else (
                state["max_train_s"] < share):
            self.model.learn(total_timesteps=10**12, callback=Counter(), progress_bar=False,
                             reset_num_timesteps=False)
        self.save()

    def _account(self) -> None:
        """The training time since the last account, into the counters."""
        now = time.monotonic()
        self.state["train_wall_s"] += now - self._mark
        if self._phase:
            self.state["max_train_s"] += now - self._mark
        self._mark = now

    def count(self, trial: dict) -> None:
        state = self.state
        state["episodes"] += 1
        held = bool(trial["caught"] and trial["held"] and trial["failure"] is None)
        if held and state["first_held_episode"] is None:
            state["first_held_episode"] = state["episodes"]
        if held and all(trial["within_tolerance"].values()) and (
                state["first_success_episode"] is None):
            state["first_success_episode"] = state["episodes"]

    def evaluate(self, budget: int | str) -> dict:
        """The deterministic policy on `eval_episodes` episodes, each its own tracker noise."""
        env = make_env(self.mode)
        t0 = time.monotonic()
        held, success, caught, closest, returns = [], [], [], [], []
        for j in range(self.settings.eval_episodes):
            obs, _ = env.reset(seed=EVAL_SEED + j)
            total, done = 0.0, False
            while not done:
                action, _ = self.model.predict(self.venv.normalize_obs(obs), deterministic=True)
                obs, reward, terminated, truncated, info = env.step(action)
                total, done = total + reward, terminated or truncated
            trial = info["trial"]
            h = bool(trial["caught"] and trial["held"] and trial["failure"] is None)
            held.append(h)
            success.append(h and all(trial["within_tolerance"].values()))
            caught.append(bool(trial["caught"]))
            closest.append(trial["closest_approach"])
            returns.append(total)
        env.close()
        state = self.state
        reached = [c for c in closest if c is not None and math.isfinite(c)]
        record = {
            "budget": budget, "episodes": state["episodes"], "env_steps": state["env_steps"],
            "train_wall_s": state["train_wall_s"], "eval_wall_s": time.monotonic() - t0,
            "eval_episodes": len(held), "success_rate": float(np.mean(success)),
            "held_rate": float(np.mean(held)), "caught_rate": float(np.mean(caught)),
            "closest_approach_median": float(np.median(reached)) if reached else None,
            "return_mean": float(np.mean(returns)),
            "first_held_episode": _within(state["first_held_episode"], state["episodes"]),
            "first_success_episode": _within(state["first_success_episode"],
                                             state["episodes"])}
        state["evaluations"] = [e for e in state["evaluations"] if e["budget"] != budget]
        state["evaluations"].append(record)
        write_json(self.dir / "state.json", state)
        return record


def _within(first: int | None, episodes: int) -> int | None:
    return first if first is not None and first <= episodes else None


def done(state: dict | None, budget: int | str) -> bool:
    return state is not None and any(e["budget"] == budget for e in state["evaluations"])


def train(algorithm: str, mode: str, seed: int, budget: int | str, settings: Settings,
          share: float | None = None) -> dict:
    """One task of the study: the run trained to `budget` episodes (or, for budget "max",
    until its training in that phase reaches `share` s), then evaluated; its state."""
    state = read_state(settings.out / run_name(algorithm, mode, seed))
    if done(state, budget):
        return state
    run = _Run(algorithm, mode, seed, settings)
    if budget == "max":
        run.train(share=share)
    else:
        run.train(episodes=int(budget))
    run.evaluate(budget)
    run.venv.close()
    return run.state
