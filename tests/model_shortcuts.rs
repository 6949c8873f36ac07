//! The hot path's shortcuts change nothing a user can see: outputs computed
//! on request are those of the current time, state, inputs and joints after
//! every kind of change; the state parts the integrator skips have zero
//! rates; the end stops' cutoff deep inside the range is below resolution.

use activearm::model::state::LiveParts;
use activearm::model::{Arm, ControllerMode, Inputs, Outputs, Parameters, State};

/// The outputs evaluated afresh at the arm's time and state.
fn fresh_outputs(arm: &Arm) -> Outputs {
    let mut report = Outputs::default();
    arm.rates(arm.time(), arm.state(), Some(&mut report));
    report
}

/// The paper's configuration: its PID straight on the muscles, no delay, no
/// activation dynamics.
fn paper_parameters() -> Parameters {
    Parameters {
        controller_mode: ControllerMode::Paper,
        activation_dynamics_enabled: false,
        neural_delay: 0.0,
        ..Parameters::default()
    }
}

fn moving_arm() -> Arm {
    moving_arm_with(Parameters::default())
}

fn moving_arm_with(parameters: Parameters) -> Arm {
    let mut arm = Arm::new(parameters, Inputs::holding(0.4, 0.1), 0.0).unwrap();
    arm.set_inputs(Inputs::holding(1.2, -0.3)).unwrap();
    arm.advance(0.05).unwrap();
    arm
}

#[test]
fn outputs_on_request_follow_every_change() {
    for parameters in [paper_parameters(), Parameters::default()] {
        let mode = parameters.controller_mode;
        let mut arm = moving_arm_with(parameters);
        // Read once, so that a stale cache would show below.
        assert_eq!(*arm.outputs(), fresh_outputs(&arm), "{mode:?}");

        arm.advance(0.013).unwrap();
        assert_eq!(*arm.outputs(), fresh_outputs(&arm), "{mode:?} after a step");

        let inputs = Inputs {
            cocontraction: 0.2,
            ..Inputs::holding(0.9, 0.2)
        };
        arm.set_inputs(inputs).unwrap();
        assert_eq!(
            *arm.outputs(),
            fresh_outputs(&arm),
            "{mode:?} after new inputs"
        );

        // A raised lower limit of the elbow range moves the clamped target
        // above the angle (and the end stop's reach over both the arm and the
        // internal model). Paper mode: the PID output turns round. Human
        // mode: the voluntary command changes at once (its feedback PID acts
        // on the internal model's delayed angle, not on the target).
        let physics = arm.physics();
        let (mut elbow_joint, forearm_joint) = (physics.elbow_joint, physics.forearm_joint);
        let before = *arm.outputs();
        elbow_joint.range.0 = arm.state().elbow_angle + 0.8;
        arm.set_joints(elbow_joint, forearm_joint);
        assert_eq!(
            *arm.outputs(),
            fresh_outputs(&arm),
            "{mode:?} after new joints"
        );
        let after = *arm.outputs();
        match mode {
            ControllerMode::Paper => assert!(
                before.controller_elbow_output < 0.0 && after.controller_elbow_output > 0.0,
                "{} -> {} at {}",
                before.controller_elbow_output,
                after.controller_elbow_output,
                arm.state().elbow_angle
            ),
            ControllerMode::Human => {
                let change = before
                    .excitation
                    .iter()
                    .zip(&after.excitation)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(
                    change > 1e-3,
                    "excitation {:?} -> {:?}",
                    before.excitation,
                    after.excitation
                );
            }
        }

        let mut state = *arm.state();
        state.elbow_velocity += 1.0;
        arm.set_state(state).unwrap();
        assert_eq!(
            *arm.outputs(),
            fresh_outputs(&arm),
            "{mode:?} after a new state"
        );

        let restored = Arm::from_snapshot(arm.snapshot()).unwrap();
        assert_eq!(
            *restored.outputs(),
            fresh_outputs(&restored),
            "{mode:?} restored"
        );
    }
}

