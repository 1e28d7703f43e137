"""`brachi compare`'s results as a rich table, and the numbers as its cells show them."""

from __future__ import annotations

from rich.table import Table

__all__ = ["compare_table", "count", "misses", "run_outcome"]


def count(value: float | None, budget: int) -> str:
    """Trials as shown: the number, or "> budget" for none within it."""
    if value is None:
        return f"> {budget}"
    return f"{value:g}"


def misses(value: float | None) -> str:
    """Median misses after the first held catch as shown: the number, or "-" for no catch."""
    return "-" if value is None else f"{value:g}"


def run_outcome(run: dict) -> str:
    """A run in the table's words: success (a held catch, any trial) and own success (a held
    catch at the learner's own estimate), each with the trial it came at."""
    got = f"success at trial {run['trials']}" if run["success"] else "no success"
    own = (f"own success at trial {run['estimate_trials']}" if run["estimate_success"]
           else "no own success")
    return f"{got}, {own}"


def compare_table(doc: dict) -> Table:
    """The rich table of a compare.json document."""
    budget = doc["budget"]
    table = Table(title=f"{doc['scenario']}: trials to a held catch, seeds "
                  f"0..{len(doc['seeds']) - 1}, budget {budget} trials",
                  caption="own: counted at the learner's own estimate, where `brachi learn` "
                  "stops; to tol: median trials to a held catch with every index within "
                  "tolerance; misses after: median trials after a run's first held catch that "
                  "were not held catches (runs with a catch)", collapse_padding=True)
    for column in ("learner", "noise", "success", "median\ntrials", "worst\ntrials",
                   "median\nwall s", "own\nsuccess", "own\nmedian", "own\nworst",
                   "to\ntol", "misses\nafter"):
        table.add_column(column, justify="left" if column in ("learner", "noise") else "right",
                         no_wrap=True)
    for entry in doc["learners"].values():
        est = entry["estimate"]
        table.add_row(entry["learner"], entry["noise"], f"{entry['success_rate']:.0%}",
                      count(entry["median_trials"], budget),
                      count(entry["worst_trials"], budget),
                      "-" if entry["median_wall_s"] is None else f"{entry['median_wall_s']:.2f}",
                      f"{est['success_rate']:.0%}", count(est["median_trials"], budget),
                      count(est["worst_trials"], budget),
                      count(entry["trials_to_tolerance"], budget),
                      misses(entry["median_misses_after_first_catch"]))
    return table
