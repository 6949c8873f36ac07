"""Runs every scenario through the packaged FMU and writes
results/report/report.md with PNG plots per run (angles vs specified angles
for both DOFs; the nine activations, with the excitations of biceps and
triceps where activation dynamics separate them; muscle forces), the tuning
results (results/tuning.json) and the human configuration. Prints the table:
each metric, the model's value, the paper's simulation, the experiment.

    .venv/bin/python -m validation.report [--fmu PATH] [--output-dir DIR]
"""

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

from . import analysis, runner
from .objective import Objective

ROOT = runner.ROOT


def plot_run(run, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r = run.result
    t = r["time"]
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(9, 11))
    ax = axes[0]
    ax.plot(t, r["elbow.target"], "k--", lw=1, label="elbow specified")
    ax.plot(t, r["elbow.angle"], "C0", label="elbow angle")
    ax.set_ylabel("elbow (rad)")
    ax.legend(loc="best", fontsize="small")
    ax.grid(True)
    ax = axes[1]
    ax.plot(t, r["forearm.target"], "k--", lw=1, label="pronation specified")
    ax.plot(t, r["forearm.angle"], "C1", label="pronation angle")
    ax.set_ylabel("pronation (rad)")
    ax.legend(loc="best", fontsize="small")
    ax.grid(True)
    ax = axes[2]
    for k, mu in enumerate(runner.MUSCLES):
        ax.plot(t, r[f"activation.{mu}"], color=f"C{k}", label=mu)
    separate = any(np.max(np.abs(r[f"activation.{mu}"] - r[f"excitation.{mu}"])) > 1e-6
                   for mu in ("BIClong", "TRIlong"))
    if separate:
        ax.plot(t, r["excitation.BIClong"], "C0:", lw=1, label="excitation BIClong")
        ax.plot(t, r["excitation.TRIlong"], "C2:", lw=1, label="excitation TRIlong")
    ax.set_ylabel("activation (1)")
    ax.set_ylim(-0.05, 1.05)
    ax.legend(ncol=4, fontsize="x-small", loc="best")
    ax.grid(True)
    ax = axes[3]
    for k, mu in enumerate(runner.MUSCLES):
        ax.plot(t, r[f"force.{mu}"], color=f"C{k}", label=mu)
    ax.set_ylabel("muscle force (N)")
    ax.set_xlabel("time (s)")
    ax.legend(ncol=5, fontsize="x-small", loc="best")
    ax.grid(True)
    title = f"{run.scenario.title} — mode {run.mode}"
    if run.variant:
        title += f", {run.variant}"
    fig.suptitle(title, fontsize="medium")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def write_csv(run, path):
    r = run.result
    names = [n for n in r if not n.startswith("_")]
    with open(path, "w", newline="") as file:
        w = csv.writer(file)
        w.writerow(names)
        for row in zip(*(r[n] for n in names)):
            w.writerow([f"{x:.7g}" for x in row])


def slug(run):
    s = f"{run.scenario.name}_{run.mode}"
    if run.variant:
        s += "_" + "".join(c if c.isalnum() else "_" for c in run.variant).strip("_")
    return s


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def status(row):
    return {True: "✅", False: "❌", None: ""}[row.ok]


