"""`brachi compare` and brachi.studies.compare: runs over seeds and noise, summary, compare.json."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from brachi.config import load_scenario
from brachi.studies.compare import (
    NOISE,
    _longest_first,
    compare,
    cost_spread,
    markdown_table,
    misses_after_first_catch,
    plot_costs,
    summarise,
    trials_to_tolerance,
    variant,
)
from brachi.views.compare import compare_table

ROOT = Path(__file__).resolve().parents[2]
OVERHAND = ROOT / "scenarios" / "overhand.yaml"
SUMMARY_KEYS = {"success_rate", "median_trials", "worst_trials", "median_wall_s",
                "trials_to_tolerance", "median_misses_after_first_catch"}
RUN_KEYS = {"cost", "within_tolerance", "trials_to_tolerance", "misses_after_first_catch",
            "error_norm", "held", "roles"}


def record(trials: int | None, estimate: int | None = None, wall: float | None = 1.0,
           held: str = "", within: str = "") -> dict:
    """A hand-made run record; held and within: a letter a trial, "x" for yes, "." for no."""
    within = within or "." * len(held)
    return {"success": trials is not None, "trials": trials,
            "wall_s": wall if trials is not None else None,
            "estimate_success": estimate is not None, "estimate_trials": estimate,
            "held": [c == "x" for c in held], "within_tolerance": [c == "x" for c in within]}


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


def test_misses_after_the_first_held_catch_count_the_later_trials_that_did_not_hold() -> None:
    assert misses_after_first_catch([False, False, True, False, True, False, False]) == 3
    assert misses_after_first_catch([True, True, True]) == 0
    assert misses_after_first_catch([False, False]) is None  # no held catch
    assert misses_after_first_catch([]) is None
    runs = [record(None, held="..x.x.."), record(None, held="x.x"), record(None, held="...")]
    assert summarise(runs)["median_misses_after_first_catch"] == 2  # median of 3 and 1
    assert summarise([record(None, held="..")])["median_misses_after_first_catch"] is None


def test_a_run_that_never_reaches_tolerance_counts_as_beyond_the_budget() -> None:
    assert trials_to_tolerance([True, False, True, True], [False, True, True, True]) == 3
    assert trials_to_tolerance([True, True], [False, False]) is None  # held, never within
    assert trials_to_tolerance([False, False], [True, True]) is None  # within, never held
    reached = record(None, held=".xx", within="..x")
    never = record(None, held="xxx", within="...")
    assert summarise([reached, reached, never])["trials_to_tolerance"] == 3
    assert summarise([reached, never, never])["trials_to_tolerance"] is None
    assert summarise([record(None, held=".x.x", within="...x"), reached]
                     )["trials_to_tolerance"] == 3.5


def test_the_table_and_the_figure_show_the_new_columns(tmp_path: Path) -> None:
    runs = [dict(record(3, 3, held="..x", within="..x"), learner="newton", noise="on", seed=0,
                 cost=[4.0, None, 0.5]),
            dict(record(None, held="x..", within="..."), learner="newton", noise="on", seed=1,
                 cost=[3.0, 2.0, 1.5, 1.2])]
    doc = {"scenario": "hand-made", "budget": 4, "seeds": [0, 1], "noise": ["on"],
           "learners": {"newton": {"learner": "newton", "noise": "on", **summarise(runs)}},
           "runs": runs}
    entry = doc["learners"]["newton"]
    assert entry["trials_to_tolerance"] is None and entry["median_misses_after_first_catch"] == 1
    assert markdown_table(doc).splitlines()[2].endswith("| > 4 | 1 |")
    table = compare_table(doc)
    assert [c.header for c in table.columns][-2:] == ["to\ntol", "misses\nafter"]
    x, low, mid, high = cost_spread(runs)
    assert list(x) == [1, 2, 3, 4] and mid[0] == 3.5 and mid[1] == 2.0 and mid[3] == 1.2
    assert low[0] <= mid[0] <= high[0]
    plot_costs(doc, tmp_path / "compare.png")
    assert (tmp_path / "compare.png").read_bytes()[:4] == b"\x89PNG"


def test_the_pool_gets_the_slow_learners_runs_first() -> None:
    jobs = [(None, None, name, seed) for name in ("newton", "cma", "damped", "bo")
            for seed in (0, 1)]
    order = [jobs[i][2:] for i in _longest_first(jobs)]
    assert order == [("bo", 0), ("bo", 1), ("cma", 0), ("cma", 1), ("newton", 0),
                     ("newton", 1), ("damped", 0), ("damped", 1)]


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
    assert RUN_KEYS <= set(on) and len(on["cost"]) == len(on["within_tolerance"]) == 1
    assert on["cost"] != off["cost"]
    assert SUMMARY_KEYS <= set(doc["learners"]["newton/noise-on"])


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
        assert RUN_KEYS <= set(run) and len(run["cost"]) == run["n_trials"]
        if run["success"]:
            assert run["held"][run["trials"] - 1]
        # the shipped scenario's rule is catch_and_tolerance: success is reaching tolerance
        assert run["trials_to_tolerance"] == run["trials"]
        assert run["trials_to_tolerance"] == trials_to_tolerance(run["held"],
                                                                 run["within_tolerance"])
        assert run["misses_after_first_catch"] == misses_after_first_catch(run["held"])
    # the paper's rule and broyden share their first n trials: the same trials, the same noise
    assert runs[0]["error_norm"][:6] == runs[2]["error_norm"][:6]
    assert (out / "compare.png").stat().st_size > 10_000
    assert "newton" in result.stdout and "median" in result.stdout
    assert "to tol" in result.stdout and "misses after" in result.stdout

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
    assert [t["role"] for t in doc["trials"]] == ["current", "probe r1", "probe r3"]
    assert doc["message"] == "no held catch within 3 trials"
