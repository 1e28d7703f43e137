"""A run folder: every file name and format of it, and the one atomic writer.

A learn run writes into its folder::

    config.json            how the run was started (scenario file, overrides, learner, budget)
    resolved_config.json   the scenario and behaviour tree as the run used them
    trials.jsonl           a line per trial, flushed as it ends
    result.json            the run's outcome and every trial (``moves``: the later moves')
    learned.yaml           the learned coefficients (``moves:``: each later move's)
    states/                the first and final trial re-run for the report (states.json, *.npz)
    figures/, report.html, report.md   the report
    replay/                continuous locomotion with the learned coefficients: replay.json,
                           replay.gif, replay.mp4, strobe.png, strobe_times.txt

`RunFolder` (and `ReplayFolder`, for replay/ or another folder `brachi replay --out` names)
is the only code that reads or writes these files, and encodes and decodes them (npz arrays,
GIF, MP4 and PNG images); `write_atomic` is the one writer, which makes sure a reader never
sees half a file.
"""

from __future__ import annotations

import importlib.util
import io
import json
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, replace
from datetime import datetime
from pathlib import Path
from typing import IO, Any

import yaml

from brachi.config import BehaviourTree, ConfigError, Problem, Scenario, load_scenario
from brachi.config.loader import SET, regroup_overrides
from brachi.config.yamldoc import read_bounded
from brachi.runs.records import (
    MAX_JSON_BYTES,
    ConfigFile,
    ResolvedFile,
    ResultFile,
    StatesFile,
    TrialRecord,
    binary_problem,
    check_states,
    check_strobe_arrays,
    check_trial_arrays,
    json_problem,
    load_learned,
    parse_json,
    read_json,
    resolved_models,
    validate_json,
)

CONFIG = "config.json"
CONFIG_FILE = "resolved_config.json"  # the scenario and behaviour tree as the run used them
RESULT = "result.json"
TRIALS = "trials.jsonl"
LEARNED = "learned.yaml"
STATES = "states"
STATES_FILE = "states.json"
FIGURE_DIR = "figures"
HTML_FILE, MD_FILE = "report.html", "report.md"
REPLAY_DIR, REPLAY_FILE = "replay", "replay.json"
REPLAY_GIF, REPLAY_MP4 = "replay.gif", "replay.mp4"
STROBE_PNG, STROBE_TIMES = "strobe.png", "strobe_times.txt"


class RunFolderError(Exception):
    """A folder cannot serve as asked (not empty for a new run, ...); the message says why."""


