"""A learn run's outcome as `brachi learn` prints it: the steps' table and the outcome line."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from rich.markup import escape
from rich.table import Table

from brachi.views import num

if TYPE_CHECKING:
    from brachi.config import Scenario
    from brachi.learning.session import LearnResult

__all__ = ["learn_line", "learn_table"]


def learn_table(scenario: Scenario, result: LearnResult) -> Table:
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
            style = "green" if trial["within_tolerance"].get(name, False) else "red"
            cells.append(f"[{style}]{num(trial['performance'][name])}\n"
                         f"{num(trial['error'][name])}[/]")
        caught = ("held" if trial["held"] else "caught") if trial["caught"] else "no"
        table.add_row(str(trial["step"]), caught, f"{trial['cost']:.3f}", *cells)
    return table


def learn_line(result: LearnResult, run_dir: Path) -> str:
    """success or not, steps, trials, wall time, bar to bar, rails, the run folder."""
    last = result.trials[-1] if result.trials else {}
    b2b = last.get("bar_to_bar")
    word = "[green]success[/]" if result.success else "[red]no success[/]"
    rails = len(result.notes)
    return (f"{word}: steps {result.steps}, trials {result.n_trials}, "
            f"wall time {result.wall_time:.1f} s, bar to bar "
            f"{'-' if b2b is None else f'{b2b:.3f} s'}, safety rails acted "
            f"{'[yellow]' if rails else ''}{rails}{'[/]' if rails else ''} times, run folder "
            f"{escape(str(run_dir))}")
