"""A learn run as its report sees it: result.json, resolved_config.json and states/, read
through `brachi.runs.folder.RunFolder` (which owns their names and formats).

Nothing here imports the simulator: a report is built from these files alone.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from brachi.runs import RunFolder
from brachi.runs.names import RESOLVED, RESULT, STATES, STATES_FILE

__all__ = ["ReportError", "Run", "TrialData", "read_run"]

T = TypeVar("T")

TRIALS = ("first", "final")


class ReportError(Exception):
    """The folder is not a run folder a report can be built from; the message says why."""


@dataclass
class TrialData:
    """One saved trial (see `brachi.report.capture.trial_arrays` for the arrays and units)."""

    label: str
    index: int
    step: int
    exact: bool
    differences: dict[str, Any]
    arrays: dict[str, np.ndarray]

    @property
    def catch_time(self) -> float | None:
        value = float(self.arrays["catch_time"])
        return None if math.isnan(value) else value

    @property
    def release_time(self) -> float | None:
        value = float(self.arrays["release_time"])
        return None if math.isnan(value) else value

    def point(self, name: str) -> np.ndarray:
        """(K, 3) m: a tracked point (a marker, ``cog`` or ``com``)."""
        names = [str(n) for n in self.arrays["track_names"]]
        if name not in names:
            raise KeyError(f"trial {self.index} tracked no point {name!r}")
        return self.arrays["track_points"][names.index(name)]


@dataclass
class Run:
    folder: Path
    result: dict[str, Any]
    config: dict[str, Any]
    states: dict[str, Any] | None = None
    trials: dict[str, TrialData] = field(default_factory=dict)
    strobe: dict[str, np.ndarray] | None = None
    missing: dict[str, str] = field(default_factory=dict)
    """what the folder lacks -> why: ``states``, ``track`` (of the final trial), ``strobe``."""

    @property
    def scenario(self) -> dict[str, Any]:
        return self.config["scenario"]

    @property
    def current(self) -> list[dict[str, Any]]:
        """The first trial of every step (the current coefficients), in step order."""
        return [t for t in self.result["trials"] if t["role"] == "current"]


def _required(path: Path, read: Callable[[], T]) -> T:
    """`read()` of the file at `path`; ReportError saying why when it cannot."""
    try:
        return read()
    except FileNotFoundError:
        raise ReportError(f"{path}: not found; is this a run folder of `brachi learn`?") from None
    except (OSError, ValueError) as err:
        raise ReportError(f"{path}: cannot read it: {err}") from None


def read_run(folder: Path, states: bool = True) -> Run:
    """Read a run folder. result.json and resolved_config.json are required; states/ is
    optional (without it the trial figures are skipped, and `Run.missing` says why).
    states: False reads the first two alone (states/ may be being written)."""
    if not folder.is_dir():
        raise ReportError(f"{folder}: not a folder")
    files = RunFolder(folder)
    run = Run(folder=folder, result=_required(files / RESULT, files.read_result),
              config=_required(files / RESOLVED, files.read_resolved_doc))
    if not states or not files.states_file.exists():
        run.missing["states"] = (f"the run folder has no {STATES}/{STATES_FILE} (learned with "
                                 "--no-report?); run `brachi learn` again without --no-report"
                                 if states else f"{STATES}/ not read")
        run.missing["track"] = run.missing["strobe"] = run.missing["states"]
        return run
    run.states = _required(files.states_file, files.read_states)
    try:
        for label in TRIALS:
            meta = run.states["trials"][label]
            run.trials[label] = TrialData(
                label=label, index=meta["index"], step=meta["step"], exact=meta["exact"],
                differences=meta["differences"], arrays=files.read_arrays(meta["file"]))
        final = run.trials["final"]
        if final.arrays["track_time"].size == 0:
            run.missing["track"] = (f"the final trial (trial {final.index}) has no track: "
                                    "the simulation failed before the tracker saw it")
        if "strobe" in run.states:
            run.strobe = files.read_arrays(run.states["strobe"]["file"])
        else:
            run.missing["strobe"] = run.states["skipped"].get("strobe", "no frames were saved")
    except (OSError, KeyError, ValueError) as err:
        raise ReportError(f"{folder / STATES}: incomplete or unreadable: {err}") from None
    return run
