"""Evaluates a scenario's [[analysis]] and [[comparisons]] entries on runs with
the metrics of validation.metrics (no metric is computed here), giving the
report's rows: each metric, the model's value, the paper's simulation, the
experiment and the target (if one is set for the run's mode and variant), and
whether the run's condition is in sample (tuning) or out of sample
(validation).

A reference sets its target as `target = [lo, hi]`, `max = x` (on |value|),
`min = x` or `less_than = x`, for every mode and variant; or as
`targets = [{modes = [...], variants = [...], <one of those>}, ...]`, the
first entry whose `modes` and `variants` (either may be left out: any)
include the run's applying. A bound written as a string names a parameter: its
value in the run (e.g. `min = "neural_delay"`)."""

from dataclasses import dataclass

from . import metrics as m

ANGLE = {"elbow": "elbow.angle", "forearm": "forearm.angle"}
TARGET = {"elbow": "elbow.target", "forearm": "forearm.target"}
#: Muscles whose EMG was recorded in the experiments, as groups.
EMG_GROUPS = {"biceps": m.BICEPS, "triceps": m.TRICEPS, "BRD": ("BRD",), "PT": ("PT",)}
#: Rows every run gets (sanity), not counted among the scenario's metrics.
SANITY = ("finite", "min_activation", "max_activation")


@dataclass
class Row:
    scenario: str
    mode: str
    variant: str
    item: str          # what is measured (e.g. "step 0.3→1.2")
    metric: str        # metric key (reference key in the scenario file)
    value: object      # float or None (event did not happen)
    unit: str
    paper: str = ""
    experiment: str = ""
    target: str = ""
    ok: object = None  # True / False against the target, None if no target
    sample: str = "tuning"

    def formatted(self):
        if self.value is None:
            return "not reached"
        v = self.value
        if v != 0 and abs(v) < 1e-3:
            return f"{v:.2e}"
        if abs(v) >= 100:
            return f"{v:.1f}"
        return f"{v:.3f}"

    @property
    def key(self):
        """What a metric is, across variants: (scenario, item, metric)."""
        return (self.scenario, self.item, self.metric)


def _bound(value, run):
    if isinstance(value, str):
        return run.parameter(value), value
    return float(value), f"{value:g}"


def target_for(ref, run):
    """(text, check) of the reference's target for this run (mode, variant);
    ("", None) when none applies."""
    if "targets" in ref:
        for entry in ref["targets"]:
            if run.mode in entry.get("modes", [run.mode]) and \
                    run.variant in entry.get("variants", [run.variant]):
                return _single_target(entry, run)
        return "", None
    if run.mode not in ref.get("modes", [run.mode]):
        return "", None
    return _single_target(ref, run)


def _single_target(ref, run):
    if "target" in ref:
        lo, hi = ref["target"]
        return f"{lo:g}–{hi:g}", lambda v: v is not None and lo <= v <= hi
    if "max" in ref:
        x, text = _bound(ref["max"], run)
        return f"≤ {text}", lambda v: v is not None and abs(v) <= x
    if "min" in ref:
        x, text = _bound(ref["min"], run)
        return f"≥ {text}", lambda v: v is not None and v >= x - 1e-12
    if "less_than" in ref:
        x, text = _bound(ref["less_than"], run)
        return f"< {text}", lambda v: v is not None and v < x
    return "", None


def _row(run, spec, item, metric, value, unit, reference_key=None):
    ref = spec.get("reference", {}).get(reference_key or metric, {})
    target, check = target_for(ref, run)
    return Row(run.scenario.name, run.mode, run.variant, item, metric, value, unit,
               ref.get("paper", ""), ref.get("experiment", ""), target,
               check(value) if check else None, run.sample)


