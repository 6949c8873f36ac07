//! The classical Runge–Kutta method (RK4) used on the global step grid, and
//! the estimate of a step's local error that decides its sub-steps without
//! neural delay.

use super::state::{LiveParts, State};

/// One RK4 step of size `h` from (`time`, `state`) for the rate function
/// `rate`, advancing the `live` parts of the state, with the rate at the
/// step's start, `k1`, already evaluated (the caller needs it for the
/// command it records). `rate` is told which of the later stages (0, 1, 2:
/// RK4's second, third, fourth) it evaluates, so that the caller can record
/// what each stage sent. Returns the state at the step's end and the fourth
/// stage's rate (for [`local_error_estimate`]).
pub fn rk4_step_from(
    rate: &mut impl FnMut(usize, f64, &State) -> State,
    time: f64,
    state: &State,
    k1: &State,
    h: f64,
    live: LiveParts,
) -> (State, State) {
    // One stage state for the three stages: its parts that do not evolve
    // are copied once.
    let mut stage = *state;
    stage.set_to_sum(state, k1, 0.5 * h, live);
    let k2 = rate(0, time + 0.5 * h, &stage);
    stage.set_to_sum(state, &k2, 0.5 * h, live);
    let k3 = rate(1, time + 0.5 * h, &stage);
    stage.set_to_sum(state, &k3, h, live);
    let k4 = rate(2, time + h, &stage);
    let mut next = stage;
    next.set_to_sum(state, k1, h / 6.0, live);
    next.accumulate(&k2, h / 3.0, live);
    next.accumulate(&k3, h / 3.0, live);
    next.accumulate(&k4, h / 6.0, live);
    (next, k4)
}

/// Time (s) over which a velocity error of a step is counted as an angle
/// error in [`local_error_estimate`]: about the decay time of the joints'
/// closed-loop motion, over which a velocity error turns into an angle error.
pub const VELOCITY_ERROR_TIME: f64 = 0.01;

/// An estimate of one RK4 step's local error in the joint angles (rad),
/// from the fourth stage's rate `k4` and the rate at the step's end `k5`
/// (the next step's first stage, so it comes at no extra cost): the
/// difference between RK4 and the third-order method with the weights
/// (1/6, 1/3, 1/3, 0, 1/6) on (k1, k2, k3, k4, k5), h·(k4 − k5)/6. It is
/// O(h⁴) where RK4's own error is O(h⁵), so it errs on the safe side. A
/// joint's velocity error counts over [`VELOCITY_ERROR_TIME`].
pub fn local_error_estimate(k4: &State, k5: &State, h: f64) -> f64 {
    let joint = |angle_rates: (f64, f64), velocity_rates: (f64, f64)| {
        (angle_rates.0 - angle_rates.1).abs()
            + VELOCITY_ERROR_TIME * (velocity_rates.0 - velocity_rates.1).abs()
    };
    let elbow = joint(
        (k4.elbow_angle, k5.elbow_angle),
        (k4.elbow_velocity, k5.elbow_velocity),
    );
    let forearm = joint(
        (k4.forearm_angle, k5.forearm_angle),
        (k4.forearm_velocity, k5.forearm_velocity),
    );
    nan_max(elbow, forearm) * h / 6.0
}

/// The larger of `a` and `b`, NaN if either is (`f64::max` drops a NaN):
/// a non-finite rate must not vanish from an error estimate.
pub fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The end of the next internal step from `time` towards `end`, on the grid
/// `start + k·step`: the next grid point, or `end` itself when that comes
/// first or lies within a millionth of a step of it. The flag tells whether
/// the returned time is (within that tolerance) a grid point.
pub fn next_step_end(start: f64, step: f64, time: f64, end: f64) -> (f64, bool) {
    let tolerance = 1.0e-6 * step;
    let index = ((time - start + tolerance) / step).floor() + 1.0;
    let grid = start + index * step;
    if grid > end + tolerance {
        (end, false)
    } else if grid >= end - tolerance {
        (end, true)
    } else {
        (grid, true)
    }
}
