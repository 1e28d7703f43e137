"""A learn run's folder, read back for its report: result.json, resolved_config.json and
states/ (file names and formats: `brachi.run_folder`).

numpy and json only. Nothing here imports the simulator: a report is built from these files alone.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from brachi.run_folder import CONFIG_FILE, RESULT, STATES, STATES_FILE, RunFolder

__all__ = ["CONFIG_FILE", "STATES", "ReportError", "Run", "TrialData", "read_run"]

TRIALS = ("first", "final")


class ReportError(Exception):
    """The folder is not a run folder a report can be built from; the message says why."""


@dataclass
class TrialData:
    """One saved trial (see `brachi.report.capture.save_trial` for the arrays and units)."""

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


def _json(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ReportError(f"{path}: not found; is this a run folder of `brachi learn`?") from None
    except (OSError, ValueError) as err:
        raise ReportError(f"{path}: cannot read it: {err}") from None


def _npz(path: Path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


def read_run(folder: Path) -> Run:
    """Read a run folder. result.json and resolved_config.json are required; states/ is
    optional (without it the trial figures are skipped, and `Run.missing` says why)."""
    if not folder.is_dir():
        raise ReportError(f"{folder}: not a folder")
    files = RunFolder(folder)
    run = Run(folder=folder, result=_json(files / RESULT), config=_json(files / CONFIG_FILE))
    states_file = files.states / STATES_FILE
    if not states_file.exists():
        run.missing["states"] = (f"the run folder has no {STATES}/{STATES_FILE} (learned with "
                                 "--no-report?); run `brachi learn` again without --no-report")
        run.missing["track"] = run.missing["strobe"] = run.missing["states"]
        return run
    run.states = _json(states_file)
    try:
        for label in TRIALS:
            meta = run.states["trials"][label]
            run.trials[label] = TrialData(
                label=label, index=meta["index"], step=meta["step"], exact=meta["exact"],
                differences=meta["differences"], arrays=_npz(folder / meta["file"]))
        final = run.trials["final"]
        if final.arrays["track_time"].size == 0:
            run.missing["track"] = (f"the final trial (trial {final.index}) has no track: "
                                    "the simulation failed before the tracker saw it")
        if "strobe" in run.states:
            run.strobe = _npz(folder / run.states["strobe"]["file"])
        else:
            run.missing["strobe"] = run.states["skipped"].get("strobe", "no frames were saved")
    except (OSError, KeyError, ValueError) as err:
        raise ReportError(f"{folder / STATES}: incomplete or unreadable: {err}") from None
    return run
