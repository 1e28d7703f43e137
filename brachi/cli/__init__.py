"""The ``brachi`` command: the one place that prints and exits.

Results go to stdout, diagnostics and progress to stderr. Bad input (a ``ConfigError``) prints
``file:line:col: path: message`` lines and exits 2 with no traceback. MuJoCo, dm_control and
the learner are imported inside the commands that need them, so ``--help`` and ``check`` stay
quick.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table
from rich.tree import Tree

import brachi
from brachi.cli.compare import compare
from brachi.cli.report import report
from brachi.config import (
    BehaviourTree,
    ConfigError,
    Problem,
    Scenario,
    load_behaviour,
    load_scenario,
    load_yaml,
)

if TYPE_CHECKING:
    from brachi.learning.session import LearnResult
    from brachi.trial import TrialResult

app = typer.Typer(
    name="brachi",
    help="Learn brachiation for a simulated Gorilla Robot II from YAML (Kajima et al. 2003).",
    epilog="Example: `brachi learn scenarios/overhand.yaml --max-steps 3`",
    no_args_is_help=True,
    add_completion=True,
    rich_markup_mode="markdown",
    pretty_exceptions_show_locals=False,
)

ScenarioArg = Annotated[
    Path, typer.Argument(metavar="SCENARIO", help="Scenario YAML file.", show_default=False)
]
SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        "-s",
        metavar="KEY=VALUE",
        help="Override one scenario value by its dotted key, e.g. ladder.spacing=0.45. Repeatable.",
        show_default=False,
    ),
]


def _stdout() -> Console:
    return Console(highlight=False)


def _stderr() -> Console:
    return Console(stderr=True, highlight=False)


def _fail(message: str, code: int = 2) -> NoReturn:
    """Print ``message`` to stderr, unformatted, and exit with ``code``."""
    typer.echo(message, err=True)
    raise typer.Exit(code)


@contextmanager
def _config_errors() -> Iterator[None]:
    """Bad input ends here: its problems on stderr, exit code 2, no traceback."""
    try:
        yield
    except ConfigError as err:
        _fail(str(err))


def _version(value: bool) -> None:
    if value:
        typer.echo(f"brachi {brachi.__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Print the version."),
    ] = False,
) -> None:
    """Learn brachiation for a simulated Gorilla Robot II from YAML (Kajima et al. 2003)."""


# --------------------------------------------------------------------------- learn


@app.command(epilog="Example: `brachi learn scenarios/overhand.yaml --max-steps 3 --seed 1`")
def learn(
    scenario: Annotated[
        Path | None,
        typer.Argument(metavar="SCENARIO", help="Scenario YAML file (none with --resume).",
                       show_default=False),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out", "-o", help="Run folder; default runs/NAME-YYYYmmdd-HHMMSS. Must be empty.",
            show_default=False,
        ),
    ] = None,
    seed: Annotated[
        int | None, typer.Option(min=0, help="Seed of the run (overrides the scenario's seed).")
    ] = None,
    max_steps: Annotated[
        int | None,
        typer.Option(min=1, max=100, help="Learning steps at most (overrides learning.max_steps)."),
    ] = None,
    learner: Annotated[
        str | None,
        typer.Option(help="Learner: newton (the paper's rule), broyden, affine, damped, cma or "
                     "fdls; the same as --set learning.learner=NAME.", show_default=False),
    ] = None,
    max_trials: Annotated[
        int | None,
        typer.Option(min=1, max=10000, help="Trials at most; default the trials the paper's rule "
                     "runs in learning.max_steps steps.", show_default=False),
    ] = None,
    set_: SetOption = None,
    no_report: Annotated[
        bool, typer.Option("--no-report", help="Do not write report.html and report.md.")
    ] = False,
    workers: Annotated[
        int | None,
        typer.Option(min=1, max=256, help="Trials run at once (this process and worker "
                     "processes); default: the cores. Results do not depend on it.",
                     show_default=False),
    ] = None,
    resume: Annotated[
        Path | None,
        typer.Option("--resume", metavar="RUN_DIR", help="Continue a killed run in RUN_DIR "
                     "(with its config.json and trials.jsonl); no SCENARIO or other settings.",
                     show_default=False),
    ] = None,
) -> None:
    """Learn the scenario's coefficients with its learner (default: the paper's rule, newton).

    Writes trials.jsonl, result.json and learned.yaml into the run folder. Exits 0 when a
    trial caught and held the target bar, 1 when learning ended without (results kept).
    """
    from brachi.cli.report import learn_report, start_run
    from brachi.learning.session import learn as run_learning
    from brachi.run_folder import resume_run, save_run_config

    recorded: list[dict] = []
    if resume is not None:
        if scenario is not None or out is not None or set_ or learner is not None or any(
                v is not None for v in (seed, max_steps, max_trials)):
            _fail("--resume RUN_DIR runs on as RUN_DIR/config.json says: give no SCENARIO, "
                  "--out, --set, --seed, --max-steps, --learner or --max-trials")
        with _config_errors():
            spec, tree, config, recorded = resume_run(resume)
        run_dir, learner, max_trials = resume, config.learner, config.max_trials
        _stderr().print(f"resuming {run_dir}: {len(recorded)} recorded trials fed to the "
                        "learner without simulating", markup=False, soft_wrap=True)
    else:
        if scenario is None:
            _fail("give a SCENARIO file, or --resume RUN_DIR")
        if learner is not None:
            set_ = [*(set_ or ()), f"learning.learner={learner}"]
        with _config_errors():
            spec, tree = load_scenario(scenario, set_ or ())
        if seed is not None:
            spec = spec.model_copy(update={"seed": seed})
        if max_steps is not None:
            learning = spec.learning.model_copy(update={"max_steps": max_steps})
            spec = spec.model_copy(update={"learning": learning})
        run_dir = _run_folder(out, spec.name)
        save_run_config(run_dir, scenario, [*(set_ or ()), *_cli_overrides(seed, max_steps)],
                        learner=spec.learning.learner, max_trials=max_trials)
    meta = start_run(run_dir, spec, tree)
    with _TrialProgress(spec, max_trials) as on_trial, _config_errors():
        result = run_learning(spec, tree, run_dir, on_trial=on_trial, meta=meta,
                              max_trials=max_trials, learner=learner,
                              workers=workers or os.cpu_count() or 1, resume=recorded)
    console = _stdout()
    console.print(_learn_table(spec, result))
    console.print(_learn_line(result, run_dir), soft_wrap=True)
    for line in [*result.notes, result.message]:
        if line:
            _stderr().print(line, markup=False, soft_wrap=True)
    success = result.success
    if success and spec.continuous.learn_periodic:
        success = _learn_periodic(run_dir, spec, tree, result.coefficients)
    if not no_report:
        learn_report(run_dir, spec, tree)
    raise typer.Exit(0 if success else 1)


def _learn_periodic(run_dir: Path, spec: Scenario, tree: BehaviourTree,
                    first: dict[str, float]) -> bool:
    """The periodic move of continuous locomotion, after the first move is learned."""
    from brachi.learning.periodic import add_periodic

    err = _stderr()
    err.print("learning the periodic move (two-move trials) ...")

    def on_trial(step: int, index: int, res: TrialResult) -> None:
        state = "caught" if res.caught else "missed"
        err.print(f"periodic step {step} trial {index:3d} {state}", markup=False)

    periodic = add_periodic(run_dir, spec, tree, first, on_trial)
    _stdout().print(f"periodic move: {'learned' if periodic.success else 'not learned'} "
                    f"({periodic.message}), steps {periodic.steps}, trials "
                    f"{periodic.n_trials}", soft_wrap=True)
    return periodic.success


def _cli_overrides(seed: int | None, max_steps: int | None) -> list[str]:
    """--seed and --max-steps as the --set values that mean the same."""
    return [*([f"seed={seed}"] if seed is not None else []),
            *([f"learning.max_steps={max_steps}"] if max_steps is not None else [])]


def _run_folder(out: Path | None, name: str) -> Path:
    """``out``, or a fresh ``runs/NAME-TIME``; never a folder that already holds files."""
    if out is None:
        out = Path("runs") / f"{name.replace(' ', '_')}-{datetime.now():%Y%m%d-%H%M%S}"
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        _fail(f"{out}: the run folder exists and is not empty; choose another --out")
    return out


class _TrialProgress:
    """A progress bar over the run's trials on stderr, and one line per trial above it."""

    def __init__(self, scenario: Scenario, max_trials: int | None = None) -> None:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

        n = len(scenario.learning.coefficients)
        self.total = max_trials or (scenario.learning.max_steps - 1) * n + 1  # last: no probes
        self.first_index = next(iter(scenario.indices))
        self.progress = Progress(
            "[progress.description]{task.description}", BarColumn(), MofNCompleteColumn(),
            TimeElapsedColumn(), console=_stderr(), transient=False,
        )
        self.task = self.progress.add_task("learning", total=self.total)
        self.step = 0

    def __enter__(self) -> _TrialProgress:
        self.progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        done = self.progress.tasks[0].completed  # learning may end before the last step
        self.progress.update(self.task, total=done)
        self.progress.stop()

    def __call__(self, step: int, index: int, trial: TrialResult) -> None:
        role = "current" if step != self.step else "probe"
        self.step = step
        value = trial.performance.get(self.first_index, math.nan)
        self.progress.console.print(
            f"step {step} trial {index:>3} {role:<7} {_catch_word(trial)}  cost "
            f"{trial.cost:.3f}  {self.first_index} {_num(value)}"
            + (f"  [yellow]{trial.failure}[/]" if trial.failure else "")
        )
        self.progress.update(self.task, advance=1, description=f"step {step}")


