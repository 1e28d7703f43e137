"""Reports of learn runs: figures and pages built from a run folder's saved results.

``build_report(run_dir)`` reads result.json, resolved_config.json and states/ and writes
report.html (self-contained) and report.md (with figures/*.png). It never imports the
simulator: what the figures need from the trials is saved at learn time by
`brachi.report.capture`, the one module here that runs trials and renders.
"""

from brachi.report.page import Report, build_report
from brachi.report.run import ReportError

__all__ = ["Report", "ReportError", "build_report"]
