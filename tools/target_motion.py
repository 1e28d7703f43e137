"""Target motions at one geometry: the trials of a first move (`Designer`) or of a later
move (`LaterDesigner`) on a ladder of that gap and rise, and the least change of the learned
coefficients that catches the bar there gently (tools/design_targets.py designs the grid)."""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import least_squares

from brachi.config import load_scenario
from brachi.engine.continuous import ContinuousRunner
from brachi.engine.trial import TrialRunner
from brachi.learning.move_trials import MoveTrials, move_scenario
from brachi.measure.targets import geometry


def parse_values(text: str) -> dict[str, float]:
    out = {}
    for part in filter(None, text.split(",")):
        name, value = part.split("=")
        out[name.strip()] = float(value)
    return out


def two_bars(scenario, gap: float, rise: float):
    """The scenario on a two-bar ladder: bar 0 at its height, bar 1 `gap` along, `rise` up."""
    ladder = scenario.ladder
    height = ladder.axes[ladder.start][1]
    data = ladder.model_dump(exclude={"spacing", "height", "count", "bars"})
    bars = [{"y": 0.0, "z": height}, {"y": round(gap, 6), "z": round(height + rise, 6)}]
    spec = ladder.model_validate({**data, "bars": bars, "start": 0, "target": 1})
    return scenario.model_copy(update={"ladder": spec, "targets": None})


