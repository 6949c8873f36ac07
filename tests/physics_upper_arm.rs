//! The moving upper arm (`shoulder.flexion` with its rate and acceleration
//! as inputs, issue 12): the motion continues between communication
//! points, the forearm feels the rotation's inertial loads and the
//! biarticular muscles follow the shoulder. The momentum balance with a
//! rotating upper arm is in physics_reaction.rs.

mod common;

use activearm::model::joint::PassiveJoint;
use activearm::model::muscle::{muscle_force, muscles_at_shoulder_flexion, MuscleId};
use activearm::model::upper_arm::UpperArmMotion;
use activearm::model::{Arm, Inputs, Parameters, GRAVITY};
use common::passive_parameters;

/// The upper arm raised from hanging at constant acceleration for 0.5 s,
/// then slowed to rest over the next 0.5 s: 0 → 0.75 rad (a reach to the
/// wheel), as (angle, rate, acceleration) at a time (s).
fn raising(time: f64) -> UpperArmMotion {
    let (a, half) = (3.0, 0.5);
    if time < half {
        UpperArmMotion {
            flexion: 0.5 * a * time * time,
            flexion_velocity: a * time,
            flexion_acceleration: a,
        }
    } else {
        let t = (time - half).min(half);
        UpperArmMotion {
            flexion: 0.5 * a * half * half + a * half * t - 0.5 * a * t * t,
            flexion_velocity: a * (half - t),
            flexion_acceleration: if time < 2.0 * half { -a } else { 0.0 },
        }
    }
}

/// Elbow and pronation angles every 10 ms over 1.5 s, the host setting the
/// upper arm's motion every `host_step` (s).
fn held_elbow_while_raising(parameters: &Parameters, host_step: f64) -> Vec<(f64, f64)> {
    let hold = Inputs::holding(1.4, 0.0);
    let mut arm = Arm::initialized(parameters.clone(), hold, 0.0).unwrap();
    let per_sample = (0.01 / host_step).round() as usize;
    let mut angles = Vec::new();
    for k in 0..150 * per_sample {
        let time = k as f64 * host_step;
        arm.set_inputs(hold.with_upper_arm(raising(time))).unwrap();
        arm.advance(host_step).unwrap();
        if (k + 1) % per_sample == 0 {
            let o = arm.outputs();
            angles.push((o.elbow_angle, o.forearm_angle));
        }
    }
    angles
}

