"""Runs every scenario of scenarios/ through the packaged FMU in every mode of
scenarios/modes.toml and every variant, and the stability grid
(validation/stability.py), and writes results/report/report.md: every metric
in sample (the conditions the controllers were tuned on) and out of sample
(validation) separately, for each mode, with plots (per-run plots of the
in-sample runs; overlays of all conditions per scenario and mode, with the
targets as corridors) and a metrics.csv of every row. Prints the same summary.

    .venv/bin/python -m validation.report [--fmu PATH] [--output-dir DIR]
        [--stability full|quick|none] [--set NAME=VALUE ...]

results/tuning.json (tools/tune_pid.py) is shown when present; nothing
depends on it.
"""

import argparse
import csv
import json
import math
import sys
import time as clock
from collections import defaultdict
from pathlib import Path

import numpy as np

from . import analysis, metrics, runner, stability
from .objective import Objective, paper_modes

ROOT = runner.ROOT
#: Rows left out of the summaries (kept in metrics.csv).
HIDDEN = {"onset", "end"} | set(analysis.SANITY)
MARK = {True: "✅", False: "❌", None: ""}
#: Misses printed per mode and sample (report.md lists all).
LIST_LIMIT = 15


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_run(run, path):
    plt = _plt()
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
    fig.savefig(path, dpi=80)
    plt.close(fig)


def _relative(run, name):
    """A signal relative to its value at t = 0 (angle changes)."""
    x = np.asarray(run.result[name], float)
    return x - x[0]