def write_atomic(path: Path, data: str | bytes) -> None:
    """Write `data` (text as UTF-8) to `path` so a reader never sees half a file."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    with open(tmp, "wb") as handle:
        handle.write(data.encode("utf-8") if isinstance(data, str) else data)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)


def write_json(path: Path, doc: Any) -> None:
    """`doc` as indented JSON with a final newline, atomically."""
    write_atomic(path, json.dumps(doc, indent=2) + "\n")


def write_arrays(path: Path, **arrays: Any) -> None:
    """`arrays` as a compressed npz (`numpy.savez_compressed`, in the order given), atomically."""
    import numpy as np

    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    write_atomic(path, buffer.getvalue())


def read_arrays(path: Path) -> dict[str, Any]:
    """Every array of an npz file by name (no pickled objects); ConfigError when it is
    missing or not an npz file."""
    import zipfile

    import numpy as np

    try:
        if not zipfile.is_zipfile(path):
            raise ValueError("not a zip archive")
        with np.load(path, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as err:
        raise ConfigError([binary_problem(str(path), "", f"not an npz file of arrays: "
                                          f"{getattr(err, 'strerror', None) or err}")]) from None


def _image_bytes(images: Any, extension: str, **options: Any) -> bytes:
    """An image, or a (N, H, W, 3) stack as an animation or video, encoded by imageio."""
    import imageio.v3 as iio

    return iio.imwrite("<bytes>", images, extension=extension, **options)


def config_doc(scenario: Scenario, tree: BehaviourTree) -> dict[str, Any]:
    """The resolved configuration as JSON-ready data; validates back into the models."""
    return {"scenario": scenario.model_dump(mode="json", by_alias=True),
            "behaviour": tree.model_dump(mode="json", by_alias=True)}


def fresh_folder(out: Path | None, name: str, prefix: str = "") -> Path:
    """``out``, or a new ``runs/PREFIXNAME-TIME``; RunFolderError when it holds files."""
    if out is None:
        out = Path("runs") / f"{prefix}{name.replace(' ', '_')}-{datetime.now():%Y%m%d-%H%M%S}"
    if out.exists() and not out.is_dir():
        raise RunFolderError(f"{out}:1:1: '{out}' is a file: give a folder as --out")
    if out.exists() and any(out.iterdir()):
        raise RunFolderError(f"{out}:1:1: the run folder exists and is not empty; choose "
                             "another --out")
    return out


@dataclass(frozen=True)
class RunConfig:
    """How a learn run was started: what `brachi learn --resume` needs to start it again."""

    scenario_file: str
    overrides: list[str]
    learner: str | None = None  # None: the scenario's learning.learner
    max_trials: int | None = None  # None: the default budget

    def load(self, overrides: Sequence[str], path: Path) -> tuple[Scenario, BehaviourTree]:
        """The run's scenario and tree, plus `overrides`; a bad override of the run's own is
        blamed on its config.json (`path`), one of `overrides` on --set."""
        if not os.path.isfile(self.scenario_file):
            raise ConfigError([json_problem(str(path), "scenario_file", f"no such file "
                                            f"{self.scenario_file!r}: the scenario the run "
                                            "was started with is gone (moved?)")])
        try:
            return load_scenario(self.scenario_file, [*self.overrides, *overrides],
                                 replaceable=len(self.overrides))
        except ConfigError as err:
            raise regroup_overrides(err, [(str(path), len(self.overrides), False),
                                          (SET, len(overrides), False)]) from None


def _not_found(path: Path, what: str = "give a run folder written by `brachi learn`") -> \
        ConfigError:
    return ConfigError([Problem(str(path), 1, 1, "", f"not found: {what}")])


LEARNED_MOVE_KEYS = ("move", "from_bar", "to_bar", "free_hand", "gap", "rise", "success",
                     "within_tolerance", "coefficients")


class RunFolder:
    """One run folder: its paths, and reading and writing each of its files."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)

    def __truediv__(self, name: str) -> Path:
        return self.path / name

    @property
    def states(self) -> Path:
        return self.path / STATES

    # ---------------------------------------------------------------- config.json

    def write_config(self, scenario_file: Path, overrides: Sequence[str],
                     learner: str | None = None, max_trials: int | None = None) -> None:
        """config.json: the scenario file (absolute), every --set the run applied and, when
        given, the learner and the trial budget."""
        self.path.mkdir(parents=True, exist_ok=True)
        doc: dict[str, Any] = {"scenario_file": str(Path(scenario_file).resolve()),
                               "overrides": list(overrides)}
        if learner is not None:
            doc["learner"] = learner
        if max_trials is not None:
            doc["max_trials"] = max_trials
        write_json(self / CONFIG, doc)

    def read_config(self) -> RunConfig:
        """config.json; ConfigError when it is missing or not one."""
        path = self / CONFIG
        doc = validate_json(ConfigFile, read_json(path), str(path))
        return RunConfig(doc.scenario_file, list(doc.overrides), doc.learner, doc.max_trials)

    # ---------------------------------------------------------------- resolved_config.json

    def write_resolved_config(self, scenario: Scenario, tree: BehaviourTree) -> Path:
        """resolved_config.json: the scenario and tree after every override."""
        self.path.mkdir(parents=True, exist_ok=True)
        path = self / CONFIG_FILE
        write_json(path, config_doc(scenario, tree))
        return path

    def read_resolved_config(self, overrides: Sequence[str] = ()) -> tuple[
            Scenario, BehaviourTree]:
        """The scenario (with `overrides`, as --set) and tree of resolved_config.json, each
        validated and cross-checked as `brachi check` does a scenario file."""
        return resolved_models(self / CONFIG_FILE, self.read_resolved_doc(), overrides)

    def read_resolved_doc(self) -> dict[str, Any]:
        """resolved_config.json as JSON data (a ``scenario`` and a ``behaviour`` mapping);
        ConfigError when it is missing or not one."""
        path = self / CONFIG_FILE
        validate_json(ResolvedFile, data := read_json(path), str(path))
        return data

    def check_same_config(self, scenario: Scenario, tree: BehaviourTree) -> None:
        """ConfigError when resolved_config.json (the scenario and tree the run started with)
        differs from `scenario` and `tree`; nothing when the run has none."""
        path = self / CONFIG_FILE
        if not path.is_file():
            return
        saved = self.read_resolved_doc()
        now = json.loads(json.dumps(config_doc(scenario, tree)))
        changed = [key for key in ("scenario", "behaviour") if saved.get(key) != now[key]]
        if changed:
            raise ConfigError([Problem(str(path), 1, 1, "", f"the {' and the '.join(changed)} "
                                       "changed since the run started (a YAML file it reads "
                                       "was edited?): resuming would mix two set-ups")])

    # ---------------------------------------------------------------- trials.jsonl

    def open_trials(self, recorded: Sequence[dict] = ()) -> IO[str]:
        """trials.jsonl for appending, holding `recorded` (rewritten whole, without a line a
        kill may have cut short) or, with none, emptied."""
        self.path.mkdir(parents=True, exist_ok=True)
        if recorded:
            write_atomic(self / TRIALS, "".join(json.dumps(e) + "\n" for e in recorded))
        return open(self / TRIALS, "a" if recorded else "w", encoding="utf-8")  # noqa: SIM115

    def read_trials(self) -> list[dict]:
        """The trials trials.jsonl holds, in order; a last line a kill cut short (no newline
        at its end) is left out. ConfigError when a line is not a trial of index 0, 1, ...
        in turn. No file: no trials."""
        path = self / TRIALS
        if not path.is_file():
            return []
        raw = read_bounded(str(path), MAX_JSON_BYTES, f"{MAX_JSON_BYTES // 1_000_000} MB")
        lines = raw.decode("utf-8", "replace").split("\n")[:-1]  # last piece: cut short
        trials = []
        for number, line in enumerate(lines, start=1):
            try:
                entry = parse_json(line, str(path), number)
            except ConfigError as err:
                raise ConfigError([replace(p, message=p.message.replace(
                    "not JSON", "not a JSON trial record")) for p in err.problems]) from None
            validate_json(TrialRecord, entry, str(path), number, line)
            if entry["index"] != number - 1:
                raise ConfigError([Problem(str(path), number, 1, "index",
                                           f"expected the record of trial {number - 1}")])
            trials.append(entry)
        return trials

    # ---------------------------------------------------------------- result and learned

    def write_result(self, doc: dict[str, Any]) -> None:
        write_json(self / RESULT, doc)

    def read_result(self, finished: bool = False) -> dict[str, Any]:
        """result.json as JSON data; ConfigError when it is missing or not one (`finished`:
        or not a finished run's, with its trials, n_trials and coefficients)."""
        path = self / RESULT
        doc = validate_json(ResultFile, data := read_json(path), str(path))
        missing = [k for k in ("trials", "n_trials", "coefficients") if getattr(doc, k) is None]
        if finished and missing:
            raise ConfigError([Problem(str(path), 1, 1, missing[0], "field required (a "
                                       "finished run's result.json has it)")])
        return data

    def write_learned(self, doc: dict[str, Any]) -> None:
        write_atomic(self / LEARNED, yaml.safe_dump(doc, sort_keys=False))

    def add_moves(self, moves: Sequence[dict[str, Any]]) -> None:
        """The moves after the first, as `brachi.learning.moves` learned them: `moves` in
        result.json (each move's record, its safety rails' `notes` and `rail_events` too) and
        `moves:` in learned.yaml (each move's bars, hand and coefficients, learned or not)."""
        learned = yaml.safe_load((self / LEARNED).read_text(encoding="utf-8"))  # ours, just written
        learned["moves"] = [{k: m[k] for k in LEARNED_MOVE_KEYS} for m in moves]
        self.write_learned(learned)
        doc = read_json(self / RESULT)
        doc["moves"] = list(moves)
        self.write_result(doc)

    def load(self, overrides: Sequence[str] = (), learned_file: Path | None = None) -> tuple[
            Scenario, BehaviourTree, dict[str, float], list[dict[str, Any]]]:
        """The scenario as the run had it plus `overrides`, the learned coefficients, and the
        later moves learned (`moves:` of learned.yaml; each with `coefficients`, `success`,
        `gap`, `rise`, `free_hand`). `learned_file`: a learned.yaml to read instead of the
        folder's own."""
        learned_path = learned_file or self / LEARNED
        config_path = self / CONFIG
        if not config_path.is_file() and (self / CONFIG_FILE).is_file():
            config_path = self / CONFIG_FILE  # written by learn() alone: the resolved config
        for path in (learned_path, config_path):
            if not path.is_file():
                raise _not_found(path, "give a run folder written by `brachi learn`, or its "
                                 "learned.yaml")
        if config_path.name == CONFIG:
            config = self.read_config()
            scenario, tree = config.load(overrides, config_path)
        else:
            scenario, tree = self.read_resolved_config(overrides)
        learned = load_learned(learned_path, tree)
        return scenario, tree, learned.coefficients, learned.moves

    # ---------------------------------------------------------------- states/

    @property
    def states_file(self) -> Path:
        return self.states / STATES_FILE

    def write_states(self, info: dict[str, Any]) -> None:
        write_json(self.states_file, info)

    def read_states(self) -> dict[str, Any]:
        """states/states.json as JSON data, its npz files checked (each array there, of its
        kind and shape); ConfigError when one is missing or not one."""
        validate_json(StatesFile, data := read_json(self.states_file), str(self.states_file))
        check_states(self.states_file, data)
        for label in ("first", "final"):
            file = data["trials"][label]["file"]
            check_trial_arrays(str(self / file), self.read_arrays(file), data["free_hand"])
        if data.get("strobe") is not None:
            file = data["strobe"]["file"]
            check_strobe_arrays(str(self / file), self.read_arrays(file))
        return data

    def write_arrays(self, name: str, **arrays: Any) -> str:
        """states/NAME.npz (see `write_arrays`); its path in the folder, as states.json
        names it."""
        self.states.mkdir(parents=True, exist_ok=True)
        write_arrays(self.states / f"{name}.npz", **arrays)
        return f"{STATES}/{name}.npz"

    def read_arrays(self, file: str) -> dict[str, Any]:
        """The arrays of an npz file of the folder (`file` as states.json names it)."""
        return read_arrays(self / file)

    @contextmanager
    def unchanged_on_error(self, *names: str) -> Iterator[None]:
        """The folder's files or folders `names` put back as they were when the block raises
        (a report that fails half-way leaves neither new nor half-rewritten figures)."""
        keep = Path(tempfile.mkdtemp(prefix=".unchanged.", dir=self.path))
        try:
            for name in names:
                if (self / name).is_dir():
                    shutil.copytree(self / name, keep / name)
                elif (self / name).exists():
                    shutil.copy2(self / name, keep / name)
            yield
        except BaseException:
            for name in names:
                if (self / name).is_dir():
                    shutil.rmtree(self / name)
                else:
                    (self / name).unlink(missing_ok=True)
                if (keep / name).exists():
                    os.replace(keep / name, self / name)
            raise
        finally:
            shutil.rmtree(keep, ignore_errors=True)

    # ---------------------------------------------------------------- the report

    def write_figure(self, name: str, png: bytes) -> str:
        """figures/NAME.png (PNG bytes); its path in the folder."""
        (self / FIGURE_DIR).mkdir(exist_ok=True)
        file = f"{FIGURE_DIR}/{name}.png"
        write_atomic(self / file, png)
        return file

    def remove_figure(self, name: str) -> None:
        """figures/NAME.png gone, if it was there (a stale figure would contradict the page)."""
        (self / FIGURE_DIR / f"{name}.png").unlink(missing_ok=True)

    def write_report(self, html: str, markdown: str) -> tuple[Path, Path]:
        """report.html and report.md; their paths."""
        write_atomic(self / HTML_FILE, html)
        write_atomic(self / MD_FILE, markdown)
        return self / HTML_FILE, self / MD_FILE

    # ---------------------------------------------------------------- replay/

    def replay(self, out: Path | None = None) -> ReplayFolder:
        """Where `brachi replay` writes: OUT, or the folder's replay/ when none is given."""
        return ReplayFolder(self / REPLAY_DIR if out is None else out)


