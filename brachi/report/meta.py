"""Run metadata: versions, git revision, seed and a hash of the resolved configuration.

The resolved configuration is the scenario and its behaviour tree after every override
(``--set``, ``--seed``, ``--max-steps``), dumped as JSON. Its sha256 is taken over canonical
JSON (sorted keys, no whitespace), so the same settings give the same hash whatever the YAML
looked like.
"""

from __future__ import annotations

import platform
import subprocess
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import brachi
from brachi.config.models import BehaviourTree, Scenario
from brachi.runs.names import RESOLVED
from brachi.runs.records import canonical_json, config_doc, config_sha256

__all__ = ["canonical_json", "config_doc", "config_sha256", "git_revision", "run_meta"]


def git_revision(where: Path | None = None) -> tuple[str | None, bool | None]:
    """(HEAD commit, whether the tree has uncommitted changes) of the checkout holding `where`
    (default: the brachi package); (None, None) when it is not a git checkout."""
    cwd = where or Path(brachi.__file__).resolve().parent

    def git(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True,
                              timeout=10, check=False)

    try:
        head = git("rev-parse", "HEAD")
        if head.returncode != 0:
            return None, None
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return None, None
    return head.stdout.strip() or None, bool(dirty.stdout.strip()) if dirty.returncode == 0 \
        else None


def _version(dist: str) -> str | None:
    try:
        return version(dist)
    except PackageNotFoundError:
        return None


def run_meta(scenario: Scenario, tree: BehaviourTree) -> dict[str, Any]:
    """The ``meta`` of result.json: what made this run, enough to repeat it."""
    revision, dirty = git_revision()
    return {
        "brachi": brachi.__version__,
        "git_revision": revision,
        "git_dirty": dirty,
        "mujoco": _version("mujoco"),
        "dm_control": _version("dm_control"),
        "numpy": _version("numpy"),
        "python": platform.python_version(),
        "seed": scenario.seed,
        "config_sha256": config_sha256(config_doc(scenario, tree)),
        "config_file": RESOLVED,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
    }
