//! The default configuration's integration converges in the
//! internal step, both angles: the delayed command's jumps and its
//! interpolation between records do not make it first order (they once did),
//! and the stage records keep the default step accurate although the
//! voluntary command changes within a step (interpolated, it was 1.1e-3 rad
//! off at the default 0.5 ms).

// Tests change a field of the default set: clearer as an assignment.
#![allow(clippy::field_reassign_with_default)]

use activearm::model::{Arm, ControllerMode, Inputs, Parameters};

/// Both angles (elbow, pronation) every `sample` seconds of the fast
/// flexion's start (target 0.2 → 1.8 rad at `switch`, the default
/// configuration), with internal steps of `step`.
fn flexion(step: f64, switch: f64, sample: f64, duration: f64) -> Vec<(f64, f64)> {
    let mut p = Parameters::default();
    p.solver_step_size = step;
    let mut arm = Arm::initialized(p, Inputs::holding(0.2, 0.0), 0.0).unwrap();
    arm.advance(switch).unwrap();
    arm.set_inputs(Inputs::holding(1.8, 0.0)).unwrap();
    let mut angles = Vec::new();
    while arm.time() < duration - 1e-9 {
        arm.advance(sample).unwrap();
        let outputs = arm.outputs();
        angles.push((outputs.elbow_angle, outputs.forearm_angle));
    }
    angles
}

/// The largest difference of either angle between two runs (rad).
fn largest_difference(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x.0 - y.0).abs().max((x.1 - y.1).abs()))
        .fold(0.0, f64::max)
}

/// Internal steps h/k compared with h/64 (h the default step).
const STEP_DIVISORS: [f64; 4] = [1.0, 2.0, 4.0, 8.0];

/// The errors of both angles at h, h/2, h/4, h/8 against h/64: below
/// 1e-5 rad at every step, and the better of h/4 and h/8 at least 16 times
/// below h's (first order gives at most 8; observed 24–121).
/// Second order is what is to be had: the command saturates (PID outputs and
/// excitations are clamped), and a kink inside a step costs RK4 its higher
/// orders. Where a kink falls inside a step changes from one step size to
/// the next, so the error does not fall monotonically (h/8 has come out
/// worse than h/4, and h/2 worse than h): only the span is asserted. A step
/// across a jump of the delayed command, or its linear interpolation, once
/// made the integration first order (1.5e-3 rad at h).
fn assert_converges(switch: f64, sample: f64) {
    let h = Parameters::default().solver_step_size;
    let duration = 0.2;
    let reference = flexion(h / 64.0, switch, sample, duration);
    let errors = STEP_DIVISORS
        .map(|k| largest_difference(&flexion(h / k, switch, sample, duration), &reference));
    let errors_text = errors.map(|e| format!("{e:.2e}")).join(", ");
    let ratio = errors[0] / errors[2].min(errors[3]);
    eprintln!("errors at h, h/2, h/4, h/8: {errors_text} rad; ratio {ratio:.0}");
    assert!(
        errors.iter().all(|&e| e < 1e-5) && ratio >= 16.0,
        "errors at h, h/2, h/4, h/8: {errors_text} rad; h to the better of h/4, h/8: {ratio:.1}"
    );
}

#[test]
fn both_angles_of_the_default_configuration_converge_with_the_step() {
    // The command jumps at the target's change and reaches the muscles one
    // 25 ms delay later, while they work hard (fast flexion): a step that
    // integrated across that jump, or a linear interpolation of the
    // delayed command, made the error 1.5e-3 rad at the default step and
    // first order.
    assert_converges(0.1, 1e-3);
}

#[test]
fn an_input_change_between_grid_points_keeps_the_order() {
    // Changed 0.1 ms past a grid point, the jump arrives one delay later,
    // between grid points too: the step ends there.
    assert_converges(0.1001, 1e-3);
}