class ReplayFolder:
    """The output of `brachi replay`: replay.json, and the video and strobe picture."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)

    @contextmanager
    def staged(self) -> Iterator[ReplayFolder]:
        """A ReplayFolder in a temporary folder whose files move into this one when the block
        ends without an error; with an error, nothing of it is left behind."""
        base = self.path.parent
        while not base.exists():
            base = base.parent
        tmp = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", dir=base))
        try:
            yield ReplayFolder(tmp)
            self.path.mkdir(parents=True, exist_ok=True)
            for file in tmp.iterdir():
                os.replace(file, self.path / file.name)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def __truediv__(self, name: str) -> Path:
        return self.path / name

    def write_doc(self, doc: dict[str, Any]) -> Path:
        """`doc` as replay.json; its path."""
        self.path.mkdir(parents=True, exist_ok=True)
        write_json(self / REPLAY_FILE, doc)
        return self / REPLAY_FILE

    def write_gif(self, images: Any, fps: float) -> str:
        """replay.gif: `images` (N, H, W, 3) at `fps`, looping; its name."""
        write_atomic(self / REPLAY_GIF, _image_bytes(images, ".gif", duration=1000 / fps,
                                                     loop=0))
        return REPLAY_GIF

    def write_mp4(self, images: Any, fps: float) -> str | None:
        """replay.mp4 (H.264) of `images` at `fps`; its name, or None without an encoder
        (imageio-ffmpeg)."""
        if importlib.util.find_spec("imageio_ffmpeg") is None:
            return None
        write_atomic(self / REPLAY_MP4, _image_bytes(images, ".mp4", fps=fps, codec="libx264"))
        return REPLAY_MP4

    def write_strobe(self, image: Any, times: Sequence[float]) -> str:
        """strobe.png, and strobe_times.txt: the times (s) of its frames; the PNG's name."""
        write_atomic(self / STROBE_PNG, _image_bytes(image, ".png"))
        write_atomic(self / STROBE_TIMES, " ".join(f"{t:.2f}" for t in times) + " s\n")
        return STROBE_PNG


def open_source(source: Path) -> tuple[RunFolder, Path | None]:
    """A run folder or its learned.yaml: the folder, and the learned.yaml when one was named."""
    source = Path(source)
    if source.is_dir():
        return RunFolder(source), None
    return RunFolder(source.parent), source


def resume_run(run_dir: Path) -> tuple[Scenario, BehaviourTree, RunConfig, list[dict]]:
    """What `brachi learn --resume RUN_DIR` continues: the scenario and tree as the run
    loaded them (checked against its resolved_config.json), its config, and the trials its
    trials.jsonl recorded. ConfigError when any of it cannot be read or does not agree."""
    folder = RunFolder(run_dir)
    config = folder.read_config()
    scenario, tree = config.load((), folder / CONFIG)
    folder.check_same_config(scenario, tree)
    return scenario, tree, config, folder.read_trials()
