"""Whole jobs, the things the commands run: a learn job, a report, continuous locomotion.

    from brachi.jobs import LearnJob, learn_job, make_report, replay_job

    done = learn_job(LearnJob("scenarios/overhand.yaml", out=Path("runs/mine")))
    make_report(done.run_dir)            # report.html and report.md again
    replay_job(done.run_dir, bars=5)     # bar to bar along a five-bar ladder

A learn job validates its settings, applies the overrides once, creates the run folder,
writes config.json, learns (`brachi.learning.session.learn`), learns the later moves one
after another when the scenario asks for several (`brachi.learning.moves`), and writes the
report. Every file it writes is described in
`brachi.runs.folder`; `make_report` and `replay_job` accept any folder it writes, and a folder
written by `brachi.learning.session.learn(scenario, tree, out)` too.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from brachi.config import BehaviourTree, Scenario, load_scenario
from brachi.runs.folder import RunFolder, RunFolderError, fresh_folder, open_source

if TYPE_CHECKING:
    from brachi.engine.continuous import LocomotionResult
    from brachi.engine.trial import TrialResult
    from brachi.learning.moves import MovesResult
    from brachi.learning.session import LearnResult, OnTrial
    from brachi.report import Report

__all__ = ["JobError", "LearnHooks", "LearnJob", "LearnJobResult", "ReplayJobResult",
           "learn_job", "load_any", "make_report", "read_coefficients", "replay_job",
           "trial_job", "view_source"]


class JobError(RunFolderError):
    """A job cannot start as asked (settings that do not go together); the message says why."""


@dataclass(frozen=True)
class LearnJob:
    """What to learn, and how: the settings of `brachi learn`.

    scenario: the scenario YAML file (None with `resume`). overrides: KEY=VALUE settings
    (as --set). out: the run folder, empty or new (default runs/NAME-YYYYmmdd-HHMMSS).
    learner, seed, max_steps: the same as the overrides learning.learner=, seed=,
    learning.max_steps=. max_trials: the trial budget (default: the paper's rule's).
    workers: trials at once, and the report's figures drawn at once (default the cores;
    results do not depend on it). report: write report.html and report.md. resume: a
    killed run's folder to continue, with no other setting.
    """

    scenario: Path | str | None = None
    overrides: Sequence[str] = ()
    out: Path | None = None
    learner: str | None = None
    max_trials: int | None = None
    max_steps: int | None = None
    seed: int | None = None
    workers: int | None = None
    report: bool = True
    resume: Path | None = None

    def all_overrides(self) -> list[str]:
        """--set, then --learner, --seed and --max-steps as the --set values that mean the same."""
        return [*self.overrides,
                *([f"learning.learner={self.learner}"] if self.learner is not None else []),
                *([f"seed={self.seed}"] if self.seed is not None else []),
                *([f"learning.max_steps={self.max_steps}"] if self.max_steps is not None
                  else [])]


@dataclass
class LearnHooks:
    """What a caller may watch of a learn job as it goes (each optional)."""

    on_start: Callable[[Path, Scenario, int | None, int], None] | None = None
    """(run folder, scenario, trial budget or None, trials recorded) before learning."""
    on_learned: Callable[[LearnResult], None] | None = None
    on_moves_start: Callable[[int], None] | None = None
    """(later moves to learn) before the moves after the first."""
    on_move_trial: OnTrial | None = None
    on_move: Callable[[dict], None] | None = None
    """(a later move's record, `brachi.learning.moves.learn_moves`) after each."""
    on_moves: Callable[[MovesResult], None] | None = None
    on_report: Callable[[Report], None] | None = None


@dataclass
class LearnJobResult:
    """What a learn job did: its folder, the learn result, the later moves' (when the scenario
    learns several) and the report (when written)."""

    run_dir: Path
    scenario: Scenario
    tree: BehaviourTree
    result: LearnResult
    moves: MovesResult | None = None
    report: Report | None = None
    resumed: int = 0  # recorded trials fed back to the learner

    @property
    def success(self) -> bool:
        """Move 0 met its success rule (`learning.success`) and, when the scenario learns
        several moves, every later move met its own (`continuous.success`)."""
        wanted = self.scenario.continuous.moves - 1
        return self.result.success and (wanted == 0 or (
            self.moves is not None and self.moves.caught == wanted))

    @property
    def report_path(self) -> Path | None:
        return None if self.report is None else self.report.html


@dataclass
class _Setup:
    run_dir: Path
    scenario: Scenario
    tree: BehaviourTree
    learner: str | None
    max_trials: int | None
    recorded: list[dict] = field(default_factory=list)


def _resume_setup(job: LearnJob) -> _Setup:
    from brachi.runs.folder import resume_run

    if job.scenario is not None or job.out is not None or job.overrides or any(
            v is not None for v in (job.learner, job.seed, job.max_steps, job.max_trials)):
        raise JobError("--resume:1:1: --resume RUN_DIR runs on as RUN_DIR/config.json says: "
                       "give no SCENARIO, --out, --set, --seed, --max-steps, --learner or "
                       "--max-trials")
    if not Path(job.resume).is_dir():
        raise JobError(f"{job.resume}:1:1: not a folder: give the run folder of a `brachi "
                       "learn` that was cut short")
    spec, tree, config, recorded = resume_run(job.resume)
    _check_finished(RunFolder(job.resume), recorded)
    _check_learner(config.learner or spec.learning.learner)
    return _Setup(Path(job.resume), spec, tree, config.learner, config.max_trials, recorded)


def _check_finished(folder: RunFolder, recorded: list[dict]) -> None:
    """A run whose result.json holds every recorded trial ended: resuming it would only
    write its result again."""
    from brachi.runs.folder import RESULT

    if not (folder / RESULT).is_file():
        return
    result = folder.read_result(finished=True)
    if result["n_trials"] == len(recorded) == len(result["trials"]):
        raise JobError(f"{folder / RESULT}:1:1: the run finished ({len(recorded)} trials, "
                       f"success: {'yes' if result['success'] else 'no'}): nothing to resume; "
                       "start a new run with `brachi learn`")


def _check_learner(name: str) -> None:
    """Before any file is written: the learner can run on this machine."""
    from brachi.learning import require_learners

    require_learners([name])


def _new_setup(job: LearnJob) -> _Setup:
    if job.scenario is None:
        raise JobError("SCENARIO:1:1: give a SCENARIO file, or --resume RUN_DIR")
    from brachi.config import ConfigError
    from brachi.config.loader import SET, regroup_overrides

    overrides = job.all_overrides()
    options = [(f"--{o.replace('_', '-')}", 1, True) for o in ("learner", "seed", "max_steps")
               if getattr(job, o) is not None]
    try:
        spec, tree = load_scenario(job.scenario, overrides)
    except ConfigError as err:
        raise regroup_overrides(err, [(SET, len(job.overrides), False), *options]) from None
    _check_learner(spec.learning.learner)
    run_dir = fresh_folder(job.out, spec.name)
    RunFolder(run_dir).write_config(Path(job.scenario), overrides,
                                    learner=spec.learning.learner, max_trials=job.max_trials)
    return _Setup(run_dir, spec, tree, job.learner, job.max_trials)


def learn_job(job: LearnJob, on_trial: OnTrial | None = None,
              hooks: LearnHooks | None = None) -> LearnJobResult:
    """Run a whole learn job (see the module's doc); `on_trial(step, index, trial)` after
    every trial. Raises JobError or RunFolderError for settings or a folder that cannot
    serve, ConfigError for bad input."""
    from brachi.learning.session import learn
    from brachi.report.meta import run_meta

    hooks = hooks or LearnHooks()
    setup = _resume_setup(job) if job.resume is not None else _new_setup(job)
    spec, tree = setup.scenario, setup.tree
    if hooks.on_start is not None:
        hooks.on_start(setup.run_dir, spec, setup.max_trials, len(setup.recorded))
    result = learn(spec, tree, setup.run_dir, on_trial=on_trial, meta=run_meta(spec, tree),
                   max_trials=setup.max_trials, learner=setup.learner,
                   workers=job.workers or os.cpu_count() or 1, resume=setup.recorded)
    if hooks.on_learned is not None:
        hooks.on_learned(result)
    done = LearnJobResult(setup.run_dir, spec, tree, result, resumed=len(setup.recorded))
    if result.success and spec.continuous.moves > 1:
        done.moves = _moves(done, hooks)
    if job.report:
        done.report = _learn_report(setup.run_dir, spec, tree, job.workers)
        if hooks.on_report is not None:
            hooks.on_report(done.report)
    return done


def _moves(done: LearnJobResult, hooks: LearnHooks) -> MovesResult:
    """The moves after the first, learned one after another, recorded in the run folder."""
    from brachi.learning.moves import learn_moves

    if hooks.on_moves_start is not None:
        hooks.on_moves_start(done.scenario.continuous.moves - 1)
    moves = learn_moves(done.scenario, done.tree, done.result.coefficients,
                        hooks.on_move_trial, hooks.on_move)
    RunFolder(done.run_dir).add_moves(moves.moves)
    if hooks.on_moves is not None:
        hooks.on_moves(moves)
    return moves


def _learn_report(run_dir: Path, scenario: Scenario, tree: BehaviourTree,
                  workers: int | None = None) -> Report:
    """Re-run the first and final trials into states/, render, and write the report
    (figures that cannot be made are listed as skipped, with what to install); the
    learning's figures are drawn meanwhile."""
    from brachi.report.capture import capture
    from brachi.report.drawing import learning_figures_meanwhile

    trials = RunFolder(run_dir).read_result(finished=True)["trials"]
    with learning_figures_meanwhile(Path(run_dir), workers) as learning_figures:
        if trials:
            capture(run_dir, scenario, tree, trials)
        drawn = learning_figures()
    return _report(Path(run_dir), workers, drawn)  # its pool forked with that one closed


def make_report(run_dir: Path | str, workers: int | None = None) -> Report:
    """Write report.html and report.md of a run folder from its saved results alone (no
    trial is run); ConfigError when it is no folder or a file of it is missing or bad,
    before anything is written. The trial figures need states/, which a learn job with its
    report writes. workers: figures drawn at once (default the cores)."""
    return _report(Path(run_dir), workers)


def _report(run_dir: Path, workers: int | None, drawn: dict[str, bytes] | None = None
            ) -> Report:
    from brachi.report import build_report
    from brachi.runs.folder import FIGURE_DIR, HTML_FILE, MD_FILE

    check_report_files(run_dir)
    with RunFolder(run_dir).unchanged_on_error(FIGURE_DIR, HTML_FILE, MD_FILE):
        return build_report(run_dir, workers, drawn)


def check_report_files(run_dir: Path) -> None:
    """What a report reads, each file as every command reads it, before anything is written:
    ConfigError when the folder is none or a file is missing or bad."""
    from brachi.config import ConfigError, Problem
    from brachi.runs.records import check_result

    folder = RunFolder(run_dir)
    if not folder.path.is_dir():
        raise ConfigError([Problem(str(folder.path), 1, 1, "", "not a folder: give a run "
                                   "folder written by `brachi learn`")])
    result = folder.read_result(finished=True)
    scenario, _ = folder.read_resolved_config()
    check_result(folder.path / "result.json", result, scenario)
    if folder.states_file.exists():
        folder.read_states()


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
               ladder: Path | str | None = None) -> ReplayJobResult:
    """Continuous locomotion with a run's learned coefficients, from rest, never reset: bar
    to bar until the ladder ends, the robot misses or it falls. Move 0 takes the learned
    coefficients, move k the learned move k (`moves:` of learned.yaml), or on another ladder
    the learned move of the same hand nearest in gap and rise (`brachi.learning.moves.
    plan_for`). `source`: a run folder or its learned.yaml; `ladder`: a YAML file whose
    `ladder:` to cross instead of the run's (no new trials); `bars`: the first `bars` bars
    (a uniform ladder may also grow). Writes OUT/replay.json (OUT default RUN_DIR/replay)
    and, with `video` where offscreen rendering works, replay.gif/mp4 and strobe.png.
    `on_start(moves, bars)` before the moves. ConfigError for a folder that is not a run's
    or a bad ladder file."""
    from brachi.config import load_ladder
    from brachi.engine.continuous import ContinuousRunner
    from brachi.learning.moves import plan_for
    from brachi.report.locomotion_media import VIDEO_FPS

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
    if on_start is not None:
        on_start(moves, spec.count)
    result = runner.run_moves(moves, plan=plan, frame_rate=VIDEO_FPS if video else 0.0,
                              seed=scenario.seed)
    doc = {"scenario": scenario.name, **({"ladder": str(ladder)} if ladder else {}),
           **traverse_summary(result, spec, source_moves)}
    done = ReplayJobResult(replay.path, doc, result, moves)
    with replay.staged() as staging:  # a failure leaves no replay/ behind, nor half of one
        staging.write_doc(doc)
        if video and result.frames is not None:
            from brachi.report.locomotion_media import write_media

            done.media, done.note = write_media(staging, runner.model, result.frames,
                                                result.frame_times, spec.axes)
    return done