def tuning_section(path, fmu, overrides):
    lines = ["## Controller tuning", "",
             "Objective J of `validation/objective.py` (the paper's criteria: as fast as "
             "possible, minimal oscillation; the experiment's 0.5–0.7 s as a constraint) at "
             "this FMU's default gains" + (" with the overrides above" if overrides else "")
             + ":", ""]
    rows = []
    for mode in fmu.mode_items():
        for dof in ("elbow", "forearm"):
            try:
                obj = Objective(fmu, dof, mode, fixed=overrides)
            except (LookupError, KeyError):
                continue
            gains = [overrides.get(n, g) for n, g in zip(obj.names, obj.defaults())]
            terms = obj.terms(gains)
            rows.append([mode, dof, ", ".join(f"{n.split('.')[-1]} = {g:.4g}"
                                             for n, g in zip(obj.names, gains)),
                         f"{terms['J']:.4f}", f"{terms['movement_time']:.3f}",
                         f"{terms['oscillation']:.4f}", terms["failures"],
                         f"{terms['outside_experiment_range']:.3f}"])
    lines.append(md_table(["mode", "DOF", "gains", "J", "Σ movement time (s)",
                           "Σ oscillation terms (rad)", "failed movements",
                           "outside 0.52–0.68 s (s)"], rows))
    lines.append("")
    if not path.is_file():
        return lines + [f"No tuning results ({path} missing): run "
                        "`.venv/bin/python tools/tune_pid.py`.", ""]
    doc = json.loads(path.read_text())
    lines += ["Results of `tools/tune_pid.py` (from `results/tuning.json`):", ""]
    lines += [f"Tool: `tools/tune_pid.py` — {doc.get('method', '')}.", "",
              f"Objective: {doc.get('objective', '')}.", ""]
    rows = []
    for key, r in sorted(doc.get("runs", {}).items()):
        d, b = r["defaults_objective"], r["best_objective"]
        rows.append([key, ", ".join(f"{k.split('.')[-1]} = {v:.4g}" for k, v in r["defaults"].items()),
                     f"{d['J']:.4f}",
                     ", ".join(f"{k.split('.')[-1]} = {v}" for k, v in r["best_rounded"].items()),
                     f"{b['J']:.4f}", f"{b['movement_time']:.3f}", f"{b['oscillation']:.4f}",
                     r["evaluations"]])
    lines.append(md_table(["run", "defaults when tuned", "J at those defaults", "best gains",
                           "best J", "Σ movement time (s)", "Σ oscillation terms (rad)",
                           "evaluations"], rows))
    lines.append("")
    for mode, gains in doc.get("recommended_defaults", {}).items():
        current = {k: float(fmu.variables[k].start) for k in gains if fmu.has(k)}
        same = all(abs(current.get(k, math.nan) - v) <= 1e-9 * max(1.0, abs(v))
                   for k, v in gains.items())
        lines.append(f"- Recommended defaults ({mode}): "
                     + ", ".join(f"`{k}` = {v}" for k, v in gains.items())
                     + (" — **these are the FMU's defaults.**" if same else
                        " — **not yet the FMU's defaults** (they are "
                        + ", ".join(f"{k} = {v:.4g}" for k, v in current.items())
                        + ")."))
    lines.append("")
    return lines