#[test]
fn skipped_state_parts_have_zero_rates() {
    // Every combination of the optional dynamics, in both controller modes,
    // at a state where every part is away from zero.
    for mode in [ControllerMode::Paper, ControllerMode::Human] {
        for activation_dynamics_enabled in [false, true] {
            for neural_delay in [0.0, 0.02] {
                let parameters = Parameters {
                    controller_mode: mode,
                    activation_dynamics_enabled,
                    neural_delay,
                    ..Parameters::default()
                };
                // Written out here, not taken from the code under test.
                let human = mode == ControllerMode::Human;
                let live = LiveParts {
                    active_state: activation_dynamics_enabled,
                    internal_model: human,
                    model_active_state: human && activation_dynamics_enabled,
                };
                assert_eq!(parameters.live_parts(), live);
                let mut arm = Arm::new(parameters, Inputs::holding(0.4, 0.1), 0.0).unwrap();
                arm.set_inputs(Inputs::holding(1.4, -0.4)).unwrap();
                arm.advance(0.03).unwrap();
                let mut state: State = *arm.state();
                state.active_state = [0.3; 9];
                let model = &mut state.model;
                model.elbow_angle = 0.9;
                model.elbow_velocity = 0.7;
                model.forearm_angle = -0.2;
                model.forearm_velocity = -0.4;
                model.active_state = [0.2; 9];
                model.elbow_target_estimate = 0.5;
                model.forearm_target_estimate = 0.5;
                let rate = arm.rates(arm.time(), &state, None);
                let label = format!(
                    "{mode:?}, dynamics {activation_dynamics_enabled}, delay {neural_delay}"
                );
                if !live.active_state {
                    assert_eq!(rate.active_state, [0.0; 9], "{label}");
                } else {
                    assert!(rate.active_state.iter().any(|&r| r != 0.0), "{label}");
                }
                let model_motion = [
                    rate.model.elbow_angle,
                    rate.model.elbow_velocity,
                    rate.model.forearm_angle,
                    rate.model.forearm_velocity,
                    rate.model.elbow_target_estimate,
                    rate.model.forearm_target_estimate,
                ];
                if !live.internal_model {
                    assert_eq!(model_motion, [0.0; 6], "{label}");
                } else {
                    assert!(model_motion.iter().all(|&r| r != 0.0), "{label}");
                }
                if !live.model_active_state {
                    assert_eq!(rate.model.active_state, [0.0; 9], "{label}");
                } else {
                    assert!(rate.model.active_state.iter().any(|&r| r != 0.0), "{label}");
                }
                // Every component the integrator skips has rate 0.
                let mut skipped = rate;
                let live_count = rate.live_components(live).len();
                skipped.set_live_components(live, &vec![0.0; live_count]);
                assert_eq!(skipped, State::zero(), "{label}");
            }
        }
    }
}

#[test]
fn end_stop_cutoff_is_below_resolution() {
    let arm = moving_arm();
    let (elbow, forearm) = (arm.physics().elbow_joint, arm.physics().forearm_joint);
    for joint in [elbow, forearm] {
        let cutoff = 36.0 * joint.end_stop_decay;
        for (limit, inward) in [(joint.range.0, 1.0), (joint.range.1, -1.0)] {
            let just_outside_cutoff = joint.end_stop(limit + inward * (cutoff - 1e-9));
            let beyond = joint.end_stop(limit + inward * (cutoff + 1e-9));
            assert!(just_outside_cutoff.abs() < 1e-15 * joint.end_stop_moment);
            assert!(
                just_outside_cutoff != 0.0,
                "the cutoff is not where it is said to be"
            );
            assert_eq!(beyond, 0.0);
        }
    }
}

#[test]
fn replaced_joints_act_from_the_time_they_are_set() {
    // The same change set on a grid point and 0.4 steps later must give
    // different motions: a change between grid points must not act from the
    // grid point before it (where steps restart from).
    let run = |delay_in_steps: f64| {
        let mut arm = moving_arm();
        let step = arm.parameters().solver_step_size;
        if delay_in_steps > 0.0 {
            arm.advance(delay_in_steps * step).unwrap();
        }
        let physics = arm.physics();
        let (mut elbow_joint, forearm_joint) = (physics.elbow_joint, physics.forearm_joint);
        elbow_joint.damping *= 50.0;
        arm.set_joints(elbow_joint, forearm_joint);
        arm.advance((10.0 - delay_in_steps) * step).unwrap();
        *arm.state()
    };
    let (on_grid, between) = (run(0.0), run(0.4));
    assert_ne!(on_grid.elbow_velocity, between.elbow_velocity);
}