class Designer:
    """Trials of the scenario's first move at any geometry, and the design residuals."""

    def __init__(self, path: str, overrides: list[str], names: list[str] | None,
                 settings: dict) -> None:
        self.scenario, self.tree = load_scenario(path, overrides)
        self.scenario = self.scenario.model_copy(update={"targets": None})
        self.names = names or list(self.scenario.learning.coefficients)
        self.settings = settings
        self.depth_index = settings["depth_index"]
        self.depth = float(self.scenario.indices[self.depth_index].target)
        self.low, self.high = self.scenario.learning.bounds
        self._runners: dict[tuple[float, float], TrialRunner] = {}
        self.trials = 0
        self.posture_base: dict[str, float] | None = None  # the reference motion's indices

    def runner(self, gap: float, rise: float) -> TrialRunner:
        key = (round(gap, 6), round(rise, 6))
        if key not in self._runners:
            self._runners[key] = TrialRunner(two_bars(self.scenario, gap, rise), self.tree)
        return self._runners[key]

    def trial(self, x: np.ndarray, gap: float, rise: float):
        self.trials += 1
        return self.runner(gap, rise).run(dict(zip(self.names, map(float, x), strict=True)))

    def residuals(self, x: np.ndarray, reference: np.ndarray, gap: float, rise: float,
                  weight: float = 1.0):
        s = self.settings
        res = self.trial(x, gap, rise)
        d = res.performance[self.depth_index]
        if not math.isfinite(d):
            extra = (len(self.scenario.indices) - 1 - len(s.get("keep", {}))
                     if s.get("posture", 0.0) and self.posture_base is not None else 0)
            return np.full(5 + len(s.get("keep", {})) + extra + x.size, 50.0), res
        speed = res.approach_speed or 0.0
        turn = res.approach_misalignment or 0.0
        force = res.catch_peak_force or 0.0
        r = [(d - self.depth) / (0.5 * s["depth_tolerance"]),
             max(0.0, speed - s["max_speed"]) / 0.02,
             max(0.0, turn - s["max_misalignment"]) / 0.02,
             max(0.0, force - s["max_force"]) / 20.0,
             0.0 if (res.held or not res.caught) else 20.0]
        for name, fraction in s.get("keep", {}).items():
            index = self.scenario.indices[name]
            off = abs(res.performance[name] - index.target) - fraction * index.tolerance
            r.append(max(0.0, off) / (0.1 * index.tolerance))
        posture = s.get("posture", 0.0)
        if posture and self.posture_base is not None:  # the indices' change, in tolerances
            for name, index in self.scenario.indices.items():
                if name != self.depth_index and name not in s.get("keep", {}):
                    off = res.performance[name] - self.posture_base[name]
                    r.append(posture * off / index.tolerance if math.isfinite(off) else 50.0)
        return np.array([*r, *(weight * (x - reference))]), res

    def feasible(self, res) -> bool:
        s = self.settings
        d = res.performance[self.depth_index]
        kept = all(abs(res.performance[n] - self.scenario.indices[n].target)
                   <= (f + 0.1) * self.scenario.indices[n].tolerance
                   for n, f in s.get("keep", {}).items())
        return bool(res.held and kept and abs(d - self.depth) <= s["depth_tolerance"]
                    and (res.approach_speed or 0) <= s["max_speed"] + 0.02
                    and (res.approach_misalignment or 0) <= s["max_misalignment"] + 0.02
                    and (res.catch_peak_force or 0) <= s["max_force"] + 40)

    def solve(self, start: np.ndarray, reference: np.ndarray, gap: float, rise: float,
              weight: float = 1.0):
        lo = np.full(start.size, self.low + 0.05)
        hi = np.full(start.size, self.high - 0.05)
        fit = least_squares(lambda x: self.residuals(x, reference, gap, rise, weight)[0],
                            np.clip(start, lo + 1e-9, hi - 1e-9), bounds=(lo, hi),
                            diff_step=0.01, x_scale=0.3, max_nfev=self.settings["max_nfev"])
        _, res = self.residuals(fit.x, reference, gap, rise, weight)
        return fit, res

    def global_search(self, x0: np.ndarray, reference: np.ndarray, gap: float, rise: float,
                      evaluations: int) -> dict:
        """Where least squares found no gentle catch: CMA-ES (the `cma` package, seeded) on
        the sum of squared residuals from x0, then least squares from its best point."""
        import cma

        es = cma.CMAEvolutionStrategy(x0, 0.15, {
            "bounds": [self.low + 0.05, self.high - 0.05], "maxfevals": evaluations,
            "verbose": -9, "seed": 1})
        best, best_x = math.inf, x0
        while not es.stop():
            xs = es.ask()
            fs = []
            for x in xs:
                r, _ = self.residuals(np.asarray(x), reference, gap, rise)
                fs.append(float(r @ r))
                if fs[-1] < best:
                    best, best_x = fs[-1], np.asarray(x)
            es.tell(xs, fs)
        fit, res = self.solve(best_x, reference, gap, rise)
        node = self.node(fit.x, res, gap, rise, "CMA-ES", int(fit.nfev) + es.countevals)
        node["objective"] = float(fit.cost)
        return node

    def node(self, x: np.ndarray, res, gap: float, rise: float, start: str, nfev: int) -> dict:
        return {"gap": gap, "rise": rise, "start": start, "nfev": nfev,
                "coefficients": dict(zip(self.names, map(float, x), strict=True)),
                "indices": dict(res.performance), "caught": res.caught, "held": res.held,
                "feasible": self.feasible(res), "closest_approach": res.closest_approach,
                "approach_speed": res.approach_speed,
                "approach_misalignment": res.approach_misalignment,
                "catch_peak_force": res.catch_peak_force, "bar_to_bar": res.bar_to_bar}

    def reference(self, given: str) -> np.ndarray:
        """The reference motion's learned coefficients: given, or solved to the targets."""
        start = np.array([self.scenario.coefficients.get(n, 1.0) for n in self.names])
        if given != "solve":
            values = parse_values(given)
            return np.array([values.get(n, s) for n, s in zip(self.names, start, strict=True)])
        sc = self.scenario
        gap, rise = geometry(sc.ladder, sc.ladder.start, sc.ladder.target)
        target = np.array([i.target for i in sc.indices.values()])
        tol = np.array([i.tolerance for i in sc.indices.values()])

        def errors(x):
            res = self.trial(x, gap, rise)
            p = np.array(list(res.performance.values()))
            return np.where(np.isfinite(p), (p - target) / tol, 50.0)

        fit = least_squares(errors, start, diff_step=0.01, x_scale=0.3,
                            bounds=(self.low + 0.05, self.high - 0.05), max_nfev=200)
        return fit.x