/// Both angles every 1 ms of the first `duration` s of the two-DOF tracking
/// scenario (scenarios/5_two_dof_tracking.toml: elbow 1 − 0.6·cos(πt),
/// pronation 0.6·sin(0.8πt), targets set every 1 ms as a host would) in
/// the default configuration, with internal steps of `step`.
fn two_dof_tracking(step: f64, duration: f64) -> Vec<(f64, f64)> {
    let mut p = Parameters::default();
    p.solver_step_size = step;
    p.elbow_angle_start = 0.4;
    let mut arm = Arm::initialized(p, Inputs::holding(0.4, 0.0), 0.0).unwrap();
    let mut angles = Vec::new();
    let pi = std::f64::consts::PI;
    for k in 0..(duration * 1e3).round() as usize {
        let t = k as f64 * 1e-3;
        let targets = Inputs::holding(1.0 - 0.6 * (pi * t).cos(), 0.6 * (0.8 * pi * t).sin());
        arm.set_inputs(targets).unwrap();
        arm.advance(1e-3).unwrap();
        let outputs = arm.outputs();
        angles.push((outputs.elbow_angle, outputs.forearm_angle));
    }
    angles
}

#[test]
fn a_smooth_two_dof_tracking_is_accurate_at_the_default_step() {
    // Human mode's internal model brings its active states to the servo's
    // in `human.activation_tracking_time`, a mode at −1/T: at T = 0.4 ms
    // the default 0.5 ms step resolved it poorly and the pronation was
    // 1.1e-4 rad off a finer run here (0.3-0.45 s, as the target's
    // pronation speed falls from its start); at 0.8 ms it is 2.0e-6.
    let h = Parameters::default().solver_step_size;
    let duration = 0.6;
    let reference = two_dof_tracking(h / 32.0, duration);
    let error = largest_difference(&two_dof_tracking(h, duration), &reference);
    eprintln!("two-DOF tracking: {error:.2e} rad off h/32");
    assert!(error < 1e-5, "two-DOF tracking: {error:.2e} rad off h/32");
}

/// Paper mode with its additions (anti-windup, derivative filter) and
/// without physiology (no activation dynamics, no delay), elbow held at 90°,
/// pronation held at 0.8 rad, then stepped to −0.8 rad at 0.05 s (the
/// elbow-hold-during-pronation scenario's second step): the bang-bang
/// control swings the forearm at 28 rad/s and stops it within 5 ms.
fn paper_pronation_step(step: f64, communication: f64) -> Arm {
    paper_pronation_step_with(step, communication, true)
}

/// [`paper_pronation_step`] with `solver.error_control` as given.
fn paper_pronation_step_with(step: f64, communication: f64, error_control: bool) -> Arm {
    let mut p = Parameters::default();
    p.solver_error_control = error_control;
    p.controller_mode = ControllerMode::Paper;
    p.activation_dynamics_enabled = false;
    p.neural_delay = 0.0;
    p.pid_derivative_filter = true;
    p.pid_anti_windup = true;
    p.solver_step_size = step;
    p.elbow_angle_start = std::f64::consts::FRAC_PI_2;
    p.forearm_angle_start = 0.8;
    let mut arm =
        Arm::initialized(p, Inputs::holding(std::f64::consts::FRAC_PI_2, 0.8), 0.0).unwrap();
    while arm.time() < 0.05 - 1e-9 {
        arm.advance(communication).unwrap();
    }
    arm.set_inputs(Inputs::holding(std::f64::consts::FRAC_PI_2, -0.8))
        .unwrap();
    arm
}

/// Both angles every 1 ms of [`paper_pronation_step_with`] until 0.15 s.
fn paper_pronation_angles(step: f64, error_control: bool) -> Vec<(f64, f64)> {
    let mut arm = paper_pronation_step_with(step, 1e-3, error_control);
    let mut angles = Vec::new();
    while arm.time() < 0.15 - 1e-9 {
        arm.advance(1e-3).unwrap();
        let outputs = arm.outputs();
        angles.push((outputs.elbow_angle, outputs.forearm_angle));
    }
    angles
}

#[test]
fn the_paper_modes_bang_bang_pronation_step_is_accurate_at_the_default_step() {
    // Without neural delay an internal step is redone with more sub-steps
    // where its local error estimate exceeds 1e-7 rad. With plain RK4
    // steps (`solver.error_control` = false) the pronation is 2.6e-4 rad
    // off a finer run (in the scenario, at the stop 60 ms after the step).
    let h = Parameters::default().solver_step_size;
    let reference = paper_pronation_angles(h / 32.0, true);
    let error = largest_difference(&paper_pronation_angles(h, true), &reference);
    let plain = largest_difference(&paper_pronation_angles(h, false), &reference);
    eprintln!("paper pronation step: {error:.2e} rad off h/32 ({plain:.2e} without the control)");
    assert!(
        error < 1e-5,
        "paper pronation step: {error:.2e} rad off h/32"
    );
    assert!(
        plain > 1e-4,
        "without the control: {plain:.2e} rad off h/32"
    );
}

