//! The human-like controller: its plan, the inverted activation dynamics,
//! and the fast flexion-and-back at EMG-like command levels.

// Tests change a few fields of the default set: clearer as assignments.
#![allow(clippy::field_reassign_with_default)]

use activearm::model::activation::{activation_rate, excitation_for};
use activearm::model::controller::{MovementPlan, PlanSegment};
use activearm::model::{Arm, ControllerMode, Inputs, MuscleId, Parameters};

#[test]
fn skewed_minimum_jerk_plan_is_smooth_and_reaches_its_target() {
    let plan = PlanSegment {
        start_angle: 0.2,
        target: 1.8,
        start_time: 1.0,
        duration: 0.4,
        acceleration_share: 0.2,
    };
    assert_eq!(plan.at(0.5).angle, 0.2);
    assert!((plan.at(1.4).angle - 1.8).abs() < 1e-12);
    assert_eq!(plan.at(2.0).velocity, 0.0);
    // Continuous angle and velocity everywhere, peak velocity at the join.
    let join = 1.0 + 0.2 * 0.4;
    let (before, after) = (plan.at(join - 1e-9), plan.at(join + 1e-9));
    assert!((before.angle - after.angle).abs() < 1e-7);
    assert!((before.velocity - after.velocity).abs() < 1e-6);
    assert!(before.acceleration.abs() < 1e-3 && after.acceleration.abs() < 1e-3);
    let peak = (0..400)
        .map(|k| plan.at(1.0 + k as f64 * 1e-3).velocity)
        .fold(0.0, f64::max);
    assert!((peak - plan.at(join).velocity).abs() < 0.05);
    // The velocity integrates to the angle.
    let step = 1e-5;
    let integrated: f64 = (0..40_000)
        .map(|k| plan.at(1.0 + (k as f64 + 0.5) * step).velocity * step)
        .sum();
    assert!((integrated - 1.6).abs() < 1e-6, "{integrated}");
    // Short acceleration, long deceleration: the peak acceleration is 4x the peak braking.
    let extreme = |sign: f64| {
        (0..400)
            .map(|k| sign * plan.at(1.0 + k as f64 * 1e-3).acceleration)
            .fold(0.0, f64::max)
    };
    assert!((extreme(1.0) / extreme(-1.0) - 4.0).abs() < 0.1);
}

#[test]
fn a_new_plan_keeps_the_reference_continuous_until_it_starts() {
    let rest = MovementPlan::resting(0.2, 0.0, 0.3);
    let moving = rest.replanned(1.8, 0.1, 0.2);
    // Retargeted mid-movement, to start 35 ms later.
    let back = moving.replanned(0.2, 0.25, 0.5);
    for k in 0..1000 {
        let t = 0.2 + k as f64 * 1e-4;
        let (a, b) = (back.at(t).angle, back.at(t + 1e-7).angle);
        assert!((a - b).abs() < 1e-4, "jump at {t}: {a} -> {b}");
    }
    assert_eq!(
        back.at(0.24).angle,
        moving.at(0.24).angle,
        "the old plan holds until the new starts"
    );
    assert!((back.at(2.0).angle - 0.2).abs() < 1e-12);
}

#[test]
fn excitation_for_inverts_the_activation_dynamics() {
    for &(active, rate) in &[
        (0.0, 5.0),
        (0.3, 20.0),
        (0.5, -3.0),
        (0.9, -10.0),
        (0.2, 0.0),
    ] {
        let u = excitation_for(active, rate, 0.01, 0.04);
        assert!(
            (activation_rate(u, active, 0.01, 0.04) - rate).abs() < 1e-9,
            "a {active} rate {rate}: u {u}"
        );
    }
    assert_eq!(excitation_for(0.5, 1e6, 0.01, 0.04), 1.0, "saturates");
    assert_eq!(excitation_for(0.5, -1e6, 0.01, 0.04), 0.0);
}

struct FlexionAndBack {
    movement_time: f64,
    peak_change: f64,
    peak_excitation: [f64; 9],
    peak_forearm_deviation: f64,
}

/// The paper's fast flexion and back: target 0.2 → 1.8 rad at 0.1 s and back
/// as soon as the elbow is within 0.05 rad of 1.8 (validation.md metrics).
fn flexion_and_back(parameters: Parameters) -> FlexionAndBack {
    let mut arm = Arm::new(parameters, Inputs::holding(0.2, 0.0), 0.0).unwrap();
    let (mut onset, mut end, mut back) = (None, None, false);
    let mut result = FlexionAndBack {
        movement_time: f64::NAN,
        peak_change: 0.0,
        peak_excitation: [0.0; 9],
        peak_forearm_deviation: 0.0,
    };
    for k in 1..=1500 {
        let t = k as f64 * 1e-3;
        if k == 101 {
            arm.set_inputs(Inputs::holding(1.8, 0.0)).unwrap();
        }
        if !back && onset.is_some() && (arm.outputs().elbow_angle - 1.8).abs() < 0.05 {
            back = true;
            arm.set_inputs(Inputs::holding(0.2, 0.0)).unwrap();
        }
        arm.advance(1e-3).unwrap();
        let o = arm.outputs();
        let change = o.elbow_angle - 0.2;
        if onset.is_none() && change.abs() > 0.05 {
            onset = Some(t);
        }
        if back && end.is_none() && change.abs() < 0.05 {
            end = Some(t);
        }
        result.peak_change = result.peak_change.max(change);
        result.peak_forearm_deviation = result.peak_forearm_deviation.max(o.forearm_angle.abs());
        for (peak, e) in result.peak_excitation.iter_mut().zip(o.excitation) {
            *peak = peak.max(e);
        }
    }
    if let (Some(onset), Some(end)) = (onset, end) {
        result.movement_time = end - onset;
    }
    result
}

#[test]
fn human_mode_moves_as_fast_as_the_volunteers_with_their_emg_levels() {
    let mut p = Parameters::default();
    p.controller_mode = ControllerMode::Human;
    p.activation_dynamics_enabled = true;
    p.neural_delay = 0.025;
    let r = flexion_and_back(p);
    // validation.md: movement time 0.5–0.7 s; EMG peaks biceps 0.76–1.03, triceps ≤ 0.15.
    assert!(
        (0.5..=0.7).contains(&r.movement_time),
        "movement time {}",
        r.movement_time
    );
    assert!(r.peak_change >= 1.55, "peak change {}", r.peak_change);
    let bic = r.peak_excitation[MuscleId::BIClong.index()];
    let tri = r.peak_excitation[MuscleId::TRIlong.index()];
    assert!((0.76..=1.03).contains(&bic), "biceps {bic}");
    assert!(tri <= 0.15, "triceps {tri}");
}

#[test]
fn paper_mode_saturates_both_groups_as_the_paper_reports() {
    let r = flexion_and_back(Parameters::default());
    assert!(
        (0.5..=0.7).contains(&r.movement_time),
        "movement time {}",
        r.movement_time
    );
    assert!(r.peak_change >= 1.55, "peak change {}", r.peak_change);
    assert_eq!(
        r.peak_excitation[MuscleId::TRIlong.index()],
        1.0,
        "the paper's open problem"
    );
}
