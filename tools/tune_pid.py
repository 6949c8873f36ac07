"""Tunes the PID gains on the fast-step scenarios, as the paper did by hand:
1) movements as fast as possible, 2) minimal oscillation.

Objective (lower is better), over the fast-step scenarios of one DOF:

    J = Σ movement time  +  W · Σ (overshoot + residual oscillation
                                   + steady-state error)
        + P · (number of movements not completed or short of the range)
        + R · (distance of the flexion-and-back movement time outside the
               experiment's 0.5–0.7 s)

with the metrics of validation.metrics, W = 5 s/rad, P = 10 s and R = 20.
Without the last term (--unconstrained) "as fast as possible" drives the
elbow gains up until the flexion and back takes ≈0.25 s: with the paper's
direct setting of the active state the model's muscles move the forearm far
faster than the volunteers did, so the experiment's range is a constraint of
the tuning (the paper's hand tuning ended at ≈0.6 s). For the
elbow the movements are the flexion and back of scenario 1 (overshoot there:
the excursion below the initial angle after the return) and the three steps
of scenario 2; for the forearm, the three pronation/supination steps of
scenario 4b plus W · the pronation deviation during the fast flexion of
scenario 4a.

The search is a deterministic compass (pattern) search over log(kp, ki, kd)
from the model's current default gains: try each gain ×/÷ a factor (2 at
first), move to the best improvement, halve the log step when none improves,
stop when the factor is below 1.02 or after --max-evaluations. There is no
randomness, so runs are reproducible. Prints every accepted point and the
best gains, and writes results/tuning.json.

    .venv/bin/python tools/tune_pid.py [--dof elbow|forearm|both] [--mode paper|human]
"""

import argparse
import json
import math
import sys
import time as clock
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from validation import metrics as m  # noqa: E402
from validation import runner  # noqa: E402

W_OSCILLATION = 5.0   # s/rad
PENALTY = 10.0        # s per failed movement
RANGE_WEIGHT = 20.0   # s per s outside the experiment's movement time range
EXPERIMENT_RANGE = (0.5, 0.7)  # s, fast flexion and back (validation.md)
MIN_IMPROVEMENT = 1e-3  # s: smaller changes of J are not accepted
GAINS = ("kp", "ki", "kd")


def _scenario(name):
    for s in runner.load_scenarios():
        if s.name == name:
            return s
    raise SystemExit(f"scenario {name} not found in {runner.SCENARIO_DIR}")


class Objective:
    def __init__(self, fmu, dof, mode, constrained=True):
        self.fmu, self.dof, self.mode = fmu, dof, mode
        self.constrained = constrained
        modes = runner.load_modes()
        items = fmu.mode_items()
        if mode not in items:
            raise SystemExit(f"the FMU's controller.mode has no item {mode!r} (has {list(items)})")
        self.base = {k: v for k, v in {**modes[mode]["parameters"],
                                       "controller.mode": items[mode]}.items() if fmu.has(k)}
        self.prefix = "pid" if mode == "paper" else "human.pid"
        self.names = [f"{self.prefix}.{dof}.{g}" for g in GAINS]
        for n in self.names:
            if not fmu.has(n):
                raise SystemExit(f"the FMU has no parameter {n}")
        if dof == "elbow":
            self.scenarios = [_scenario("fast_flexion"), _scenario("two_positions")]
        else:
            self.scenarios = [_scenario("elbow_hold_during_pronation"),
                              _scenario("pronation_hold_during_flexion")]
        self.evaluations = 0

    def defaults(self):
        return [float(self.fmu.variables[n].start) for n in self.names]

    def terms(self, gains):
        """The objective's terms at these gains (dict)."""
        self.evaluations += 1
        p = {**self.base, **dict(zip(self.names, gains))}
        movement, oscillation, failures, detail = 0.0, 0.0, 0, {}
        outside = 0.0
        for s in self.scenarios:
            r = self.fmu.simulate(s, p)
            t = r["time"]
            if not m.all_finite(r):
                return {"J": math.inf, "failures": 1}
            for spec in s.analysis:
                if spec["kind"] == "flexion_and_back":
                    angle = r["elbow.angle"]
                    fb = m.flexion_and_back(t, angle, spec["initial"], spec["t0"])
                    back = m.overshoot(t, angle, 1.8, spec["initial"], fb["end"] or spec["t0"])
                    res = m.residual_oscillation(t, angle, s.stop_time)
                    detail["flexion_and_back"] = {**fb, "undershoot": back,
                                                  "residual_oscillation": res}
                    if fb["movement_time"] is None or fb["peak_angle_change"] < 1.55:
                        failures += 1
                    else:
                        movement += fb["movement_time"]
                        lo, hi = EXPERIMENT_RANGE
                        outside += max(0.0, lo - fb["movement_time"], fb["movement_time"] - hi)
                    oscillation += back + res
                elif spec["kind"] == "steps" and spec["dof"] == self.dof:
                    angle = r[f"{self.dof}.angle"]
                    for k, st in enumerate(spec["steps"]):
                        res = m.step(t, angle, st["initial"], st["target"], st["t0"], st["t1"])
                        res["residual_oscillation"] = m.residual_oscillation(t, angle, st["t1"])
                        detail[f"step_{k + 1}"] = res
                        if res["movement_time"] is None:
                            failures += 1
                        else:
                            movement += res["movement_time"]
                        oscillation += (res["overshoot"] + res["residual_oscillation"]
                                        + res["steady_state_error"])
                elif spec["kind"] == "hold" and spec["dof"] == self.dof:
                    dev = m.max_abs_deviation(t, r[f"{self.dof}.angle"], r[f"{self.dof}.target"],
                                              spec["t0"], spec["t1"])
                    detail["hold_during_flexion"] = dev
                    oscillation += dev
        J = movement + W_OSCILLATION * oscillation + PENALTY * failures
        if self.constrained:
            J += RANGE_WEIGHT * outside
        return {"J": J, "movement_time": movement, "oscillation": oscillation,
                "failures": failures, "outside_experiment_range": outside, "detail": detail}

    def __call__(self, gains):
        return self.terms(gains)["J"]


