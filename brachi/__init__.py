"""brachi: learn brachiation for a simulated Gorilla Robot II from YAML (Kajima et al. 2003).

    import brachi
    env = brachi.load("scenarios/overhand.yaml")   # a dm_control Composer environment

    import gymnasium
    env = gymnasium.make("brachi/Overhand-v0")    # with brachi[gym]: see brachi.envs.gym

``import brachi`` stays cheap: ``load`` (and with it MuJoCo and dm_control) is imported on
first use, and Gymnasium (a fifth of a second) only by whoever imports it: brachi's ids are
registered when it is.
"""

from __future__ import annotations

import os
import sys
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import TYPE_CHECKING, Any

# Before anything imports dm_control: on a machine without a display, render offscreen with EGL
# instead of letting dm_control try GLFW and warn that DISPLAY is missing.
if not os.environ.get("MUJOCO_GL") and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"

try:
    __version__ = version("brachi")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

if TYPE_CHECKING:
    from brachi.envs.dm import load

__all__ = ["GYM_IDS", "__version__", "load", "register_gym"]

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"  # the source tree's
GYM_IDS = {"brachi/Overhand-v0": "overhand.yaml", "brachi/Sidehand-v0": "sidehand.yaml",
           "brachi/Scenario-v0": None}
"""Gymnasium id -> the shipped scenario it runs (Scenario-v0: give ``scenario=PATH``)."""


def register_gym() -> None:
    """brachi's ids in Gymnasium's registry (done on its import; again is harmless). The entry
    point is a string: nothing of brachi's simulator is imported until an env is made."""
    import gymnasium

    for env_id, file in GYM_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point="brachi.envs.gym:BrachiEnv",
                               kwargs={"scenario": str(SCENARIOS / file)} if file else {})


class _RegisterOnImport:
    """A meta path finder that registers brachi's ids right after Gymnasium is imported."""

    def find_spec(self, name: str, path=None, target=None):
        if name != "gymnasium":
            return None
        sys.meta_path.remove(self)
        from importlib.util import find_spec

        spec = find_spec(name)
        if spec is not None and spec.loader is not None:
            run = spec.loader.exec_module

            def exec_module(module) -> None:
                run(module)
                register_gym()

            spec.loader.exec_module = exec_module
        return spec


if "gymnasium" not in sys.modules:
    sys.meta_path.insert(0, _RegisterOnImport())
elif sys.modules["gymnasium"] is not None:  # None: its import is blocked
    register_gym()


def __getattr__(name: str) -> Any:
    if name == "load":
        from brachi.envs.dm import load

        return load
    raise AttributeError(f"module 'brachi' has no attribute {name!r}")
