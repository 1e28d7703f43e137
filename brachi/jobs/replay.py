"""A replay: a run's learned moves from rest in one simulation, never reset."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from pydantic import ValidationError

from brachi.config import BehaviourTree, Scenario, load_ladder
from brachi.engine.continuous import STATE, ContinuousRunner, LocomotionResult
from brachi.engine.situation import move_situation
from brachi.jobs.errors import JobError
from brachi.jobs.skills import kinds, read_skill_book
from brachi.learning.move_trials import move_scenario
from brachi.learning.moves import plan_for
from brachi.learning.session import first_situation
from brachi.learning.skills import SkillBook, prediction_record, within_bounds
from brachi.runs import open_source

__all__ = ["ReplayJobResult", "replay_job", "traverse_summary"]


@dataclass
class ReplayJobResult:
    """What `replay_job` did: where it wrote, the replay.json document, the locomotion
    result, the moves asked for, the media files written and a note on media not made."""

    out: Path
    doc: dict[str, Any]
    result: LocomotionResult
    moves: int
    media: list[str] = field(default_factory=list)
    note: str | None = None

    @property
    def success(self) -> bool:
        """Every move caught."""
        return self.result.moves_completed == self.moves


def replay_job(source: Path | str, bars: int | None = None, out: Path | None = None,
               overrides: Sequence[str] = (), video: bool = True,
               on_start: Callable[[int, int], None] | None = None,
               ladder: Path | str | None = None,
               skills: Sequence[Path] | None = None) -> ReplayJobResult:
    """Continuous locomotion with a run's learned coefficients, from rest, never reset: bar
    to bar until the ladder ends, the robot misses or it falls. Move 0 takes the learned
    coefficients, move k the learned move k (`moves:` of learned.yaml), or on another ladder
    the learned move of the same hand nearest in gap and rise (`brachi.learning.moves.
    plan_for`). `source`: a run folder or its learned.yaml; `ladder`: a YAML file whose
    `ladder:` to cross instead of the run's (no new trials); `bars`: the first `bars` bars
    (a uniform ladder may also grow). Writes OUT/replay.json (OUT default RUN_DIR/replay)
    and, with `video` where offscreen rendering works, replay.gif/mp4 and strobe.png.
    `on_start(moves, bars)` before the moves. skills: given (even empty), every move's
    coefficients are predicted, at its start, from the skills of the run's skills.json and
    of these run folders', from the situation the robot measures there (zero-shot: no new
    trial; replay.json says per move what was predicted, how far from the nearest skill, and
    flags a move farther than every skill allows). ConfigError for a folder that is not a
    run's or a bad ladder file."""

    if out is not None and Path(out).exists() and not Path(out).is_dir():
        raise JobError(f"--out:1:1: '{out}' is a file: give a folder for replay.json")
    folder, learned_file = open_source(Path(source))
    scenario, tree, learned, moves_learned = folder.load(overrides, learned_file)
    scenario = _replay_scenario(scenario, load_ladder(ladder) if ladder is not None
                                else scenario.ladder, bars)
    replay = folder.replay(out)
    spec = scenario.ladder
    moves = spec.count - 1 - spec.start
    plan, source_moves = plan_for(spec.axes, spec.start, learned, moves_learned,
                                  scenario.robot.free_hand)
    runner = ContinuousRunner(scenario, tree)
    predicted: list[dict] = []
    if skills is not None:
        book = read_skill_book([folder.path, *skills], scenario.seed)
        plan = [_first(book, scenario, tree, plan[0], predicted), *plan[1:]]
        runner.choose = chooser(runner, book, scenario, tree, predicted)
    frame_rate = 0.0
    if video:  # matplotlib and the renderer: 0.4 s that `--no-video` saves
        from brachi.report.locomotion_media import VIDEO_FPS, write_media

        frame_rate = VIDEO_FPS
    if on_start is not None:
        on_start(moves, spec.count)
    result = runner.run_moves(moves, plan=plan, frame_rate=frame_rate,
                              seed=scenario.seed)
    doc = {"scenario": scenario.name, **({"ladder": str(ladder)} if ladder else {}),
           **traverse_summary(result, spec, source_moves)}
    for entry in predicted:  # the moves' coefficients came from the skills, at their start
        if entry["move"] < len(doc["moves"]):
            doc["moves"][entry["move"]]["prediction"] = entry["prediction"]
    done = ReplayJobResult(replay.path, doc, result, moves)
    with replay.staged() as staging:  # a failure leaves no replay/ behind, nor half of one
        staging.write_doc(doc)
        if video and result.frames is not None:
            done.media, done.note = write_media(staging, runner.model, result.frames,
                                                result.frame_times, spec.axes)
    return done