def compass_search(f, x0, factor=2.0, min_factor=1.02, max_evaluations=200, log=print):
    """Deterministic pattern search in log space; returns (x, f(x), history)."""
    x = np.log(np.asarray(x0, float))
    fx = f(np.exp(x))
    history = [(list(np.exp(x)), fx)]
    log(f"  start  {fmt(np.exp(x))}  J = {fx:.4f}")
    step, evaluations = math.log(factor), 1
    while step > math.log(min_factor) and evaluations < max_evaluations:
        best = None
        for i in range(len(x)):
            for sign in (1.0, -1.0):
                y = x.copy()
                y[i] += sign * step
                fy = f(np.exp(y))
                evaluations += 1
                if fy < fx - MIN_IMPROVEMENT and (best is None or fy < best[1]):
                    best = (y, fy)
        if best is None:
            step /= 2
        else:
            x, fx = best
            history.append((list(np.exp(x)), fx))
            log(f"  accept {fmt(np.exp(x))}  J = {fx:.4f}  (factor {math.exp(step):.3f})")
    return np.exp(x), fx, history, evaluations


def fmt(gains):
    return "  ".join(f"{g}={v:.4g}" for g, v in zip(GAINS, gains))


def tune(fmu, dof, mode, max_evaluations, constrained=True):
    objective = Objective(fmu, dof, mode, constrained)
    x0 = objective.defaults()
    print(f"tuning {objective.prefix}.{dof}.{{kp,ki,kd}} in mode {mode}")
    start_terms = objective.terms(x0)
    t = clock.time()
    best, fbest, history, evaluations = compass_search(objective, x0,
                                                       max_evaluations=max_evaluations)
    best_terms = objective.terms(best)
    print(f"  best   {fmt(best)}  J = {fbest:.4f}  ({evaluations} evaluations, "
          f"{clock.time() - t:.0f} s)")
    return {
        "dof": dof, "mode": mode, "constrained": constrained, "parameters": objective.names,
        "defaults": dict(zip(objective.names, x0)), "defaults_objective": start_terms,
        "best": dict(zip(objective.names, [float(v) for v in best])),
        "best_rounded": dict(zip(objective.names, [float(f"{v:.3g}") for v in best])),
        "best_objective": best_terms, "evaluations": evaluations,
        "history": [{"gains": g, "J": j} for g, j in history],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=runner.DEFAULT_FMU, type=Path)
    parser.add_argument("--dof", choices=["elbow", "forearm", "both"], default="both")
    parser.add_argument("--mode", choices=["paper", "human"], default="paper")
    parser.add_argument("--max-evaluations", type=int, default=200)
    parser.add_argument("--unconstrained", action="store_true",
                        help="drop the experiment's movement time range from the objective")
    parser.add_argument("--output", default=ROOT / "results" / "tuning.json", type=Path)
    args = parser.parse_args()
    dofs = ["elbow", "forearm"] if args.dof == "both" else [args.dof]
    with runner.Fmu(args.fmu) as fmu:
        results = [tune(fmu, dof, args.mode, args.max_evaluations, not args.unconstrained)
                   for dof in dofs]
    document = {}
    if args.output.is_file():
        try:
            document = json.loads(args.output.read_text())
        except json.JSONDecodeError:
            document = {}
    document.setdefault("runs", {})
    document["objective"] = ("J = sum of movement times + %g s/rad * sum of (overshoot + "
                             "residual oscillation + steady-state error) + %g s per failed "
                             "movement + %g * (flexion-and-back movement time outside "
                             "%g-%g s; constrained runs only)" %
                             (W_OSCILLATION, PENALTY, RANGE_WEIGHT, *EXPERIMENT_RANGE))
    document["method"] = ("deterministic compass search in log(kp, ki, kd) from the "
                          "defaults; factor 2 halved in log space down to 1.02")
    for r in results:
        key = f"{r['mode']}.{r['dof']}" + ("" if r["constrained"] else ".unconstrained")
        document["runs"][key] = r
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(document, indent=2, default=float) + "\n")
    print(f"wrote {args.output}")
    for r in results:
        print(f"{r['mode']} {r['dof']}: defaults J = {r['defaults_objective']['J']:.4f}, "
              f"best J = {r['best_objective']['J']:.4f} at "
              + ", ".join(f"{k} = {v}" for k, v in r["best_rounded"].items()))


if __name__ == "__main__":
    main()