def _catch_word(trial: TrialResult) -> str:
    """held (caught and hung from the target bar alone), caught (but not held) or missed."""
    if trial.caught and trial.held:
        return "[green]held  [/]"
    return "[yellow]caught[/]" if trial.caught else "[red]missed[/]"


def _learn_table(scenario: Scenario, result: LearnResult) -> Table:
    """Per step: the current trial's performance p and error e of each index, and the catch."""
    table = Table(title="learning steps: p (top) and e = p* - p (bottom) of each index")
    table.add_column("step", justify="right")
    table.add_column("caught")
    table.add_column("cost", justify="right")
    for name in scenario.indices:
        table.add_column(name, justify="right")
    for trial in result.trials:
        if trial["role"] != "current":
            continue
        cells = []
        for name in scenario.indices:
            ok = trial["within_tolerance"].get(name, False)
            style = "green" if ok else "red"
            cells.append(f"[{style}]{_num(trial['performance'][name])}\n"
                         f"{_num(trial['error'][name])}[/]")
        caught = ("held" if trial["held"] else "caught") if trial["caught"] else "no"
        table.add_row(str(trial["step"]), caught, f"{trial['cost']:.3f}", *cells)
    return table


def _learn_line(result: LearnResult, run_dir: Path) -> str:
    last = result.trials[-1] if result.trials else {}
    b2b = last.get("bar_to_bar")
    word = "[green]success[/]" if result.success else "[red]no success[/]"
    rails = len(result.notes)
    return (f"{word}: steps {result.steps}, trials {result.n_trials}, "
            f"wall time {result.wall_time:.1f} s, bar to bar "
            f"{'-' if b2b is None else f'{b2b:.3f} s'}, safety rails acted "
            f"{'[yellow]' if rails else ''}{rails}{'[/]' if rails else ''} times, run folder "
            f"{escape(str(run_dir))}")


