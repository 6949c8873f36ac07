//! The default configuration's integration converges at high order in the
//! internal step: the delayed command's jumps and its interpolation between
//! records do not cost RK4 its accuracy (they once made it first order).

// Tests change a field of the default set: clearer as an assignment.
#![allow(clippy::field_reassign_with_default)]

use activearm::model::{Arm, Inputs, Parameters};

/// The elbow angle every `sample` seconds of the fast flexion's start
/// (target 0.2 → 1.8 rad at `switch`, the default configuration), with
/// internal steps of `step`.
fn flexion(step: f64, switch: f64, sample: f64, duration: f64) -> Vec<f64> {
    let mut p = Parameters::default();
    p.solver_step_size = step;
    let mut arm = Arm::initialized(p, Inputs::holding(0.2, 0.0), 0.0).unwrap();
    arm.advance(switch).unwrap();
    arm.set_inputs(Inputs::holding(1.8, 0.0)).unwrap();
    let mut angles = Vec::new();
    while arm.time() < duration - 1e-9 {
        arm.advance(sample).unwrap();
        angles.push(arm.outputs().elbow_angle);
    }
    angles
}

fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The errors at the default step h and at h/2 against h/32: the order is
/// at least 2 and the error at h below 1e-5 rad. (Against h, 2h = 0.5 ms is
/// not yet in the asymptotic range: its error can come out below h's.)
fn assert_second_order_or_better(switch: f64, sample: f64) {
    let h = Parameters::default().solver_step_size;
    let duration = 0.2;
    let reference = flexion(h / 32.0, switch, sample, duration);
    let coarse = largest_difference(&flexion(h, switch, sample, duration), &reference);
    let fine = largest_difference(&flexion(h / 2.0, switch, sample, duration), &reference);
    let order = (coarse / fine).log2();
    eprintln!("h: {coarse:.3e} rad, h/2: {fine:.3e} rad, order {order:.2}");
    assert!(
        order >= 2.0 && coarse < 1e-5,
        "error {coarse:.3e} rad at h, {fine:.3e} rad at h/2: order {order:.2}"
    );
}

#[test]
fn the_default_configuration_converges_at_second_order_or_better() {
    // The command jumps at the target's change and reaches the muscles one
    // 25 ms delay later, while they work hard (fast flexion): a step that
    // integrated across that jump, or a linear interpolation of the
    // delayed command, made the error 1.5e-3 rad at the default step and
    // first order.
    assert_second_order_or_better(0.1, 1e-3);
}

#[test]
fn an_input_change_between_grid_points_keeps_the_order() {
    // Changed 0.1 ms past a grid point, the jump arrives one delay later,
    // between grid points too: the step ends there.
    assert_second_order_or_better(0.1001, 1e-3);
}
