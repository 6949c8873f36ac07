"""The stability grid (issue 10, "Stable everywhere"): every posture of the
grid in scenarios/stability.toml held with constant inputs in each mode with
physiological settings (activation dynamics on, each neural delay of the
file), perturbed at the start by a small hand moment pulse; held = the
peak-to-peak of both angles after `window_start` is ≤ `limit`. Also records
whether the FMU logged a warning at initialization (the stability check of
the linearised loop).

    .venv/bin/python -m validation.stability [--quick] [--fmu PATH] [--jobs N]
                                             [--json PATH] [--modes MODE ...]

`--quick` runs the file's [quick] subset (a few seconds; the tests use it).
The report (validation/report.py) runs the whole grid.
"""

import argparse
import atexit
import itertools
import json
import math
import multiprocessing.util
import os
import re
import shutil
import sys
import time as clock
import tomllib
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from . import metrics as m
from . import runner

SPEC = runner.SCENARIO_DIR / "stability.toml"


@dataclass
class Case:
    mode: str
    neural_delay: float
    posture: dict          # start values: parameters, and the inputs shoulder.flexion and cocontraction
    elbow_pp: float = math.nan
    forearm_pp: float = math.nan
    held: bool = False
    finite: bool = True
    warnings: list = field(default_factory=list)
    error: str = ""

    @property
    def silent(self):
        """Not held and no warning at initialization: a silent limit cycle."""
        return not self.held and not self.warnings

    def label(self):
        p = self.posture
        return (f"elbow {p['elbow.angle_start']:.2f}, pronation {p['forearm.angle_start']:+.2f}, "
                f"shoulder {p['shoulder.flexion']:.3f}, payload {p['hand.payload_mass']:g} kg, "
                f"co-contraction {p['cocontraction']:g}")


def load_spec(path=SPEC):
    with open(path, "rb") as file:
        return tomllib.load(file)


def cases(spec, quick=False, modes=None):
    """Every (mode, delay, posture) of the grid, or of the quick subset."""
    names = list(spec["grid"])
    if quick:
        postures = [dict(p) for p in spec["quick"]["postures"]]
        delays = spec["quick"]["neural_delay"]
    else:
        postures = [dict(zip(names, values))
                    for values in itertools.product(*(spec["grid"][n] for n in names))]
        delays = spec["neural_delay"]
    return [Case(mode, float(d), p) for mode in (modes or spec["modes"]) for d in delays
            for p in postures]


# One FMU per worker process.
_WORKER = {}


def _init_worker(fmu_path, spec, modes_config):
    md = read_model_description(str(fmu_path))
    messages = []
    unzipped = extract(str(fmu_path))
    # Removed at the worker's exit (multiprocessing runs Finalize, not atexit).
    multiprocessing.util.Finalize(None, shutil.rmtree, args=(unzipped, True), exitpriority=10)
    atexit.register(shutil.rmtree, unzipped, True)
    _WORKER.update(md=md, unzipped=unzipped, spec=spec, modes=modes_config,
                   variables={v.name: v for v in md.modelVariables}, messages=messages,
                   callbacks=runner.capturing_callbacks(messages), count=0)


def _set(slave, variables, values):
    for name, value in values.items():
        runner.set_value(slave, variables[name], value)


class _ModeLookup:
    """runner.mode_parameters needs mode_items() and has()."""

    def __init__(self, md, variables):
        self.md, self.variables = md, variables

    def mode_items(self):
        for t in self.md.typeDefinitions:
            if t.name == "ControllerMode":
                return {item.name: int(item.value) for item in t.items}
        return {}

    def has(self, name):
        return name in self.variables