# --------------------------------------------------------------------------- trial


@app.command(epilog="Example: `brachi trial scenarios/overhand.yaml --coefficients "
             "runs/overhand-20250101-120000/learned.yaml`")
def trial(
    scenario: ScenarioArg,
    set_: SetOption = None,
    coefficients: Annotated[
        Path | None,
        typer.Option(help="A learned.yaml (a mapping with 'coefficients:') whose values to run.",
                     show_default=False),
    ] = None,
    as_json: Annotated[
        bool, typer.Option("--json", help="Print the trial's summary as JSON.")
    ] = False,
) -> None:
    """Run one trial and print its indices, errors, catch, hold and bar-to-bar time."""
    from brachi.trial import TrialRunner

    with _config_errors():
        spec, tree = load_scenario(scenario, set_ or ())
        values = _read_coefficients(coefficients, tree) if coefficients else None
    result = TrialRunner(spec, tree).run(values, seed=spec.seed)
    if as_json:
        typer.echo(json.dumps(result.summary(), indent=2))
        return
    console = _stdout()
    console.print(_trial_table(spec, result))
    console.print(_trial_line(result), soft_wrap=True, markup=False)


def _read_coefficients(path: Path, tree: BehaviourTree) -> dict[str, float]:
    """Coefficient name -> value from the ``coefficients:`` mapping of a YAML file."""
    doc = load_yaml(path)
    data = doc.data.get("coefficients") if isinstance(doc.data, dict) else None
    if not isinstance(data, dict):
        raise ConfigError([doc.problem("coefficients", "need a mapping 'coefficients:' of "
                                       "coefficient name -> value")])
    known = tree.coefficient_names()
    problems: list[Problem] = []
    for name, value in data.items():
        where = f"coefficients.{name}"
        if name not in known:
            problems.append(doc.problem(where, f"no behaviour names coefficient '{name}'",
                                        key=True))
        elif isinstance(value, bool) or not isinstance(value, int | float):
            problems.append(doc.problem(where, f"must be a number, got {value!r}"))
    if problems:
        raise ConfigError(problems)
    return {name: float(value) for name, value in data.items()}