def _replay_scenario(scenario: Scenario, ladder, bars: int | None) -> Scenario:
    """The scenario on `ladder` (its first `bars` bars), the target the bar after the start."""
    if bars is not None:
        if ladder.bars is not None and bars > ladder.count:
            raise JobError(f"--bars:1:1: --bars {bars}: the ladder has {ladder.count} bars")
        try:
            ladder = ladder.first(bars)
        except ValidationError as err:
            raise JobError(f"--bars:1:1: --bars {bars}: {err.errors()[0]['msg']}") from None
    if ladder.start + 1 >= ladder.count:
        raise JobError(f"--bars:1:1: the ladder has no bar after its start bar {ladder.start}")
    return scenario.model_copy(update={"ladder": ladder.model_copy(
        update={"target": ladder.start + 1})})


def traverse_summary(result: LocomotionResult, ladder, sources: Sequence[int]) -> dict:
    """replay.json's fields: the result's summary, its moves with their geometry (bar caught,
    gap and rise: m) and the learned move whose coefficients each took, and the mean speed
    along y (m/s) from move 0's release to the last catch (None without a catch)."""
    doc = result.summary()
    moves = [{**summary, "bar": move.to_bar, "gap": ladder.gap(move.to_bar),
              "rise": ladder.rise(move.to_bar),
              "coefficients_from": int(sources[min(move.index, len(sources) - 1)])}
             for move, summary in zip(result.moves, doc["moves"], strict=True)]
    caught = [m for m in result.moves if m.caught]
    speed = None
    if caught:
        first, last = result.moves[0], caught[-1]
        speed = (ladder.axes[last.to_bar][0] - ladder.axes[first.from_bar][0]) / (
            last.catch_time - first.release_time)
    return {**doc, "moves": moves, "mean_speed_y": speed}


def _first(book: SkillBook, scenario: Scenario, tree: BehaviourTree, learned: dict,
           predicted: list[dict]) -> dict[str, float]:
    """Move 0's coefficients from the skills (from rest: its gap and rise alone), the run's
    learned ones where there is no skill of its kind."""
    (names, indices), _ = kinds(scenario)
    prediction = book.predict("first", names, indices, first_situation(scenario))
    if prediction is None:
        return learned
    prediction = within_bounds(prediction, scenario, tree)
    predicted.append({"move": 0, "prediction": prediction_record(prediction)})
    return {**learned, **prediction.coefficients}


def chooser(runner: ContinuousRunner, book: SkillBook, scenario: Scenario,
            tree: BehaviourTree, predicted: list[dict]):
    """`ContinuousRunner.choose` from the skills: a later move's coefficients predicted from
    the situation measured at its start (the robot's state there), each prediction logged
    into `predicted`; {} (the plan's) where no skill is of the kind."""
    spec = move_scenario(scenario)
    _, (names, indices) = kinds(scenario)

    def choose(index: int, side: str, from_bar: int) -> dict[str, float]:
        state = np.empty(mujoco.mj_stateSize(runner.model, STATE))
        mujoco.mj_getState(runner.model, runner.data, state, STATE)
        situation = move_situation(runner, from_bar, side, state)
        prediction = book.predict("later", names, indices, situation)
        if prediction is None:
            return {}
        prediction = within_bounds(prediction, spec, tree)
        predicted.append({"move": index, "prediction": prediction_record(prediction)})
        return prediction.coefficients

    return choose