def run_case(case):
    w = _WORKER
    md, variables, spec = w["md"], w["variables"], w["spec"]
    base = runner.mode_parameters(_ModeLookup(md, variables), w["modes"][case.mode], case.mode)
    if base is None:
        case.error = f"the FMU has no controller mode for {case.mode}"
        return case
    parameters = {**base, **spec.get("physiological", {}), "neural_delay": case.neural_delay}
    inputs = {"elbow.target": case.posture["elbow.angle_start"],
              "forearm.target": case.posture["forearm.angle_start"]}
    for name, value in case.posture.items():
        (inputs if variables[name].causality == "input" else parameters)[name] = value
    w["count"] += 1
    instance = f"stability_{os.getpid()}_{w['count']}"
    first = len(w["messages"])
    step, stop = float(spec["step"]), float(spec["stop_time"])
    pulse = spec["pulse"]
    ref_pulse = variables[pulse["input"]].valueReference
    refs = [variables["elbow.angle"].valueReference, variables["forearm.angle"].valueReference]
    n = int(round(stop / step))
    angles = np.empty((n + 1, 2))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=w["unzipped"],
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance)
    try:
        slave.instantiate(callbacks=w["callbacks"])
        slave.setupExperiment(startTime=0.0, stopTime=stop)
        _set(slave, variables, {**parameters, **inputs})
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        on = False
        for k in range(n + 1):
            t = k * step
            angles[k] = slave.getReal(refs)
            if k == n:
                break
            want = pulse["start"] - 1e-9 <= t < pulse["start"] + pulse["duration"] - 1e-9
            if want != on:
                slave.setReal([ref_pulse], [float(pulse["value"]) if want else 0.0])
                on = want
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        slave.terminate()
    except Exception as e:  # noqa: BLE001 - an FMU error is a result of the grid
        case.error = str(e)
    finally:
        try:
            slave.freeInstance()
        except Exception:  # noqa: BLE001
            pass
    case.warnings = [msg for (inst, status, _, msg) in w["messages"][first:]
                     if inst == instance and status != "OK"]
    del w["messages"][first:]
    time = np.arange(n + 1) * step
    case.finite = bool(np.all(np.isfinite(angles)))
    if not case.error and case.finite:
        t0 = float(spec["window_start"])
        case.elbow_pp = m.peak_to_peak(time, angles[:, 0], t0)
        case.forearm_pp = m.peak_to_peak(time, angles[:, 1], t0)
        case.held = max(case.elbow_pp, case.forearm_pp) <= float(spec["limit"])
    return case


