"""`brachi compare` and brachi.studies.compare: runs over seeds and noise, summary, compare.json."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from brachi.config import load_scenario
from brachi.studies.compare import NOISE, compare, summarise, variant

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
SUMMARY_KEYS = {"success_rate", "median_trials", "worst_trials", "median_wall_s"}




def record(trials: int | None, estimate: int | None = None, wall: float | None = 1.0) -> dict:
    return {"success": trials is not None, "trials": trials,
            "wall_s": wall if trials is not None else None,
            "estimate_success": estimate is not None, "estimate_trials": estimate}


def test_summary_counts_a_run_without_success_as_beyond_the_budget() -> None:
    runs = [record(5, 7), record(3, 13), record(None)]
    summary = summarise(runs)
    assert summary["success_rate"] == pytest.approx(2 / 3)
    assert summary["median_trials"] == 5
    assert summary["worst_trials"] is None  # one run never succeeded
    assert summary["median_wall_s"] == 1.0
    assert summary["estimate"] == {"success_rate": pytest.approx(2 / 3), "median_trials": 13,
                                   "worst_trials": None}
    assert summarise([record(None), record(None), record(4, 4)])["median_trials"] is None
    assert summarise([record(4, 6), record(8, 9)])["worst_trials"] == 8


def test_a_run_variant_sets_its_seed_and_noise() -> None:
    scenario, _ = load_scenario(OVERHAND)
    assert scenario.tracker.noise == 0.0
    on, off = variant(scenario, 3, True), variant(scenario, 4, False)
    assert (on.seed, on.tracker.noise) == (3, NOISE)
    assert (off.seed, off.tracker.noise) == (4, 0.0)
    own, _ = load_scenario(OVERHAND, ["tracker.noise=0.004"])
    assert variant(own, 0, True).tracker.noise == 0.004  # the scenario's own noise stays


def test_both_noise_settings_are_keyed_by_learner_and_noise() -> None:
    scenario, tree = load_scenario(OVERHAND)
    doc = compare(scenario, tree, ["newton"], seeds=1, noise="both", budget=1, workers=1)
    assert set(doc["learners"]) == {"newton/noise-on", "newton/noise-off"}
    assert doc["learners"]["newton/noise-on"]["noise"] == "on"
    assert [(r["noise"], r["tracker_noise"], r["n_trials"]) for r in doc["runs"]] == [
        ("on", NOISE, 1), ("off", 0.0, 1)]
    on, off = doc["runs"]
    assert on["error_norm"] != off["error_norm"]  # the noise reached the tracker


@pytest.mark.slow
def test_compare_two_learners_two_seeds_writes_its_table_json_and_figure(invoke,
                                                                         tmp_path: Path) -> None:
    out = tmp_path / "cmp"
    result = invoke("compare", OVERHAND, "--learners", "newton,broyden", "--seeds", "2",
                    "--noise", "on", "--budget", "13", "--out", out)
    assert result.exit_code == 0, result.output
    doc = json.loads((out / "compare.json").read_text())
    assert set(doc["learners"]) == {"newton", "broyden"}
    for entry in doc["learners"].values():
        assert SUMMARY_KEYS <= set(entry)
        assert 0.0 <= entry["success_rate"] <= 1.0
    assert doc["budget"] == 13 and doc["seeds"] == [0, 1] and doc["noise"] == ["on"]
    runs = doc["runs"]
    assert [(r["learner"], r["seed"]) for r in runs] == [
        ("newton", 0), ("newton", 1), ("broyden", 0), ("broyden", 1)]
    for run in runs:
        assert run["tracker_noise"] == NOISE
        assert 1 <= run["n_trials"] <= 13 and len(run["error_norm"]) == run["n_trials"]
        if run["success"]:
            assert run["held"][run["trials"] - 1] and not any(run["held"][:run["trials"] - 1])
    # the paper's rule and broyden share their first n trials: the same trials, the same noise
    assert runs[0]["error_norm"][:6] == runs[2]["error_norm"][:6]
    assert (out / "compare.png").stat().st_size > 10_000
    assert "newton" in result.stdout and "median" in result.stdout

    serial = compare(*load_scenario(OVERHAND), ["newton", "broyden"], seeds=2, noise="on",
                     budget=13, workers=1)
    timeless = [{k: v for k, v in r.items() if "wall" not in k} for r in serial["runs"]]
    assert timeless == [{k: v for k, v in r.items() if "wall" not in k} for r in runs]


def test_compare_refuses_an_unknown_learner(invoke) -> None:
    result = invoke("compare", OVERHAND, "--learners", "newton,gauss")
    assert result.exit_code == 2
    assert "gauss" in result.output


def test_learn_takes_a_learner_and_a_trial_budget(invoke, tmp_path: Path) -> None:
    result = invoke("learn", OVERHAND, "--learner", "broyden", "--max-trials", "3", "--out",
                    tmp_path / "run", "--no-report")
    assert result.exit_code == 1, result.output  # the untuned controller misses
    doc = json.loads((tmp_path / "run" / "result.json").read_text())
    assert doc["learner"] == "broyden" and doc["n_trials"] == 3 and not doc["success"]
    assert [t["role"] for t in doc["trials"]] == ["current", "probe r3", "probe r4"]
    assert doc["message"] == "no held catch within 3 trials"