def plot_overlay(scenario, runs, modes_config, path):
    """All conditions of a scenario, one column per mode: the elbow angle
    change (and the specified one), the pronation angle, the biceps and
    triceps excitation; in-sample runs bold, out-of-sample thin with their
    envelope shaded; the targets drawn as corridors where they are simple."""
    plt = _plt()
    modes = list(dict.fromkeys(r.mode for r in runs))
    fig, axes = plt.subplots(4, len(modes), sharex=True, sharey="row",
                             figsize=(4.2 * len(modes), 10), squeeze=False)
    for j, mode in enumerate(modes):
        mine = [r for r in runs if r.mode == mode]
        t = mine[0].result["time"]
        panels = [("elbow angle − start (rad)", lambda r: _relative(r, "elbow.angle")),
                  ("pronation (rad)", lambda r: r.result["forearm.angle"]),
                  ("biceps excitation (1)",
                   lambda r: metrics.group_activation(r.result, metrics.BICEPS, "excitation.")),
                  ("triceps excitation (1)",
                   lambda r: metrics.group_activation(r.result, metrics.TRICEPS, "excitation."))]
        for i, (label, signal) in enumerate(panels):
            ax = axes[i][j]
            out = [signal(r) for r in mine if r.sample == "validation"]
            if out:
                ax.fill_between(t, np.min(out, axis=0), np.max(out, axis=0), color="C1",
                                alpha=0.25, lw=0, label="out of sample (envelope)")
                for y in out:
                    ax.plot(t, y, color="C1", lw=0.5, alpha=0.6)
            for r in mine:
                if r.sample == "tuning":
                    ax.plot(t, signal(r), color="C0", lw=1.8,
                            label=f"in sample: {r.variant}" if r.variant else "in sample")
            if i == 0:
                ax.plot(t, _relative(mine[0], "elbow.target"), "k--", lw=0.8,
                        label="specified (in sample)")
                ax.set_title(modes_config[mode].get("label", mode), fontsize="medium")
            if scenario.name == "fast_flexion":
                if i == 0:
                    # The movement-time corridor: back within 0.05 rad of the start
                    # between 0.5 and 0.7 s after the onset (≈ 0.1 s + a few ms).
                    ax.axvspan(0.1 + 0.5, 0.1 + 0.7, color="green", alpha=0.1,
                               label="end of movement 0.5–0.7 s after t = 0.1 s")
                if i == 1:
                    ax.axhspan(-0.05, 0.05, color="green", alpha=0.1, label="±0.05 rad")
                if i == 2 and mode == "human":
                    ax.axhspan(0.76, 0.98, color="green", alpha=0.15, label="target 0.76–0.98")
                if i == 3 and mode == "human":
                    ax.axhspan(0.0, 0.15, color="green", alpha=0.15, label="target ≤ 0.15")
            if j == 0:
                ax.set_ylabel(label)
            ax.grid(True)
            if j == 0 or (scenario.name == "fast_flexion" and mode == "human"):
                ax.legend(fontsize="xx-small", loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{scenario.title}: every condition", fontsize="medium")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def plot_variants(scenario, runs, modes_config, path, t_zoom=None, dof="elbow"):
    """The angle relative to the specified one for each variant, one panel per
    mode (braking, impedance: relaxed against braced)."""
    plt = _plt()
    modes = list(dict.fromkeys(r.mode for r in runs))
    # Each mode on its own angle scale: the paper's servo moves by milliradians.
    fig, axes = plt.subplots(2, len(modes), sharex=True, sharey=False,
                             figsize=(4.2 * len(modes), 6.5), squeeze=False)
    for j, mode in enumerate(modes):
        for k, r in enumerate(x for x in runs if x.mode == mode):
            t = r.result["time"]
            dev = r.result[f"{dof}.angle"] - r.result[f"{dof}.target"]
            axes[0][j].plot(t, dev, color=f"C{k}", label=r.variant)
            axes[1][j].plot(t, metrics.group_activation(r.result, metrics.BICEPS), color=f"C{k}",
                            label=f"biceps, {r.variant}")
            axes[1][j].plot(t, metrics.group_activation(r.result, metrics.TRICEPS), ":",
                            color=f"C{k}", label=f"triceps, {r.variant}")
        axes[0][j].set_title(modes_config[mode].get("label", mode), fontsize="medium")
        for ax in axes[:, j]:
            ax.grid(True)
            if t_zoom:
                ax.set_xlim(*t_zoom)
        axes[1][j].set_ylim(-0.05, 1.05)
    axes[0][0].set_ylabel(f"{dof} angle − specified (rad)")
    axes[1][0].set_ylabel("activation (1)")
    axes[0][0].legend(fontsize="x-small")
    axes[1][0].legend(fontsize="xx-small", ncol=2)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{scenario.title}", fontsize="medium")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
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


def _range(values):
    vals = [v for v in values if v is not None]
    if not vals:
        return "not reached"
    lo, hi = min(vals), max(vals)

    def f(v):
        return analysis.Row("", "", "", "", "", v, "").formatted()
    text = f(lo) if lo == hi else f"{f(lo)} … {f(hi)}"
    missing = len(values) - len(vals)
    return text + (f" ({missing} not reached)" if missing else "")


def target_text(rows, modes_config):
    """The targets of a metric over the modes: one text if all modes share it."""
    by_mode = {}
    for r in rows:
        if r.target:
            by_mode.setdefault(r.mode, set()).add(r.target)
    if not by_mode:
        return ""
    texts = {t for ts in by_mode.values() for t in ts}
    modes = list(dict.fromkeys(r.mode for r in rows))
    if len(texts) == 1 and set(by_mode) == set(modes):
        return next(iter(texts))
    parts = []
    for text in sorted(texts):
        ms = [m for m in modes if text in by_mode.get(m, ())]
        parts.append(f"{text} ({', '.join(modes_config[m].get('label', m) for m in ms)})")
    return "; ".join(parts)


def cell(rows):
    """One summary cell: a single run's value and mark, or over several runs
    `n/N met` and the range of values."""
    if not rows:
        return "–"
    checked = [r for r in rows if r.ok is not None]
    if len(rows) == 1:
        r = rows[0]
        return f"{r.formatted()} {MARK[r.ok]}".strip()
    text = _range([r.value for r in rows])
    if checked:
        met = sum(r.ok for r in checked)
        text = f"{met}/{len(checked)} {MARK[met == len(checked)]} [{text}]"
    else:
        text = f"[{text}]"
    return text


def summary(all_rows, modes, modes_config, sample):
    """(header, rows) of the summary table of one sample. In sample, a
    scenario with several in-sample conditions gets a row per condition."""
    rows = [r for r in all_rows if r.sample == sample and r.metric not in HIDDEN]
    conditions = defaultdict(set)
    for r in rows:
        conditions[r.scenario].add(r.variant)

    def key(r):
        if sample == "tuning" and len(conditions[r.scenario]) > 1:
            return (r.scenario, f"{r.item} [{r.variant}]", r.metric)
        return r.key
    keys = list(dict.fromkeys(key(r) for r in rows))
    header = ["scenario", "item", "metric", "target"] + [
        modes_config[m].get("label", m) for m in modes]
    table = []
    for k in keys:
        mine = [r for r in rows if key(r) == k]
        unit = mine[0].unit
        table.append([k[0], k[1], f"{k[2]} ({unit})", target_text(mine, modes_config)]
                     + [cell([r for r in mine if r.mode == m]) for m in modes])
    return header, table


def print_table(header, rows, out=print):
    widths = [max(len(str(row[i])) for row in [header] + rows) for i in range(len(header))]
    out("  ".join(str(c).ljust(w) for c, w in zip(header, widths)).rstrip())
    for row in rows:
        out("  ".join(str(c).ljust(w) for c, w in zip(row, widths)).rstrip())


def counts(all_rows, modes, modes_config):
    rows = []
    for m in modes:
        for sample in runner.SAMPLES:
            checked = [r for r in all_rows if r.mode == m and r.sample == sample
                       and r.ok is not None and r.metric not in analysis.SANITY]
            met = sum(r.ok for r in checked)
            rows.append([modes_config[m].get("label", m), runner.SAMPLE_LABEL[sample],
                         f"{met}/{len(checked)}", len(checked) - met])
    return ["mode", "sample", "targets met", "not met"], rows


def objective_section(fmu, overrides, tuning_path):
    lines = ["## Controller tuning (paper's PID)", "",
             "Objective J of `validation/objective.py` (the paper's criteria: as fast as possible, "
             "minimal oscillation; the experiment's 0.5–0.7 s as a constraint), on the in-sample "
             "conditions only, at this FMU's `pid.*` gains"
             + (" with the overrides given" if overrides else "") + ". `tools/tune_pid.py` "
             "tunes these gains (`bash scripts/report.sh --tune`); human mode is not tuned by it.",
             ""]
    rows = []
    for mode in paper_modes():
        for dof in ("elbow", "forearm"):
            try:
                obj = Objective(fmu, dof, mode, fixed=overrides)
            except (LookupError, KeyError) as e:
                rows.append([mode, dof, f"not evaluated: {e}", "", "", "", "", ""])
                continue
            gains = [overrides.get(n, g) for n, g in zip(obj.names, obj.defaults())]
            terms = obj.terms(gains)
            if not math.isfinite(terms["J"]):
                rows.append([mode, dof, "", "∞ (NaN in a run)", "", "", "", ""])
                continue
            rows.append([mode, dof, ", ".join(f"{n.split('.')[-1]} = {g:.4g}"
                                             for n, g in zip(obj.names, gains)),
                         f"{terms['J']:.4f}", f"{terms['movement_time']:.3f}",
                         f"{terms['oscillation']:.4f}", terms["failures"],
                         f"{terms['outside_experiment_range']:.3f}"])
    lines.append(md_table(["mode", "DOF", "gains", "J", "Σ movement time (s)",
                           "Σ oscillation terms (rad)", "failed movements",
                           "outside 0.52–0.68 s (s)"], rows))
    lines.append("")
    if tuning_path.is_file():
        try:
            doc = json.loads(tuning_path.read_text())
            lines += [f"Last run of `tools/tune_pid.py` ({tuning_path.relative_to(ROOT)}): "
                      + "; ".join(f"{mode}: " + ", ".join(f"`{k}` = {v}" for k, v in g.items())
                                  for mode, g in doc.get("recommended_defaults", {}).items()),
                      ""]
        except (json.JSONDecodeError, ValueError, AttributeError):
            lines += [f"{tuning_path} is not readable; ignored.", ""]
    return lines


def relaxed_forearm_section(out):
    """Issue 11 point 3: the relaxed forearm's resting angle and swing decay
    against MoBL's passive curves, from `examples/relaxed_forearm.rs`
    (scripts/report.sh writes its output to relaxed_forearm.txt)."""
    path = out / "relaxed_forearm.txt"
    if not path.exists():
        return []
    return ["## Relaxed forearm (issue 11, point 3)", "",
            "Every gain 0 and no activation, the upper arm hanging, released at rest from "
            "1.2 rad (`cargo run --release --example relaxed_forearm`; not a tuning "
            "constraint: the passive curves are MoBL's, fitted to its curves alone):", "",
            "```", path.read_text().rstrip(), "```", "",
            "The resting angle is where the passive muscle moment carries the forearm's "
            "weight. MoBL-ARMS 4.1's own passive moment (data/mobl_passive_elbow.csv, "
            "shoulder 0) carries this model's weight at the angle printed, and the model "
            "rests the printed distance from it (a test holds it within 0.06 rad; before "
            "the muscles got MoBL's passive curves it rested at 0.585 rad, 0.16 rad too "
            "flexed, its passive BIClong force at 0.05 rad 121 N against MoBL's 77 N); its "
            "passive moment and BIClong "
            "passive force within 0.12 N·m and 10 % of MoBL's at 0–35°. The swing is "
            "lightly damped (amplitude ratio per period about 0.5, i.e. a damping ratio "
            "near 0.1, period near 0.9 s, four visible oscillations), the behaviour of "
            "pendulum tests of relaxed limbs (e.g. the elbow pendulum test of Lin et al., "
            "J. Med. Biol. Eng. 21, 2001, modelled as a linear spring and damper).", "",
            "**Against measured swings (out of sample: nothing was fitted to them).** The "
            "pendulum test printed last follows Son et al. 1993 (data/anatomy.md: 40 healthy "
            "subjects prone; first and second peak angular velocities 6.19 ± 1.34 and "
            "5.17 ± 1.03 rad/s). The abstract gives neither the release angle nor the "
            "shoulder posture: the model is released near full extension (0.05 rad, clear "
            "of the extension stop; the usual prone set-up drops the forearm from "
            "horizontal) and at 0.2 rad, with the effective gravity turned across a hanging "
            "upper arm. As printed, it swings faster than the subjects' means at either "
            "release (the release angle alone moves the peaks by about 0.5 SD) and loses a "
            "little more per half-swing; its first swing reaches the flexion stop at 130°. "
            "Candidate causes, not separated here: a lower release in the test, the "
            "subjects' larger resistance (residual tone, passive tissue) or inertia "
            "(goniometer), the shoulder posture of the biarticular muscles, and the "
            "dissipation of the model's joint damping (0.1 N·m·s/rad, MoBL) and friction "
            "(0.02 N·m, assumed); without them the model swings on undiminished (printed "
            "last), as its passive muscle elements store and return energy. A test holds "
            "both peaks within 2 SD of the subjects' means and checks that the undamped arm "
            "fails that. The subjects' peak accelerations (same abstract) are not compared: "
            "their definition is not given (the second is larger than the first). Neither "
            "damping nor friction is fitted to these data.", ""]


#: The body.preset items run by --body-presets: (value, label).
BODY_PRESETS = ((2, "5th-percentile female (1.501 m, 49.0 kg)"),
                (3, "50th-percentile male (1.753 m, 78.2 kg)"),
                (4, "95th-percentile male (1.88 m, 101.2 kg)"))


def body_presets_section(fmu, modes_config, overrides):
    """Issue 12: every scenario and condition in human mode (the default) for
    each body size preset; targets met per sample, and the misses. No
    controller was tuned on another body size: every condition is out of
    sample for the presets' sizes, whatever its sample for the reference."""
    if not fmu.has("body.preset"):
        return []
    lines = ["## Body sizes (issue 12)", "",
             "Every scenario and condition in human mode (the FMU's defaults) with "
             "`body.preset` set; the scenarios' own sample labels are those of the reference "
             "body (de Leva's 1.741 m, 73 kg male, the default), and nothing was tuned on the "
             "presets.", "",
             "| body | in-sample conditions: targets met | out-of-sample conditions: targets met |",
             "|---|---|---|"]
    misses = []
    for value, label in BODY_PRESETS:
        rows = []
        for scenario in runner.load_scenarios():
            runs, _ = runner.runs_of(fmu, scenario, modes_config, modes=["human"],
                                     extra_parameters={**overrides, "body.preset": value})
            runs_rows = [(run, analysis.evaluate(run)) for run in runs]
            rows += [r for _, rr in runs_rows for r in rr]
            rows += analysis.compare(scenario, runs_rows)
        counted = [r for r in rows if r.ok is not None]
        cells = []
        for sample in runner.SAMPLES:
            mine = [r for r in counted if r.sample == sample]
            cells.append(f"{sum(r.ok for r in mine)} / {len(mine)}")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
        misses += [(label, r) for r in counted if not r.ok]
    lines.append("")
    if misses:
        lines += ["Targets not met:", ""]
        lines += [f"- {label}: {r.scenario} ({r.variant or 'default'}, "
                  f"{runner.SAMPLE_LABEL[r.sample]}): {r.item} {r.metric} = {r.formatted()} "
                  f"(target {r.target})" for label, r in misses]
        lines.append("")
    return lines


def convergence_section(out):
    """Issue 11 point 5: both angles against a 100× finer step in every
    scenario and mode (validation/convergence.py writes convergence.md)."""
    path = out / "convergence.md"
    if not path.exists():
        return []
    return ["## Accuracy of the solver step (issue 11, point 5)", "",
            "Each scenario's first condition in each of its modes, at the mode's "
            "`solver.step_size` and at a step 100× finer (`.venv/bin/python -m "
            "validation.convergence`); the largest difference of each angle over the run. "
            "Where the target is missed (the paper modes) the error falls about 19× from "
            "0.5 to 0.25 ms (paper + additions, elbow hold during pronation: 2.6e-4 and "
            "1.4e-5 rad), as RK4's fourth order does: the stiff PID and the muscles' "
            "force-velocity damping without activation dynamics are fast modes the default "
            "step resolves poorly. Human mode's activation tracking, such a mode at 0.4 ms, "
            "is 0.8 ms since it was found here.", "",
            path.read_text().rstrip(), ""]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=runner.DEFAULT_FMU, type=Path)
    parser.add_argument("--output-dir", default=ROOT / "results" / "report", type=Path)
    parser.add_argument("--tuning", default=ROOT / "results" / "tuning.json", type=Path)
    parser.add_argument("--stability", choices=["full", "quick", "none"], default="full",
                        help="the stability grid: all of it (default), the quick subset, or none")
    parser.add_argument("--jobs", type=int, default=None, help="processes for the stability grid")
    parser.add_argument("--body-presets", action="store_true",
                        help="also run every scenario in human mode for each body.preset")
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
    for old in list(out.glob("*.png")) + list(out.glob("*.csv")):
        old.unlink()
    modes_config = runner.load_modes()
    all_rows, sections, skipped_modes, warnings = [], [], set(), defaultdict(list)
    n_runs = defaultdict(int)
    started = clock.time()
    with runner.Fmu(args.fmu) as fmu:
        modes = [m for m in modes_config if runner.mode_parameters(fmu, modes_config[m], m)]
        skipped_modes = set(modes_config) - set(modes)
        tuning = objective_section(fmu, overrides, args.tuning)
        for scenario in runner.load_scenarios():
            runs, skipped = runner.runs_of(fmu, scenario, modes_config,
                                           extra_parameters=overrides)
            runs_rows = [(run, analysis.evaluate(run)) for run in runs]
            comparison_rows = analysis.compare(scenario, runs_rows)
            for run, rows in runs_rows:
                all_rows += rows
                n_runs[(scenario.name, run.mode)] += 1
                for msg in run.result.get("_messages", [])[:1]:
                    warnings[(scenario.name, run.mode)].append((run.variant, msg[3]))
            all_rows += comparison_rows
            sections += scenario_section(scenario, runs_rows, comparison_rows, skipped,
                                         modes_config, out)
        body_lines = body_presets_section(fmu, modes_config, overrides) if args.body_presets else []
    simulated = clock.time() - started

    stab_lines, stab_print = [], None
    if args.stability != "none":
        t = clock.time()
        spec, done = stability.run_grid(args.fmu, quick=args.stability == "quick", jobs=args.jobs)
        seconds = clock.time() - t
        stab_lines = stability.section(spec, done, args.stability == "quick", seconds)
        (out / "stability.json").write_text(json.dumps(
            [stability.asdict(c) for c in done], indent=1) + "\n")
        stab_print = (spec, done)

    with open(out / "metrics.csv", "w", newline="") as file:
        w = csv.writer(file)
        w.writerow(["scenario", "mode", "variant", "sample", "item", "metric", "value", "unit",
                    "target", "ok", "paper", "experiment"])
        for r in all_rows:
            w.writerow([r.scenario, r.mode, r.variant, r.sample, r.item, r.metric,
                        "" if r.value is None else f"{r.value:.6g}", r.unit, r.target,
                        {True: "yes", False: "no", None: ""}[r.ok], r.paper, r.experiment])

    failed = [r for r in all_rows if r.ok is False]
    sanity = all(r.ok for r in all_rows if r.metric in analysis.SANITY)
    head = ["# ActiveArm validation report", "",
            f"FMU: `{args.fmu}`. Every scenario of `scenarios/` run through the packaged FMU "
            "with fmpy (`validation/runner.py`) in every mode of `scenarios/modes.toml` and every "
            "condition (variant); metrics as defined in `validation/metrics.py`. Regenerate with "
            "`bash scripts/report.sh`. All signals finite and activations in [0, 1] in every run: "
            f"{'yes' if sanity else '**no**'}."
            + (f" Overrides in every run: {overrides}." if overrides else ""), ""]
    if skipped_modes:
        head += [f"Modes not offered by this FMU (skipped): {', '.join(sorted(skipped_modes))}.",
                 ""]
    head += ["## Modes", "", md_table(
        ["mode", "name in the report", "configuration", "start values set"],
        [[f"`{m}`", modes_config[m].get("label", m), modes_config[m].get("description", ""),
          ", ".join(f"`{k}` = {v}" for k, v in modes_config[m].get("parameters", {}).items())
          or "none (the FMU's defaults)"] for m in modes_config]), ""]
    human = modes_config.get("human", {})
    if human.get("design"):
        head += ["### Human mode", "", human["design"].strip(), ""]
    head += ["## In sample and out of sample", "",
             "**In sample (tuning)** are the conditions a controller was designed and tuned "
             "on; their metrics were tuning constraints and say little about validity. For "
             "every mode: the paper's own conditions — fast flexion from 0.2 rad and the steps "
             "from 0.3 rad, without payload, upper arm hanging (`shoulder.flexion` 0) — and the "
             "start at rest at 1.2 rad; for the paper modes also the other scenarios of the PID "
             "tuning objective (holding 2 kg, pronation steps). For human mode, whose servo and "
             "feedback were retuned on the worst case over them, every condition of the issue's "
             "list: the fast flexion from 0.05–0.5 rad × payload 0/0.5 kg × shoulder 0/0.5 rad, "
             "the steps, drops, sines and impedance steps with those payloads and shoulder "
             "angles; the stability grid, on which its gain adaptation was designed; and, "
             "since its elbow kd was chosen (0.035) after the muscles got MoBL's strength and "
             "passive curves, the relaxed impedance step with 0.25 kg and shoulder 0.25 rad "
             "and the braking. "
             "**Out of sample (validation)** is everything else: the conditions added after "
             "that retuning and before the model was run on them (starts 0.15–0.45 rad, "
             "0.25 kg, shoulder 0.25 rad, co-contraction with payload), the paper modes' "
             "braking, the two-DOF tracking, other postures and loads at rest, and a mode's "
             "scenarios it was not tuned on. Each scenario file says which of its conditions is "
             "which (`sample` of its variants, per mode where it differs).", "",
             md_table(*counts(all_rows, modes, modes_config)), ""]
    for sample in runner.SAMPLES:
        header, table = summary(all_rows, modes, modes_config, sample)
        head += [f"### {runner.SAMPLE_LABEL[sample].capitalize()}", "",
                 "One value per run (a row per condition where a scenario has several "
                 "in-sample conditions)" if sample == "tuning" else
                 "Over the out-of-sample conditions: targets met / conditions checked, and "
                 "[smallest … largest value]", "", md_table(header, table), ""]
    if failed:
        head += ["### Targets not met", ""]
        for sample in runner.SAMPLES:
            for m in modes:
                mine = [r for r in failed if r.sample == sample and r.mode == m]
                if not mine:
                    continue
                head.append(f"- **{modes_config[m].get('label', m)}, "
                            f"{runner.SAMPLE_LABEL[sample]}** ({len(mine)}):")
                head += [f"  - {r.scenario} ({r.variant or 'default'}): {r.item} {r.metric} = "
                         f"{r.formatted()} (target {r.target})" for r in mine]
        head.append("")
    if warnings:
        head += ["### Warnings the FMU logged", "",
                 "Per scenario and mode: the runs whose instance logged a warning, and the "
                 "first warning.", ""]
        head += [f"- {s} ({m}): {len(vs)} of {n_runs[(s, m)]} run(s) "
                 f"({', '.join(v or 'default' for v, _ in vs)}); first: {vs[0][1]}"
                 for (s, m), vs in warnings.items()]
        head.append("")
    head += ["Plots: every in-sample run and each scenario's base condition has its own plot "
             "(angles, activations and "
             "excitations, muscle forces) and data (CSV) under its scenario; the out-of-sample "
             "conditions are overlaid per scenario and mode (in sample bold, out of sample thin "
             "with their envelope shaded, targets as green corridors). `metrics.csv` holds every "
             "metric of every run.", ""]
    text = (head + stab_lines + body_lines + relaxed_forearm_section(out) + convergence_section(out)
            + tuning + sections)
    (out / "report.md").write_text("\n".join(text) + "\n")

    # The printed summary.
    print("ActiveArm validation: every metric per mode, IN SAMPLE (tuning constraints) and OUT OF "
          "SAMPLE (validation) separately.")
    print("Modes: " + "; ".join(f"{m} = {modes_config[m].get('label', m)}" for m in modes))
    for sample in runner.SAMPLES:
        header, table = summary(all_rows, modes, modes_config, sample)
        print()
        print("=" * 20 + f" {runner.SAMPLE_LABEL[sample].upper()}: "
              + ("these metrics were TUNING CONSTRAINTS" if sample == "tuning"
                 else "VALIDATION (targets met / conditions, [range])") + " " + "=" * 20)
        print_table(header, table)
    print()
    print_table(*counts(all_rows, modes, modes_config))
    if failed:
        print("\nTargets not met (per mode and sample; report.md lists all):")
        for m in modes:
            for sample in runner.SAMPLES:
                mine = [r for r in failed if r.mode == m and r.sample == sample]
                if not mine:
                    continue
                print(f"  {modes_config[m].get('label', m)}, {runner.SAMPLE_LABEL[sample]}: "
                      f"{len(mine)}")
                for r in mine[:LIST_LIMIT]:
                    print(f"    {r.scenario} ({r.variant or 'default'}): {r.item} {r.metric} = "
                          f"{r.formatted()} (target {r.target})")
                if len(mine) > LIST_LIMIT:
                    print(f"    ... and {len(mine) - LIST_LIMIT} more")
    if warnings:
        print("\nWarnings the FMU logged (runs with a warning; the first one, shortened):")
        for (s, m), vs in warnings.items():
            print(f"  {s} ({m}): {len(vs)} of {n_runs[(s, m)]} run(s): {vs[0][1][:160]}…")
    if stab_print:
        print()
        stability.print_summary(*stab_print)
    print(f"\nwrote {out / 'report.md'} (scenarios simulated in {simulated:.0f} s); targets not "
          f"met: {len(failed)}; all signals finite and activations in [0, 1]: {sanity}")
    return 0


