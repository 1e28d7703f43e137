"""`brachi learn`: one learn job (`brachi.jobs.learn_job`), its progress and its outcome."""

from __future__ import annotations

import math
import statistics
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

from brachi.cli.console import (
    SetOption,
    catch_state,
    catch_word,
    config_errors,
    interruptible,
    num,
    say_report,
    stderr,
    stdout,
)
from brachi.config.learners import LEARNERS
from brachi.learning.verdicts import move_verdict, outside_note
from brachi.runs.records import trials_run

if TYPE_CHECKING:
    from brachi.config import Scenario
    from brachi.engine.trial import TrialResult
    from brachi.jobs import LearnHooks
    from brachi.learning.moves import MovesResult
    from brachi.learning.session import LearnResult

EXAMPLE = "brachi learn scenarios/overhand.yaml --max-steps 3 --seed 1"


ScenarioOrNone = Annotated[Path | None, typer.Argument(
    metavar="SCENARIO", help="Scenario YAML file (none with --resume).", show_default=False)]
OutOption = Annotated[Path | None, typer.Option(
    "--out", "-o", help="Run folder; default runs/NAME-YYYYmmdd-HHMMSS. Must be empty.",
    show_default=False)]
SeedOption = Annotated[int | None, typer.Option(
    min=0, help="Seed of the run (overrides the scenario's seed).")]
MaxStepsOption = Annotated[int | None, typer.Option(
    min=1, max=100, help="Learning steps at most (overrides learning.max_steps).")]
LearnerOption = Annotated[str | None, typer.Option(
    help=f"Learner, of: {', '.join(LEARNERS)} (newton: the paper's rule); the same as --set "
    "learning.learner=NAME.", show_default=False)]
MaxTrialsOption = Annotated[int | None, typer.Option(
    min=1, max=10000, help="Trials at most; default the trials the paper's rule runs in "
    "learning.max_steps steps.", show_default=False)]
NoReportOption = Annotated[bool, typer.Option(
    "--no-report", help="Do not write report.html and report.md.")]
WorkersOption = Annotated[int | None, typer.Option(
    min=1, max=256, help="Trials run at once (this thread and worker threads), and the "
    "report's figures drawn at once; default: the cores. Results do not depend on it.",
    show_default=False)]
SkillsOption = Annotated[list[Path] | None, typer.Option(
    "--skills", metavar="RUN_DIR", help="Start each move from the prediction of the skills "
    "RUN_DIR/skills.json holds (its learned moves), with their W; repeatable. The later moves "
    "add their own as they are learned.", show_default=False)]
LadderOption = Annotated[Path | None, typer.Option(
    "--ladder", metavar="FILE", help="Learn on this file's `ladder:` (a ladder file, `brachi "
    "ladder random`, or a scenario file) in place: every move from its start bar to its last "
    "bar, with the scenario's `continuous` settings.", show_default=False)]
ResumeOption = Annotated[Path | None, typer.Option(
    "--resume", metavar="RUN_DIR", help="Continue a killed run in RUN_DIR (with its "
    "config.json and trials.jsonl); no SCENARIO or other settings.", show_default=False)]


def learn(
    scenario: ScenarioOrNone = None,
    out: OutOption = None,
    seed: SeedOption = None,
    max_steps: MaxStepsOption = None,
    learner: LearnerOption = None,
    max_trials: MaxTrialsOption = None,
    set_: SetOption = None,
    no_report: NoReportOption = False,
    workers: WorkersOption = None,
    ladder: LadderOption = None,
    resume: ResumeOption = None,
    skills: SkillsOption = None,
) -> None:
    """Learn the scenario's coefficients with its learner (default: the paper's rule, newton).

    Writes trials.jsonl, result.json and learned.yaml into the run folder. Exits 0 when a
    trial caught and held the target bar, 1 when learning ended without (results kept).
    """
    from brachi.jobs import LearnJob, learn_job

    job = LearnJob(scenario=scenario, overrides=tuple(set_ or ()), out=out, learner=learner,
                   max_trials=max_trials, max_steps=max_steps, seed=seed, workers=workers,
                   report=not no_report, ladder=ladder, resume=resume,
                   skills=tuple(skills or ()))
    progress = _TrialProgress()
    try:
        with config_errors(), interruptible(progress.resume_command):
            done = learn_job(job, on_trial=progress, hooks=_hooks(progress))
    finally:
        progress.stop()
    raise typer.Exit(0 if done.success else 1)