def show(n: dict, depth_index: str) -> None:
    print(f"{n['gap']:.3f} {n['rise']:+.3f} {'ok ' if n['feasible'] else 'BAD'} from "
          f"{n['start']:<16} {' '.join(f'{k}={v:.3f}' for k, v in n['coefficients'].items())}"
          f"  d={n['indices'][depth_index]:.4f} v={n['approach_speed'] or 0:.2f} "
          f"F={n['catch_peak_force'] or 0:.0f} change={n.get('objective', 0):.4f}", flush=True)


class LaterDesigner(Designer):
    """Trials of a later move (move 1) at any geometry: a three-bar ladder, the first move
    `first_gap` level with `first` (the designed first motion) in continuous locomotion,
    then the move of (gap, rise) from where its catch left the robot, learned with the
    scenario's `continuous:` coefficients and indices (`brachi.learning.moves`)."""

    def __init__(self, path: str, overrides: list[str], names: list[str] | None,
                 settings: dict, first: dict[str, float], first_gap: float) -> None:
        super().__init__(path, overrides, None, settings)
        self.scenario = move_scenario(self.scenario).model_copy(update={"targets": None})
        self.names = names or list(self.scenario.learning.coefficients)
        self.depth = float(self.scenario.indices[self.depth_index].target)
        self.first, self.first_gap = dict(first), first_gap
        self._moves: dict[tuple[float, float], object] = {}

    def runner(self, gap: float, rise: float):
        key = (round(gap, 6), round(rise, 6))
        if key not in self._moves:
            sc = self.scenario
            height = sc.ladder.axes[sc.ladder.start][1]
            data = sc.ladder.model_dump(exclude={"spacing", "height", "count", "bars"})
            bars = [{"y": 0.0, "z": height}, {"y": self.first_gap, "z": height},
                    {"y": round(self.first_gap + gap, 6), "z": round(height + rise, 6)}]
            ladder = sc.ladder.model_validate({**data, "bars": bars, "start": 0, "target": 1})
            here = sc.model_copy(update={"ladder": ladder})
            runner = ContinuousRunner(here, self.tree)
            warm = runner.run_moves(1, plan=[self.first], seed=sc.seed)
            if not warm.moves[0].caught or not warm.starts:
                raise SystemExit(f"the first move does not catch bar 1 ({warm.stop_reason})")
            self._moves[key] = MoveTrials(runner, warm.starts[0], runner.coefficients(
                self.first), dict(here.indices))
        return self._moves[key]

    def trial(self, x: np.ndarray, gap: float, rise: float):
        self.trials += 1
        return self.runner(gap, rise).run(dict(zip(self.names, map(float, x), strict=True)))

    def reference(self, given: str) -> np.ndarray:
        """The later move's reference at the design geometry: the least change from the
        first move's coefficients that meets the later-move targets (or given values)."""
        start = np.array([self.first.get(n, 1.0) for n in self.names])
        if given != "solve":
            values = parse_values(given)
            return np.array([values.get(n, s) for n, s in zip(self.names, start, strict=True)])
        target = np.array([i.target for i in self.scenario.indices.values()])
        tol = np.array([i.tolerance for i in self.scenario.indices.values()])

        def errors(x):
            res = self.trial(x, self.first_gap, 0.0)
            p = np.array(list(res.performance.values()))
            e = np.where(np.isfinite(p), (p - target) / (0.2 * tol), 50.0)
            return np.array([*e, 0.0 if res.held else 20.0, *(x - start)])

        fit = least_squares(errors, start, diff_step=0.01, x_scale=0.3,
                            bounds=(self.low + 0.05, self.high - 0.05), max_nfev=300)
        return fit.x
