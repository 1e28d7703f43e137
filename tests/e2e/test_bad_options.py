"""Command-line values that would be ignored, and files given to the wrong command: each an
error at its option or file (exit 2, no traceback), before anything is run or written."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
SWEEP = ROOT / "scenarios" / "sweeps" / "overhand-robustness.yaml"


def refused(result) -> str:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    return result.stderr


@pytest.mark.parametrize(("key", "why"), [
    ("seed", "each run takes its seed, 0..K-1 (--seeds K)"),
    ("learning.learner", "each run takes its learner from --learners"),
])
def test_compare_refuses_an_override_every_run_replaces(invoke, tmp_path: Path, key: str,
                                                        why: str) -> None:
    out = tmp_path / "out"
    result = invoke("compare", OVERHAND, "--set", "ladder.spacing=0.41", "--set",
                    f"{key}=3", "--learners", "newton", "--seeds", "1", "--out", out)
    assert refused(result) == f"--set:2:1: {key}: {why}: the override would be ignored\n"
    assert not out.exists()


@pytest.mark.parametrize(("learners", "message"), [
    ("newton,cma,newton", "'newton' is named twice"),
    ("newton,,cma", "an empty name between commas"),
])
def test_compare_refuses_a_learner_list_it_would_shorten(invoke, tmp_path: Path,
                                                         learners: str, message: str) -> None:
    result = invoke("compare", OVERHAND, "--learners", learners, "--out", tmp_path / "out")
    assert message in refused(result)
    assert not (tmp_path / "out").exists()


def test_a_set_key_given_twice_is_refused_at_the_second(invoke, tmp_path: Path) -> None:
    result = invoke("trial", OVERHAND, "--set", "seed=1", "--set", "robot.mass_scale=1.1",
                    "--set", "seed=2")
    assert refused(result) == ("--set:3:1: seed: also given as --set 'seed=1': one of the two "
                               "would be ignored; give it once\n")


def test_replay_may_replace_an_override_of_the_run(tmp_path: Path) -> None:
    from brachi.runs import RunSettings

    config = RunSettings(str(OVERHAND), ["ladder.spacing=0.42"])
    scenario, _ = config.load(["ladder.spacing=0.44"], tmp_path / "config.json")
    assert scenario.ladder.spacing == 0.44
    with pytest.raises(Exception, match="also given as --set 'ladder.spacing=0.43'"):
        config.load(["ladder.spacing=0.43", "ladder.spacing=0.44"], tmp_path / "config.json")


def test_files_given_to_the_wrong_command(invoke, tmp_path: Path) -> None:
    axes = SWEEP.read_text().splitlines().index("axes:") + 1  # the line of its own key
    assert refused(invoke("tree", SWEEP)).startswith(
        f"{SWEEP}:{axes}:1: axes: a sweep file: give a behaviour file or a scenario file")
    assert refused(invoke("sweep", OVERHAND, "--out", tmp_path / "s")).startswith(
        f"{OVERHAND}:6:1: behaviour: a scenario file, not a sweep file")
    learned = tmp_path / "learned.yaml"
    learned.write_text("coefficients: {r3: 1.0}\n")
    assert refused(invoke("learn", "--resume", learned)) == (
        f"{learned}:1:1: not a folder: give the run folder of a `brachi learn` that was cut "
        "short\n")
    assert refused(invoke("schema", "--out", learned)) == (
        f"--out:1:1: '{learned}' is a file: give a folder for the schemas\n")
    assert learned.read_text() == "coefficients: {r3: 1.0}\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["learned.yaml"]


@pytest.mark.parametrize("command", [
    ("replay", "{tmp}/run", "--no-video", "--out", "{file}"),
    ("sweep", str(SWEEP), "--out", "{file}"),
    ("learn", str(OVERHAND), "--out", "{file}"),
    ("compare", str(OVERHAND), "--learners", "newton", "--out", "{file}"),
])
def test_an_out_that_is_a_file_is_refused_before_any_work(invoke, tmp_path: Path,
                                                          command: tuple[str, ...]) -> None:
    file = tmp_path / "taken"
    file.write_text("mine\n")
    result = invoke(*[a.format(tmp=tmp_path, file=file) for a in command])
    lines = refused(result).splitlines()
    assert any(f"'{file}' is a file" in line for line in lines), result.stderr
    assert file.read_text() == "mine\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken"]


def test_coefficients_of_a_folder_name_its_learned_yaml(invoke, tmp_path: Path) -> None:
    assert refused(invoke("trial", OVERHAND, "--coefficients", tmp_path)) == (
        f"{tmp_path}:1:1: a folder: give a YAML file with `coefficients:`, such as "
        f"{tmp_path / 'learned.yaml'}\n")
