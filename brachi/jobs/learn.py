"""A learn job: what `brachi learn` runs, from its settings to the run folder and report.

    from brachi.jobs import LearnJob, learn_job, make_report, replay_job

    done = learn_job(LearnJob("scenarios/overhand.yaml", out=Path("runs/mine")))
    make_report(done.run_dir)            # report.html and report.md again
    replay_job(done.run_dir, bars=5)     # bar to bar along a five-bar ladder

A learn job validates its settings, applies the overrides once, creates the run folder,
writes config.json, learns (`learn_run`: `brachi.learning.session.learn` into the folder),
learns the later moves one after another when the scenario asks for several
(`brachi.learning.moves`), and writes the report. Every file it writes is described in
`brachi.runs.folder`; `make_report` and `replay_job` accept any folder it writes, and a
folder written by `learn_run` too.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from brachi.assets import scenario_file
from brachi.config import BehaviourTree, ConfigError, Scenario, load_scenario
from brachi.config.loader import SET, regroup_overrides
from brachi.jobs.errors import JobError
from brachi.jobs.skills import first_prediction, read_skill_book, write_skills
from brachi.learning import require_learners
from brachi.learning.moves import MovesResult, learn_moves
from brachi.learning.session import (
    LearnResult,
    OnTrial,
    learn,
    learned_record,
    result_record,
)
from brachi.learning.skills import Prediction, SkillBook
from brachi.report.meta import run_meta
from brachi.runs import RunFolder, clear_leftovers, fresh_folder, resume_run
from brachi.runs.names import HTML_FILE, MD_FILE, RESULT

if TYPE_CHECKING:
    from brachi.report import Report

__all__ = ["LearnHooks", "LearnJob", "LearnJobResult", "check_finished",
           "learn_job", "learn_run"]


@dataclass(frozen=True)
class LearnJob:
    """What to learn, and how: the settings of `brachi learn`.

    scenario: the scenario YAML file (None with `resume`). overrides: KEY=VALUE settings
    (as --set). out: the run folder, empty or new (default runs/NAME-YYYYmmdd-HHMMSS).
    learner, seed, max_steps: the same as the overrides learning.learner=, seed=,
    learning.max_steps=. max_trials: the trial budget (default: the paper's rule's).
    workers: trials at once, and the report's figures drawn at once (default the cores;
    results do not depend on it). report: write report.html and report.md. resume: a
    killed run's folder to continue, with no other setting. skills: run folders whose
    skills.json each move starts from (`brachi.learning.skills`; with them the later moves
    add their own, as `continuous.skills: own`).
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
    ladder: Path | None = None
    resume: Path | None = None
    skills: Sequence[Path] = ()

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
    prediction: Prediction | None = None  # the skills' the first move started from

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
    moves: list[dict] = field(default_factory=list)  # the later moves' recorded trials
    report: bool = True
    skills: SkillBook | None = None  # the skills the moves start from (`--skills`, own)


def _resume_setup(job: LearnJob) -> _Setup:
    if job.scenario is not None or job.out is not None or job.overrides or job.ladder \
            or job.skills or any(v is not None for v in (job.learner, job.seed, job.max_steps,
                                                         job.max_trials)):
        raise JobError("--resume:1:1: --resume RUN_DIR runs on as RUN_DIR/config.json says: "
                       "give no SCENARIO, --ladder, --out, --set, --seed, --max-steps, "
                       "--learner, --max-trials or --skills")
    if not Path(job.resume).is_dir():
        raise JobError(f"{job.resume}:1:1: not a folder: give the run folder of a `brachi "
                       "learn` that was cut short")
    resumed = resume_run(job.resume)
    clear_leftovers(RunFolder(job.resume))  # half-made files a kill left: made again
    settings, spec = resumed.settings, resumed.scenario
    report = settings.report and job.report
    check_finished(RunFolder(job.resume), resumed.trials, spec, report)
    require_learners([settings.learner or spec.learning.learner])
    book = read_skill_book(settings.skills, spec.seed) if settings.skills else None
    return _Setup(Path(job.resume), spec, resumed.tree, settings.learner, settings.max_trials,
                  resumed.trials, resumed.moves, report, book)


def check_finished(folder: RunFolder, recorded: list[dict], scenario: Scenario,
                   report: bool) -> None:
    """JobError for a run that ended (resuming it would only write its files again): its
    result.json holds every recorded trial and, when it learns later moves, their records,
    and it has its report when it ends with one."""
    if not (folder / RESULT).is_file():
        return
    result = folder.read_result()
    first = result["n_trials"] == len(recorded) == len(result["trials"])
    moves = scenario.continuous.moves == 1 or not result["success"] or "moves" in result
    reported = not report or all((folder / name).is_file() for name in (HTML_FILE, MD_FILE))
    if first and moves and reported:
        raise JobError(f"{folder / RESULT}:1:1: the run finished ({len(recorded)} trials, "
                       f"success: {'yes' if result['success'] else 'no'}): nothing to resume; "
                       "start a new run with `brachi learn`")