/// Paper mode with its additions behind physiology (activation dynamics,
/// 25 ms neural delay: validation's `paper_physiological` mode), with
/// `solver.error_control` as given: both angles every 1 ms of the
/// two-positions scenario's first step (elbow 0.3 → 1.2 rad at 0.2 s) until
/// 0.5 s, with internal steps of `step`.
fn delayed_paper_step(step: f64, error_control: bool) -> (Vec<(f64, f64)>, usize) {
    let mut p = Parameters::default();
    p.controller_mode = ControllerMode::Paper;
    p.activation_dynamics_enabled = true;
    p.neural_delay = 0.025;
    p.pid_derivative_filter = true;
    p.pid_anti_windup = true;
    p.solver_error_control = error_control;
    p.solver_step_size = step;
    p.elbow_angle_start = 0.3;
    let mut arm = Arm::initialized(p, Inputs::holding(0.3, 0.0), 0.0).unwrap();
    let substeps = arm.fixed_substeps();
    arm.advance(0.2).unwrap();
    arm.set_inputs(Inputs::holding(1.2, 0.0)).unwrap();
    let mut angles = Vec::new();
    while arm.time() < 0.5 - 1e-9 {
        arm.advance(1e-3).unwrap();
        let outputs = arm.outputs();
        angles.push((outputs.elbow_angle, outputs.forearm_angle));
    }
    (angles, substeps)
}

