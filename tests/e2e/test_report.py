"""Reports: a learn run leaves report.html and report.md with the paper's figures, and
`brachi report` rebuilds them from the run folder alone."""

from __future__ import annotations

import base64
import functools
import hashlib
import io
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib.image
import mujoco
import numpy as np
import pytest

from brachi.config import load_scenario
from brachi.report import ReportError, build_report
from brachi.report.capture import learned_joints, reproduction, strobe_times
from brachi.report.figures import FIGURES, composite
from brachi.report.meta import canonical_json, config_doc, config_sha256
from brachi.report.render import RenderUnavailable, render_frames, side_camera

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
RENDERED = {"strobe", "frames"}
ALL = [spec.name for spec in FIGURES  # one move, no skills
       if spec.name not in ("moves", "pace", "skills")]




@functools.cache
def gl_works() -> bool:
    """`brachi learn` can make an offscreen GL context here: probed in a fresh process that,
    like the command, imports brachi (which picks the backend) before MuJoCo."""
    probe = ("import brachi, mujoco; "
             "mujoco.Renderer(mujoco.MjModel.from_xml_string('<mujoco/>'), 8, 8).close()")
    return subprocess.run([sys.executable, "-c", probe], capture_output=True, timeout=120,
                          check=False).returncode == 0


def brachi_learn(*args: str | os.PathLike[str], **env: str) -> subprocess.CompletedProcess:
    """`brachi learn ...` in a fresh process, as a user runs it (the GL backend is chosen
    when MuJoCo is first imported, so an in-process run would inherit pytest's choice)."""
    return subprocess.run([sys.executable, "-m", "brachi", "learn", *map(os.fspath, args)],
                          env={**os.environ, **env}, capture_output=True, text=True,
                          timeout=600, check=False)


def figure_files(run: Path) -> list[str]:
    return sorted(p.stem for p in (run / "figures").glob("*.png"))


def embedded_pngs(html: str) -> list[bytes]:
    return [base64.b64decode(m) for m in re.findall(r'src="data:image/png;base64,([^"]+)"', html)]


def assert_readable(png: bytes, name: str) -> None:
    """Not blank: the pixels vary, and some are coloured (data, bars, the floor), not only the
    black and grey of axes and text."""
    rgb = matplotlib.image.imread(io.BytesIO(png), format="png")[..., :3]
    assert rgb.shape[0] > 200 and rgb.shape[1] > 300, (name, rgb.shape)
    assert rgb.mean(axis=-1).std() > 0.05, name
    coloured = (rgb.max(axis=-1) - rgb.min(axis=-1)) > 0.1
    assert coloured.mean() > 0.005, (name, coloured.mean())


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("learn") / "run"
    proc = brachi_learn(OVERHAND, "--out", out)
    assert proc.returncode == 0, proc.stderr
    return out


# --------------------------------------------------------------------------- end to end


@pytest.mark.slow
def test_learn_leaves_a_report_with_every_figure_readable_and_embedded(run: Path) -> None:
    expected = ALL if gl_works() else [n for n in ALL if n not in RENDERED]
    assert figure_files(run) == sorted(expected)
    html = (run / "report.html").read_text(encoding="utf-8")
    embedded = embedded_pngs(html)
    files = {name: (run / "figures" / f"{name}.png").read_bytes() for name in expected}
    assert sorted(embedded) == sorted(files.values())  # every figure, each once, nothing else
    for name, png in files.items():
        assert_readable(png, name)
    markdown = (run / "report.md").read_text(encoding="utf-8")
    assert sorted(re.findall(r"\]\(figures/(\w+)\.png\)", markdown)) == sorted(expected)
    if not gl_works():
        assert "Skipped figures" in html and "libegl1" in html


@pytest.mark.slow
def test_the_strobe_is_rendered_when_gl_works(run: Path) -> None:
    if not gl_works():
        pytest.skip("no offscreen GL context on this machine")
    states = json.loads((run / "states" / "states.json").read_text())
    assert states["skipped"] == {}
    with np.load(run / "states" / "strobe.npz") as strobe:
        frames, times, empty = strobe["frames"], strobe["times"], strobe["background"]
    assert frames.shape[0] == len(times) == 8 and frames.dtype == np.uint8
    robot = np.any(frames != empty, axis=-1).mean(axis=(1, 2))
    assert np.all(robot > 0.02), robot  # the robot is in every frame
    assert np.all(np.diff(times) > 0)
    moved = [np.abs(frames[i].astype(int) - frames[i + 1]).mean() for i in range(len(frames) - 1)]
    assert min(moved) > 0.05  # the robot moves between frames: not the same picture 8 times


