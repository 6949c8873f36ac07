//! What keeps human mode's holds stable over the posture grid: the
//! co-contraction that takes only the room a muscle's task leaves (the
//! reserve), and `controller.adapt_gains`' search over factors on both
//! joints alike and on each joint alone.

// Tests change a few fields of the default set: clearer as assignments.
#![allow(clippy::field_reassign_with_default)]

mod fmi_common;

use activearm::fmi::fmi2Status;
use activearm::model::arm::GainFactors;
use activearm::model::controller::{Allocation, DesiredMotion};
use activearm::model::stability::GROWTH_RESOLUTION;
use activearm::model::{Arm, Inputs, Parameters};
use fmi_common::Fmu;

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
    let inputs = Inputs {
        shoulder_flexion: shoulder,
        ..Inputs::holding(elbow, pronation)
    };
    let arm = Arm::initialized(p.clone(), inputs, 0.0).unwrap();
    Allocation::new(
        arm.physics(),
        shoulder,
        p.muscle_strength_scale,
        cocontraction,
        reserve,
        &DesiredMotion::holding(elbow),
        &DesiredMotion::holding(pronation),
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
    // hold is the relaxed one (PT holding a pronated forearm at 2.2 rad,
    // upper arm raised, 2 kg).
    let loaded = (2.2, 1.0, std::f64::consts::FRAC_PI_2, 2.0);
    assert!(largest(&holding(loaded, 0.0, f64::INFINITY)) > reserve);
    assert_eq!(
        holding(loaded, 0.25, reserve),
        holding(loaded, 0.0, reserve)
    );
}

#[test]
fn adapt_gains_scales_each_joint_where_one_factor_for_both_cannot_stabilise() {
    // Upper arm raised 90° (forearm reaching forward and up at elbow 0.7)
    // with 2 kg behind a 25 ms delay: the given gains grow; the search finds
    // factors that differ between the joints and a loop that decays.
    let mut p = Parameters::default();
    p.neural_delay = 0.025;
    p.hand_payload_mass = 2.0;
    p.elbow_angle_start = 0.7;
    let raised = Inputs {
        shoulder_flexion: std::f64::consts::FRAC_PI_2,
        ..Inputs::holding(0.7, 0.0)
    };
    let arm = Arm::initialized(p.clone(), raised, 0.0).unwrap();
    let scale = arm.feedback_scale();
    assert!(scale.given_growth_rate > 0.0, "{scale:?}");
    assert!(scale.growth_rate < -1.0, "{scale:?}");
    assert_ne!(scale.elbow, scale.forearm, "{scale:?}");
    // Without adaptation the gains stay as given, and grow.
    p.controller_adapt_gains = false;
    let given = Arm::initialized(p, raised, 0.0).unwrap();
    assert!(given.feedback_scale().is_given());
    assert!(given.feedback_scale().growth_rate > 0.0);
}