def _replay_scenario(scenario: Scenario, ladder, bars: int | None) -> Scenario:
    """The scenario on `ladder` (its first `bars` bars), the target the bar after the start."""
    from pydantic import ValidationError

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


def load_any(path: Path | str) -> tuple[Scenario | None, BehaviourTree]:
    """A scenario file (it has a 'behaviour:' key) with its tree, or a behaviour file."""
    from collections.abc import Mapping

    from brachi.config import ConfigError, load_behaviour, load_yaml

    doc = load_yaml(path)
    data = doc.data
    if isinstance(data, Mapping) and "axes" in data:
        raise ConfigError([doc.problem("axes", "a sweep file: give a behaviour file or a "
                                       "scenario file (its `scenario:` names one)", key=True)])
    if isinstance(data, Mapping) and "behaviour" in data:
        return load_scenario(path)
    return None, load_behaviour(path)


def check_file(path: Path | str) -> str:
    """Validate any of brachi's YAML files and say which kind it is: a sweep file (it has
    'axes:'; checked with its base scenario), a ladder file ('ladder:' alone, for `brachi
    replay --ladder`), a scenario file ('behaviour:') or a behaviour file. ConfigError with
    every problem."""
    from collections.abc import Mapping

    from brachi.config import load_ladder, load_yaml
    from brachi.config.sweep import load_sweep

    data = load_yaml(path).data
    if isinstance(data, Mapping) and "axes" in data:
        load_sweep(path)
        return "sweep"
    if isinstance(data, Mapping) and set(data) <= {"ladder", "$schema", "description"} \
            and "ladder" in data:
        load_ladder(path)
        return "ladder"
    scenario, _ = load_any(path)
    return "behaviour" if scenario is None else "scenario"


