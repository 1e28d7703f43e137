"""Test session set-up: pick the headless GL backend before anything imports MuJoCo."""

import os

if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"  # brachi's own default on a machine with no display
