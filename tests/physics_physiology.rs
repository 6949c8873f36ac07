//! The physiological parts of the controller: the start at rest, the neural
//! delay as a pure transport delay (latency), the stability analysis of the
//! closed loop against simulation, the paper's literal PID, and exact
//! snapshots of an arm whose delay line is full.
// Tests change a few fields of the default set: clearer as assignments.
#![allow(clippy::field_reassign_with_default)]

mod common;

use std::f64::consts::FRAC_PI_2;

use activearm::model::delay_line::{Command, DelayLine};
use activearm::model::stability::analyse;
use activearm::model::{Arm, ControllerMode, Inputs, MuscleId, Parameters, State, MUSCLE_COUNT};

/// Peak-to-peak of `values`.
fn peak_to_peak(values: &[f64]) -> f64 {
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    max - min
}

/// The state's bits, for bit-for-bit comparisons (`==` on f64 would take
/// −0 for 0).
fn state_bits(state: &State) -> Vec<u8> {
    postcard::to_stdvec(state).unwrap()
}

// ------------------------------------------------------------ start at rest

/// How far an arm moved from its start.
struct Drift {
    /// Largest motion of either angle (rad).
    angle: f64,
    /// Largest change of any activation output (1).
    activation: f64,
    /// Largest angular acceleration at the start (rad/s²).
    start_acceleration: f64,
}

/// The drift over the first 0.5 s (1 ms steps) of an arm started at
/// (`elbow`, `forearm`) with its targets there and the given co-contraction
/// and loads (present from the start).
fn start_drift(
    base: &Parameters,
    elbow: f64,
    forearm: f64,
    cocontraction: f64,
    loaded: bool,
) -> Drift {
    let mut p = base.clone();
    p.elbow_angle_start = elbow;
    p.forearm_angle_start = forearm;
    let mut inputs = Inputs {
        cocontraction,
        ..Inputs::holding(elbow, forearm)
    };
    if loaded {
        inputs.hand_force = [0.0, 0.0, -5.0];
        inputs.shoulder_acceleration = [-3.0, 0.0, 0.0];
    }
    let mut arm = Arm::initialized(p, inputs, 0.0).expect("valid set-up");
    let start = *arm.outputs();
    let rate = arm.rates(arm.time(), arm.state(), None);
    let mut drift = Drift {
        angle: 0.0,
        activation: 0.0,
        start_acceleration: rate.elbow_velocity.abs().max(rate.forearm_velocity.abs()),
    };
    for _ in 0..500 {
        arm.advance(1e-3).expect("finite step");
        let o = arm.outputs();
        drift.angle = drift
            .angle
            .max((o.elbow_angle - elbow).abs())
            .max((o.forearm_angle - forearm).abs());
        for m in 0..MUSCLE_COUNT {
            drift.activation = drift
                .activation
                .max((o.activation[m] - start.activation[m]).abs());
        }
    }
    drift
}