def human_section(all_rows, modes_config, skipped_human):
    lines = ["## Human configuration (beyond the paper)", "",
             modes_config["human"]["description"], "",
             modes_config["human"].get("design", "").strip(), "",
             "Parameters: " + ", ".join(f"`{k}` = {v}" for k, v in
                                         modes_config["human"]["parameters"].items()), "",
             "Surface EMG measures the neural command, so the experiment's EMG peaks compare "
             "with the excitation; the active state is reported beside it. Target: movement "
             "time 0.5–0.7 s, peak biceps 0.76–1.03, peak triceps ≤ 0.15 for the same step.", ""]
    if skipped_human:
        return lines + ["**Not run:** the FMU's `controller.mode` has no item `human` yet.", ""]
    wanted = [("movement_time", "s", "0.5–0.7"), ("peak_angle_change", "rad", "≥ 1.55"),
              ("peak_excitation_biceps", "1", "0.76–1.03"), ("peak_biceps", "1", ""),
              ("saturated_biceps", "s", ""), ("peak_excitation_triceps", "1", "≤ 0.15"),
              ("peak_triceps", "1", ""), ("saturated_triceps", "s", "")]
    found = {(row.mode, row.metric): row for row in all_rows if row.scenario == "fast_flexion"}
    rows = []
    for metric, unit, target in wanted:
        paper, human = found.get(("paper", metric)), found.get(("human", metric))
        ref = paper or human
        rows.append([metric, unit, paper.formatted() if paper else "",
                     human.formatted() if human else "", ref.paper if ref else "",
                     ref.experiment if ref else "", target])
    lines.append(md_table(["fast flexion and back", "unit", "model, paper mode",
                           "model, human mode", "paper (simulation)", "experiment",
                           "target (human mode)"], rows))
    lines += ["", "Peak excitation = the controller's command (the EMG analogue); peak "
              "activation = the active state after neural delay and activation dynamics; "
              "saturated = time at or above 0.99 (activation).", ""]
    lines.append("")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=runner.DEFAULT_FMU, type=Path)
    parser.add_argument("--output-dir", default=ROOT / "results" / "report", type=Path)
    parser.add_argument("--tuning", default=ROOT / "results" / "tuning.json", type=Path)
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="override a parameter in every run (e.g. candidate gains)")
    args = parser.parse_args(argv)
    overrides = {}
    for item in args.set:
        name, value = item.split("=", 1)
        overrides[name] = {"true": True, "false": False}.get(value.lower(), None)
        if overrides[name] is None:
            overrides[name] = float(value)
    if not args.fmu.is_file():
        raise SystemExit(f"{args.fmu} not found: run `bash scripts/package.sh` first")
    out = args.output_dir
    out.mkdir(parents=True, exist_ok=True)
    modes_config = runner.load_modes()
    all_rows, sections, skipped_modes = [], [], set()
    with runner.Fmu(args.fmu) as fmu:
        tuning = tuning_section(args.tuning, fmu, overrides)
        for scenario in runner.load_scenarios():
            runs, skipped = runner.runs_of(fmu, scenario, modes_config,
                                           extra_parameters=overrides)
            skipped_modes.update(skipped)
            sec = [f"## {scenario.title}", "", scenario.description.strip(), "",
                   f"File: `scenarios/{scenario.path.name}`; stop time {scenario.stop_time} s, "
                   f"communication step {scenario.step * 1e3:g} ms.", ""]
            if skipped:
                sec += [f"Not run in mode(s) {', '.join(skipped)}: not offered by this FMU.", ""]
            for run in runs:
                rows = analysis.evaluate(run)
                all_rows += rows
                name = slug(run)
                plot_run(run, out / f"{name}.png")
                write_csv(run, out / f"{name}.csv")
                label = f"mode `{run.mode}`" + (f", {run.variant}" if run.variant else "")
                fired = [f"{t:.3f} s" for t in run.result["_triggers"].values() if t is not None]
                sec += [f"### {label}", ""]
                if scenario.triggers:
                    sec += [f"Closed-loop trigger fired at: {', '.join(fired) or 'never'}.", ""]
                sec.append(md_table(["item", "metric", "model", "unit", "paper (simulation)",
                                     "experiment", "target", ""],
                                    [[r.item, r.metric, r.formatted(), r.unit, r.paper,
                                      r.experiment, r.target, status(r)] for r in rows]))
                sec += ["", f"![{name}]({name}.png)", "", f"Data: `{name}.csv`", ""]
            sections += sec
    failed = [r for r in all_rows if r.ok is False]
    head = ["# ActiveArm validation report", "",
            f"FMU: `{args.fmu}`. Every scenario of `scenarios/` run through the packaged FMU "
            "with fmpy (`validation/runner.py`); metrics as defined in `validation/metrics.py` "
            "(validation.md). Regenerate with `bash scripts/report.sh`.", "",
            f"Targets checked: {sum(r.ok is not None for r in all_rows)}, "
            f"not met: {len(failed)}.", ""]
    if failed:
        head += ["Targets not met:", ""]
        head += [f"- {r.scenario} ({r.mode}{', ' + r.variant if r.variant else ''}): "
                 f"{r.item} {r.metric} = {r.formatted()} (target {r.target})" for r in failed]
        head.append("")
    if skipped_modes:
        head += [f"Modes not offered by this FMU (skipped): {', '.join(sorted(skipped_modes))}.", ""]
    text = head + tuning + human_section(
        all_rows, modes_config, "human" in skipped_modes) + sections
    (out / "report.md").write_text("\n".join(text) + "\n")

    # The printed table.
    header = ("scenario", "mode/variant", "item", "metric", "model", "paper sim", "experiment",
              "target", "ok")
    table = [header]
    for r in all_rows:
        if r.metric in ("finite", "min_activation", "max_activation", "onset", "end"):
            continue
        mv = r.mode + (f"/{r.variant}" if r.variant else "")
        table.append((r.scenario, mv, r.item, r.metric, r.formatted(), r.paper, r.experiment,
                      r.target, {True: "yes", False: "NO", None: ""}[r.ok]))
    widths = [max(len(str(row[i])) for row in table) for i in range(len(header))]
    for row in table:
        print("  ".join(str(c).ljust(w) for c, w in zip(row, widths)).rstrip())
    finite = all(r.ok for r in all_rows if r.metric in ("finite", "min_activation",
                                                          "max_activation"))
    print(f"\nwrote {out / 'report.md'}; targets not met: {len(failed)}; "
          f"all signals finite and activations in [0, 1]: {finite}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
