"""The one definition of the validation metrics (validation.md, "Metrics").

Every function takes sampled signals as numpy arrays on a common time base
(``time`` in s, angles in rad) and returns a float, or None when the event it
measures does not happen. The report, the tuning tool and the tests all use
these functions; do not re-implement a metric anywhere else.
"""

import numpy as np

#: Movement onset / end tolerance (rad): validation.md.
MOVEMENT_TOLERANCE = 0.05
#: Weight drop recovery band (rad): validation.md.
RECOVERY_TOLERANCE = 0.02
#: An activation at or above this counts as saturated.
SATURATION_LEVEL = 0.99
#: Final part of a hold over which the steady-state error is averaged (s).
STEADY_STATE_WINDOW = 0.2
#: Final part of a hold over which residual oscillation is measured (s).
OSCILLATION_WINDOW = 0.5

BICEPS = ("BIClong", "BICshort")
TRICEPS = ("TRIlong", "TRIlat", "TRImed")


def _window(time, t0=None, t1=None):
    time = np.asarray(time, dtype=float)
    mask = np.ones(time.shape, dtype=bool)
    if t0 is not None:
        mask &= time >= t0 - 1e-12
    if t1 is not None:
        mask &= time <= t1 + 1e-12
    return mask


def onset(time, angle, initial, t0=None, tolerance=MOVEMENT_TOLERANCE):
    """First time (at or after t0) the angle is more than `tolerance` away from
    its initial value."""
    time, angle = np.asarray(time, float), np.asarray(angle, float)
    idx = np.flatnonzero(_window(time, t0) & (np.abs(angle - initial) > tolerance))
    return float(time[idx[0]]) if idx.size else None


def peak_time(time, angle, t0=None, t1=None, direction=1.0):
    """Time of the largest (direction > 0) or smallest angle in [t0, t1]."""
    time, angle = np.asarray(time, float), np.asarray(angle, float)
    idx = np.flatnonzero(_window(time, t0, t1))
    if idx.size == 0:
        return None
    k = idx[np.argmax(direction * angle[idx])]
    return float(time[k])


def flexion_and_back_end(time, angle, initial, t0=None, tolerance=MOVEMENT_TOLERANCE):
    """Movement end of a flexion and back: the first time after the peak
    flexion that the angle is back within `tolerance` of the initial value."""
    time, angle = np.asarray(time, float), np.asarray(angle, float)
    start = onset(time, angle, initial, t0, tolerance)
    if start is None:
        return None
    t_peak = peak_time(time, angle, start)
    idx = np.flatnonzero((time >= t_peak) & (np.abs(angle - initial) <= tolerance))
    return float(time[idx[0]]) if idx.size else None


def step_end(time, angle, target, t0, t1=None, tolerance=MOVEMENT_TOLERANCE):
    """Movement end of a step: the first time after t0 that the angle is within
    `tolerance` of the target."""
    time, angle = np.asarray(time, float), np.asarray(angle, float)
    idx = np.flatnonzero(_window(time, t0, t1) & (np.abs(angle - target) <= tolerance))
    return float(time[idx[0]]) if idx.size else None


def movement_time(onset_time, end_time):
    """end − onset, None if either is missing."""
    if onset_time is None or end_time is None:
        return None
    return float(end_time - onset_time)


def flexion_and_back(time, angle, initial, t0=None):
    """Onset, end, movement time and peak angle change of a flexion and back."""
    start = onset(time, angle, initial, t0)
    end = flexion_and_back_end(time, angle, initial, t0)
    mask = _window(time, t0)
    peak_change = float(np.max(np.asarray(angle, float)[mask]) - initial)
    return {"onset": start, "end": end, "movement_time": movement_time(start, end),
            "peak_angle_change": peak_change}


def overshoot(time, angle, initial, target, t0=None, t1=None):
    """Largest excursion beyond the target, in the direction of the movement
    from `initial` to `target` (0 if the angle never passes the target)."""
    time, angle = np.asarray(time, float), np.asarray(angle, float)
    mask = _window(time, t0, t1)
    direction = 1.0 if target >= initial else -1.0
    beyond = direction * (angle[mask] - target)
    return float(max(0.0, np.max(beyond))) if beyond.size else None