#[test]
fn a_hold_that_decays_slowly_is_warned_about_naming_the_gains() {
    // Upper arm hanging, elbow at 0.6 rad, forearm supinated 1 rad, behind
    // a 50 ms delay: the best factors decay, but slower than the 1 1/s
    // asked, and the initialization says so. (At 0.2 rad, the posture this
    // test held before, the search now finds factors that decay fast
    // enough, through the tie-break by the oscillations' decay.)
    let fmu = Fmu::new();
    for (name, value) in [
        ("elbow.angle_start", 0.6),
        ("forearm.angle_start", -1.0),
        ("neural_delay", 0.05),
        ("elbow.target", 0.6),
        ("forearm.target", -1.0),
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

#[test]
fn a_configuration_initialized_again_gets_the_same_arm_and_no_other_does() {
    // Near the default posture (elbow 0.2 rad) the gains must be smaller; at
    // 90° the given ones suffice. The angles are used by no other test, so
    // each first initialization runs the search and the second is recalled.
    let at = |elbow: f64| {
        let mut p = Parameters::default();
        p.elbow_angle_start = elbow;
        Arm::initialized(p, Inputs::holding(elbow, 0.0), 0.0).unwrap()
    };
    let (extended, right_angle) = (0.200_000_1, 1.570_000_1);
    let first_extended = at(extended);
    let first_right_angle = at(right_angle);
    assert!(!first_extended.feedback_scale().is_given());
    assert!(first_right_angle.feedback_scale().is_given());
    // Recalled, each gets its own choice and the same settled arm.
    assert_eq!(at(extended).snapshot(), first_extended.snapshot());
    assert_eq!(at(right_angle).snapshot(), first_right_angle.snapshot());
}

#[test]
fn a_hold_near_the_reserve_with_cocontraction_is_stable() {
    // Pronated forearm with the upper arm raised 90°, elbow 1.7 rad: PT holds
    // near the reserve, so co-contraction is cut back. When the cut-back
    // followed the motion's allocation instead of the pose's hold, the
    // internal model grew at +661 1/s here, whatever the gains and delay.
    for cocontraction in [0.1, 0.25, 0.5] {
        let mut p = Parameters::default();
        p.elbow_angle_start = 1.7;
        p.forearm_angle_start = 1.0;
        p.controller_adapt_gains = false;
        let inputs = Inputs {
            cocontraction,
            shoulder_flexion: std::f64::consts::FRAC_PI_2,
            ..Inputs::holding(1.7, 1.0)
        };
        let arm = Arm::initialized(p, inputs, 0.0).unwrap();
        let growth = arm.feedback_scale().growth_rate;
        assert!(
            growth < -1.0,
            "co-contraction {cocontraction}: {growth} 1/s"
        );
    }
}

/// Peak-to-peak (rad) of the elbow angle over each window [from, to) s of
/// a hold at 60° under a 1 g braking that ramps on over 0.15 s from 0.5 s
/// (scenario 6), relaxed; and the arm as initialized.
fn braking_swing(neural_delay: f64, gains: Option<f64>, windows: &[(f64, f64)]) -> (Arm, Vec<f64>) {
    let start = std::f64::consts::FRAC_PI_3;
    let mut p = Parameters::default();
    p.neural_delay = neural_delay;
    p.elbow_angle_start = start;
    // `Some(f)`: human mode's feedback gains times f, as given (no
    // adaptation); `None`: adapted.
    if let Some(factor) = gains {
        p.controller_adapt_gains = false;
        for g in [&mut p.human_pid_elbow, &mut p.human_pid_forearm] {
            g.kp *= factor;
            g.ki *= factor;
            g.kd *= factor;
        }
    }
    let hold = Inputs::holding(start, 0.0);
    let mut arm = Arm::initialized(p, hold, 0.0).unwrap();
    let initialized = arm.clone();
    let end = windows.iter().map(|w| w.1).fold(0.0, f64::max);
    let mut spans = vec![(f64::INFINITY, f64::NEG_INFINITY); windows.len()];
    let step = 1e-3;
    for k in 0..(end / step).round() as usize {
        let t = k as f64 * step;
        let braking = -9.81 * ((t - 0.5) / 0.15).clamp(0.0, 1.0);
        arm.set_inputs(Inputs {
            shoulder_acceleration: [braking, 0.0, 0.0],
            ..hold
        })
        .unwrap();
        arm.advance(step).unwrap();
        let angle = arm.outputs().elbow_angle;
        for (span, window) in spans.iter_mut().zip(windows) {
            if t >= window.0 && t < window.1 {
                *span = (span.0.min(angle), span.1.max(angle));
            }
        }
    }
    (initialized, spans.iter().map(|s| s.1 - s.0).collect())
}

#[test]
fn the_gains_hold_the_posture_under_braking_too() {
    // Relaxed, elbow at 60°, 35 ms delay. With the feedback gains halved
    // (what controller.adapt_gains chose from the start posture alone), the
    // start's loop decays, but the hold under a sustained 1 g braking grows:
    // the analysis says so and the swing after the braking's onset grows
    // from one second to the next. The gains it chooses now hold it: the
    // loaded hold decays, and so does the swing.
    let windows = [(2.0, 3.0), (5.0, 6.0)];
    let (given, swing) = braking_swing(0.035, Some(0.5), &windows);
    let before = given.feedback_scale();
    assert!(before.growth_rate < -1.0 && before.fore_aft_growth_rates[0] > 0.0);
    let (adapted, adapted_swing) = braking_swing(0.035, None, &windows);
    // Without the vehicle-load check the choice is the start posture's
    // alone (the halved gains) and the loads are not analysed.
    let mut p = adapted.parameters().clone();
    p.controller_check_vehicle_loads = false;
    let unchecked = Arm::initialized(p, *adapted.inputs(), 0.0).unwrap();
    let scale = unchecked.feedback_scale();
    assert_eq!(
        scale.elbow,
        GainFactors {
            proportional: 0.5,
            derivative: 0.5
        }
    );
    assert!(
        scale.fore_aft_growth_rates.iter().all(|r| r.is_nan()),
        "{scale:?}"
    );
    let chosen = adapted.feedback_scale();
    assert!(chosen.growth_rate < -1.0, "{chosen:?}");
    assert!(chosen.fore_aft_growth_rates[0] < 0.0, "{chosen:?}");
    assert!(
        swing[1] > swing[0] && swing[1] > 0.1,
        "given gains: {swing:?}"
    );
    assert!(adapted_swing[1] < 0.005, "adapted: {adapted_swing:?}");
}

/// An FMU holding the elbow at 60° behind a 35 ms delay with human mode's
/// feedback gains halved (the start posture's choice before the braking
/// check).
fn halved_gains_at_60_degrees() -> Fmu {
    let fmu = Fmu::new();
    let start = std::f64::consts::FRAC_PI_3;
    let defaults = Parameters::default();
    let (elbow, forearm) = (defaults.human_pid_elbow, defaults.human_pid_forearm);
    for (name, value) in [
        ("elbow.angle_start", start),
        ("neural_delay", 0.035),
        ("elbow.target", start),
        ("human.pid.elbow.kp", 0.5 * elbow.kp),
        ("human.pid.elbow.ki", 0.5 * elbow.ki),
        ("human.pid.elbow.kd", 0.5 * elbow.kd),
        ("human.pid.forearm.kp", 0.5 * forearm.kp),
        ("human.pid.forearm.ki", 0.5 * forearm.ki),
        ("human.pid.forearm.kd", 0.5 * forearm.kd),
    ] {
        assert_eq!(fmu.set_real(name, value), fmi2Status::fmi2OK, "{name}");
    }
    fmu
}

#[test]
fn a_hold_that_would_grow_under_a_vehicle_load_is_warned_about() {
    // The halved gains (no adaptation) at the 35 ms hold above: warned
    // about the braking. With adaptation, the braking hold decays, but holding the
    // elbow at 0.2 rad with 0.5 kg and the upper arm raised 0.5 rad the
    // hold under a push (not adapted to) grows: warned about the push.
    let start = std::f64::consts::FRAC_PI_3;
    let given = halved_gains_at_60_degrees();
    assert_eq!(
        given.set_boolean("controller.adapt_gains", false),
        fmi2Status::fmi2OK
    );
    assert_eq!(
        given.initialize_allowing_instability(),
        fmi2Status::fmi2Warning
    );
    assert!(
        given.log.has(
            fmi2Status::fmi2Warning,
            &[
                "fmi2ExitInitializationMode",
                "fore-aft",
                "under a braking",
                "neural_delay = 0.035"
            ]
        ),
        "{:?}",
        given.log.entries()
    );
    let pushed = Fmu::new();
    for (name, value) in [
        ("elbow.angle_start", 0.2),
        ("hand.payload_mass", 0.5),
        ("shoulder.flexion", 0.5),
        ("elbow.target", 0.2),
    ] {
        assert_eq!(pushed.set_real(name, value), fmi2Status::fmi2OK, "{name}");
    }
    assert_eq!(
        pushed.initialize_allowing_instability(),
        fmi2Status::fmi2Warning
    );
    assert!(
        pushed.log.has(
            fmi2Status::fmi2Warning,
            &["fmi2ExitInitializationMode", "fore-aft", "under a push"]
        ),
        "{:?}",
        pushed.log.entries()
    );
    assert!(!pushed
        .log
        .has(fmi2Status::fmi2Warning, &["under a braking"]));
    // Without the vehicle-load check the same halved gains are not
    // analysed under the loads: no warning (their start decays fast enough).
    let unchecked = halved_gains_at_60_degrees();
    for (name, value) in [
        ("controller.adapt_gains", false),
        ("controller.check_vehicle_loads", false),
    ] {
        assert_eq!(unchecked.set_boolean(name, value), fmi2Status::fmi2OK);
    }
    assert_eq!(
        unchecked.initialize_allowing_instability(),
        fmi2Status::fmi2OK
    );
    // Braced, the 35 ms hold decays under both loads: no warning.
    let braced = Fmu::new();
    for (name, value) in [
        ("elbow.angle_start", start),
        ("neural_delay", 0.035),
        ("elbow.target", start),
        ("cocontraction", 0.3),
    ] {
        assert_eq!(braced.set_real(name, value), fmi2Status::fmi2OK, "{name}");
    }
    assert_eq!(braced.initialize_allowing_instability(), fmi2Status::fmi2OK);
}

/// Peak-to-peak (elbow, pronation; rad) after 1.5 s of an arm held at its
/// start posture, perturbed at 0.1 s by the stability grid's pulse (a
/// 0.5 N·m flexing hand moment for 20 ms), stepped as the grid does (5 ms).
fn swing_after_the_grids_pulse(mut arm: Arm) -> (f64, f64) {
    let (mut elbow, mut forearm) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    for k in 0..500 {
        let t = k as f64 * 0.005;
        let mut inputs = *arm.inputs();
        inputs.hand_moment[1] = if (0.1 - 1e-9..0.12 - 1e-9).contains(&t) {
            -0.5
        } else {
            0.0
        };
        arm.set_inputs(inputs).unwrap();
        arm.advance(0.005).unwrap();
        if t + 0.005 > 1.5 {
            let o = arm.outputs();
            elbow = (elbow.0.min(o.elbow_angle), elbow.1.max(o.elbow_angle));
            forearm = (
                forearm.0.min(o.forearm_angle),
                forearm.1.max(o.forearm_angle),
            );
        }
    }
    (elbow.1 - elbow.0, forearm.1 - forearm.0)
}

/// Paper mode with its additions behind a 15 ms delay, elbow 0.6 rad,
/// forearm supinated 1 rad: at rest the elbow PID's output is 3e-4, so the
/// triceps' command sits at its clamp and PT's below it. The exact
/// linearisation left them out of the loop and called the adapted gains
/// stable (−0.30 1/s), but the grid's pulse grew into a 5 Hz swing of
/// 0.17 rad. Seen also through the clamps' describing functions, the
/// search picks gains that hold.
#[test]
fn paper_mode_gains_hold_where_a_muscle_rests_at_its_clamp() {
    let arm = paper_with_additions_behind_15_ms(0.6, -1.0);
    assert_holds_after_the_grids_pulse(arm);
}

/// Paper mode with its additions (the defaults' filter and anti-windup),
/// activation dynamics and a 15 ms delay, initialized holding (`elbow`,
/// `forearm`) with adapted gains.
fn paper_with_additions_behind_15_ms(elbow: f64, forearm: f64) -> Arm {
    let mut p = Parameters::default();
    p.controller_mode = activearm::model::ControllerMode::Paper;
    p.activation_dynamics_enabled = true;
    p.neural_delay = 0.015;
    p.elbow_angle_start = elbow;
    p.forearm_angle_start = forearm;
    Arm::initialized(p, Inputs::holding(elbow, forearm), 0.0).unwrap()
}

/// The chosen gains decay, and the grid's pulse leaves at most 0.005 rad
/// peak to peak after 1.5 s.
fn assert_holds_after_the_grids_pulse(arm: Arm) {
    let growth = arm.feedback_scale().growth_rate;
    assert!(growth < 0.0, "the chosen gains grow at {growth}");
    let (elbow, forearm) = swing_after_the_grids_pulse(arm);
    assert!(
        elbow <= 0.005 && forearm <= 0.005,
        "peak-to-peak after 1.5 s: elbow {elbow:.4}, pronation {forearm:.4} rad"
    );
}

/// Paper mode with its additions behind a 15 ms delay, elbow 0.2 rad,
/// forearm supinated 1 rad: no factor on the gains decays at the required
/// 1 1/s, and the slowest mode of the best ones is a real one at −0.30 1/s
/// (an integral creeping back) that the pulse barely excites. Ranked by it,
/// the search kept gains with a 6.5 Hz mode decaying at 1.05 1/s, and the
/// pulse still swung the forearm 0.02 rad after 1.5 s; ranked by how fast
/// their oscillations die out, it picks gains that hold.
#[test]
fn paper_mode_gains_that_decay_too_slowly_are_ranked_by_their_oscillations() {
    let arm = paper_with_additions_behind_15_ms(0.2, -1.0);
    // Still too slow (so the tie-break chose): decaying, but below 1 1/s.
    let growth = arm.feedback_scale().growth_rate;
    assert!(
        (-1.0..0.0).contains(&growth),
        "the chosen gains decay at {growth}"
    );
    let oscillation = activearm::model::stability::oscillation_growth(&arm);
    assert!(
        oscillation < -1.5,
        "the chosen gains' oscillations decay at {oscillation} 1/s"
    );
    assert_holds_after_the_grids_pulse(arm);
}

/// Paper mode behind physiology (activation dynamics, 25 ms delay), started
/// at 0.3 rad: its gains are adapted for the start (decaying there), but
/// holding 1.2 rad with them grows at about 14 1/s, and a specified angle
/// there oscillates (the paper's two-positions scenario). Initialization
/// warns, naming the angles. Human mode at the same start holds the range
/// and gets no such warning.
#[test]
fn paper_mode_warns_where_its_gains_cannot_hold_another_elbow_angle() {
    let range_warning = [
        "fmi2ExitInitializationMode",
        "holding elbow angles of",
        "will oscillate",
    ];
    let paper = Fmu::new();
    assert_eq!(paper.set_integer("controller.mode", 1), fmi2Status::fmi2OK);
    for name in ["elbow.angle_start", "elbow.target"] {
        assert_eq!(paper.set_real(name, 0.3), fmi2Status::fmi2OK, "{name}");
    }
    assert_eq!(
        paper.initialize_allowing_instability(),
        fmi2Status::fmi2Warning
    );
    let warned = paper
        .log
        .entries()
        .into_iter()
        .find(|e| range_warning.iter().all(|part| e.message.contains(part)));
    let message = warned.map(|e| e.message).unwrap_or_default();
    // The angles named: the list between "holding elbow angles of " and
    // " rad".
    let named: Vec<f64> = message
        .split("holding elbow angles of ")
        .nth(1)
        .and_then(|rest| rest.split(" rad").next())
        .map(|list| list.split(", ").map(|a| a.parse().unwrap()).collect())
        .unwrap_or_default();
    assert!(named.contains(&1.2), "{:?}", paper.log.entries());
    assert!(
        !named.contains(&0.2),
        "the start's neighbour decays: {message}"
    );

    let human = Fmu::new();
    for name in ["elbow.angle_start", "elbow.target"] {
        assert_eq!(human.set_real(name, 0.3), fmi2Status::fmi2OK, "{name}");
    }
    human.initialize_allowing_instability();
    assert!(
        !human.log.has(fmi2Status::fmi2Warning, &range_warning),
        "{:?}",
        human.log.entries()
    );
}

/// The literal paper controller (no derivative filter, no anti-windup, the
/// gains of validation's `paper` mode) behind activation dynamics and a
/// 50 ms delay, elbow 2.2 rad, pronated 1 rad, upper arm raised by
/// `shoulder_flexion`, co-contraction 0.5: PT, the only pronator, is at full activation (the
/// co-contraction and the elbow's flexion output add to its pronation
/// output) and cannot hold the pronation against BRD's and the passive
/// supination. The forearm sags until PT at full activation holds it
/// (0.9375 rad with the upper arm raised 45°).
fn literal_paper_where_pronation_cannot_be_held(shoulder_flexion: f64) -> (Parameters, Inputs) {
    let mut p = Parameters::default();
    p.controller_mode = activearm::model::ControllerMode::Paper;
    p.pid_derivative_filter = false;
    p.pid_anti_windup = false;
    p.pid_elbow.kp = 13.6;
    p.pid_elbow.ki = 0.682;
    p.pid_elbow.kd = 0.951;
    p.pid_forearm.kp = 40.0;
    p.pid_forearm.ki = 1.49;
    p.pid_forearm.kd = 0.141;
    p.neural_delay = 0.05;
    p.elbow_angle_start = 2.2;
    p.forearm_angle_start = 1.0;
    let inputs = Inputs {
        shoulder_flexion,
        cocontraction: 0.5,
        ..Inputs::holding(2.2, 1.0)
    };
    (p, inputs)
}

#[test]
fn gains_are_analysed_where_an_unheld_start_comes_to_rest() {
    // Analysed at the start, which is no equilibrium (the forearm
    // accelerates), every candidate showed the neutral mode of the wound-up
    // forearm integral (growing at 1e-5 1/s by the analysis), the search
    // chose by that noise, and the grid's pulse grew into a 0.5 rad swing
    // of both joints (before the resolution rule below). Analysed where
    // the forearm comes to rest, without the decoupled integral, the
    // chosen gains read as decaying (at the start as neutral, 2e-4 1/s).
    let (p, inputs) = literal_paper_where_pronation_cannot_be_held(std::f64::consts::FRAC_PI_4);
    let arm = Arm::initialized(p, inputs, 0.0).unwrap();
    let growth = arm.feedback_scale().growth_rate;
    // Not growing by more than the analysis resolves. Its sign below that
    // is noise: a refit of PT's path without its ~1e-14 mixed terms (a
    // 1e-13 m change of its moment arms) read these same gains at the same
    // rest posture as growing at 2.4e-4 1/s instead of decaying at 7.9e-3,
    // which is what analysing the start reads too. Since the resolution
    // rule ranks such gains by their oscillations, this posture no longer
    // tells the rest posture's analysis from the start's (with the search
    // switched off this test passes too); it asserts the rest posture, the
    // pulse dying out and the arm coming to rest there.
    assert!(
        growth < GROWTH_RESOLUTION,
        "the chosen gains grow at {growth} 1/s"
    );
    let rest = arm.rest_posture().unwrap().expect("the start is not held");
    let (elbow, forearm) = (rest.elbow_angle, rest.forearm_angle);
    assert!((elbow - 2.2).abs() < 1e-9, "elbow {elbow}");
    assert!((0.9..0.97).contains(&forearm), "pronation {forearm}");
    assert!(!rest.at_range_end);
    let (elbow_swing, forearm_swing) = swing_after_the_grids_pulse(arm.clone());
    assert!(
        elbow_swing <= 0.005 && forearm_swing <= 0.005,
        "peak-to-peak after 1.5 s: elbow {elbow_swing:.4}, pronation {forearm_swing:.4} rad"
    );
    // And it comes to rest there.
    let mut resting = arm;
    resting.advance(1.5).unwrap();
    let o = resting.outputs();
    assert!(
        (o.forearm_angle - forearm).abs() < 2e-3,
        "{} against {forearm}",
        o.forearm_angle
    );
    // A held start has no other rest posture.
    let held = Arm::initialized(Parameters::default(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
    assert_eq!(held.rest_posture().unwrap(), None);
}

#[test]
fn an_unheld_start_is_warned_about_naming_where_the_arm_comes_to_rest() {
    let (p, inputs) = literal_paper_where_pronation_cannot_be_held(std::f64::consts::FRAC_PI_4);
    let fmu = Fmu::new();
    assert_eq!(fmu.set_integer("controller.mode", 1), fmi2Status::fmi2OK);
    for (name, value) in [
        ("pid.elbow.kp", p.pid_elbow.kp),
        ("pid.elbow.ki", p.pid_elbow.ki),
        ("pid.elbow.kd", p.pid_elbow.kd),
        ("pid.forearm.kp", p.pid_forearm.kp),
        ("pid.forearm.ki", p.pid_forearm.ki),
        ("pid.forearm.kd", p.pid_forearm.kd),
        ("neural_delay", p.neural_delay),
        ("elbow.angle_start", 2.2),
        ("forearm.angle_start", 1.0),
        ("elbow.target", 2.2),
        ("forearm.target", 1.0),
        ("shoulder.flexion", inputs.shoulder_flexion),
        ("cocontraction", 0.5),
    ] {
        assert_eq!(fmu.set_real(name, value), fmi2Status::fmi2OK, "{name}");
    }
    for name in ["pid.derivative_filter", "pid.anti_windup"] {
        assert_eq!(fmu.set_boolean(name, false), fmi2Status::fmi2OK, "{name}");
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
                "cannot hold the start posture",
                "PT",
                "pronation 0.93",
                "where it is held",
            ]
        ),
        "{:?}",
        fmu.log.entries()
    );
    // The default start is held: no such warning.
    let quiet = Fmu::new();
    quiet.initialize_allowing_instability();
    assert!(!quiet
        .log
        .has(fmi2Status::fmi2Warning, &["cannot hold the start posture"]));
}

#[test]
fn gains_the_analysis_cannot_tell_from_neutral_are_ranked_by_their_oscillations() {
    // The same with the upper arm raised 90°: even where the forearm comes
    // to rest, every candidate reads as growing at 1e-5 to 3e-4 1/s (the
    // describing functions couple the wound-up integral weakly), far below
    // what the analysis resolves. Ranked by that, the search kept gains
    // whose elbow swing the pulse grew to 0.5 rad; ranked by how fast their
    // oscillations die out, as a hold that decays too slowly is, it picks
    // gains that hold.
    let (p, inputs) = literal_paper_where_pronation_cannot_be_held(std::f64::consts::FRAC_PI_2);
    let arm = Arm::initialized(p, inputs, 0.0).unwrap();
    let growth = arm.feedback_scale().growth_rate;
    assert!(growth.abs() < GROWTH_RESOLUTION, "growth {growth} 1/s");
    let (elbow, forearm) = swing_after_the_grids_pulse(arm);
    assert!(
        elbow <= 0.005 && forearm <= 0.005,
        "peak-to-peak after 1.5 s: elbow {elbow:.4}, pronation {forearm:.4} rad"
    );
}

#[test]
fn a_pd_controller_is_not_searched_for_a_rest_posture() {
    // Paper mode without integral action holding 1 kg at 1.2 rad: its PID
    // output is 0 at the start (no error), so the start accelerates, but
    // it comes to rest at an offset where kp times the error holds the
    // load, which the search (for a held angle with the output at rest)
    // does not model: no rest posture is claimed.
    let mut p = Parameters::default();
    p.controller_mode = activearm::model::ControllerMode::Paper;
    p.activation_dynamics_enabled = false;
    p.neural_delay = 0.0;
    p.controller_adapt_gains = false;
    p.pid_elbow.ki = 0.0;
    p.pid_forearm.ki = 0.0;
    p.hand_payload_mass = 1.0;
    p.elbow_angle_start = 1.2;
    let mut arm = Arm::initialized(p, Inputs::holding(1.2, 0.0), 0.0).unwrap();
    assert_eq!(arm.rest_posture().unwrap(), None);
    arm.advance(0.2).unwrap();
    let sag = (arm.outputs().elbow_angle - 1.2).abs();
    assert!(sag > 1e-3, "the start is held: moved {sag:.2e} rad");
}

#[test]
fn human_mode_warns_of_an_unheld_start_without_claiming_a_rest_posture() {
    // 20 kg at 90°: beyond the flexors' strength. Human mode's settling is
    // no fixed point where its voluntary command bends at the soft limit,
    // so the posture a search finds held (0.46 rad) is not where the arm
    // goes (full extension): no rest posture is claimed, but the start is
    // warned about.
    let mut p = Parameters::default();
    p.hand_payload_mass = 20.0;
    p.elbow_angle_start = 1.57;
    let arm = Arm::initialized(p, Inputs::holding(1.57, 0.0), 0.0).unwrap();
    assert!(!arm.holds_start().unwrap());
    assert_eq!(arm.rest_posture().unwrap(), None);
    let fmu = Fmu::new();
    for (name, value) in [
        ("hand.payload_mass", 20.0),
        ("elbow.angle_start", 1.57),
        ("elbow.target", 1.57),
    ] {
        assert_eq!(fmu.set_real(name, value), fmi2Status::fmi2OK, "{name}");
    }
    fmu.initialize_allowing_instability();
    assert!(
        fmu.log.has(
            fmi2Status::fmi2Warning,
            &["cannot hold the start posture", "moves away from it"]
        ),
        "{:?}",
        fmu.log.entries()
    );
    let held = Arm::initialized(Parameters::default(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
    assert!(held.holds_start().unwrap());
}
