"""The table and the figure of `benchmarks/rl.py --report`: deep RL and brachi's learners on
one axis, episodes (a trial is an episode).

For every method and seed, the first episode that was a held catch with every index within
tolerance: for an RL run the first such training episode (`first_success_episode`, the
stochastic policy exploring), for a learner of `brachi compare` the first such trial
(`trials_to_tolerance`). A method's success within B episodes is the fraction of its seeds
whose first success came at or before episode B; it is known only up to the episodes every
seed ran (a seed that stopped before B without one leaves it unknown: "?"). For RL runs
beside it: the deterministic policy's success rate after B episodes (`success_rate` of the
evaluation at that budget, the mean over the seeds).
"""

from __future__ import annotations

import json
import statistics
from pathlib import Path

NAMES = {("ppo", "setpoints"): "PPO, set-points", ("ppo", "residual"): "PPO, residual",
         ("sac", "residual"): "SAC, residual"}
LEARNERS = {"newton": "the paper's rule (newton)", "jacobian": "jacobian (keeps its W)",
            "damped": "damped (over-hand's)", "cma": "CMA-ES (cma)",
            "bo": "Bayesian optimisation (bo)"}


def methods(rl: dict, compares: list[dict]) -> list[dict]:
    """Every method: name, kind, per seed (first success or None, the episodes up to which
    that is known, first held catch), and for RL the evaluations by budget."""
    out = []
    for key, name in NAMES.items():
        runs = [r for r in rl["runs"] if (r["algorithm"], r["mode"]) == key]
        if runs:
            out.append({"name": name, "kind": "rl", "seeds": [
                (r["first_success_episode"], r["episodes"], r["first_held_episode"])
                for r in runs], "evaluations": [r["evaluations"] for r in runs],
                "wall_s": [r["train_wall_s"] for r in runs]})
    for doc in compares:
        for learner in doc["learners"]:
            runs = [r for r in doc["runs"] if r["learner"] == learner and r["noise"] == "on"]
            if runs:  # a run that succeeded stopped there; it is known up to the budget
                out.append({"name": LEARNERS.get(learner, learner), "kind": "learner",
                            "budget": doc["budget"], "seeds": [
                                (r["trials_to_tolerance"], doc["budget"] if
                                 r["trials_to_tolerance"] else r["n_trials"], _first(r["held"]))
                                for r in runs],
                            "wall_s": [r["total_wall_s"] for r in runs]})
    return out


def _first(held: list[bool]) -> int | None:
    return next((i + 1 for i, h in enumerate(held) if h), None)


def within(seeds: list[tuple], budget: int) -> float | None:
    """The fraction of seeds with a success at or before episode `budget` (None: unknown)."""
    hits = 0
    for first, ran, _ in seeds:
        if first is not None and first <= budget:
            hits += 1
        elif ran < budget:
            return None
    return hits / len(seeds)


def policy_rate(method: dict, budget) -> float | None:
    rates = [e["success_rate"] for runs in method.get("evaluations", [])
             for e in runs if e["budget"] == budget]
    return statistics.mean(rates) if rates else None


def table(rl: dict, compares: list[dict]) -> str:
    budgets = rl["study"]["budgets"]
    head = ["method", "seeds", "first success (episode, each seed)",
            *[f"within {b}" for b in budgets], "within the last", "policy at " + ", ".join(
                str(b) for b in budgets) + ", max", "episodes at max", "first held catch",
            "wall s (median)"]  # the last: RL's max, a learner's budget
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m in methods(rl, compares):
        seeds = m["seeds"]
        top = min(ran for _, ran, _ in seeds)
        cells = [m["name"], str(len(seeds)),
                 ", ".join(str(f) if f is not None else f"> {ran}" for f, ran, _ in seeds)]
        cells += [_rate(within(seeds, b)) for b in budgets]
        cells.append(_rate(within(seeds, top)))
        if m["kind"] == "rl":
            cells.append(", ".join(_rate(policy_rate(m, b), "-") for b in [*budgets, "max"]))
            cells.append(", ".join(str(ran) for _, ran, _ in seeds))
        else:
            cells += ["-", f"(budget {m['budget']})"]
        cells.append(", ".join(str(h) if h is not None else "-" for _, _, h in seeds))
        cells.append(f"{statistics.median(m['wall_s']):.1f}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _rate(value: float | None, unknown: str = "?") -> str:
    return unknown if value is None else f"{value:.0%}"


def figure(rl: dict, compares: list[dict], path: Path) -> None:
    """Success within B episodes against B (log axis), a line per method; RL's policy
    success rate at each budget as open markers on a dashed line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.8))
    widths = iter((5.0, 3.5, 2.0))  # RL lines often lie on one another (at 0): widest first
    for k, m in enumerate(methods(rl, compares)):
        colour = f"C{k}"
        width = next(widths, 2.0) if m["kind"] == "rl" else 2.0
        top = min(ran for _, ran, _ in m["seeds"])
        firsts = sorted({f for f, _, _ in m["seeds"] if f is not None and f <= top})
        xs = [1, *firsts, top]
        ys = [within(m["seeds"], x) for x in xs]
        ax.step(xs, ys, where="post", color=colour, lw=width, label=m["name"],
                zorder=3 if m["kind"] == "rl" else 2, alpha=0.85)
        if m["kind"] == "rl":
            points = [(statistics.median(e["episodes"] for runs in m["evaluations"]
                                         for e in runs if e["budget"] == b), policy_rate(m, b))
                      for b in [*rl["study"]["budgets"], "max"] if policy_rate(m, b) is not None]
            ax.plot(*zip(*points, strict=True), "o--", mfc="none", color=colour, lw=1,
                    label=f"{m['name']}: its policy after B")
    ax.set_xscale("log")
    ax.set_xlabel("episodes (trials) B")
    ax.set_ylabel("seeds with a held catch in tolerance within B\n"
                  "(dashed: the RL policy's success rate after B)", fontsize=8)
    ax.set_ylim(-0.03, 1.03)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
    ax.set_title("over-hand, 2 mm tracker noise: deep RL against brachi's learners", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def report(rl_path: Path, compare_paths: list[Path], figure_path: Path | None) -> str:
    rl = json.loads(rl_path.read_text())
    compares = [json.loads(p.read_text()) for p in compare_paths]
    if figure_path is not None:
        figure(rl, compares, figure_path)
    return table(rl, compares)