def read_coefficients(path: Path | str, tree: BehaviourTree) -> dict[str, float]:
    """Coefficient name -> value from the ``coefficients:`` mapping of a YAML file (a
    learned.yaml, say), read as every command reads a learned.yaml
    (`brachi.runs.records.load_learned`); ConfigError naming each bad entry."""
    from brachi.config import ConfigError, Problem
    from brachi.runs.records import load_learned

    if Path(path).is_dir():
        raise ConfigError([Problem(str(path), 1, 1, "", "a folder: give a YAML file with "
                                   f"`coefficients:`, such as {Path(path) / 'learned.yaml'}")])
    return load_learned(path, tree).coefficients


def trial_job(scenario: Path | str, overrides: Sequence[str] = (),
              coefficients: Path | str | None = None) -> tuple[Scenario, TrialResult]:
    """One trial of a scenario, with the coefficients of a YAML file's ``coefficients:``
    (a learned.yaml) or, without one, as the scenario sets them."""
    from brachi.engine.trial import TrialRunner

    spec, tree = load_scenario(scenario, overrides)
    values = read_coefficients(coefficients, tree) if coefficients else None
    return spec, TrialRunner(spec, tree).run(values, seed=spec.seed)


def view_source(source: Path, overrides: Sequence[str] = ()) -> tuple[
        Scenario, BehaviourTree, dict[str, float] | None, str]:
    """What `brachi view` plays: a run folder's (or learned.yaml's) learned trial, or a
    scenario file's untuned one; the scenario, tree, coefficients and which trial it is."""
    source = Path(source)
    if source.is_dir() or source.name == "learned.yaml":
        folder, learned_file = open_source(source)
        scenario, tree, values, _ = folder.load(overrides, learned_file)
        return scenario, tree, values, "learned trial"
    scenario, tree = load_scenario(source, overrides)
    return scenario, tree, None, "untuned trial"
