"""Accuracy of the internal step in every validation scenario and mode
(issue 11, point 5): each scenario's first condition in each of its modes,
run at the mode's solver step (the FMU's default unless the mode sets one)
and at a step 100× finer, and the largest difference of each angle over the
run. Writes results/report/convergence.md and convergence.csv.

    .venv/bin/python -m validation.convergence [--fmu PATH] [--jobs N] [--factor F]
"""

import argparse
import csv
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from validation import runner

ROOT = Path(__file__).resolve().parents[1]
#: The accuracy the issue asks of both angles (rad).
LIMIT = 1e-5
ANGLES = ("elbow.angle", "forearm.angle")

_fmu = None


def _init(path):
    global _fmu
    _fmu = runner.Fmu(path)


def _case(args):
    """Largest angle differences (rad) between the run at the step and at
    step/factor, for one scenario and mode; or the error."""
    scenario_name, mode, factor = args
    scenario = runner.scenario_named(scenario_name)
    modes = runner.load_modes()
    variant = scenario.variants[0]
    base = runner.mode_parameters(_fmu, modes[mode], mode) or {}
    merged = {**scenario.parameters, **base, **variant.get("parameters", {})}
    step = float(merged.get("solver.step_size", _fmu.start("solver.step_size")))
    try:
        coarse = runner.run_one(_fmu, scenario, mode, variant, modes).result
        fine = runner.run_one(_fmu, scenario, mode, variant, modes,
                              {"solver.step_size": step / factor}).result
    except Exception as e:  # noqa: BLE001 - reported, not fatal
        return scenario_name, mode, variant.get("name", ""), step, None, str(e)
    errors = [float(np.max(np.abs(coarse[a] - fine[a]))) for a in ANGLES]
    return scenario_name, mode, variant.get("name", ""), step, errors, ""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=runner.DEFAULT_FMU, type=Path)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--factor", type=float, default=100.0)
    parser.add_argument("--output-dir", default=ROOT / "results" / "report", type=Path)
    args = parser.parse_args(argv)
    todo = [(s.name, m, args.factor) for s in runner.load_scenarios() for m in s.modes]
    with ProcessPoolExecutor(args.jobs, initializer=_init, initargs=(str(args.fmu),)) as pool:
        done = list(pool.map(_case, todo))
    out = args.output_dir
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "convergence.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scenario", "mode", "variant", "step_s", "elbow_error_rad",
                    "forearm_error_rad", "error"])
        for s, m, v, step, errors, error in done:
            w.writerow([s, m, v, step, *(errors or ["", ""]), error])
    lines = ["| scenario | mode | condition | step (s) | elbow (rad) | pronation (rad) | "
             f"both ≤ {LIMIT:g} |", "|---|---|---|---|---|---|---|"]
    met = 0
    for s, m, v, step, errors, error in done:
        if errors is None:
            lines.append(f"| {s} | {m} | {v or 'default'} | {step:g} | – | – | error: {error} |")
            continue
        ok = max(errors) <= LIMIT
        met += ok
        lines.append(f"| {s} | {m} | {v or 'default'} | {step:g} | {errors[0]:.2e} | "
                     f"{errors[1]:.2e} | {'yes' if ok else '**no**'} |")
    summary = (f"Both angles within {LIMIT:g} rad of a run with a {args.factor:g}× finer "
               f"step: {met} of {len(done)} (scenario, mode) runs.")
    (out / "convergence.md").write_text(summary + "\n\n" + "\n".join(lines) + "\n")
    print(f"{summary} Table: {out / 'convergence.md'}")


if __name__ == "__main__":
    main()