def evaluate(run):
    """All rows of one run."""
    r, rows = run.result, []
    time = r["time"]
    for spec in run.scenario.analysis:
        kind = spec["kind"]
        if kind == "flexion_and_back":
            dof = spec["dof"]
            res = m.flexion_and_back(time, r[ANGLE[dof]], spec["initial"], spec.get("t0"))
            item = f"{dof} flexion and back"
            for key, unit in (("onset", "s"), ("end", "s"), ("movement_time", "s"),
                              ("peak_angle_change", "rad")):
                rows.append(_row(run, spec, item, key, res[key], unit))
        elif kind == "activations":
            for group, muscles in EMG_GROUPS.items():
                act = m.group_activation(r, muscles)
                exc = m.group_activation(r, muscles, prefix="excitation.")
                rows.append(_row(run, spec, group, f"peak_{group}", m.peak(act), "1"))
                rows.append(_row(run, spec, group, f"saturated_{group}",
                                 m.time_at_or_above(time, act), "s"))
                rows.append(_row(run, spec, group, f"peak_excitation_{group}", m.peak(exc), "1"))
        elif kind == "steps":
            dof = spec["dof"]
            for s in spec["steps"]:
                res = m.step(time, r[ANGLE[dof]], s["initial"], s["target"], s["t0"], s["t1"])
                item = f"{dof} step {s['initial']}→{s['target']}"
                for key, unit in (("movement_time", "s"), ("overshoot", "rad"),
                                  ("steady_state_error", "rad")):
                    rows.append(_row(run, spec, item, key, res[key], unit))
        elif kind == "load_changes":
            dof = spec["dof"]
            for w in spec["windows"]:
                res = m.load_change(time, r[ANGLE[dof]], r[TARGET[dof]], w["t0"], w["t1"])
                item = f"{dof}, {w['label']}"
                for key, unit in (("peak_deviation", "rad"), ("recovery_time", "s"),
                                  ("residual_oscillation", "rad")):
                    rows.append(_row(run, spec, item, key, res[key], unit))
        elif kind == "hold":
            dof = spec["dof"]
            value = m.max_abs_deviation(time, r[ANGLE[dof]], r[TARGET[dof]],
                                        spec.get("t0"), spec.get("t1"))
            rows.append(_row(run, spec, f"{dof} held", "max_deviation", value, "rad"))
        elif kind == "tracking":
            for dof in spec["dofs"]:
                args = (time, r[ANGLE[dof]], r[TARGET[dof]], spec.get("t0"), spec.get("t1"))
                rows.append(_row(run, spec, f"{dof} tracking", "rms_error", m.rms_error(*args), "rad"))
                rows.append(_row(run, spec, f"{dof} tracking", "max_error",
                                 m.max_abs_deviation(*args), "rad"))
        elif kind == "impedance":
            dof, t0, t1 = spec["dof"], spec["t0"], spec["t1"]
            angle = r[ANGLE[dof]]
            item = f"{dof}, {spec['moment']:g} N·m step"
            delay = spec.get("delay", 0.15)
            deflection = m.value_at(time, angle, t0 + delay) - m.value_at(time, angle, t0)
            rows.append(_row(run, spec, item, "stiffness",
                             m.effective_stiffness(time, angle, t0, spec["moment"], delay),
                             "N·m/rad"))
            rows.append(_row(run, spec, item, f"deflection_{delay * 1e3:g}ms", deflection, "rad"))
            rows.append(_row(run, spec, item, "largest_excursion",
                             m.largest_excursion(time, angle, t0, t1), "rad"))
            rows.append(_row(run, spec, item, "overshoot_ratio",
                             m.overshoot_ratio(time, angle, t0, t1), "1"))
            rows.append(_row(run, spec, item, "residual_oscillation",
                             m.residual_oscillation(time, angle, t1), "rad"))
            rows.append(_row(run, spec, item, "decay_ratio", m.decay_ratio(time, angle, t0, t1),
                             "1"))
        elif kind == "latency":
            prefix = spec.get("signals", "activation.")
            signals = [v for k, v in r.items() if k.startswith(prefix)]
            rows.append(_row(run, spec, f"{prefix.rstrip('.')}s respond", "latency",
                             m.latency(time, signals, spec["t0"], spec.get("threshold", 1e-6)),
                             "s"))
        elif kind == "rest":
            t0, t1 = spec.get("t0", 0.0), spec.get("t1")
            for dof in ("elbow", "forearm"):
                rows.append(_row(run, spec, "at rest", f"{dof}_drift",
                                 m.max_drift(time, r[ANGLE[dof]], t0, t1), "rad"))
            for prefix, key in (("activation.", "activation_drift"),
                                ("excitation.", "excitation_drift")):
                drift = max(m.max_drift(time, v, t0, t1) for k, v in r.items()
                            if k.startswith(prefix))
                rows.append(_row(run, spec, "at rest", key, drift, "1"))
        elif kind == "first_motion":
            dof = spec["dof"]
            rows.append(_row(run, spec, f"{dof} after t = {spec['t0']:g} s", "first_motion",
                             m.first_motion(time, r[ANGLE[dof]], spec["t0"],
                                            spec.get("threshold", 1e-3)), "+1 flexion"))
        else:
            raise ValueError(f"{run.scenario.name}: unknown analysis kind {kind!r}")
    lo, hi = m.activation_range(r)
    for metric, value, target, ok in (
            ("finite", float(m.all_finite(r)), "1 (no NaN)", m.all_finite(r)),
            ("min_activation", lo, "≥ 0", lo >= 0.0), ("max_activation", hi, "≤ 1", hi <= 1.0)):
        rows.append(Row(run.scenario.name, run.mode, run.variant, "all signals", metric, value,
                        "bool" if metric == "finite" else "1", target=target, ok=ok,
                        sample=run.sample))
    return rows


def compare(scenario, runs_rows):
    """The rows of a scenario's [[comparisons]]: for each mode, the ratio
    |value of `metric` in `variant`| / |value in `relative_to`| (same item, or
    the given `item`). `runs_rows`: [(run, rows)] of the scenario."""
    out = []
    by = {(run.mode, run.variant): (run, rows) for run, rows in runs_rows}
    for spec in scenario.comparisons:
        for mode in dict.fromkeys(run.mode for run, _ in runs_rows):
            if (mode, spec["variant"]) not in by or (mode, spec["relative_to"]) not in by:
                continue
            run, rows = by[(mode, spec["variant"])]
            _, base_rows = by[(mode, spec["relative_to"])]

            def pick(rs):
                return [x for x in rs if x.metric == spec["metric"]
                        and x.item == spec.get("item", x.item)]
            for a in pick(rows):
                b = next((x for x in pick(base_rows) if x.item == a.item), None)
                if b is None:
                    continue
                ratio = (abs(a.value) / abs(b.value)
                         if a.value is not None and b.value not in (None, 0) else None)
                target, check = target_for(spec, run)
                out.append(Row(scenario.name, mode, f"{spec['variant']} / {spec['relative_to']}",
                               a.item, f"{spec['metric']}_ratio", ratio, "1",
                               spec.get("paper", ""), spec.get("experiment", ""), target,
                               check(ratio) if check else None,
                               "validation" if "validation" in (a.sample, b.sample) else "tuning"))
    return out
