"""A run's report: re-run the first and final trials into states/, draw, write the pages;
or the pages again from the saved results alone."""

from __future__ import annotations

from pathlib import Path

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario
from brachi.report.capture import capture
from brachi.report.drawing import learning_figures_meanwhile
from brachi.report.page import Report, build_report
from brachi.runs import RunFolder
from brachi.runs.checks import check_result
from brachi.runs.names import FIGURE_DIR, HTML_FILE, MD_FILE
from brachi.runs.records import fingerprint
from brachi.runs.resume import check_fingerprint

__all__ = ["check_report_files", "learn_report", "make_report"]


def learn_report(run_dir: Path, scenario: Scenario, tree: BehaviourTree,
                  workers: int | None = None) -> Report:
    """Re-run the first and final trials into states/, render, and write the report
    (figures that cannot be made are listed as skipped, with what to install); the
    learning's figures are drawn meanwhile."""
    trials = RunFolder(run_dir).read_result()["trials"]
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
    check_report_files(run_dir)
    with RunFolder(run_dir).unchanged_on_error(FIGURE_DIR, HTML_FILE, MD_FILE):
        return build_report(run_dir, workers, drawn)


def check_report_files(run_dir: Path) -> None:
    """What a report reads, each file as every command reads it, before anything is written:
    ConfigError when the folder is none or a file is missing or bad."""
    folder = RunFolder(run_dir)
    if not folder.path.is_dir():
        raise ConfigError([Problem(str(folder.path), 1, 1, "", "not a folder: give a run "
                                   "folder written by `brachi learn`")])
    result = folder.read_result()
    scenario, tree = folder.read_resolved_config()
    check_fingerprint(folder, fingerprint(scenario, tree))
    check_result(folder.path / "result.json", result, scenario)
    if folder.states_file.exists():
        folder.read_states()


