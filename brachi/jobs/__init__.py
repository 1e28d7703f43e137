"""Whole jobs, the things the commands run: a learn job, a report, a replay, one trial.

    from brachi.jobs import LearnJob, learn_job, make_report, replay_job

    done = learn_job(LearnJob("scenarios/overhand.yaml", out=Path("runs/mine")))
    make_report(done.run_dir)            # report.html and report.md again
    replay_job(done.run_dir, bars=5)     # bar to bar along a five-bar ladder

Each name is imported from its module on first use (`brachi.jobs.learn`, `.replay`,
`.report`, `.trial`), so that a command loads only what its job needs: MuJoCo for a trial,
matplotlib (0.4 s) for a report.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from brachi.jobs.errors import JobError
    from brachi.jobs.learn import (
        LearnHooks,
        LearnJob,
        LearnJobResult,
        check_finished,
        learn_job,
        learn_run,
    )
    from brachi.jobs.replay import ReplayJobResult, replay_job, traverse_summary
    from brachi.jobs.report import check_report_files, learn_report, make_report
    from brachi.jobs.trial import read_coefficients, trial_job, view_source

_HOMES = {
    "errors": ["JobError"],
    "learn": ["LearnHooks", "LearnJob", "LearnJobResult", "check_finished", "learn_job",
              "learn_run"],
    "replay": ["ReplayJobResult", "replay_job", "traverse_summary"],
    "report": ["check_report_files", "learn_report", "make_report"],
    "trial": ["read_coefficients", "trial_job", "view_source"],
}
_HOME = {name: module for module, names in _HOMES.items() for name in names}

__all__ = ["JobError", "LearnHooks", "LearnJob", "LearnJobResult", "ReplayJobResult",
           "check_finished", "check_report_files", "learn_job", "learn_report", "learn_run",
           "make_report", "read_coefficients", "replay_job", "traverse_summary", "trial_job",
           "view_source"]


def __getattr__(name: str) -> Any:
    if name in _HOME:
        return getattr(importlib.import_module(f"brachi.jobs.{_HOME[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
