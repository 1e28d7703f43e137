"""Whole jobs, the things the commands run."""

from brachi.jobs.learn import (  # noqa: F401
    JobError,
    LearnHooks,
    LearnJob,
    LearnJobResult,
    ReplayJobResult,
    check_file,
    check_report_files,
    learn_job,
    load_any,
    make_report,
    read_coefficients,
    replay_job,
    traverse_summary,
    trial_job,
    view_source,
)
