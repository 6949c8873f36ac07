//! The loads on the upper arm (`elbow.reaction.*`, issue 12): the momentum
//! balance of the forearm system along a simulated motion. With the
//! reaction R (on the upper arm, so −R on the forearm), gravity, the hand
//! loads and the elbow centre's acceleration a (the shoulder's, and the
//! upper arm's rotation about it):
//!   dp/dt + m·a           = −R_force + m·g + F_hand,
//!   dH_E/dt + m·r_c × a   = −R_moment + r_c × m·g + r_hand × F_hand + M_hand,
//! with p and H_E the linear and angular momentum relative to the elbow,
//! differentiated numerically along the run (the reaction uses the
//! accelerations of the equations of motion).

use activearm::model::dynamics::{forearm_axis, kinetic_energy};
use activearm::model::reaction::{momenta, ForearmMotion};
use activearm::model::upper_arm::UpperArmMotion;
use activearm::model::{Arm, Inputs, Parameters, GRAVITY};
use nalgebra::Vector3;

/// Output (and solver) step (s), and the samples: 1 s.
const STEP: f64 = 1e-4;
const SAMPLES: usize = 10_000;

struct Sample {
    motion: ForearmMotion,
    upper_arm: UpperArmMotion,
    reaction: (Vector3<f64>, Vector3<f64>),
}

fn run(inputs_during: Inputs, parameters: Parameters) -> (Arm, Vec<Sample>) {
    // The upper arm moves as the inputs say from the start (set once: the
    // model continues it at constant acceleration).
    let start = Inputs::holding(parameters.elbow_angle_start, 0.0)
        .with_upper_arm(inputs_during.upper_arm());
    let mut arm = Arm::initialized(parameters, start, 0.0).unwrap();
    arm.set_inputs(inputs_during).unwrap();
    let mut samples = Vec::new();
    for _ in 0..SAMPLES {
        arm.advance(STEP).unwrap();
        let o = arm.outputs();
        let upper_arm = arm.upper_arm_at(arm.time());
        samples.push(Sample {
            motion: ForearmMotion {
                total_flexion: upper_arm.flexion + o.elbow_angle,
                forearm_angle: o.forearm_angle,
                flexion_velocity: upper_arm.flexion_velocity + o.elbow_velocity,
                forearm_velocity: o.forearm_velocity,
                flexion_acceleration: 0.0,
                forearm_acceleration: 0.0,
            },
            upper_arm,
            reaction: (
                Vector3::from(o.elbow_reaction_force),
                Vector3::from(o.elbow_reaction_moment),
            ),
        });
    }
    (arm, samples)
}

fn check_balance(inputs: Inputs, parameters: Parameters) {
    let parameters = Parameters {
        solver_step_size: STEP,
        ..parameters
    };
    let (arm, samples) = run(inputs, parameters);
    let segments = arm.physics().segments;
    let gravity = Vector3::new(0.0, 0.0, -GRAVITY);
    let force = Vector3::from(inputs.hand_force);
    let hand_moment = Vector3::from(inputs.hand_moment);
    let (mut worst_force, mut worst_moment, mut scale_force, mut scale_moment) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    // The input change at t = 0 reaches the muscles one neural delay later:
    // there the activations' rate jumps, so the central difference (not the
    // balance) is off by O(step) for the samples around it.
    let arrival = arm.parameters().neural_delay;
    // Fourth-order central differences: the activations' onset after the
    // arrival makes the momenta's higher derivatives large, where the
    // second-order difference's own error (h²/6 · p‴) came near the bound.
    let momenta_at = |k: usize| {
        let (p, h) = momenta(&segments, &samples[k].motion);
        (Vector3::from(p), Vector3::from(h))
    };
    let derivative = |k: usize| {
        let (m2, m1, p1, p2) = (
            momenta_at(k - 2),
            momenta_at(k - 1),
            momenta_at(k + 1),
            momenta_at(k + 2),
        );
        let d = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, e: Vector3<f64>| {
            (a - b * 8.0 + c * 8.0 - e) / (12.0 * STEP)
        };
        (d(m2.0, m1.0, p1.0, p2.0), d(m2.1, m1.1, p1.1, p2.1))
    };
    // The elbow centre's acceleration from its rotation about the shoulder,
    // differentiated from its position along the run (independent of the
    // model's own expression).
    let elbow_position = |k: usize| {
        let q = samples[k].upper_arm.flexion;
        Vector3::new(q.sin(), 0.0, -q.cos()) * segments.upper_arm_length
    };
    let elbow_rotation_acceleration = |k: usize| {
        (-elbow_position(k - 2) + elbow_position(k - 1) * 16.0 - elbow_position(k) * 30.0
            + elbow_position(k + 1) * 16.0
            - elbow_position(k + 2))
            / (12.0 * STEP * STEP)
    };
    for (k, now) in samples.iter().enumerate().take(samples.len() - 2).skip(2) {
        let time = (k + 1) as f64 * STEP;
        if (time - arrival).abs() <= 4.0 * STEP {
            continue;
        }
        let (dp, dh) = derivative(k);
        let a = Vector3::from(inputs.shoulder_acceleration) + elbow_rotation_acceleration(k);
        let axis = forearm_axis(now.motion.total_flexion);
        let mass_moment = axis * segments.mass_moment;
        let hand = axis * segments.hand_distance;
        let force_residual =
            dp + a * segments.mass - (-now.reaction.0 + gravity * segments.mass + force);
        let moment_residual = dh + mass_moment.cross(&a)
            - (-now.reaction.1 + mass_moment.cross(&gravity) + hand.cross(&force) + hand_moment);
        worst_force = worst_force.max(force_residual.norm());
        worst_moment = worst_moment.max(moment_residual.norm());
        scale_force = scale_force.max(dp.norm()).max(now.reaction.0.norm());
        scale_moment = scale_moment.max(dh.norm()).max(now.reaction.1.norm());
    }
    println!(
        "worst force residual {worst_force:.2e} N of {scale_force:.2e}, moment {worst_moment:.2e} N·m of {scale_moment:.2e}"
    );
    assert!(
        worst_force <= 1e-4 * scale_force,
        "force residual {worst_force}"
    );
    assert!(
        worst_moment <= 1e-4 * scale_moment,
        "moment residual {worst_moment}"
    );
}

