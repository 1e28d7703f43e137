"""brachi: learn brachiation for a simulated Gorilla Robot II from YAML (Kajima et al. 2003).

    import brachi
    env = brachi.load("overhand")        # a dm_control Composer environment of a scenario

    import gymnasium
    import brachi.envs.gym               # registers brachi's Gymnasium ids (brachi[gym])
    env = gymnasium.make("brachi/Overhand-v0")

``import brachi`` stays cheap: ``load`` (and with it MuJoCo and dm_control) is imported on
first use.
"""

from __future__ import annotations

import os
from importlib.metadata import PackageNotFoundError, version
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

__all__ = ["__version__", "load"]


def __getattr__(name: str) -> Any:
    if name == "load":  # MuJoCo and dm_control: a second of start that `brachi check` never needs
        from brachi.envs.dm import load

        return load
    raise AttributeError(f"module 'brachi' has no attribute {name!r}")