#[test]
fn the_upper_arms_motion_continues_between_communication_points() {
    // The raise is quadratic in time piece by piece, so a host that sets it
    // every 1 ms or every 10 ms (the model continuing it in between) drives
    // the same motion: the same angles (within the host-step independence
    // of physics_control.rs: each input change is a restart of the delay
    // line's record).
    let p = Parameters {
        elbow_angle_start: 1.4,
        ..Parameters::default()
    };
    let fine = held_elbow_while_raising(&p, 1e-3);
    let coarse = held_elbow_while_raising(&p, 1e-2);
    for (k, (a, b)) in fine.iter().zip(&coarse).enumerate() {
        assert!(
            (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6,
            "sample {k}: {a:?} vs {b:?}"
        );
    }
    // And the arm keeps the elbow near its target through the raise (the
    // internal model follows gravity's turn, feedback the inertial load).
    let worst = fine
        .iter()
        .map(|(elbow, _)| (elbow - 1.4).abs())
        .fold(0.0, f64::max);
    println!("elbow deviation during the raise: {worst:.4} rad");
    assert!(worst > 1e-3 && worst < 0.1, "elbow deviation {worst} rad");
}

#[test]
fn a_turning_upper_arm_leaves_the_forearm_behind() {
    // Muscles off, lossless joints, the upper arm hanging and turning
    // forward (2 rad/s, 4 rad/s²), the elbow at 0.3 rad, the forearm
    // pronated 0.5 rad (the flat hand makes the elbow's inertia depend on
    // it): the forearm's absolute flexion ψ = q + θe answers only to gravity
    // and to the elbow centre's acceleration (L·q̈ forward, L·q̇² up the
    // upper arm: a d'Alembert load on the centre of mass), and the
    // pronation to the centrifugal term of ψ̇. The model's rates equal
    // these equations written out; the elbow opens as the upper arm swings
    // ahead of the forearm.
    let mut p = passive_parameters();
    p.elbow_angle_start = 0.3;
    p.forearm_angle_start = 0.5;
    let start = Inputs::holding(0.3, 0.5);
    let mut arm = Arm::initialized(p, start, 0.0).unwrap();
    let physics = arm.physics().clone();
    let lossless = |joint: PassiveJoint| PassiveJoint {
        damping: 0.0,
        friction_moment: 0.0,
        ..joint
    };
    let (elbow_joint, forearm_joint) = (
        lossless(physics.elbow_joint),
        lossless(physics.forearm_joint),
    );
    arm.set_joints(elbow_joint, forearm_joint);
    let (rate, acceleration) = (2.0, 4.0);
    let turning = UpperArmMotion {
        flexion: 0.0,
        flexion_velocity: rate,
        flexion_acceleration: acceleration,
    };
    arm.set_inputs(start.with_upper_arm(turning)).unwrap();
    let (elbow_before, forearm) = (arm.state().elbow_angle, arm.state().forearm_angle);
    let rates = arm.rates(arm.time(), arm.state(), None);
    let segments = physics.segments;
    let length = segments.upper_arm_length;
    // I(θp) = I_sym + ΔI·cos²θp, I′ = −2ΔI·sin θp·cos θp.
    let variation = segments.elbow_inertia_pronation_variation;
    let inertia = segments.elbow_inertia_axisymmetric + variation * forearm.cos().powi(2);
    let slope = -2.0 * variation * forearm.sin() * forearm.cos();
    let psi = elbow_before;
    // Effective gravity g − a_E = (−L·q̈, 0, −g − L·q̇²) along the hand's
    // direction of motion (cos ψ, 0, sin ψ).
    let generalised = segments.mass_moment
        * (-length * acceleration * psi.cos() - (GRAVITY + length * rate * rate) * psi.sin())
        + elbow_joint.moment(psi, 0.0);
    let expected_elbow = generalised / inertia - acceleration;
    let expected_forearm = (forearm_joint.moment(forearm, 0.0) + 0.5 * slope * rate * rate)
        / segments.forearm_axial_inertia;
    assert!(
        (rates.elbow_velocity - expected_elbow).abs() < 1e-9 * expected_elbow.abs(),
        "{} vs {expected_elbow}",
        rates.elbow_velocity
    );
    assert!(
        (rates.forearm_velocity - expected_forearm).abs() < 1e-9 * expected_forearm.abs(),
        "{} vs {expected_forearm}",
        rates.forearm_velocity
    );
    arm.advance(0.05).unwrap();
    // The model continued the turn: q = q̇·t + ½·q̈·t².
    let upper_arm = arm.upper_arm_at(arm.time());
    let expected_flexion = rate * 0.05 + 0.5 * acceleration * 0.05 * 0.05;
    assert!((upper_arm.flexion - expected_flexion).abs() < 1e-12);
    assert!(arm.state().elbow_angle < elbow_before);
}

#[test]
fn other_inputs_and_a_saved_state_leave_the_upper_arm_going() {
    // The host sets the upper arm's motion once, then changes only the
    // elbow target: the upper arm goes on from where it is, not from the
    // angle set. A snapshot taken mid-swing continues the same way.
    let hold = Inputs::holding(1.0, 0.0);
    let p = Parameters {
        elbow_angle_start: 1.0,
        ..Parameters::default()
    };
    let swing = UpperArmMotion {
        flexion: 0.0,
        flexion_velocity: 1.0,
        flexion_acceleration: 0.0,
    };
    let mut arm = Arm::initialized(p, hold.with_upper_arm(swing), 0.0).unwrap();
    arm.advance(0.3).unwrap();
    arm.set_inputs(Inputs::holding(1.2, 0.0).with_upper_arm(swing))
        .unwrap();
    let snapshot = arm.snapshot();
    arm.advance(0.2).unwrap();
    assert!((arm.upper_arm_at(arm.time()).flexion - 0.5).abs() < 1e-12);
    let mut restored = Arm::from_snapshot(snapshot).unwrap();
    restored.advance(0.2).unwrap();
    assert_eq!(restored.state(), arm.state());
    assert_eq!(
        restored.upper_arm_at(restored.time()),
        arm.upper_arm_at(arm.time())
    );
}

#[test]
fn the_biarticular_muscles_follow_the_shoulder_as_it_moves() {
    // Relaxed (active state 0, passive tension only) and still, the arm
    // raised by the input: the tension output of each muscle is that of the
    // muscle set taken at the raised shoulder (BIClong shorter, TRIlong
    // longer than hanging), and while the shoulder turns their speed adds
    // −r_s·q̇.
    let start = Inputs::holding(1.0, 0.0);
    let mut arm = Arm::initialized(Parameters::relaxed(1.0), start, 0.0).unwrap();
    let hanging = arm.outputs().force;
    let raised = UpperArmMotion::held(1.2);
    arm.set_inputs(start.with_upper_arm(raised)).unwrap();
    let state = *arm.state();
    let force = arm.outputs().force;
    let taken = muscles_at_shoulder_flexion(1.2);
    for muscle in &taken {
        let path = muscle.path().at(state.elbow_angle, state.forearm_angle);
        let velocity = -(path.elbow_moment_arm * state.elbow_velocity
            + path.forearm_moment_arm * state.forearm_velocity);
        let expected = muscle_force(muscle, 0.0, path.length, velocity, 1.0).tension;
        let m = muscle.id().index();
        assert!(
            (force[m] - expected).abs() <= 1e-12 * expected.abs().max(1.0),
            "{:?}: {} vs {expected}",
            muscle.id(),
            force[m]
        );
    }
    let (bic, tri) = (MuscleId::BIClong.index(), MuscleId::TRIlong.index());
    assert!(force[tri] > hanging[tri], "TRIlong lengthens");
    assert!(
        force[bic] < hanging[bic] || hanging[bic] == 0.0,
        "BIClong shortens"
    );
    // Active (the default's resting tone), TRIlong pulls harder while the
    // shoulder turns forward: it lengthens (r_s < 0), and its active force
    // rises on the force-velocity curve's eccentric side.
    let still = arm.physics().muscles()[MuscleId::TRIlong.index()];
    let r_s = still.shoulder_moment_arm_at(1.2);
    assert!(r_s < 0.0);
    let turning = Inputs {
        shoulder_flexion_velocity: 2.0,
        ..start.with_upper_arm(raised)
    };
    let mut fast =
        Arm::initialized(Parameters::default(), start.with_upper_arm(raised), 0.0).unwrap();
    let force_still = fast.outputs().force[MuscleId::TRIlong.index()];
    fast.set_inputs(turning).unwrap();
    let force_turning = fast.outputs().force[MuscleId::TRIlong.index()];
    assert!(
        force_turning > force_still,
        "{force_turning} vs {force_still}"
    );
}
