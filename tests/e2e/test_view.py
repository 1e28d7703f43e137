"""``brachi view``: the viewer's playback, and the clear exit where no display exists."""

from __future__ import annotations

import sys
from contextlib import contextmanager
from pathlib import Path

import mujoco
import mujoco.viewer
import numpy as np
import pytest
import yaml

from brachi.config import load_scenario
from brachi.engine.trial import TrialRunner
from brachi.runs.folder import RunFolder
from brachi.views import player as cli_view
from brachi.views.player import Keys, Recording, display_problem, play, record

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"



@pytest.fixture(scope="module")
def trial_runner() -> TrialRunner:
    return TrialRunner(*load_scenario(OVERHAND))


class FakeHandle:
    """Stands in for mujoco.viewer's Handle: open for `frames` syncs, keeps what it showed."""

    def __init__(self, data: mujoco.MjData, frames: int, on_sync=None) -> None:
        self.data, self.left, self.on_sync = data, frames, on_sync
        self.shown: list[float] = []
        self.cam = mujoco.MjvCamera()
        self.closed = False

    def is_running(self) -> bool:
        return self.left > 0

    @contextmanager
    def lock(self):
        yield

    def sync(self) -> None:
        self.shown.append(float(self.data.time))
        self.left -= 1
        if self.on_sync:
            self.on_sync(len(self.shown))

    def __enter__(self) -> FakeHandle:
        return self

    def __exit__(self, *exc: object) -> None:
        self.closed = True