def steady_state_error(time, angle, target, t_end, window=STEADY_STATE_WINDOW):
    """|mean(angle) − target| over the final `window` before t_end (after
    settling)."""
    time, angle = np.asarray(time, float), np.asarray(angle, float)
    mask = _window(time, t_end - window, t_end)
    return float(abs(np.mean(angle[mask]) - target))


def step(time, angle, initial, target, t0, t1):
    """All metrics of one step of the specified angle from `initial` to
    `target` at t0, held until t1."""
    start = onset(time, angle, initial, t0)
    end = step_end(time, angle, target, t0, t1)
    return {"onset": start, "end": end, "movement_time": movement_time(start, end),
            "overshoot": overshoot(time, angle, initial, target, t0, t1),
            "steady_state_error": steady_state_error(time, angle, target, t1)}


def peak(values, time=None, t0=None, t1=None):
    """Largest value (in [t0, t1] if given)."""
    values = np.asarray(values, float)
    if time is not None:
        values = values[_window(time, t0, t1)]
    return float(np.max(values))


def time_at_or_above(time, values, level=SATURATION_LEVEL):
    """Total time (s) a signal spends at or above `level`: the sum of the sample
    intervals that start at such a sample."""
    time, values = np.asarray(time, float), np.asarray(values, float)
    dt = np.diff(time)
    return float(np.sum(dt[values[:-1] >= level]))


def group_activation(result, muscles, prefix="activation."):
    """Per-sample maximum over a group of muscles (e.g. the biceps heads)."""
    return np.max(np.vstack([np.asarray(result[prefix + m], float) for m in muscles]), axis=0)


def deviation(angle, specified):
    """angle − specified angle."""
    return np.asarray(angle, float) - np.asarray(specified, float)


def peak_deviation(time, angle, specified, t0, t1):
    """Signed deviation of largest magnitude from the specified angle in [t0, t1]."""
    dev = deviation(angle, specified)[_window(time, t0, t1)]
    return float(dev[np.argmax(np.abs(dev))])


def max_abs_deviation(time, angle, specified, t0=None, t1=None):
    """Largest |angle − specified| in [t0, t1]."""
    return float(np.max(np.abs(deviation(angle, specified)[_window(time, t0, t1)])))


def recovery_time(time, angle, specified, t0, t1, tolerance=RECOVERY_TOLERANCE):
    """Time from t0 until the angle is back within `tolerance` of the specified
    angle and stays there until t1; 0 if it never leaves; None if it is still
    (or again) outside at t1."""
    time = np.asarray(time, float)
    mask = _window(time, t0, t1)
    t, dev = time[mask], np.abs(deviation(angle, specified)[mask])
    outside = np.flatnonzero(dev > tolerance)
    if outside.size == 0:
        return 0.0
    last = outside[-1]
    if last + 1 >= t.size:
        return None
    return float(t[last + 1] - t0)


def residual_oscillation(time, angle, t1, window=OSCILLATION_WINDOW):
    """Peak-to-peak of the angle over the final `window` before t1: the
    amplitude of any sustained oscillation (0 for a still arm)."""
    a = np.asarray(angle, float)[_window(time, t1 - window, t1)]
    return float(np.max(a) - np.min(a))


def load_change(time, angle, specified, t0, t1):
    """Metrics of a load change at t0 held until t1: peak deviation, recovery
    time and residual oscillation."""
    return {"peak_deviation": peak_deviation(time, angle, specified, t0, t1),
            "recovery_time": recovery_time(time, angle, specified, t0, t1),
            "residual_oscillation": residual_oscillation(time, angle, t1)}


def rms_error(time, angle, specified, t0=None, t1=None):
    """Root-mean-square of angle − specified angle in [t0, t1]."""
    dev = deviation(angle, specified)[_window(time, t0, t1)]
    return float(np.sqrt(np.mean(dev ** 2)))


def all_finite(result):
    """True if no recorded signal holds a NaN or infinity (entries whose name
    starts with "_" are bookkeeping, not signals)."""
    return all(np.all(np.isfinite(np.asarray(v, float)))
               for k, v in result.items() if not k.startswith("_"))


