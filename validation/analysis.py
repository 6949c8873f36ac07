"""Evaluates a scenario's [[analysis]] entries on a run with the metrics of
validation.metrics (no metric is computed here), giving the report's rows:
each metric, the model's value, the paper's simulation, the experiment and
the target (if the issue sets one)."""

from dataclasses import dataclass

from . import metrics as m

ANGLE = {"elbow": "elbow.angle", "forearm": "forearm.angle"}
TARGET = {"elbow": "elbow.target", "forearm": "forearm.target"}
#: Muscles whose EMG was recorded in the experiments, as groups.
EMG_GROUPS = {"biceps": m.BICEPS, "triceps": m.TRICEPS, "BRD": ("BRD",), "PT": ("PT",)}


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

    def formatted(self):
        if self.value is None:
            return "not reached"
        return f"{self.value:.3f}"


def _target(ref):
    if "target" in ref:
        lo, hi = ref["target"]
        return f"{lo}–{hi}", lambda v: v is not None and lo <= v <= hi
    if "max" in ref:
        return f"≤ {ref['max']}", lambda v: v is not None and abs(v) <= ref["max"]
    if "min" in ref:
        return f"≥ {ref['min']}", lambda v: v is not None and v >= ref["min"]
    return "", None


def _row(run, spec, item, metric, value, unit, reference_key=None):
    ref = spec.get("reference", {}).get(reference_key or metric, {})
    target, check = _target(ref)
    return Row(run.scenario.name, run.mode, run.variant, item, metric, value, unit,
               ref.get("paper", ""), ref.get("experiment", ""), target,
               check(value) if check else None)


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
        else:
            raise ValueError(f"{run.scenario.name}: unknown analysis kind {kind!r}")
    lo, hi = m.activation_range(r)
    rows.append(Row(run.scenario.name, run.mode, run.variant, "all signals", "finite",
                    float(m.all_finite(r)), "bool", target="1 (no NaN)",
                    ok=m.all_finite(r)))
    rows.append(Row(run.scenario.name, run.mode, run.variant, "activations", "min_activation",
                    lo, "1", target="≥ 0", ok=lo >= 0.0))
    rows.append(Row(run.scenario.name, run.mode, run.variant, "activations", "max_activation",
                    hi, "1", target="≤ 1", ok=hi <= 1.0))
    return rows