def _hooks(progress: _TrialProgress) -> LearnHooks:
    from brachi.jobs import LearnHooks

    return LearnHooks(on_start=progress.start, on_learned=progress.learned,
                      on_moves_start=_moves_start, on_move_trial=_move_trial,
                      on_move=_move_done, on_moves=_moves_done, on_report=say_report)


def _moves_start(count: int) -> None:
    stderr().print(f"learning {count} more moves, each from where the one before left the "
                   "robot ...")


def _move_trial(step: int, index: int, res: TrialResult) -> None:
    stderr().print(f"  step {step} trial {index:3d} {catch_state(res)}", markup=False)


def _move_done(move: dict) -> None:
    costs = ", ".join(f"{c:.2f}" for c in move["cost"])
    how = (f"caught at once with move {move['start_from']}'s coefficients" if move["reused"]
           else f"from move {move['start_from']}'s coefficients")
    tries = f", {move['attempts']} attempts" if move["attempts"] > 1 else ""
    stdout().print(
        f"move {move['move']} (bar {move['from_bar']} -> {move['to_bar']}, {move['free_hand']} "
        f"hand, gap {move['gap']:.3f} m, rise {move['rise']:+.3f} m): {move_verdict(move)} in "
        f"{_count(move['n_trials'], 'trial')}, {_count(move['steps'], 'step')}{tries} ({how}, "
        f"{move['start_why']}); cost {costs}; safety rails acted {move['rail_events']} times"
        + (f"; {note}" if (note := outside_note(move)) else ""), soft_wrap=True)
    for line in move["notes"]:
        stderr().print(f"  move {move['move']} {line}", markup=False, soft_wrap=True)


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _moves_done(moves: MovesResult) -> None:
    later = [trials_run(m) for m in moves.moves]
    median = f", median {statistics.median(later):g} trials a move" if later else ""
    stdout().print(f"later moves: {moves.message}{median}", soft_wrap=True)


class _TrialProgress:
    """A progress bar over the run's trials on stderr, and one line per trial above it; at
    the end the steps' table and the outcome on stdout."""

    def __init__(self) -> None:
        self.progress = None
        self.step = 0
        self.run_dir = Path()
        self.scenario: Scenario | None = None

    def start(self, run_dir: Path, scenario: Scenario, max_trials: int | None,
              recorded: int) -> None:
        if recorded:
            stderr().print(f"resuming {run_dir}: {recorded} recorded trials fed to the "
                           "learner without simulating", markup=False, soft_wrap=True)
        self.run_dir, self.scenario = run_dir, scenario
        n = len(scenario.learning.coefficients)
        total = max_trials or (scenario.learning.max_steps - 1) * n + 1  # last: no probes
        self.first_index = next(iter(scenario.indices))
        self.progress = Progress(
            "[progress.description]{task.description}", BarColumn(), MofNCompleteColumn(),
            TimeElapsedColumn(), console=stderr(), transient=False,
        )
        self.task = self.progress.add_task("learning", total=total)
        self.progress.start()

    def resume_command(self) -> str | None:
        """What continues this run once its folder is made."""
        return f"brachi learn --resume {self.run_dir}" if self.scenario is not None else None

    def stop(self) -> None:
        if self.progress is not None:
            done = self.progress.tasks[0].completed  # learning may end before the last step
            self.progress.update(self.task, total=done)
            self.progress.stop()
            self.progress = None

    def __call__(self, step: int, index: int, trial: TrialResult) -> None:
        role = "current" if step != self.step else "probe"
        self.step = step
        value = trial.performance.get(self.first_index, math.nan)
        self.progress.console.print(
            f"step {step} trial {index:>3} {role:<7} {catch_word(trial)}  cost "
            f"{trial.cost:.3f}  {self.first_index} {num(value)}"
            + (f"  [yellow]{trial.failure}[/]" if trial.failure else "")
        )
        self.progress.update(self.task, advance=1, description=f"step {step}")

    def learned(self, result: LearnResult) -> None:
        self.stop()
        console = stdout()
        from brachi.views.learn import learn_line, learn_table

        console.print(learn_table(self.scenario, result))
        console.print(learn_line(result, self.run_dir), soft_wrap=True)
        for line in [*result.notes, result.message]:
            if line:
                stderr().print(line, markup=False, soft_wrap=True)