def run_grid(fmu_path=runner.DEFAULT_FMU, quick=False, jobs=None, modes=None, spec=None,
             progress=None):
    """Runs the grid (or the quick subset); returns (spec, cases)."""
    spec = spec or load_spec()
    todo = cases(spec, quick, modes)
    modes_config = runner.load_modes()
    jobs = jobs or min(len(todo), os.cpu_count() or 1)
    if jobs <= 1:
        _init_worker(fmu_path, spec, modes_config)
        done = [run_case(c) for c in todo]
    else:
        with ProcessPoolExecutor(jobs, initializer=_init_worker,
                                 initargs=(fmu_path, spec, modes_config)) as pool:
            done = list(pool.map(run_case, todo, chunksize=max(1, len(todo) // (8 * jobs))))
    if progress:
        progress(len(done))
    return spec, done


def summary(spec, done, modes_config=None):
    """Rows (mode, label, delay, held, total, worst pp, warned, silent) and the
    cases not held."""
    modes_config = modes_config or runner.load_modes()
    rows, failures = [], []
    for (mode, delay), group in itertools.groupby(
            sorted(done, key=lambda c: (list(spec["modes"]).index(c.mode), c.neural_delay)),
            key=lambda c: (c.mode, c.neural_delay)):
        group = list(group)
        held = sum(c.held for c in group)
        worst = max((max(c.elbow_pp, c.forearm_pp) for c in group
                     if not math.isnan(c.elbow_pp)), default=math.nan)
        warned = sum(bool(c.warnings) for c in group)
        silent = sum(c.silent for c in group)
        rows.append((mode, modes_config.get(mode, {}).get("label", mode), delay, held,
                     len(group), worst, warned, silent))
        failures += [c for c in group if not c.held]
    return rows, failures


def section(spec, done, quick=False, seconds=None):
    """Markdown lines of the report's stability section."""
    rows, failures = summary(spec, done)
    grid = spec["grid"]
    lines = ["## Stability over the posture grid (issue 10, point 2)", "",
             ("The quick subset of " if quick else "Every posture of ")
             + "`scenarios/stability.toml` held with constant inputs in each mode with "
             "physiological settings (activation dynamics on; `neural_delay` "
             + ", ".join(f"{d:g}" for d in sorted({c.neural_delay for c in done})) + " s), "
             f"perturbed by a {abs(spec['pulse']['value']):g} N·m flexing hand moment for "
             f"{spec['pulse']['duration'] * 1e3:g} ms at {spec['pulse']['start']:g} s; held = the "
             f"peak-to-peak of both angles after {spec['window_start']:g} s (of "
             f"{spec['stop_time']:g} s) is ≤ {spec['limit']:g} rad. Grid: "
             + "; ".join(f"`{k}` {', '.join(f'{v:.3g}' for v in vals)}"
                         for k, vals in grid.items()) + ". "
             "`paper_physiological` is `paper_additions` with these settings, so it is not run "
             "twice."
             + (f" ({len(done)} runs in {seconds:.0f} s.)" if seconds else ""), ""]
    lines.append(runner_table(["mode", "neural delay (s)", "postures held", "worst peak-to-peak "
                               "after 1.5 s (rad)", "runs warned at initialization",
                               "silent limit cycles (not held, no warning)"],
                              [[label, f"{d:g}", f"{h}/{n}", f"{w:.2e}", f"{warned}",
                                f"{silent}"]
                               for _, label, d, h, n, w, warned, silent in rows]))
    lines.append("")
    if failures:
        lines += [f"Postures not held ({len(failures)}; \"none\" = a silent limit cycle; the "
                  "warning column gives the growth rate the FMU's initialization warning "
                  "names):", ""]
        shown = failures[:200]
        lines.append(runner_table(
            ["mode", "delay (s)", "posture", "elbow p-p (rad)", "pronation p-p (rad)",
             "warning at initialization"],
            [[c.mode, f"{c.neural_delay:g}", c.label(), f"{c.elbow_pp:.3g}",
              f"{c.forearm_pp:.3g}", warning_summary(c)
              + (f" — error: {c.error}" if c.error else "")] for c in shown]))
        if len(failures) > len(shown):
            lines.append(f"\n… and {len(failures) - len(shown)} more (see stability.json).")
        lines.append("")
    else:
        lines += ["Every posture held in every mode and delay.", ""]
    return lines


def warning_summary(case):
    """The initialization warning in short: the growth rate it names."""
    if not case.warnings:
        return "none"
    found = re.search(r"grow at ([-+0-9.e]+) 1/s", case.warnings[0])
    return f"unstable, grows at {found.group(1)} 1/s" if found else case.warnings[0][:120]


def runner_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def print_summary(spec, done):
    rows, failures = summary(spec, done)
    print("stability grid: mode, neural delay, postures held, worst peak-to-peak after "
          f"{spec['window_start']:g} s, runs warned at initialization, silent limit cycles "
          "(not held, no warning)")
    for _, label, d, h, n, w, warned, silent in rows:
        print(f"  {label:22s} delay {d:5.3f} s: {h:4d}/{n:<4d} held, worst {w:.2e} rad, "
              f"{warned} warned, {silent} silent")
    for c in failures[:40]:
        print(f"  NOT HELD {c.mode} delay {c.neural_delay:g}: {c.label()}: elbow p-p "
              f"{c.elbow_pp:.3g}, pronation p-p {c.forearm_pp:.3g}"
              + (f" (warned: {warning_summary(c)})" if c.warnings else " (SILENT)")
              + (f" [{c.error}]" if c.error else ""))
    if len(failures) > 40:
        print(f"  ... and {len(failures) - 40} more")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=runner.DEFAULT_FMU, type=Path)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--jobs", type=int, default=None)
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--modes", nargs="+", default=None,
                        help="run only these modes of the grid (default: the file's modes)")
    args = parser.parse_args(argv)
    t = clock.time()
    spec, done = run_grid(args.fmu, args.quick, args.jobs, args.modes)
    print_summary(spec, done)
    print(f"{len(done)} runs in {clock.time() - t:.1f} s")
    if args.json:
        args.json.write_text(json.dumps([asdict(c) for c in done], indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
