"""The runs of a study: a full grid over its grid factors, crossed with a
Latin hypercube or random samples over the others, from the study's seed.
The same file and seed give the same runs in the same order."""

import itertools

import numpy as np
from scipy.stats import qmc, norm

from .config import StudyError


def _from_unit(factor, u):
    """The factor's value at a point u in [0, 1) of its marginal."""
    if factor.is_discrete:
        choices = factor.choices()
        return choices[min(int(u * len(choices)), len(choices) - 1)]
    if factor.range is not None:
        low, high = factor.range
        return low + u * (high - low)
    d = factor.distribution
    if d["kind"] == "uniform":
        return d["min"] + u * (d["max"] - d["min"])
    # Normal, truncated to [min, max] where given (inverse CDF of the
    # truncated distribution, so a stratified u stays stratified).
    low = norm.cdf(d.get("min", -np.inf), d["mean"], d["sd"])
    high = norm.cdf(d.get("max", np.inf), d["mean"], d["sd"])
    # u = 0 (possible from a random generator) would give −∞ untruncated.
    p = min(max(low + u * (high - low), 1e-12), 1.0 - 1e-12)
    return float(norm.ppf(p, d["mean"], d["sd"]))


def _plain(value):
    """numpy scalars to Python ones (Parquet and TOML round trips)."""
    return value.item() if isinstance(value, np.generic) else value


def runs(study):
    """The design: a list of {factor name: value} (level names for factors
    with `levels`), run k at index k."""
    grid = list(itertools.product(*[f.choices() for f in study.grid])) or [()]
    if study.sampled:
        dimensions = len(study.sampled)
        if study.design == "lhs":
            unit = qmc.LatinHypercube(d=dimensions, seed=study.seed).random(study.samples)
        else:
            unit = np.random.default_rng(study.seed).random((study.samples, dimensions))
        sampled = [[_from_unit(f, u[k]) for k, f in enumerate(study.sampled)] for u in unit]
    else:
        sampled = [[]]
    design = []
    for cell in grid:
        for point in sampled:
            run = dict(zip([f.name for f in study.grid], cell))
            run.update(zip([f.name for f in study.sampled], point))
            design.append({k: _plain(v) for k, v in run.items()})
    if not design:
        raise StudyError(f"{study.path}: the design has no runs")
    return design


def settings(study, run):
    """What one run sets: (parameters, inputs, pulse) from the scenario with
    the run's factor values (a factor with levels applies its level's
    settings; names starting `pulse.` set the pulse)."""
    parameters = dict(study.parameters)
    inputs = dict(study.inputs)
    pulse = dict(study.pulse) if study.pulse else None
    assignments = []
    factors = {f.name: f for f in study.grid + study.sampled}
    for name, value in run.items():
        factor = factors[name]
        if factor.levels is not None:
            assignments.extend(factor.levels[value].items())
        else:
            assignments.append((name, value))
    for name, value in assignments:
        if name.startswith("pulse."):
            if pulse is None:
                raise StudyError(f"{name} is set but the scenario has no pulse")
            pulse[name[len("pulse."):]] = value
        elif name in inputs:
            inputs[name] = value
        else:
            # Parameters and inputs alike: the runner sorts them by the
            # model description's causality.
            parameters[name] = value
    return parameters, inputs, pulse
