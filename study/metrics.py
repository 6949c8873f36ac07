"""Metrics of one run, from the elbow angle against its held target: what a
population study of an occupant's arm under a pulse compares."""

import math

import numpy as np

#: Deviation (rad) within which the elbow counts as back at its target.
RECOVERED_WITHIN = 0.02
#: Deviation (rad) that counts as the response's first motion.
FIRST_MOTION = 1e-3


def _deviation(angles, target):
    return angles - target


def peak_elbow_deviation(time, angles, target, onset):
    """Largest deviation from the target after the onset, signed (rad, +
    flexion)."""
    d = _deviation(angles, target)[time >= onset]
    return float(d[np.argmax(np.abs(d))]) if d.size else math.nan


def peak_time(time, angles, target, onset):
    """When that peak occurs, from the onset (s)."""
    after = time >= onset
    d = _deviation(angles, target)[after]
    return float(time[after][np.argmax(np.abs(d))] - onset) if d.size else math.nan


def first_motion(time, angles, target, onset):
    """+1 if the elbow first moves into flexion after the onset, −1 into
    extension, 0 if it never moves by 1 mrad."""
    d = _deviation(angles, target)[time >= onset]
    moved = np.flatnonzero(np.abs(d) > FIRST_MOTION)
    return float(np.sign(d[moved[0]])) if moved.size else 0.0


def recovery_time(time, angles, target, onset):
    """From the onset until the elbow is back within 0.02 rad of its target
    for good (s); NaN if it is not back by the end (a response that never
    left the band recovers at 0)."""
    after = time >= onset
    outside = np.flatnonzero(np.abs(_deviation(angles, target)[after]) > RECOVERED_WITHIN)
    if not outside.size:
        return 0.0
    last = outside[-1]
    t = time[after]
    return float(t[last + 1] - onset) if last + 1 < t.size else math.nan


def final_elbow_deviation(time, angles, target, onset):
    """Deviation at the end of the run (rad)."""
    return float(angles[-1] - target)


METRICS = {f.__name__: f for f in (peak_elbow_deviation, peak_time, first_motion,
                                   recovery_time, final_elbow_deviation)}


def compute_metrics(names, time, angles, target, onset):
    unknown = [n for n in names if n not in METRICS]
    if unknown:
        raise ValueError(f"unknown metrics {unknown}; known: {sorted(METRICS)}")
    return {n: METRICS[n](time, angles, target, onset) for n in names}