#[test]
fn paper_mode_behind_a_delay_is_accurate_at_the_default_step() {
    // Behind a delay the sub-steps cannot follow a local error estimate
    // (each RK4 stage receives what the same stage one delay earlier
    // sent): paper mode, whose clamps put corners in its command, splits
    // each 0.5 ms step into two. With plain steps (`solver.error_control`
    // = false) it is 1.3e-5 rad off here (2.0e-5 off a 100x finer run in
    // the scenario), split 2.9e-6; human mode, accurate at 0.5 ms, is not
    // split.
    let h = Parameters::default().solver_step_size;
    let (reference, fine_substeps) = delayed_paper_step(h / 32.0, true);
    let (angles, substeps) = delayed_paper_step(h, true);
    let (plain_angles, plain_substeps) = delayed_paper_step(h, false);
    let error = largest_difference(&angles, &reference);
    let plain = largest_difference(&plain_angles, &reference);
    eprintln!("delayed paper step: {error:.2e} rad off h/32 ({plain:.2e} with plain steps)");
    assert_eq!((substeps, plain_substeps, fine_substeps), (2, 1, 1));
    assert!(error < 1e-5, "delayed paper step: {error:.2e} rad off h/32");
    assert!(plain > 1e-5, "with plain steps: {plain:.2e} rad off h/32");
    let human = Arm::initialized(Parameters::default(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
    assert_eq!(human.fixed_substeps(), 1);
}

#[test]
fn the_local_error_control_does_not_depend_on_how_a_host_splits_time() {
    // The sub-steps depend only on the anchor (its time, state and the
    // sub-steps expected of it), the inputs and the step's width, and the
    // rates reused from the previous step's end are those it would
    // compute: a host stepping 0.3125 ms (mostly between grid points) gets
    // the same motion to rounding of its summed times, and an arm restored
    // from a snapshot every 3.125 ms (which has no rates to reuse, but the
    // expected sub-steps) exactly the same.
    let h = Parameters::default().solver_step_size;
    let split_step = 3.125e-4;
    let mut whole = paper_pronation_step(h, 1e-3);
    let mut split = paper_pronation_step(h, split_step);
    let mut restored = Arm::from_snapshot(whole.snapshot()).unwrap();
    let largest = |a: &Arm, b: &Arm| {
        let (a, b) = (a.state(), b.state());
        (a.elbow_angle - b.elbow_angle)
            .abs()
            .max((a.forearm_angle - b.forearm_angle).abs())
    };
    assert!(largest(&whole, &split) < 1e-12, "at the step");
    for k in 1..=32 {
        whole.advance(10.0 * split_step).unwrap();
        for _ in 0..10 {
            split.advance(split_step).unwrap();
        }
        restored = Arm::from_snapshot(restored.snapshot()).unwrap();
        restored.advance(10.0 * split_step).unwrap();
        let difference = largest(&whole, &split);
        assert!(
            difference < 1e-9,
            "split, after {k} steps: {difference:.2e} rad"
        );
        assert_eq!(whole.state(), restored.state(), "restored, after {k} steps");
    }
}

#[test]
fn the_local_error_control_carries_the_sub_steps_a_fast_stretch_needs() {
    // In the bang-bang swing the steps need sub-steps one after another:
    // the next step from the anchor expects the count the last one asked
    // for (so a rejected try is paid once per stretch, not at every step);
    // at the hold it falls back to one.
    let h = Parameters::default().solver_step_size;
    let mut arm = paper_pronation_step(h, 1e-3);
    let mut most = 1;
    let mut grid_points_above_one = 0;
    while arm.time() < 0.05 + 0.06 - 1e-9 {
        arm.advance(h).unwrap();
        let expected = arm.snapshot().anchor_substeps;
        most = most.max(expected);
        grid_points_above_one += usize::from(expected > 1);
    }
    assert!(
        most > 1 && grid_points_above_one >= 3,
        "expected sub-steps in the swing: at most {most}, above one at \
         {grid_points_above_one} grid points"
    );
    while arm.time() < 0.6 - 1e-9 {
        arm.advance(h).unwrap();
    }
    assert_eq!(arm.snapshot().anchor_substeps, 1, "at the hold");
}

#[test]
fn a_snapshot_with_an_expected_sub_step_count_out_of_range_is_refused() {
    let arm = paper_pronation_step(Parameters::default().solver_step_size, 1e-3);
    for count in [0, activearm::model::step_stiffness::MAX_SUBSTEPS + 1] {
        let mut snapshot = arm.snapshot();
        snapshot.anchor_substeps = count;
        let message = Arm::from_snapshot(snapshot)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(
            message.contains("sub-step count expected by the local error control"),
            "count {count}: {message:?}"
        );
    }
    let mut snapshot = arm.snapshot();
    snapshot.anchor_substeps = activearm::model::step_stiffness::MAX_SUBSTEPS;
    assert!(Arm::from_snapshot(snapshot).is_ok());
}

#[test]
fn the_rates_reused_from_a_steps_end_see_a_change_of_joints_or_state() {
    // Mid-swing, on the grid: replacing the joints (more damping) or the
    // state must not let the next step reuse the rates the previous step
    // evaluated at its end. An arm restored from a snapshot (no rates to
    // reuse) with the same change shows what the step gives.
    let h = Parameters::default().solver_step_size;
    let mut changed = paper_pronation_step(h, 1e-3);
    changed.advance(0.02).unwrap();
    let mut fresh = Arm::from_snapshot(changed.snapshot()).unwrap();
    let damped = |arm: &Arm| {
        let physics = arm.physics();
        let (mut elbow, mut forearm) = (physics.elbow_joint, physics.forearm_joint);
        elbow.damping *= 50.0;
        forearm.damping *= 50.0;
        (elbow, forearm)
    };
    let (elbow, forearm) = damped(&changed);
    changed.set_joints(elbow, forearm);
    fresh.set_joints(elbow, forearm);
    changed.advance(2e-3).unwrap();
    fresh.advance(2e-3).unwrap();
    assert_eq!(changed.state(), fresh.state(), "after set_joints");

    let mut nudged = *changed.state();
    nudged.forearm_velocity += 1.0;
    // (A snapshot does not carry replaced joints.)
    let mut fresh = Arm::from_snapshot(changed.snapshot()).unwrap();
    fresh.set_joints(elbow, forearm);
    changed.set_state(nudged).unwrap();
    fresh.set_state(nudged).unwrap();
    changed.advance(2e-3).unwrap();
    fresh.advance(2e-3).unwrap();
    assert_eq!(changed.state(), fresh.state(), "after set_state");
}