def scenario_section(scenario, runs_rows, comparison_rows, skipped, modes_config, out):
    sec = [f"## {scenario.title}", "", scenario.description.strip(), "",
           f"File: `scenarios/{scenario.path.name}`; stop time {scenario.stop_time} s, "
           f"communication step {scenario.step * 1e3:g} ms; "
           f"{len(scenario.variants)} condition(s) × {len(scenario.modes)} mode(s).", ""]
    if skipped:
        sec += [f"Not run in mode(s) {', '.join(skipped)}: not offered by this FMU.", ""]
    runs = [run for run, _ in runs_rows]
    if len(scenario.variants) > 1 and scenario.name not in ("pre_crash_braking", "impedance"):
        name = f"{scenario.name}_overlay"
        plot_overlay(scenario, runs, modes_config, out / f"{name}.png")
        sec += [f"![{name}]({name}.png)", ""]
    if scenario.name == "pre_crash_braking":
        name = f"{scenario.name}_relaxed_braced"
        plot_variants(scenario, runs, modes_config, out / f"{name}.png")
        sec += [f"![{name}]({name}.png)", ""]
    if scenario.name == "impedance":
        name = f"{scenario.name}_responses"
        plot_variants(scenario, runs, modes_config, out / f"{name}.png", t_zoom=(0.9, 3.0))
        sec += [f"![{name}]({name}.png)", ""]
    if comparison_rows:
        sec += ["Comparisons between conditions:", "", md_table(
            ["mode", "ratio", "item", "metric", "value", "target", ""],
            [[r.mode, r.variant, r.item, r.metric, r.formatted(), r.target, MARK[r.ok]]
             for r in comparison_rows]), ""]
    for mode in dict.fromkeys(run.mode for run in runs):
        mine = [(run, rows) for run, rows in runs_rows if run.mode == mode]
        sec += [f"### mode `{mode}` ({modes_config[mode].get('label', mode)})", ""]
        if len(mine) > 1:
            sec += ["Per-run plots and CSV data: the first (base) condition and any other "
                    "in-sample one; the others are in the overlay above.", ""]
        keys = list(dict.fromkeys(r.key for _, rows in mine for r in rows
                                  if r.metric not in HIDDEN))
        if len(mine) > 1:
            header = ["condition", "sample"] + [f"{k[1]}: {k[2]}" for k in keys]
            table = []
            for run, rows in mine:
                by = {r.key: r for r in rows}
                table.append([run.variant, "in" if run.sample == "tuning" else "out"]
                             + [f"{by[k].formatted()} {MARK[by[k].ok]}".strip() if k in by
                                else "" for k in keys])
            targets = ["target", ""] + [next((r.target for _, rows in mine for r in rows
                                              if r.key == k and r.target), "") for k in keys]
            sec += [md_table(header, [targets] + table), ""]
        else:
            run, rows = mine[0]
            sec.append(md_table(["item", "metric", "model", "unit", "paper (simulation)",
                                 "experiment", "target", ""],
                                [[r.item, r.metric, r.formatted(), r.unit, r.paper,
                                  r.experiment, r.target, MARK[r.ok]] for r in rows
                                 if r.metric not in analysis.SANITY]))
            sec.append("")
        for run, rows in mine:
            if scenario.triggers:
                fired = [f"{t:.3f} s" for t in run.result["_triggers"].values() if t is not None]
                if not fired:
                    sec += [f"{run.variant or 'default'}: the closed-loop trigger never fired.",
                            ""]
            base = run.variant == scenario.variants[0].get("name", "")
            if run.sample == "validation" and not base:
                continue  # shown in the scenario's overlay plot
            name = slug(run)
            plot_run(run, out / f"{name}.png")
            write_csv(run, out / f"{name}.csv")
            sec += [f"![{name}]({name}.png)", ""]
    return sec


if __name__ == "__main__":
    sys.exit(main())