/// Every start posture, co-contraction and load case of one configuration
/// stays at rest. A failure lists the cases, each with the largest rate of
/// the velocities at the start (0 at an exact equilibrium: a case that
/// starts there and still moves has an unstable hold).
fn starts_at_rest(mode: ControllerMode, activation_dynamics_enabled: bool, neural_delay: f64) {
    let mut p = Parameters::default();
    p.controller_mode = mode;
    p.activation_dynamics_enabled = activation_dynamics_enabled;
    p.neural_delay = neural_delay;
    let mut failures = Vec::new();
    for elbow in [0.3, 1.2, 2.0] {
        for forearm in [-0.5, 0.5] {
            for cocontraction in [0.0, 0.3] {
                for loaded in [false, true] {
                    let drift = start_drift(&p, elbow, forearm, cocontraction, loaded);
                    if !(drift.angle <= 1e-4 && drift.activation <= 0.01) {
                        failures.push(format!(
                            "posture ({elbow}, {forearm}), co-contraction {cocontraction}, \
                             loads {loaded}: angles move {:.2e} rad, activations {:.2e} \
                             (start accelerations {:.1e} rad/s²)",
                            drift.angle, drift.activation, drift.start_acceleration
                        ));
                    }
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{mode:?}, activation dynamics {activation_dynamics_enabled}, delay {neural_delay} s: \
         {} of 24 cases leave rest:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn paper_mode_starts_at_rest() {
    starts_at_rest(ControllerMode::Paper, false, 0.0);
}

#[test]
fn paper_mode_with_activation_dynamics_starts_at_rest() {
    starts_at_rest(ControllerMode::Paper, true, 0.0);
}

#[test]
fn paper_mode_with_a_neural_delay_starts_at_rest() {
    starts_at_rest(ControllerMode::Paper, false, 0.025);
}

#[test]
fn paper_mode_with_activation_dynamics_and_a_neural_delay_starts_at_rest() {
    starts_at_rest(ControllerMode::Paper, true, 0.025);
}

#[test]
fn human_mode_without_activation_dynamics_or_delay_starts_at_rest() {
    starts_at_rest(ControllerMode::Human, false, 0.0);
}

#[test]
fn human_mode_without_activation_dynamics_starts_at_rest() {
    starts_at_rest(ControllerMode::Human, false, 0.025);
}

#[test]
fn human_mode_without_delay_starts_at_rest() {
    starts_at_rest(ControllerMode::Human, true, 0.0);
}

#[test]
fn human_mode_starts_at_rest() {
    starts_at_rest(ControllerMode::Human, true, 0.025);
}

/// Paper mode behind physiology (activation dynamics, 25 ms delay) at the
/// pronated forearm, elbow 2.2 rad, 2 kg and co-contraction 0.2: the hold
/// takes PT to full activation and the forearm PID's output to its bound
/// (+1). The settled integral keeps the output there, so the forearm stays
/// within 0.01 rad of its start. Restarted from 0 (as the settling did
/// before), the output was 0 from the start, the muscles got that once the
/// delay had passed, and the forearm dropped 0.5 rad.
#[test]
fn paper_mode_holds_a_start_that_takes_a_pid_output_to_its_bound() {
    let mut p = Parameters::default();
    p.controller_mode = ControllerMode::Paper;
    p.activation_dynamics_enabled = true;
    p.neural_delay = 0.025;
    p.elbow_angle_start = 2.2;
    p.forearm_angle_start = 1.0;
    p.hand_payload_mass = 2.0;
    let inputs = Inputs {
        cocontraction: 0.2,
        ..Inputs::holding(2.2, 1.0)
    };
    let mut arm = Arm::initialized(p, inputs, 0.0).expect("valid set-up");
    let output = arm.outputs().controller_forearm_output;
    assert!(
        output >= 1.0 - 1e-12,
        "the settled forearm output is {output}, not at its bound (+1) where the hold takes it"
    );
    let mut forearm_drift: f64 = 0.0;
    for _ in 0..1000 {
        arm.advance(1e-3).expect("finite step");
        forearm_drift = forearm_drift.max((arm.outputs().forearm_angle - 1.0).abs());
    }
    assert!(
        forearm_drift <= 0.01,
        "the forearm moved {forearm_drift:.3e} rad from its start"
    );
}

/// Human mode (the default) behind a 50 ms delay at the three postures the
/// stability grid missed until the pronator relief reached BRD and used
/// PT's uncapped demand: elbow 2.2 rad, pronation +1 rad, (shoulder π/2, no
/// payload, co-contraction 0 and 0.5) and (shoulder 0, 2 kg, co-contraction
/// 0.5). The hold keeps PT below the voluntary command's soft limit, so the
/// arm starts at rest: with PT at that limit (0.85) the forearm sagged
/// 36 mrad in the first 50 ms and then swung at 4 Hz; with the relief on
/// the capped demand only, PT stayed at full activation at the 2 kg pose.
#[test]
fn human_mode_holds_a_pronated_forearm_at_full_flexion_behind_a_long_delay() {
    let pt = MuscleId::PT.index();
    for (shoulder, payload, cocontraction) in [
        (FRAC_PI_2, 0.0, 0.0),
        (FRAC_PI_2, 0.0, 0.5),
        (0.0, 2.0, 0.5),
    ] {
        let mut p = Parameters::default();
        p.neural_delay = 0.05;
        p.elbow_angle_start = 2.2;
        p.forearm_angle_start = 1.0;
        p.hand_payload_mass = payload;
        let inputs = Inputs {
            cocontraction,
            shoulder_flexion: shoulder,
            ..Inputs::holding(2.2, 1.0)
        };
        let mut arm = Arm::initialized(p, inputs, 0.0).expect("valid set-up");
        let start_pt = arm.outputs().activation[pt];
        assert!(
            start_pt < 0.75,
            "PT holds at {start_pt:.3} (shoulder {shoulder}, {payload} kg, co-contraction {cocontraction})"
        );
        let mut drift: f64 = 0.0;
        for _ in 0..1500 {
            arm.advance(1e-3).expect("finite step");
            let o = arm.outputs();
            drift = drift
                .max((o.elbow_angle - 2.2).abs())
                .max((o.forearm_angle - 1.0).abs());
        }
        assert!(
            drift <= 1e-4,
            "the angles moved {drift:.3e} rad (shoulder {shoulder}, {payload} kg, co-contraction {cocontraction})"
        );
    }
}

// ------------------------------------------------------------------ latency

/// Activation outputs of the default (human) configuration at elbow 90°
/// with `neural_delay`, sampled every solver step from `change_time`
/// − 0.01 s to `change_time` + delay + 0.05 s; with `moment`, the hand
/// moment about y steps to it at `change_time`. (time, activations).
fn activations_around_a_moment_step(
    neural_delay: f64,
    change_time: f64,
    moment: Option<f64>,
) -> Vec<(f64, [f64; MUSCLE_COUNT])> {
    let mut p = Parameters::default();
    p.elbow_angle_start = FRAC_PI_2;
    p.neural_delay = neural_delay;
    let step = p.solver_step_size;
    let mut arm = Arm::initialized(p, Inputs::holding(FRAC_PI_2, 0.0), 0.0).unwrap();
    let start = (change_time - 0.01).max(0.0);
    if start > 0.0 {
        arm.advance(start).unwrap();
    }
    let end = change_time + neural_delay + 0.05;
    let mut samples = vec![(arm.time(), arm.outputs().activation)];
    while arm.time() < end - 1e-12 {
        if let Some(moment) = moment {
            if (arm.time() - change_time).abs() < 1e-9 {
                let mut inputs = *arm.inputs();
                inputs.hand_moment[1] = moment;
                arm.set_inputs(inputs).unwrap();
            }
        }
        arm.advance(step).unwrap();
        samples.push((arm.time(), arm.outputs().activation));
    }
    samples
}

/// The step's effect on the activations, against the same run without the
/// step: the largest difference before `change_time` + delay, and the
/// largest within 0.05 s after. (Against the twin, not against the value at
/// the change: the arm at rest may creep by far less than the start-at-rest
/// tests allow, which is no reaction to the step.)
fn latency(neural_delay: f64, change_time: f64) -> (f64, f64) {
    let stepped = activations_around_a_moment_step(neural_delay, change_time, Some(-1.0));
    let unstepped = activations_around_a_moment_step(neural_delay, change_time, None);
    assert_eq!(stepped.len(), unstepped.len());
    let (mut before, mut after) = (0.0_f64, 0.0_f64);
    for ((t, a), (t_twin, twin)) in stepped.iter().zip(&unstepped) {
        assert_eq!(t, t_twin);
        for m in 0..MUSCLE_COUNT {
            let difference = (a[m] - twin[m]).abs();
            if *t < change_time + neural_delay - 1e-9 {
                before = before.max(difference);
            } else {
                after = after.max(difference);
            }
        }
    }
    (before, after)
}

#[test]
fn a_load_step_reaches_the_muscles_one_neural_delay_later() {
    for neural_delay in [0.02, 0.04] {
        let (before, after) = latency(neural_delay, 0.5);
        assert!(
            before <= 1e-9,
            "delay {neural_delay}: the activations move by {before:.3e} before the delay"
        );
        assert!(
            after > 1e-4,
            "delay {neural_delay}: no reaction within 50 ms after the delay ({after:.3e})"
        );
    }
}

#[test]
fn a_load_step_at_the_start_time_reaches_the_muscles_one_neural_delay_later() {
    // The start's settled command stands for all of the past: a change right
    // at the start must not replace it.
    for neural_delay in [0.02, 0.04] {
        let (before, after) = latency(neural_delay, 0.0);
        assert!(
            before <= 1e-9,
            "delay {neural_delay}: the activations move by {before:.3e} before the delay"
        );
        assert!(
            after > 1e-4,
            "delay {neural_delay}: no reaction ({after:.3e})"
        );
    }
}

/// Activation outputs every solver step over the first `duration` of an
/// arm started at rest at 0.2 rad, its elbow target set to `target` at the
/// start time.
fn activations_after_a_start_target(
    mode: ControllerMode,
    target: f64,
    duration: f64,
) -> Vec<(f64, [f64; MUSCLE_COUNT])> {
    let mut p = Parameters::default();
    p.controller_mode = mode;
    let step = p.solver_step_size;
    let mut arm = Arm::initialized(p, Inputs::holding(0.2, 0.0), 0.0).unwrap();
    arm.set_inputs(Inputs::holding(target, 0.0)).unwrap();
    let mut samples = Vec::new();
    while arm.time() < duration - 1e-12 {
        arm.advance(step).unwrap();
        samples.push((arm.time(), arm.outputs().activation));
    }
    samples
}

#[test]
fn a_target_step_at_the_start_time_reaches_the_muscles_one_neural_delay_later() {
    // The start's settled command stands for all of the past: a new command
    // at the start time must not replace it.
    let mut failures = Vec::new();
    for mode in [ControllerMode::Paper, ControllerMode::Human] {
        let delay = Parameters::default().neural_delay;
        let duration = delay + 0.03;
        let stepped = activations_after_a_start_target(mode, 1.8, duration);
        let unstepped = activations_after_a_start_target(mode, 0.2, duration);
        let (mut before, mut after) = (0.0_f64, 0.0_f64);
        for ((t, a), (_, twin)) in stepped.iter().zip(&unstepped) {
            for m in 0..MUSCLE_COUNT {
                let difference = (a[m] - twin[m]).abs();
                if *t < delay - 1e-9 {
                    before = before.max(difference);
                } else {
                    after = after.max(difference);
                }
            }
        }
        if before > 1e-9 {
            failures.push(format!(
                "{mode:?}: the activations move by {before:.3e} before the {delay} s delay"
            ));
        }
        if after <= 1e-2 {
            failures.push(format!("{mode:?}: no reaction ({after:.3e})"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("; "));
}

// --------------------------------------------------------------- pure delay

fn command(value: f64) -> Command {
    Command {
        excitation: [value; MUSCLE_COUNT],
        model_angles: [value, 2.0 * value],
        model_velocities: [-value, 0.5 * value],
    }
}

#[test]
fn the_delay_line_returns_a_recorded_step_exactly_one_delay_later() {
    let (step, delay) = (0.00025, 0.025);
    let mut line = DelayLine::settled(0.0, command(0.1), 256);
    // 0.1 up to 10 steps, then 0.7 from 11 steps on.
    for k in 1..=200 {
        let value = if k <= 10 { 0.1 } else { 0.7 };
        line.record(k as f64 * step, command(value));
    }
    assert!(line.is_valid());
    // Nothing of the step before the delay, all of it one delay later
    // (exactly, between records of the same value; at a record's own time
    // to rounding, as t − delay is rounded).
    assert_eq!(line.at(-1.0, delay), command(0.1), "the settled past");
    for k in 0..=10 {
        let t = k as f64 * step + delay;
        assert_eq!(line.at(t - 1e-9, delay), command(0.1), "at {t}");
        let at_record = line.at(t, delay).excitation[0];
        assert!((at_record - 0.1).abs() < 1e-12, "at {t}: {at_record}");
    }
    for k in 11..=200 {
        let t = k as f64 * step + delay;
        assert_eq!(line.at(t + 1e-9, delay), command(0.7), "at {t}");
        let at_record = line.at(t, delay).excitation[0];
        assert!((at_record - 0.7).abs() < 1e-12, "at {t}: {at_record}");
    }
    // Between the two records, the line is linear.
    let middle = line.at(10.5 * step + delay, delay);
    assert!((middle.excitation[0] - 0.4).abs() < 1e-9, "{middle:?}");
    assert!((middle.model_angles[1] - 0.8).abs() < 1e-9, "{middle:?}");
}

#[test]
fn without_activation_dynamics_the_muscles_get_the_command_of_one_delay_ago() {
    for mode in [ControllerMode::Paper, ControllerMode::Human] {
        let mut p = Parameters::default();
        p.controller_mode = mode;
        p.activation_dynamics_enabled = false;
        let step = p.solver_step_size;
        let lag = (p.neural_delay / step).round() as usize;
        assert!(lag > 10, "the delay spans {lag} steps");
        let mut arm = Arm::initialized(p, Inputs::holding(0.3, 0.0), 0.0).unwrap();
        arm.advance(0.01).unwrap();
        let settled = arm.outputs().excitation;
        arm.set_inputs(Inputs::holding(1.2, 0.3)).unwrap();
        // Excitation and activation at every grid point.
        let mut samples = Vec::new();
        for _ in 0..(3 * lag) {
            arm.advance(step).unwrap();
            let o = arm.outputs();
            samples.push((o.excitation, o.activation));
        }
        let mut largest_change = 0.0_f64;
        for k in lag..samples.len() {
            let (sent, _) = samples[k - lag];
            let (_, arrived) = samples[k];
            for m in 0..MUSCLE_COUNT {
                assert!(
                    (arrived[m] - sent[m]).abs() < 1e-12,
                    "{mode:?}, muscle {m}, step {k}: arrived {} sent {}",
                    arrived[m],
                    sent[m]
                );
                largest_change = largest_change.max((sent[m] - settled[m]).abs());
            }
        }
        assert!(largest_change > 0.05, "{mode:?}: the command hardly moved");
    }
}

// -------------------------------------------------------- stability analysis

/// Peak-to-peak of the elbow angle over [0, 1 s] and [2 s, 3 s] after a
/// kick of 0.01 rad/s, in 1 ms steps.
fn kicked_peak_to_peak(arm: &mut Arm) -> (f64, f64) {
    let mut state = *arm.state();
    state.elbow_velocity += 0.01;
    arm.set_state(state).unwrap();
    let mut angles = Vec::with_capacity(3000);
    for _ in 0..3000 {
        arm.advance(1e-3).expect("finite step");
        angles.push(arm.state().elbow_angle);
    }
    (peak_to_peak(&angles[..1000]), peak_to_peak(&angles[2000..]))
}

#[test]
fn the_default_hold_is_stable_by_analysis_and_by_simulation() {
    let mut p = Parameters::default();
    p.elbow_angle_start = 1.2;
    let mut arm = common::arm(p);
    let growth = analyse(&arm).growth_rate;
    assert!(growth < 0.0, "growth rate {growth} 1/s");
    let (early, late) = kicked_peak_to_peak(&mut arm);
    assert!(
        late < 0.1 * early,
        "the kick does not die out: peak-to-peak {early:.3e} then {late:.3e} rad"
    );
}

#[test]
fn a_delayed_paper_loop_with_high_gains_is_unstable_by_analysis_and_by_simulation() {
    let mut p = Parameters::default();
    p.controller_mode = ControllerMode::Paper;
    p.activation_dynamics_enabled = true;
    p.neural_delay = 0.05;
    p.elbow_angle_start = 1.2;
    for gains in [&mut p.pid_elbow, &mut p.pid_forearm] {
        gains.kp *= 10.0;
        gains.ki *= 10.0;
        gains.kd *= 10.0;
    }
    let mut arm = common::arm(p);
    let growth = analyse(&arm).growth_rate;
    assert!(growth > 1.0, "growth rate {growth} 1/s");
    // The kick's own displacement is about 0.01 rad/s · 0.05 s = 5e-4 rad:
    // 0.1 rad peak-to-peak two seconds later is a 200-fold growth.
    let (early, late) = kicked_peak_to_peak(&mut arm);
    assert!(
        late > 0.1,
        "no growing oscillation: peak-to-peak {early:.3e} then {late:.3e} rad"
    );
}

// ------------------------------------------------------ the paper's literal PID

/// The elbow angle every 1 ms over 1 s of the paper's fast flexion (target
/// 0.2 → 1.8 rad at 0.1 s) in the paper's configuration.
fn paper_flexion(derivative_filter: bool, anti_windup: bool) -> Vec<f64> {
    let mut p = Parameters::default();
    p.controller_mode = ControllerMode::Paper;
    p.activation_dynamics_enabled = false;
    p.neural_delay = 0.0;
    p.pid_derivative_filter = derivative_filter;
    p.pid_anti_windup = anti_windup;
    let mut arm = Arm::initialized(p, Inputs::holding(0.2, 0.0), 0.0).unwrap();
    let mut angles = Vec::with_capacity(1000);
    for k in 0..1000 {
        if k == 100 {
            arm.set_inputs(Inputs::holding(1.8, 0.0)).unwrap();
        }
        arm.advance(1e-3).expect("finite step");
        let o = arm.outputs();
        assert!(
            o.is_finite(),
            "filter {derivative_filter}, anti-windup {anti_windup}"
        );
        angles.push(o.elbow_angle);
    }
    angles
}

#[test]
fn the_papers_plain_pid_runs_and_differs_from_the_filtered_one() {
    let literal = paper_flexion(false, false);
    let filtered = paper_flexion(true, true);
    // Both make the flexion.
    for (label, angles) in [("literal", &literal), ("filtered", &filtered)] {
        let peak = angles.iter().copied().fold(f64::MIN, f64::max);
        assert!(peak > 1.5, "{label}: peak {peak}");
    }
    let difference = literal
        .iter()
        .zip(&filtered)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(difference > 1e-3, "largest difference {difference:.3e} rad");
    // Each addition alone changes the motion too.
    for (filter, windup) in [(true, false), (false, true)] {
        let one = paper_flexion(filter, windup);
        assert_ne!(one, filtered, "filter {filter}, anti-windup {windup}");
        assert_ne!(one, literal, "filter {filter}, anti-windup {windup}");
    }
}

// ---------------------------------------------------------------- snapshots

#[test]
fn a_restored_snapshot_continues_bit_for_bit() {
    let mut arm = common::arm(Parameters::default());
    arm.set_inputs(Inputs {
        cocontraction: 0.1,
        hand_force: [0.0, 0.0, -2.0],
        ..Inputs::holding(1.0, 0.3)
    })
    .unwrap();
    // 0.3 s, ending between grid points (the anchor lies behind the time).
    arm.advance(0.3 + 0.4 * arm.parameters().solver_step_size)
        .unwrap();
    let snapshot = arm.snapshot();
    assert!(snapshot.delay_line.len() > 10, "the line is full");
    assert!(snapshot.anchor_time < snapshot.time);
    // Restored directly and through the serialized form an FMU state holds.
    let mut direct = Arm::from_snapshot(snapshot.clone()).unwrap();
    let bytes = postcard::to_stdvec(&snapshot).unwrap();
    let mut serialized = Arm::from_snapshot(postcard::from_bytes(&bytes).unwrap()).unwrap();
    assert_eq!(*direct.outputs(), *arm.outputs());
    for _ in 0..300 {
        arm.advance(1e-3).unwrap();
        direct.advance(1e-3).unwrap();
        serialized.advance(1e-3).unwrap();
    }
    assert_eq!(state_bits(direct.state()), state_bits(arm.state()));
    assert_eq!(state_bits(serialized.state()), state_bits(arm.state()));
    // (Bytes: a snapshot may hold NaN, e.g. a growth rate not analysed.)
    let snapshot_bytes = |a: &Arm| postcard::to_stdvec(&a.snapshot()).unwrap();
    assert_eq!(snapshot_bytes(&direct), snapshot_bytes(&arm));
    assert_eq!(snapshot_bytes(&serialized), snapshot_bytes(&arm));
    assert_eq!(*direct.outputs(), *arm.outputs());
    assert!(
        (arm.state().elbow_angle - snapshot.state.elbow_angle).abs() > 1e-3,
        "the arm moved after the snapshot"
    );
}
