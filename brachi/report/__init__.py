"""Reports of learn runs: figures and pages built from a run folder's saved results.

``build_report(run_dir)`` reads result.json, resolved_config.json and states/ and writes
report.html (self-contained) and report.md (with figures/*.png). It never imports the
simulator: what the figures need from the trials is saved at learn time by
`brachi.report.capture`, the one module here that runs trials and renders.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from brachi.report.page import Report, build_report
    from brachi.report.run import ReportError

__all__ = ["Report", "ReportError", "build_report"]

_HOMES = {
    "Report": "brachi.report.page",
    "build_report": "brachi.report.page",
    "ReportError": "brachi.report.run",
}


def __getattr__(name: str) -> Any:
    # Imported on first use: the page pulls in matplotlib, which `brachi learn --no-report`
    # (and brachi.report.meta's users) never need.
    if name in _HOMES:
        return getattr(importlib.import_module(_HOMES[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