@pytest.mark.slow
def test_result_json_records_run_metadata(run: Path) -> None:
    doc = json.loads((run / "result.json").read_text())
    meta = doc["meta"]
    assert meta["seed"] == doc["seed"] == 0
    assert meta["mujoco"] == mujoco.__version__
    assert meta["dm_control"] and meta["brachi"]
    assert meta["git_revision"] is None or re.fullmatch(r"[0-9a-f]{40}", meta["git_revision"])
    config = json.loads((run / meta["config_file"]).read_text())
    assert meta["config_sha256"] == hashlib.sha256(
        canonical_json(config).encode()).hexdigest()
    scenario, tree = load_scenario(OVERHAND)
    assert config == config_doc(scenario, tree)
    html = (run / "report.html").read_text(encoding="utf-8")
    assert meta["config_sha256"] in html and mujoco.__version__ in html


@pytest.mark.slow
def test_saved_trials_reproduce_the_recorded_ones(run: Path) -> None:
    doc = json.loads((run / "result.json").read_text())
    states = json.loads((run / "states" / "states.json").read_text())
    final = [t for t in doc["trials"] if t["role"] == "current"][-1]
    assert states["trials"]["first"]["index"] == 0
    assert states["trials"]["final"]["index"] == final["index"]
    for label, entry in (("first", doc["trials"][0]), ("final", final)):
        assert states["trials"][label]["exact"], states["trials"][label]["differences"]
        with np.load(run / "states" / f"{label}.npz") as data:
            catch = float(data["catch_time"])
            assert (np.isnan(catch) and entry["catch_time"] is None) or \
                catch == entry["catch_time"]
            n = data["time"].size
            assert data["actual"].shape == data["set_point"].shape == data["torque"].shape
            assert data["actual"].shape[0] == n
            assert data["qpos"].shape[0] == data["track_time"].size > 0
    assert "elbow_l" in states["learned_joints"]  # arm reaching, scaled by r6


