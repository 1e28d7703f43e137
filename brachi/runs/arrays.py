"""The npz files of a run folder's states/: each array of its kind and shape."""

from __future__ import annotations

import io
import os
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from brachi.config import ConfigError, Problem

__all__ = ["STROBE_ARRAYS", "TRIAL_ARRAYS", "binary_problem", "check_arrays", "check_state_arrays",
           "check_states", "check_strobe_arrays", "check_trial_arrays", "npz_bytes",
           "read_arrays", "state_files"]


# name -> (dtype kinds accepted, shape: a number, or a letter every array shares). The order
# is the files' own: a letter takes its size from the first array that has it.
NUMBER = "fiu"
TRIAL_ARRAYS: dict[str, tuple[str, tuple[str | int, ...]]] = {
    "time": (NUMBER, ("T",)), "set_point": (NUMBER, ("T", "nu")),
    "planned": (NUMBER, ("T", "nu")), "actual": (NUMBER, ("T", "nu")),
    "torque": (NUMBER, ("T", "nu")), "torque_limit": (NUMBER, ("nu", 2)),
    "joints": ("U", ("nu",)), "track_time": (NUMBER, ("K",)), "track_names": ("U", ("P",)),
    "track_points": (NUMBER, ("P", "K", 3)), "qpos_time": (NUMBER, ("K",)),
    "qpos": (NUMBER, ("K", "nq")), "catch_time": (NUMBER, ()), "release_time": (NUMBER, ()),
    "index": ("iu", ()), "seed": ("iu", ()),
}
STROBE_ARRAYS: dict[str, tuple[str, tuple[str | int, ...]]] = {
    "frames": ("u", ("F", "H", "W", 3)), "background": ("u", ("H", "W", 3)),
    "times": (NUMBER, ("F",)),
}
_KINDS = {NUMBER: "numbers", "iu": "integers", "U": "text", "u": "8-bit pixels (uint8)"}


def binary_problem(file: str, path: str, message: str) -> Problem:
    """A problem of a binary file: no line or column (printed ``PATH: field: message``)."""
    return Problem(file, 0, 0, path, message)


def check_arrays(file: str, arrays: dict[str, Any],
                 spec: dict[str, tuple[str, tuple[str | int, ...]]],
                 at_least: dict[str, int] | None = None) -> list[Problem]:
    """Each array of ``spec`` is in ``arrays``, of its kind and shape (a letter of the shape the
    same size in every array; ``at_least``: its least size); a problem per array that is not."""
    sizes: dict[str, tuple[int, str]] = {}
    problems = []
    for name, (kinds, shape) in spec.items():
        if name not in arrays:
            problems.append(binary_problem(file, name, "missing: a report's capture writes it"))
            continue
        array = arrays[name]
        if array.dtype.kind not in kinds:
            problems.append(binary_problem(file, name, f"must hold {_KINDS[kinds]}, got "
                                           f"dtype {array.dtype}"))
            continue
        if kinds == "u" and array.dtype.itemsize != 1:
            problems.append(binary_problem(file, name, f"must hold 8-bit pixels (uint8), got "
                                           f"dtype {array.dtype}"))
            continue
        wanted = "(" + ", ".join(str(d) for d in shape) + ("," if len(shape) == 1 else "") + ")"
        if array.ndim != len(shape):
            problems.append(binary_problem(file, name, f"must have shape {wanted}, got "
                                           f"{tuple(array.shape)}"))
            continue
        for dim, size in zip(shape, array.shape, strict=True):
            if isinstance(dim, int):
                bad = None if size == dim else f"{dim}"
            elif dim in sizes:
                bad = None if size == sizes[dim][0] else \
                    f"{dim} = {sizes[dim][0]} (from {sizes[dim][1]})"
            else:
                sizes[dim] = (size, name)
                least = (at_least or {}).get(dim, 0)
                bad = None if size >= least else f"{dim} >= {least}"
            if bad is not None:
                problems.append(binary_problem(file, name, f"must have shape {wanted} with "
                                               f"{bad}, got {tuple(array.shape)}"))
                break
    return problems


def check_trial_arrays(file: str, arrays: dict[str, Any], free_hand: str) -> None:
    """A trial's npz file (`brachi.report.capture.trial_arrays`): every array, of its kind and
    shape; a track (K > 0) follows the free hand, ``cog`` and ``com``. ConfigError naming each
    array that is not so."""
    problems = check_arrays(file, arrays, TRIAL_ARRAYS)
    if not problems and arrays["track_time"].size:
        names = [str(n) for n in arrays["track_names"]]
        problems = [binary_problem(file, "track_names", f"has no point '{point}' (the report "
                                   "draws it)") for point in (free_hand, "cog", "com")
                    if point not in names]
    if problems:
        raise ConfigError(problems)


def check_strobe_arrays(file: str, arrays: dict[str, Any]) -> None:
    """The strobe's npz file: at least one frame, the empty scene the frames' size, and a
    time (s) per frame. ConfigError naming each array that is not so."""
    problems = check_arrays(file, arrays, STROBE_ARRAYS, at_least={"F": 1, "H": 1, "W": 1})
    if problems:
        raise ConfigError(problems)


def check_states(path: os.PathLike[str], data: dict[str, Any]) -> None:
    """Every arrays file states.json names (relative to the run folder) exists."""
    folder = os.path.dirname(os.path.dirname(os.fspath(path)))
    problems = [Problem(os.fspath(path), 1, 1, key, f"no such file '{file}' in the run folder")
                for key, file in state_files(data)
                if not os.path.isfile(os.path.join(folder, file))]
    if problems:
        raise ConfigError(problems)


def check_state_arrays(folder: Path, data: dict[str, Any]) -> None:
    """Each npz file states.json (`data`) names in the run folder: every array there, of
    its kind and shape (a trial's for the run's free hand, the strobe's)."""
    for label in ("first", "final"):
        file = data["trials"][label]["file"]
        check_trial_arrays(str(folder / file), read_arrays(folder / file), data["free_hand"])
    if data.get("strobe") is not None:
        file = data["strobe"]["file"]
        check_strobe_arrays(str(folder / file), read_arrays(folder / file))


def state_files(data: dict[str, Any]) -> list[tuple[str, str]]:
    """(field of states.json, arrays file it names) of each trial and the strobe."""
    named = [(f"trials.{k}.file", data["trials"][k]["file"]) for k in ("first", "final")]
    if data.get("strobe") is not None:
        named.append(("strobe.file", data["strobe"]["file"]))
    return named



def npz_bytes(**arrays: Any) -> bytes:
    """`arrays` as a compressed npz (`numpy.savez_compressed`, in the order given)."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


def read_arrays(path: Path) -> dict[str, Any]:
    """Every array of an npz file by name (no pickled objects); ConfigError when it is
    missing or not an npz file."""
    try:
        if not zipfile.is_zipfile(path):
            raise ValueError("not a zip archive")
        with np.load(path, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as err:
        raise ConfigError([binary_problem(str(path), "", f"not an npz file of arrays: "
                                          f"{getattr(err, 'strerror', None) or err}")]) from None