class Clock:
    """A clock that only moves when played sleeps."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now

    def sleep(self, dt: float) -> None:
        self.now += dt


# --------------------------------------------------------------------------- no display


def test_without_a_display_it_says_so_and_exits_1(invoke, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(cli_view.sys, "platform", "linux")
    result = invoke("view", OVERHAND)
    assert result.exit_code == 1, result.output
    assert result.stdout == ""
    assert result.stderr.startswith("brachi view: no display: neither DISPLAY nor "
                                    "WAYLAND_DISPLAY is set.\n")
    assert "`brachi replay RUN_DIR --video`" in result.stderr
    assert "`brachi trial SCENARIO`" in result.stderr
    assert "Traceback" not in result.output
    assert isinstance(result.exception, SystemExit)


def test_bad_input_is_reported_before_the_display(invoke) -> None:
    result = invoke("view", ROOT / "nowhere.yaml")
    assert result.exit_code == 2
    assert result.stderr.startswith(f"{ROOT / 'nowhere.yaml'}:1:1: ")


@pytest.mark.parametrize(("env", "platform", "problem"), [
    ({}, "linux", True),
    ({"DISPLAY": ""}, "linux", True),
    ({"DISPLAY": ":0"}, "linux", False),
    ({"WAYLAND_DISPLAY": "wayland-0"}, "linux", False),
    ({}, "freebsd14", True),
    ({}, "darwin", False),  # macOS and Windows always have a window system
    ({}, "win32", False),
])
def test_display_problem(env: dict, platform: str, problem: bool) -> None:
    assert (display_problem(env, platform) is not None) is problem


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11's DISPLAY is Linux's")
def test_a_display_that_does_not_answer(invoke, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("glfw")
    monkeypatch.setenv("DISPLAY", ":987")  # no X server there
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    result = invoke("view", OVERHAND)
    assert result.exit_code == 1, result.output
    assert result.stderr.startswith("brachi view: could not start GLFW")
    assert "brachi replay RUN_DIR --video" in result.stderr and "Traceback" not in result.output


def test_a_viewer_that_fails_to_open(invoke, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cli_view, "display_problem", lambda: None)
    monkeypatch.setattr(cli_view, "glfw_problem", lambda: None)

    def launch(*args, **kwargs):
        raise RuntimeError("no GL 1.5")

    monkeypatch.setattr(mujoco.viewer, "launch_passive", launch)
    result = invoke("view", OVERHAND)
    assert result.exit_code == 1, result.output
    assert "overhand, untuned trial: caught: no" in result.stdout  # the trial still ran
    assert result.stderr.startswith("brachi view: the viewer could not open: no GL 1.5")
    assert "Traceback" not in result.output


# --------------------------------------------------------------------------- with a viewer


def _fake_viewer(monkeypatch: pytest.MonkeyPatch, frames: int) -> list[FakeHandle]:
    handles: list[FakeHandle] = []

    def launch(model, data, key_callback=None, **kwargs):
        assert isinstance(model, mujoco.MjModel) and callable(key_callback)
        handles.append(FakeHandle(data, frames))
        return handles[-1]

    monkeypatch.setattr(cli_view, "display_problem", lambda: None)
    monkeypatch.setattr(cli_view, "glfw_problem", lambda: None)
    monkeypatch.setattr(mujoco.viewer, "launch_passive", launch)
    monkeypatch.setattr(cli_view.time, "sleep", lambda dt: None)
    return handles


def test_view_plays_the_untuned_trial(invoke, monkeypatch: pytest.MonkeyPatch) -> None:
    handles = _fake_viewer(monkeypatch, frames=5)
    result = invoke("view", OVERHAND)
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("overhand, untuned trial: caught: no, held: no")
    (handle,) = handles
    assert handle.closed and len(handle.shown) == 5
    assert handle.shown == sorted(handle.shown)
    assert handle.cam.azimuth == 180.0  # the side view, as the report's pictures


def test_view_plays_a_runs_learned_trial(invoke, monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                         trial_runner: TrialRunner) -> None:
    run = tmp_path / "run"
    RunFolder(run).write_settings(OVERHAND, ["ladder.spacing=0.42"])
    learned = {"r3": 1.1, "r5": 1.2, "t3": 0.95}
    (run / "learned.yaml").write_text(yaml.safe_dump({"coefficients": learned}))
    scenario, tree = load_scenario(OVERHAND, ["ladder.spacing=0.42"])
    expected = TrialRunner(scenario, tree).run(learned, seed=scenario.seed)
    handles = _fake_viewer(monkeypatch, frames=3)
    for source in (run, run / "learned.yaml"):
        result = invoke("view", source)
        assert result.exit_code == 0, result.output
        caught = "yes" if expected.caught else "no"
        assert result.stdout.startswith(f"overhand, learned trial: caught: {caught}")
    assert len(handles) == 2
    result = invoke("view", tmp_path)  # a folder that is not a run
    assert result.exit_code == 2 and "not found" in result.stderr


# --------------------------------------------------------------------------- recording, playback


def test_recording_changes_nothing_and_keeps_every_step(trial_runner: TrialRunner) -> None:
    values = {"r3": 1.05}
    plain = trial_runner.run(values, seed=0)
    result, rec = record(trial_runner, values, seed=0)
    assert result.summary() == plain.summary()
    dt = trial_runner.model.opt.timestep
    assert np.allclose(np.diff(rec.times), dt)
    assert rec.qpos.shape == (len(rec.times), trial_runner.model.nq)
    assert rec.eq_active.shape == (len(rec.times), trial_runner.model.neq)
    assert not np.allclose(rec.qpos[0], rec.qpos[-1])  # it moved
    assert mujoco.get_mjcb_control() is None


def _recording(n: int = 101, dt: float = 0.01) -> Recording:
    times = np.arange(n) * dt
    return Recording(times, times[:, None] * np.ones((1, 2)), np.zeros((n, 1), dtype=bool))


class _Model:
    """Enough of a model and data for play(): qpos, eq_active, time."""

    def __init__(self) -> None:
        self.model = mujoco.MjModel.from_xml_string(
            "<mujoco><worldbody><body><joint type='slide'/><geom size='.1'/></body>"
            "<body pos='1 0 0'><joint type='slide'/><geom size='.1'/></body></worldbody>"
            "</mujoco>")
        self.data = mujoco.MjData(self.model)


def _play(rec: Recording, frames: int, speed: float = 1.0, loop: bool = False,
          keys: Keys | None = None, on_sync=None) -> list[float]:
    m = _Model()
    rec = Recording(rec.times, rec.qpos, np.zeros((len(rec.times), m.model.neq), dtype=bool))
    handle = FakeHandle(m.data, frames, on_sync)
    clock = Clock()
    play(handle, m.model, m.data, rec, speed=speed, loop=loop, keys=keys, clock=clock,
         sleep=clock.sleep)
    return handle.shown


def test_playback_runs_in_real_time_and_holds_the_end() -> None:
    shown = _play(_recording(), frames=90)  # 1.5 s of wall time over a 1 s recording
    assert shown[0] == 0.0
    assert shown[30] == pytest.approx(0.5, abs=0.011)  # 30 frames at 60 Hz: 0.5 s
    assert shown[62:] == [1.0] * 28  # the last frame, held


def test_playback_speed_and_loop() -> None:
    fast = _play(_recording(), frames=40, speed=2.0)
    assert fast[15] == pytest.approx(0.5, abs=0.011)
    looped = _play(_recording(), frames=90, loop=True)
    back = [i for i in range(89) if looped[i + 1] < looped[i]]
    assert back in ([60], [61]) and looped[-1] < 0.5  # it came round again after 1 s


def test_space_pauses_and_backspace_restarts() -> None:
    keys = Keys()

    def press(n: int) -> None:
        if n in (30, 60):
            keys(cli_view.KEY_SPACE)  # pause after 0.5 s, resume 0.5 s later
        if n == 80:
            keys(cli_view.KEY_BACKSPACE)

    shown = _play(_recording(), frames=90, keys=keys, on_sync=press)
    assert shown[31:60] == [shown[30]] * 29  # paused
    assert shown[70] == pytest.approx(shown[30] + 10 / 60, abs=0.011)  # resumed from there
    assert shown[81] == pytest.approx(0.0, abs=0.011)  # started again