@pytest.mark.slow
def test_report_rebuilds_from_a_copied_folder_without_simulating(invoke,
        run: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    copy = tmp_path / "copy"
    shutil.copytree(run, copy)
    for name in ("report.html", "report.md"):
        (copy / name).unlink()
    shutil.rmtree(copy / "figures")
    constructed: list[object] = []

    def spy(self, *args, **kwargs):
        constructed.append(self)
        raise AssertionError("the report ran a trial")

    import brachi.engine.trial
    import brachi.learning.session

    monkeypatch.setattr(brachi.engine.trial.TrialRunner, "__init__", spy)
    monkeypatch.setattr(brachi.learning.session, "learn", spy)
    result = invoke("report", copy)
    assert result.exit_code == 0, result.output
    assert not constructed
    assert figure_files(copy) == figure_files(run)
    for name in figure_files(run):
        assert (copy / "figures" / f"{name}.png").read_bytes() == \
            (run / "figures" / f"{name}.png").read_bytes(), name
    assert (copy / "report.html").read_bytes() == (run / "report.html").read_bytes()
    assert (copy / "report.md").read_bytes() == (run / "report.md").read_bytes()


@pytest.mark.slow
def test_the_report_is_the_same_drawn_here_or_by_worker_processes(run: Path,
                                                                  tmp_path: Path) -> None:
    pages = {}
    for workers in (1, 3):  # 3: more workers than cores here, each figure in some process
        copy = tmp_path / f"workers{workers}"
        shutil.copytree(run, copy)
        shutil.rmtree(copy / "figures")
        build_report(copy, workers=workers)
        pages[workers] = {p.relative_to(copy): p.read_bytes() for p in
                          [copy / "report.html", copy / "report.md",
                           *(copy / "figures").glob("*.png")]}
    assert len(pages[1]) == len(figure_files(run)) + 2
    assert pages[1] == pages[3]


def test_the_report_draws_a_ladder_given_bar_by_bar(invoke, run: Path, tmp_path: Path) -> None:
    # the same run, its resolved config's ladder written bar by bar (the same bars): the
    # same figures, drawn from the bars' own axes
    from brachi.config.models import LadderSpec

    copy = tmp_path / "copy"
    shutil.copytree(run, copy)
    config = json.loads((copy / "resolved_config.json").read_text(encoding="utf-8"))
    ladder = LadderSpec.model_validate(config["scenario"]["ladder"])
    config["scenario"]["ladder"] = ladder.expanded().model_dump(mode="json")
    assert "bars" in config["scenario"]["ladder"]
    (copy / "resolved_config.json").write_text(json.dumps(config), encoding="utf-8")
    result = invoke("report", copy)
    assert result.exit_code == 0, result.output
    assert figure_files(copy) == figure_files(run)
    assert (copy / "figures" / "trajectory.png").read_bytes() == \
        (run / "figures" / "trajectory.png").read_bytes()


@pytest.mark.slow
def test_without_gl_the_learn_succeeds_and_the_report_says_what_it_skipped(
        tmp_path: Path) -> None:
    out = tmp_path / "run"
    proc = brachi_learn(OVERHAND, "--out", out, MUJOCO_GL="disable")
    assert proc.returncode == 0, proc.stderr
    assert "skipped figure strobe.png" in proc.stderr
    assert figure_files(out) == sorted(n for n in ALL if n not in RENDERED)
    html = (out / "report.html").read_text(encoding="utf-8")
    assert len(embedded_pngs(html)) == len(ALL) - len(RENDERED)
    skipped = html[html.index("Skipped figures"):html.index("<h2>Figures")]
    for name in RENDERED:
        assert f"{name}.png" in skipped
    assert "MUJOCO_GL=disable" in skipped and "apt-get install libegl1" in skipped
    assert "libosmesa6" in skipped


@pytest.mark.slow
def test_no_report_skips_the_pages_and_report_builds_what_it_can(invoke, tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = invoke("learn", OVERHAND, "--out", out, "--max-steps", "1", "--no-report")
    assert result.exit_code == 1, result.output  # one trial: the untuned motion misses
    assert not (out / "report.html").exists() and not (out / "states").exists()
    assert "meta" in json.loads((out / "result.json").read_text())
    result = invoke("report", out)
    assert result.exit_code == 0, result.output
    assert figure_files(out) == ["coefficients", "errors"]
    assert "without --no-report" in (out / "report.md").read_text()


# --------------------------------------------------------------------------- pieces


def test_report_of_a_folder_that_is_no_run_exits_2(invoke, tmp_path: Path) -> None:
    result = invoke("report", tmp_path)
    assert result.exit_code == 2
    assert result.output == f"{tmp_path / 'result.json'}:1:1: not found: give a run folder " \
        "written by `brachi learn`\n"
    nothing = invoke("report", tmp_path / "nothing")
    assert nothing.exit_code == 2
    assert nothing.output.startswith(f"{tmp_path / 'nothing'}:1:1: not a folder")
    with pytest.raises(ReportError, match="not a folder"):
        build_report(tmp_path / "nothing")


def test_config_hash_is_canonical_and_follows_the_settings() -> None:
    scenario, tree = load_scenario(OVERHAND)
    doc = config_doc(scenario, tree)
    shuffled = json.loads(json.dumps(doc))
    shuffled["scenario"] = dict(reversed(list(shuffled["scenario"].items())))
    assert config_sha256(shuffled) == config_sha256(doc)
    spaced, _ = load_scenario(OVERHAND, ["ladder.spacing=0.42"])
    assert config_sha256(config_doc(spaced, tree)) != config_sha256(doc)
    assert len(config_sha256(doc)) == 64


def test_learned_joints_follow_the_learned_coefficients() -> None:
    scenario, tree = load_scenario(OVERHAND)
    joints = ["hip_pitch_l", "knee_l", "shoulder_yaw_r", "elbow_r", "elbow_l", "ankle_pitch_l"]
    only_lift = learned_joints(tree, joints, ["r5"])
    assert only_lift == {"elbow_r": ["locomotion/body lift"]}
    legs = learned_joints(tree, joints, ["t3"])  # a timing coefficient counts too
    assert set(legs) == {"hip_pitch_l", "knee_l"}
    assert learned_joints(tree, joints, ["r1"])["hip_pitch_l"] == ["preliminary swing/leg swing"]


def test_reproduction_names_each_difference() -> None:
    entry = {"performance": {"a": 1.0, "b": float("nan")}, "error": {"a": 0.5, "b": float("nan")},
             "caught": True, "held": True, "catch_time": 5.9}

    class Same:
        def summary(self):
            return json.loads(json.dumps(entry))  # NaN survives JSON as NaN

    assert reproduction(entry, Same()) == {"exact": True, "differences": {}}

    class Other(Same):
        def summary(self):
            return {**super().summary(), "catch_time": 6.0, "performance": {"a": 1.0, "b": 2.0}}

    diff = reproduction(entry, Other())
    assert not diff["exact"]
    assert set(diff["differences"]) == {"catch_time", "performance.b"}


def test_strobe_times_span_release_to_catch_and_one_after() -> None:
    times = strobe_times(4.88, 5.95, 7.0, n=8)
    assert times[0] == 4.88 and times[-2] == pytest.approx(5.95) and times[-1] == pytest.approx(
        6.45)
    assert np.all(np.diff(times) > 0)
    missed = strobe_times(4.88, None, 6.0, n=5)
    assert missed[0] == 4.88 and missed[-1] == 6.0 and len(missed) == 5


def test_composite_lays_later_frames_over_earlier_ones() -> None:
    background = np.full((4, 4, 3), 200, np.uint8)
    first, second = background.copy(), background.copy()
    first[0, 0] = first[1, 1] = 0
    second[1, 1] = 50
    out = composite(np.stack([first, second]), background, faint=0.5)
    assert out[0, 0].tolist() == [100] * 3  # the earlier frame at half strength
    assert out[1, 1].tolist() == [50] * 3  # the later frame on top, at full strength
    assert out[3, 3].tolist() == [200] * 3  # the background where no robot was


def test_rendering_disabled_raises_with_the_package_to_install(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MUJOCO_GL", "disable")
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    with pytest.raises(RenderUnavailable, match="apt-get install libegl1"):
        render_frames(model, np.zeros((1, 0)), side_camera((0, 0, 0), 1.0))