def activation_range(result, prefix="activation."):
    """(min, max) over all recorded activations."""
    values = [np.asarray(v, float) for k, v in result.items() if k.startswith(prefix)]
    return float(min(np.min(v) for v in values)), float(max(np.max(v) for v in values))


def value_at(time, values, t):
    """The signal's value at the first sample at or after t."""
    time, values = np.asarray(time, float), np.asarray(values, float)
    idx = np.flatnonzero(time >= t - 1e-12)
    return float(values[idx[0]]) if idx.size else None


def effective_stiffness(time, angle, t0, moment, delay=0.15):
    """ΔM/Δθ (N·m/rad) of a moment step `moment` at t0 (> 0: in the direction
    of increasing angle): moment / (θ(t0 + delay) − θ(t0)); None if the angle
    did not move."""
    d = value_at(time, angle, t0 + delay) - value_at(time, angle, t0)
    return float(moment / d) if d != 0 else None


def overshoot_ratio(time, angle, t0, t1, window=STEADY_STATE_WINDOW):
    """How far a step response passes its final value (the mean over the last
    `window` before t1), as a share of its largest excursion from it: with d =
    angle − final, the largest excursion is d at t_m (max |d| in [t0, t1]);
    the overshoot is the largest d of the opposite sign after t_m. 0 for a
    response that approaches its final value from one side (not underdamped)."""
    time, angle = np.asarray(time, float), np.asarray(angle, float)
    mask = _window(time, t0, t1)
    t, a = time[mask], angle[mask]
    final = float(np.mean(angle[_window(time, t1 - window, t1)]))
    d = a - final
    k = int(np.argmax(np.abs(d)))
    if d[k] == 0:
        return 0.0
    beyond = -np.sign(d[k]) * d[k:]
    return float(max(0.0, np.max(beyond)) / abs(d[k]))


def largest_excursion(time, angle, t0, t1):
    """Largest |angle − angle(t0)| in [t0, t1]."""
    a0 = value_at(time, angle, t0)
    return float(np.max(np.abs(np.asarray(angle, float)[_window(time, t0, t1)] - a0)))


def decay_ratio(time, angle, t0, t1, window=OSCILLATION_WINDOW):
    """Peak-to-peak over the last `window` before t1 as a share of the largest
    excursion from angle(t0) in [t0, t1]: small for a decaying response."""
    excursion = largest_excursion(time, angle, t0, t1)
    if excursion == 0:
        return 0.0
    return residual_oscillation(time, angle, t1, window) / excursion


def first_change(time, signals, t0, threshold=1e-6):
    """First sample time after t0 at which any of the signals differs from its
    value at t0 by more than `threshold`; None if none does."""
    time = np.asarray(time, float)
    k0 = int(np.flatnonzero(time >= t0 - 1e-12)[0])
    first = None
    for s in signals:
        s = np.asarray(s, float)
        idx = np.flatnonzero(np.abs(s[k0 + 1:] - s[k0]) > threshold)
        if idx.size:
            t = float(time[k0 + 1 + idx[0]])
            first = t if first is None else min(first, t)
    return first


def latency(time, signals, t0, threshold=1e-6):
    """first_change − t0 (s): how long after an event at t0 the signals
    (e.g. the activations) respond; None if they never do."""
    t = first_change(time, signals, t0, threshold)
    return None if t is None else float(t - t0)


def max_drift(time, values, t0=None, t1=None):
    """Largest |x(t) − x(t0)| in [t0, t1] (the first sample of the window is
    the reference)."""
    v = np.asarray(values, float)[_window(time, t0, t1)]
    return float(np.max(np.abs(v - v[0])))


def first_motion(time, angle, t0, threshold=1e-3):
    """Direction of the first motion after t0: +1 if the angle first leaves
    angle(t0) ± threshold upward (flexion, pronation), −1 downward; None if it
    stays within."""
    time, angle = np.asarray(time, float), np.asarray(angle, float)
    mask = _window(time, t0)
    d = angle[mask] - value_at(time, angle, t0)
    idx = np.flatnonzero(np.abs(d) > threshold)
    return float(np.sign(d[idx[0]])) if idx.size else None


def peak_to_peak(time, values, t0=None, t1=None):
    """max − min in [t0, t1]."""
    v = np.asarray(values, float)[_window(time, t0, t1)]
    return float(np.max(v) - np.min(v))