def _new_setup(job: LearnJob) -> _Setup:
    if job.scenario is None:
        raise JobError("SCENARIO:1:1: give a SCENARIO file, or --resume RUN_DIR")
    overrides = job.all_overrides()
    options = [(f"--{o.replace('_', '-')}", 1, True) for o in ("learner", "seed", "max_steps")
               if getattr(job, o) is not None]
    try:
        spec, tree = load_scenario(job.scenario, overrides, ladder=job.ladder)
    except ConfigError as err:
        raise regroup_overrides(err, [(SET, len(job.overrides), False), *options]) from None
    require_learners([spec.learning.learner])
    book = read_skill_book(job.skills, spec.seed) if job.skills else None  # checked first
    run_dir = fresh_folder(job.out, spec.name)
    RunFolder(run_dir).write_settings(Path(scenario_file(job.scenario)), overrides,
                                      learner=spec.learning.learner, max_trials=job.max_trials,
                                      report=job.report, skills=job.skills,
                                      ladder_file=job.ladder)
    return _Setup(run_dir, spec, tree, job.learner, job.max_trials, report=job.report,
                  skills=book)


def learn_job(job: LearnJob, on_trial: OnTrial | None = None,
              hooks: LearnHooks | None = None) -> LearnJobResult:
    """Run a whole learn job (see the module's doc); `on_trial(step, index, trial)` after
    every trial. Raises JobError or RunFolderError for settings or a folder that cannot
    serve, ConfigError for bad input."""
    hooks = hooks or LearnHooks()
    setup = _resume_setup(job) if job.resume is not None else _new_setup(job)
    spec, tree = setup.scenario, setup.tree
    if hooks.on_start is not None:
        hooks.on_start(setup.run_dir, spec, setup.max_trials, len(setup.recorded))
    book = setup.skills
    if book is None and spec.continuous.skills == "own":
        book = SkillBook(seed=spec.seed)  # the moves learned before each one
    prediction = first_prediction(book, spec, tree) if book is not None else None
    warm = {} if prediction is None else {"learner": "warm", "jacobian": prediction.W,
                                          "initial": prediction.coefficients}
    result = learn_run(setup.run_dir, spec, tree, run_meta(spec, tree), prediction,
                       on_trial=on_trial, max_trials=setup.max_trials,
                       workers=job.workers or os.cpu_count() or 1, resume=setup.recorded,
                       **({"learner": setup.learner} | warm))
    if hooks.on_learned is not None:
        hooks.on_learned(result)
    done = LearnJobResult(setup.run_dir, spec, tree, result, resumed=len(setup.recorded),
                          prediction=prediction)
    if result.success and spec.continuous.moves > 1:
        done.moves = _moves(done, hooks, setup.moves, book)
    write_skills(setup.run_dir, spec)
    if setup.report:
        from brachi.jobs.report import learn_report  # matplotlib: 0.4 s a --no-report learn saves

        done.report = learn_report(setup.run_dir, spec, tree, job.workers)
        if hooks.on_report is not None:
            hooks.on_report(done.report)
    return done


def learn_run(run_dir: Path, scenario: Scenario, tree: BehaviourTree,
              meta: dict | None = None, prediction: Prediction | None = None,
              **options: Any) -> LearnResult:
    """Learn `scenario` into the run folder `run_dir`: resolved_config.json and trials.jsonl
    as the trials come, then result.json (with `meta`, the run's metadata, and the skills'
    `prediction` the first move started from, when given) and learned.yaml. `options`: those
    of `brachi.learning.session.learn` (on_trial, learner, max_trials, workers, resume,
    initial, jacobian, ...)."""
    folder = RunFolder(run_dir)
    result = learn(scenario, tree, folder.trial_log(scenario, tree), **options)
    folder.write_result(result_record(scenario, result, meta, prediction=prediction))
    folder.write_learned(learned_record(scenario, result))
    return result


def _moves(done: LearnJobResult, hooks: LearnHooks, recorded: list[dict],
           skills: SkillBook | None) -> MovesResult:
    """The moves after the first, learned one after another, their trials into moves.jsonl
    as they come (resuming, the `recorded` ones fed back first), then result.json and
    learned.yaml written again whole, with the moves."""
    if hooks.on_moves_start is not None:
        hooks.on_moves_start(done.scenario.continuous.moves - 1)
    folder = RunFolder(done.run_dir)
    log = folder.moves_log()
    log.start(recorded)
    try:
        moves = learn_moves(done.scenario, done.tree, done.result.coefficients,
                            hooks.on_move_trial, hooks.on_move, log=log, resume=recorded,
                            skills=skills)
    except BaseException:
        log.close(whole=False)  # a refused resume changes nothing; an interrupted run's lines
        raise
    log.close()
    meta = folder.read_result().get("meta")
    folder.write_result(result_record(done.scenario, done.result, meta, moves.moves,
                                      done.prediction))
    folder.write_learned(learned_record(done.scenario, done.result, moves.moves))
    if hooks.on_moves is not None:
        hooks.on_moves(moves)
    return moves