def _trial_table(scenario: Scenario, result: TrialResult) -> Table:
    table = Table(title="performance indices (m or rad)")
    for column in ("index", "p", "p*", "e = p* - p", "tolerance", "ok"):
        table.add_column(column, justify="left" if column in ("index", "ok") else "right")
    for name, spec in scenario.indices.items():
        ok = result.within_tolerance.get(name, False)
        table.add_row(name, _num(result.performance[name]), _num(spec.target),
                      _num(result.errors[name]), _num(spec.tolerance, signed=False),
                      "[green]yes[/]" if ok else "[red]no[/]")
    return table


def _trial_line(result: TrialResult) -> str:
    catch = f"yes at {result.catch_time:.3f} s" if result.catch_time is not None else "no"
    b2b = "-" if result.bar_to_bar is None else f"{result.bar_to_bar:.3f} s"
    line = (f"caught: {catch}, held: {'yes' if result.held else 'no'}, bar to bar: {b2b}, "
            f"cost {result.cost:.3f}")
    if result.closest_approach is not None:
        line += f", closest approach {result.closest_approach:.4f} m"
    if result.catch_work is not None:
        line += (f", catch work {result.catch_work:+.2f} J, peak wrist force "
                 f"{result.catch_peak_force:.0f} N")
    return line + (f", failure: {result.failure}" if result.failure else "")


# --------------------------------------------------------------------------- check


@app.command(epilog="Example: `brachi check scenarios/*.yaml behaviours/*.yaml`")
def check(
    files: Annotated[
        list[Path],
        typer.Argument(metavar="FILE",
                       help="Scenario or behaviour YAML files (a scenario has 'behaviour:').",
                       show_default=False),
    ],
) -> None:
    """Validate scenario and behaviour files: 'ok FILE' for each good one, exit 2 if any is bad."""
    bad = False
    for path in files:
        try:
            _load_any(path)
        except ConfigError as err:
            typer.echo(str(err), err=True)
            bad = True
        else:
            typer.echo(f"ok {path}")
    if bad:
        raise typer.Exit(2)


def _load_any(path: Path) -> tuple[Scenario | None, BehaviourTree]:
    """A scenario file (it has a 'behaviour:' key) with its tree, or a behaviour file."""
    data = load_yaml(path).data
    if isinstance(data, Mapping) and "behaviour" in data:
        return load_scenario(path)
    return None, load_behaviour(path)


# --------------------------------------------------------------------------- tree


@app.command(epilog="Example: `brachi tree behaviours/overhand.yaml`")
def tree(
    file: Annotated[
        Path,
        typer.Argument(metavar="FILE", help="Scenario or behaviour YAML file.", show_default=False),
    ],
) -> None:
    """Show the behaviour tree: coordinators, behaviours, joints, coefficients and knots."""
    from brachi.cli.tree import origin_marks

    with _config_errors():
        scenario, behaviours = _load_any(file)
        marks = origin_marks(file)  # where each part is from, when the file extends another
    learned = list(scenario.learning.coefficients) if scenario else []
    _stdout().print(_tree_view(behaviours, set(learned), marks))
    if learned:
        _stdout().print(f"{scenario.name} learns (bold): {', '.join(learned)}")


