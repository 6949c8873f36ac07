//! With the muscles off the forearm is a pendulum of the model's own inertia.
// Tests change one or two fields of the default set: clearer as assignments.
#![allow(clippy::field_reassign_with_default)]

mod common;

use std::f64::consts::FRAC_PI_2;

use activearm::model::joint::PassiveJoint;
use activearm::model::segments::SegmentInertia;
use activearm::model::{Arm, GRAVITY};
use common::{arm_with_shoulder, passive_parameters, run};

/// Upper arm pointing backwards, so the forearm hangs at elbow 90°, mid-range.
fn hanging_at_90() -> Arm {
    let mut p = passive_parameters();
    p.elbow_angle_start = FRAC_PI_2 + 0.2;
    arm_with_shoulder(p, -FRAC_PI_2)
}

#[test]
fn small_swing_has_the_analytic_period() {
    let mut arm = hanging_at_90();
    // Released 0.2 rad off the bottom (small-angle period error (θ²/16) 0.25 %),
    // friction and damping on. The period is timed between turning points
    // (velocity crossing zero upwards): Coulomb friction shifts the swing's
    // centre each half cycle but leaves the time between turning points alone.
    let mut turning_points = Vec::new();
    let mut previous = arm.outputs().elbow_velocity;
    let mut time = 0.0;
    let step = 1e-4;
    run(&mut arm, 2.5, step, |a| {
        time += step;
        let velocity = a.outputs().elbow_velocity;
        if previous < 0.0 && velocity >= 0.0 {
            turning_points.push(time - step * velocity / (velocity - previous));
        }
        previous = velocity;
    });
    assert!(
        turning_points.len() >= 2,
        "the pendulum must swing: {turning_points:?}"
    );
    let period = turning_points[1] - turning_points[0];
    let segments = SegmentInertia::new(1.0, 0.0);
    let (inertia, _) = segments.elbow_inertia(0.0);
    let stiffness = segments.mass_moment * GRAVITY;
    let undamped = 2.0 * std::f64::consts::PI * (inertia / stiffness).sqrt();
    let decay = arm.physics().elbow_joint.damping / (2.0 * inertia);
    let damped = 2.0 * std::f64::consts::PI / (stiffness / inertia - decay * decay).sqrt();
    for analytic in [undamped, damped] {
        let relative = (period - analytic).abs() / analytic;
        assert!(
            relative < 0.02,
            "period {period} s vs analytic {analytic} s ({relative})"
        );
    }
}

#[test]
fn swing_decays_with_damping_and_friction() {
    let mut arm = hanging_at_90();
    let mut late_peak: f64 = 0.0;
    let mut t = 0.0;
    run(&mut arm, 6.0, 1e-3, |a| {
        t += 1e-3;
        if t > 5.0 {
            late_peak = late_peak.max((a.outputs().elbow_angle - FRAC_PI_2).abs());
        }
    });
    assert!(late_peak < 0.5 * 0.2, "amplitude after 5 s: {late_peak}");
}

#[test]
fn energy_is_conserved_without_dissipation_in_a_two_dof_swing() {
    let mut p = passive_parameters();
    p.elbow_angle_start = FRAC_PI_2 + 0.6;
    let mut arm = arm_with_shoulder(p, -FRAC_PI_2);
    let lossless = |joint: PassiveJoint| PassiveJoint {
        damping: 0.0,
        friction_moment: 0.0,
        ..joint
    };
    let physics = arm.physics();
    let (elbow_joint, forearm_joint) = (physics.elbow_joint, physics.forearm_joint);
    arm.set_joints(lossless(elbow_joint), lossless(forearm_joint));
    // Spin the forearm too, so the pronation-dependent elbow inertia and its
    // centrifugal/Coriolis terms are exercised; the spin stays within range.
    let mut state = *arm.state();
    state.forearm_velocity = 1.5;
    arm.set_state(state).unwrap();
    let initial = arm.mechanical_energy();
    let mut worst: f64 = 0.0;
    let mut forearm_span = (0.0f64, 0.0f64);
    run(&mut arm, 1.0, 1e-3, |a| {
        worst = worst.max(((a.mechanical_energy() - initial) / initial).abs());
        let f = a.outputs().forearm_angle;
        forearm_span = (forearm_span.0.min(f), forearm_span.1.max(f));
    });
    assert!(
        forearm_span.1 - forearm_span.0 > 0.5,
        "forearm must rotate: {forearm_span:?}"
    );
    assert!(worst < 1e-6, "relative energy drift {worst}");
}

#[test]
fn elbow_inertia_depends_on_pronation() {
    // The flat hand makes the elbow's inertia vary with pronation: the
    // coupling whose Coriolis terms the energy test above exercises.
    let segments = SegmentInertia::new(1.0, 0.0);
    let (neutral, slope) = segments.elbow_inertia(0.0);
    let (pronated, _) = segments.elbow_inertia(FRAC_PI_2);
    assert!(neutral - pronated > 1e-4, "{neutral} vs {pronated}");
    assert_eq!(slope, 0.0);
    assert!(segments.elbow_inertia(0.7).1 < 0.0);
}
