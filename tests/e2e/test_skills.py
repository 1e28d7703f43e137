"""Skills that carry: a run's skills.json predicts, warm-starts, and is checked on read."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from brachi.engine.situation import Situation
from brachi.learning.skills import MAX_DISTANCE, Skill, SkillModel

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"


def _skill(gap: float, rise: float, r3: float, t3: float) -> Skill:
    return Skill(Situation(gap, rise, "left", {"cog_y": 0.1 * gap}), {"r3": r3, "t3": t3},
                 ("d_hand",), np.array([[0.1, -0.2]]), f"gap {gap}")


def test_a_prediction_at_a_learned_situation_is_its_coefficients() -> None:
    skills = [_skill(g, r, 1 + 2 * g - r, 0.9 + g * r) for g in (0.32, 0.40, 0.48)
              for r in (-0.06, 0.0, 0.06)]
    model = SkillModel(skills)
    for skill in skills:
        got = model.predict(skill.situation)
        assert not got.flagged and got.distance == 0.0 and got.nearest == skill.source
        for name, value in skill.coefficients.items():
            assert got.coefficients[name] == pytest.approx(value, abs=2e-3)
    between = model.predict(Situation(0.36, 0.03, "left", {"cog_y": 0.036}))
    assert not between.flagged and 1.6 < between.coefficients["r3"] < 1.7


def test_a_situation_far_from_every_skill_is_flagged() -> None:
    model = SkillModel([_skill(0.40, 0.0, 1.2, 0.9), _skill(0.44, 0.0, 1.3, 0.9)])
    far = model.predict(Situation(0.70, 0.0, "left", {"cog_y": 0.07}))
    assert far.flagged and far.distance > MAX_DISTANCE


def test_a_learned_run_keeps_its_skill(learned_run: Path) -> None:
    doc = json.loads((learned_run / "skills.json").read_text())
    result = json.loads((learned_run / "result.json").read_text())
    (skill,) = doc["skills"]
    assert skill["coefficients"] == result["coefficients"]
    assert skill["situation"]["gap"] == pytest.approx(0.40)
    assert doc["fingerprint"] == result["fingerprint"]


def test_a_warm_start_at_a_learned_situation_catches_at_its_first_trial(
        invoke, learned_run: Path, tmp_path: Path) -> None:
    out = tmp_path / "again"
    done = invoke("learn", OVERHAND, "--skills", learned_run, "--no-report", "--out", out)
    assert done.exit_code == 0, done.output
    result = json.loads((out / "result.json").read_text())
    assert result["n_trials"] == 1 and result["success"]
    assert result["prediction"]["distance"] == 0.0 and not result["prediction"]["flagged"]
    first = json.loads((out / "trials.jsonl").read_text().splitlines()[0])
    learned = json.loads((learned_run / "result.json").read_text())["coefficients"]
    for name, value in learned.items():
        assert first["coefficients"][name] == pytest.approx(value, abs=2e-3)


def test_no_skills_leave_the_paper_s_rule_as_it_was(learned_run: Path) -> None:
    result = json.loads((learned_run / "result.json").read_text())
    assert result.get("prediction") is None and result["n_trials"] > 1


@pytest.mark.parametrize("edit, where", [
    (lambda d: d["skills"][0]["coefficients"].update(r3="high"), "coefficients.r3"),
    (lambda d: d["skills"][0]["situation"].pop("gap"), "situation"),
    (lambda d: d.update(skills="none"), "skills"),
])
def test_a_broken_skills_file_is_an_error_at_its_place(invoke, learned_run: Path,
                                                         tmp_path: Path, edit, where) -> None:
    run = tmp_path / "run"
    shutil.copytree(learned_run, run)
    doc = json.loads((run / "skills.json").read_text())
    edit(doc)
    (run / "skills.json").write_text(json.dumps(doc, indent=2) + "\n")
    before = (run / "skills.json").read_bytes()
    done = invoke("learn", OVERHAND, "--skills", run, "--out", tmp_path / "out")
    assert done.exit_code == 2, done.output
    line = done.stderr.splitlines()[0]
    assert line.startswith(f"{run / 'skills.json'}:") and where in line, line
    assert "Traceback" not in done.output and not (tmp_path / "out").exists()
    assert (run / "skills.json").read_bytes() == before


def test_a_missing_skills_file_says_so(invoke, tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    done = invoke("learn", OVERHAND, "--skills", tmp_path / "empty", "--out", tmp_path / "o")
    assert done.exit_code == 2 and "skills.json" in done.stderr


def test_zero_shot_on_a_far_ladder_flags_the_move(invoke, learned_run: Path,
                                                  tmp_path: Path) -> None:
    ladder = tmp_path / "far.yaml"
    ladder.write_text("ladder:\n  bars: [{y: 0, z: 2}, {y: 0.62, z: 2}]\n")
    out = tmp_path / "replay"
    done = invoke("replay", learned_run, "--predict", "--ladder", ladder, "--no-video",
                  "--out", out)
    assert done.exit_code in (0, 1), done.output
    move = json.loads((out / "replay.json").read_text())["moves"][0]
    assert move["prediction"]["flagged"] and move["prediction"]["distance"] > MAX_DISTANCE
    assert "flagged" in done.stderr