def _tree_view(tree: BehaviourTree, learned: set[str],
               marks: Mapping[str, str] | None = None) -> Tree:
    """Rich tree; coefficients the scenario learns are shown in bold, `marks` (dotted path ->
    'inherited from ...', see brachi.cli.tree) after the parts they name."""
    from brachi.cli.tree import coordinator_note, note

    marks = marks or {}
    root = Tree(f"[bold]{tree.name}[/]  (end {tree.end:g} s)")
    windows = tree.windows()
    for cname, coord in tree.coordinators.items():
        t0, t1 = windows[cname]
        release = f", releases the {coord.release}" if coord.release != "none" else ""
        node = root.add(f"[bold cyan]{cname}[/]  start {coord.start:g} s, "
                        f"window [{t0:g}, {t1:g}) s{release}" + coordinator_note(marks, cname))
        for bname, beh in coord.behaviours.items():
            leaf = node.add(f"[bold]{bname}[/]  group '{beh.group}'"
                            + note(marks, f"coordinators.{cname}.behaviours.{bname}"))
            channels = tree.joint_groups[beh.group]
            leaf.add("joints: " + "; ".join(f"{ch} -> {', '.join(js)}"
                                            for ch, js in channels.items())
                     + note(marks, f"joint_groups.{beh.group}"))
            leaf.add(_coefficient_line(beh.amplitude, beh.timing, beh.onset_time,
                                       beh.onset is None, learned))
            leaf.add(_knot_table(beh.knots, list(channels)))
    return root


def _coefficient_line(amplitude: list[str], timing: str | None, onset: float, default: bool,
                      learned: set[str]) -> str:
    def show(name: str) -> str:
        return f"[bold magenta]{name}[/]" if name in learned else name

    amp = " x ".join(show(n) for n in amplitude) or "-"
    onset_text = f"{onset:g} s" + (" (default: mid-knots)" if default else "")
    return (f"coefficients: amplitude {amp}, timing {show(timing) if timing else '-'}, "
            f"onset {onset_text}")


def _knot_table(knots: list, channels: list[str]) -> Table:
    table = Table(title=None, box=None, padding=(0, 1), show_edge=False, header_style="dim")
    table.add_column("t (s)", justify="right")
    for channel in channels:
        table.add_column(f"{channel} (rad)", justify="right")
    for knot in knots:
        table.add_row(f"{knot.t:.2f}", *(f"{knot.angles[c]:+.3f}" for c in channels))
    return table


# --------------------------------------------------------------------------- model


@app.command(epilog="Example: `brachi model scenarios/overhand.yaml --xml build/overhand.xml`")
def model(
    scenario: ScenarioArg,
    xml: Annotated[
        Path, typer.Option("--xml", help="Where to write the compiled MJCF.", show_default=False)
    ],
    set_: SetOption = None,
) -> None:
    """Write the scenario's compiled MJCF, check MuJoCo loads it, print the robot's numbers."""
    from brachi.env import build_task, export_xml, robot_mass, standing_height

    with _config_errors():
        spec, tree = load_scenario(scenario, set_ or ())
    compiled = export_xml(build_task(spec, tree), xml)
    console = _stdout()
    console.print(f"wrote {os.fspath(xml)}", markup=False)
    console.print(f"actuators: {compiled.nu}")
    console.print(f"total mass: {robot_mass(compiled):.2f} kg")
    console.print(f"standing height: {standing_height(compiled):.3f} m")


def _num(value: float | None, signed: bool = True) -> str:
    """Three decimals, '-' for a missing or non-finite value."""
    if value is None or not math.isfinite(value):
        return "-"
    return f"{value:+.3f}" if signed else f"{value:.3f}"


def _register() -> None:
    """Commands that live in their own modules."""
    from brachi.cli.replay import replay
    from brachi.cli.sweep import sweep

    app.command(epilog="Example: `brachi sweep scenarios/sweeps/overhand-robustness.yaml "
                "--executor ray`")(sweep)

    app.command(epilog="Example: `brachi replay runs/continuous-20261212-120000 --bars 9`")(
        replay)


_register()


app.command(epilog="Example: `brachi report runs/overhand-20250101-120000`")(report)
app.command(epilog="Example: `brachi compare scenarios/overhand.yaml --learners newton,broyden,cma "
            "--seeds 5`")(compare)


def _register_workbench() -> None:
    """The researcher's workbench: editor schemas, the viewer, behaviour diffs."""
    from brachi.cli.diff import diff
    from brachi.cli.schema import schema
    from brachi.cli.view import view

    app.command(epilog="Example: `brachi schema --out schemas`")(schema)
    app.command(epilog="Example: `brachi view runs/overhand-20250101-120000 --speed 0.5`")(view)
    app.command(epilog="Example: `brachi diff behaviours/overhand.yaml behaviours/sidehand.yaml`")(
        diff)


_register_workbench()


def main() -> None:
    """Entry point of the ``brachi`` console script."""
    app()