#[test]
fn the_reaction_balances_the_forearms_momentum_in_a_fast_flexion_with_hand_loads() {
    let inputs = Inputs {
        hand_force: [3.0, -4.0, 5.0],
        hand_moment: [0.2, -0.1, 0.3],
        ..Inputs::holding(1.8, 0.6)
    };
    check_balance(inputs, Parameters::default());
}

#[test]
fn the_reaction_balances_it_under_the_upper_arms_acceleration_with_the_shoulder_raised() {
    let inputs = Inputs {
        shoulder_acceleration: [-8.0, 2.0, 1.5],
        hand_force: [0.0, 2.0, -3.0],
        shoulder_flexion: 0.6,
        ..Inputs::holding(0.5, -0.7)
    };
    let parameters = Parameters {
        elbow_angle_start: 1.2,
        hand_payload_mass: 0.5,
        ..Parameters::default()
    };
    check_balance(inputs, parameters);
}

#[test]
fn the_reaction_balances_it_with_the_upper_arm_rotating_about_the_shoulder() {
    // The upper arm swings back and forward again (0.5 rad at −3 rad/s,
    // 6 rad/s²: back to 0.5 rad after 1 s; tangential and centripetal
    // acceleration of the elbow, the forearm's absolute rate) while the
    // elbow flexes and the shoulder translates, with a payload and hand
    // loads.
    let inputs = Inputs {
        shoulder_acceleration: [-3.0, 0.0, 1.0],
        hand_force: [1.0, -2.0, 0.5],
        shoulder_flexion: 0.5,
        shoulder_flexion_velocity: -3.0,
        shoulder_flexion_acceleration: 6.0,
        ..Inputs::holding(1.5, 0.4)
    };
    let parameters = Parameters {
        elbow_angle_start: 0.8,
        hand_payload_mass: 0.5,
        ..Parameters::default()
    };
    check_balance(inputs, parameters);
}

#[test]
fn the_angular_momentum_carries_the_kinetic_energy_and_the_rest_load_is_the_weight() {
    // ½ ω·H = the equations of motion's kinetic energy (the same inertia).
    let p = Parameters::default();
    let arm = Arm::initialized(p.clone(), Inputs::holding(0.2, 0.0), 0.0).unwrap();
    let segments = arm.physics().segments;
    for (angle, de, dp) in [(0.3, 2.0, -3.0), (1.1, -1.0, 4.0), (-0.8, 3.0, 0.5)] {
        let motion = ForearmMotion {
            total_flexion: 1.0,
            forearm_angle: angle,
            flexion_velocity: de,
            forearm_velocity: dp,
            flexion_acceleration: 0.0,
            forearm_acceleration: 0.0,
        };
        let (_, h) = momenta(&segments, &motion);
        let axis = forearm_axis(1.0);
        let omega = Vector3::new(0.0, -1.0, 0.0) * de - axis * dp;
        let energy = kinetic_energy(&segments, angle, de, dp);
        let half = 0.5 * omega.dot(&Vector3::from(h));
        assert!(
            (half - energy).abs() <= 1e-12 * energy,
            "{half} vs {energy}"
        );
    }
    // At rest the upper arm carries the forearm's weight, straight down.
    let o = arm.outputs();
    let weight = segments.mass * GRAVITY;
    assert!((o.elbow_reaction_force[2] + weight).abs() < 1e-9 * weight);
    assert!(o.elbow_reaction_force[0].abs() < 1e-9 && o.elbow_reaction_force[1].abs() < 1e-9);
}
