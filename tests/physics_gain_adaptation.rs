//! What keeps human mode's holds stable over the posture grid: the
//! co-contraction that takes only the room a muscle's task leaves (the
//! reserve), and `controller.adapt_gains`' search over factors on both
//! joints alike and on each joint alone.

// Tests change a few fields of the default set: clearer as assignments.
#![allow(clippy::field_reassign_with_default)]

mod fmi_common;

use activearm::fmi::fmi2Status;
use activearm::model::controller::{Allocation, DesiredMotion};
use activearm::model::{Arm, Inputs, Parameters};
use fmi_common::Fmu;

fn still(angle: f64) -> DesiredMotion {
    DesiredMotion {
        angle,
        velocity: 0.0,
        acceleration: 0.0,
    }
}

/// The active states that hold a posture (elbow, pronation, shoulder
/// flexion, payload) with a co-contraction level, within a reserve.
fn holding(
    posture: (f64, f64, f64, f64),
    cocontraction: f64,
    reserve: f64,
) -> [f64; activearm::model::MUSCLE_COUNT] {
    let (elbow, pronation, shoulder, payload) = posture;
    let mut p = Parameters::default();
    p.hand_payload_mass = payload;
    p.shoulder_flexion = shoulder;
    let arm = Arm::initialized(p.clone(), Inputs::holding(elbow, pronation), 0.0).unwrap();
    Allocation::new(
        arm.physics(),
        shoulder,
        p.muscle_strength_scale,
        cocontraction,
        reserve,
        &still(elbow),
        &still(pronation),
    )
    .active(0.0, 0.0)
}

fn largest(active: &[f64]) -> f64 {
    active.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn cocontraction_takes_only_the_room_the_task_leaves() {
    let reserve = Arm::initialized(Parameters::default(), Inputs::holding(0.6, 1.0), 0.0)
        .unwrap()
        .reserve_limit();
    // Pronated, the pronator holds the biceps' and the passive supination:
    // co-contraction 0.5 on top would take it past the reserve.
    let pronated = (0.6, 1.0, 0.0, 0.0);
    let unlimited = holding(pronated, 0.5, f64::INFINITY);
    assert!(largest(&unlimited) > reserve, "{unlimited:?}");
    let limited = holding(pronated, 0.5, reserve);
    assert!(largest(&limited) <= reserve + 1e-6, "{limited:?}");
    // Reduced, not removed: still above the relaxed hold.
    let relaxed = holding(pronated, 0.0, reserve);
    assert!(
        limited.iter().zip(&relaxed).any(|(a, b)| a > &(b + 0.01)),
        "{limited:?} vs {relaxed:?}"
    );
    // Where the reserve is not reached, the asked level is kept.
    let neutral = (1.57, 0.0, 0.0, 0.0);
    assert_eq!(holding(neutral, 0.3, reserve), holding(neutral, 0.3, 1.0));
    // A muscle the task alone takes past the reserve leaves no room: the
    // hold is the relaxed one.
    let loaded = (0.2, 1.0, std::f64::consts::FRAC_PI_2, 2.0);
    assert!(largest(&holding(loaded, 0.0, f64::INFINITY)) > reserve);
    assert_eq!(
        holding(loaded, 0.25, reserve),
        holding(loaded, 0.0, reserve)
    );
}

#[test]
fn adapt_gains_scales_each_joint_where_one_factor_for_both_cannot_stabilise() {
    // Forearm nearly upright (shoulder flexed 90°, elbow 1.8 rad) with 2 kg
    // behind a 50 ms delay: the given gains grow; the search finds factors
    // that differ between the joints and a loop that decays.
    let mut p = Parameters::default();
    p.neural_delay = 0.05;
    p.shoulder_flexion = std::f64::consts::FRAC_PI_2;
    p.hand_payload_mass = 2.0;
    p.elbow_angle_start = 1.8;
    let arm = Arm::initialized(p.clone(), Inputs::holding(1.8, 0.0), 0.0).unwrap();
    let scale = arm.feedback_scale();
    assert!(scale.given_growth_rate > 0.0, "{scale:?}");
    assert!(scale.growth_rate < -1.0, "{scale:?}");
    assert_ne!(scale.elbow, scale.forearm, "{scale:?}");
    // Without adaptation the gains stay as given, and grow.
    p.controller_adapt_gains = false;
    let given = Arm::initialized(p, Inputs::holding(1.8, 0.0), 0.0).unwrap();
    assert!(given.feedback_scale().is_given());
    assert!(given.feedback_scale().growth_rate > 0.0);
}

#[test]
fn a_hold_that_decays_slowly_is_warned_about_naming_the_gains() {
    // Elbow 0.2 rad with the upper arm raised 90° (forearm above the
    // horizontal) behind a 50 ms delay: the best factors decay, but slower
    // than the 1 1/s asked, and the initialization says so.
    let fmu = Fmu::new();
    for (name, value) in [
        ("elbow.angle_start", 0.2),
        ("shoulder.flexion", std::f64::consts::FRAC_PI_2),
        ("neural_delay", 0.05),
        ("elbow.target", 0.2),
    ] {
        assert_eq!(fmu.set_real(name, value), fmi2Status::fmi2OK, "{name}");
    }
    assert_eq!(
        fmu.initialize_allowing_instability(),
        fmi2Status::fmi2Warning
    );
    assert!(
        fmu.log.has(
            fmi2Status::fmi2Warning,
            &[
                "fmi2ExitInitializationMode",
                "decays only at",
                "human.pid.elbow.kp/ki/kd",
                "controller.adapt_gains"
            ]
        ),
        "{:?}",
        fmu.log.entries()
    );
    // The default posture's hold decays fast enough: no warning.
    let quiet = Fmu::new();
    assert_eq!(quiet.initialize_allowing_instability(), fmi2Status::fmi2OK);
}
