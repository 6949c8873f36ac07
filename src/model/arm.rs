//! The simulated arm: parameters, inputs and state, and how they advance.

use std::cell::OnceCell;

use serde::{Deserialize, Serialize};

use super::activation::{activation_rate, delay_rates, excitation_for, DELAY_STAGES};
use super::controller::{excitations, feedforward, pid_output, MovementPlan};
use super::dynamics::{
    accelerations, external_moments, forearm_axis, gravity_energy, kinetic_energy,
};
use super::error::{SetupError, StepError};
use super::inputs::Inputs;
use super::integrator::{next_step_end, rk4_step};
use super::joint::PassiveJoint;
use super::muscle::{muscle_force, muscles, MuscleProperties, PathGeometry, Pose, MUSCLE_COUNT};
use super::outputs::Outputs;
use super::parameters::{ControllerMode, Parameters};
use super::segments::SegmentInertia;
use super::state::State;

/// Half-width of the central difference that gives the rate of the
/// feedforward's active state (s).
const FEEDFORWARD_DIFFERENCE_STEP: f64 = 1.0e-3;

/// Largest phase ω·h of the end stops' oscillation in one RK4 step (rad):
/// well inside RK4's stability limit (2.8) and accurate enough in an impact.
const MAX_STIFF_PHASE_PER_STEP: f64 = 0.5;
/// Most sub-steps one internal step is split into.
const MAX_SUBSTEPS: usize = 4096;

/// The physical constants of one arm, derived from its parameters.
#[derive(Debug, Clone)]
pub struct Physics {
    /// The muscles, and their paths evaluated together (built from them):
    /// private, so that the two cannot disagree.
    muscles: [MuscleProperties; MUSCLE_COUNT],
    paths: PathGeometry,
    pub segments: SegmentInertia,
    pub elbow_joint: PassiveJoint,
    pub forearm_joint: PassiveJoint,
}

impl Physics {
    /// The cited anatomy, scaled and loaded as the parameters say.
    pub fn new(parameters: &Parameters) -> Self {
        let muscles = muscles();
        Physics {
            muscles,
            paths: PathGeometry::new(&muscles),
            segments: SegmentInertia::new(
                parameters.segment_mass_scale,
                parameters.hand_payload_mass,
            ),
            elbow_joint: PassiveJoint::elbow(),
            forearm_joint: PassiveJoint::forearm(),
        }
    }

    /// The nine muscles, in [`crate::model::MuscleId::ALL`] order.
    pub fn muscles(&self) -> &[MuscleProperties; MUSCLE_COUNT] {
        &self.muscles
    }

    /// The muscles' paths, evaluated together.
    pub fn paths(&self) -> &PathGeometry {
        &self.paths
    }
}

/// Everything needed to continue a simulation exactly (of an arm whose
/// joints were not replaced with [`Arm::set_joints`]): what an FMU state holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmSnapshot {
    pub parameters: Parameters,
    pub inputs: Inputs,
    pub state: State,
    pub start_time: f64,
    pub time: f64,
    pub anchor_state: State,
    pub anchor_time: f64,
    pub plans: [MovementPlan; 2],
}

/// The forearm with its muscles and controller.
#[derive(Debug, Clone)]
pub struct Arm {
    parameters: Parameters,
    physics: Physics,
    inputs: Inputs,
    state: State,
    start_time: f64,
    time: f64,
    /// The state at `anchor_time`, the last grid point (or input change) at
    /// or before `time`; `state` is one RK4 step from it. Steps always start
    /// from the anchor, so a host's communication points between grid
    /// points do not change the trajectory.
    anchor_state: State,
    anchor_time: f64,
    /// Human mode's movement plans for (elbow, pronation).
    plans: [MovementPlan; 2],
    /// The outputs at (`time`, `state`), computed on first request after a
    /// change (a host that reads only the angles never pays for them).
    outputs: OnceCell<Outputs>,
}

impl Arm {
    /// An arm at its start posture at `start_time`, at rest, with the
    /// controller's states consistent with the inputs (no derivative kick, and
    /// delayed and active states equal to the initial excitation).
    pub fn new(parameters: Parameters, inputs: Inputs, start_time: f64) -> Result<Arm, SetupError> {
        parameters.validate()?;
        inputs.validate()?;
        let physics = Physics::new(&parameters);
        let duration = parameters.human_movement_time;
        let plans = [
            MovementPlan::resting(parameters.elbow_angle_start, start_time, duration),
            MovementPlan::resting(parameters.forearm_angle_start, start_time, duration),
        ];
        let mut arm = Arm {
            parameters,
            physics,
            inputs,
            state: State::zero(),
            start_time,
            time: start_time,
            anchor_state: State::zero(),
            anchor_time: start_time,
            plans,
            outputs: OnceCell::new(),
        };
        arm.state.elbow_angle = arm.parameters.elbow_angle_start;
        arm.state.forearm_angle = arm.parameters.forearm_angle_start;
        arm.replan();
        let (elbow_error, forearm_error) = arm.angle_errors(start_time, &arm.state);
        arm.state.elbow_filtered_error = elbow_error;
        arm.state.forearm_filtered_error = forearm_error;
        let mut report = Outputs::default();
        arm.rates(start_time, &arm.state, Some(&mut report));
        arm.state.active_state = report.excitation;
        arm.state.delayed_excitation = [report.excitation; DELAY_STAGES];
        arm.anchor_state = arm.state;
        arm.invalidate_outputs();
        arm.check_finite()?;
        Ok(arm)
    }

    /// Rejects a set-up whose state or outputs are not finite.
    fn check_finite(&self) -> Result<(), SetupError> {
        if self.state.is_finite() && self.anchor_state.is_finite() && self.outputs().is_finite() {
            Ok(())
        } else {
            Err(SetupError::NonFiniteState)
        }
    }

    /// Restores an arm from a snapshot, checking it as a fresh set-up.
    pub fn from_snapshot(snapshot: ArmSnapshot) -> Result<Arm, SetupError> {
        if !(snapshot.state.is_finite()
            && snapshot.time.is_finite()
            && snapshot.start_time.is_finite()
            && snapshot.anchor_state.is_finite()
            && snapshot.anchor_time.is_finite())
        {
            return Err(SetupError::NonFiniteState);
        }
        let mut arm = Arm::new(snapshot.parameters, snapshot.inputs, snapshot.start_time)?;
        arm.state = snapshot.state;
        arm.time = snapshot.time;
        arm.anchor_state = snapshot.anchor_state;
        arm.anchor_time = snapshot.anchor_time;
        let duration = arm.parameters.human_movement_time;
        if !snapshot
            .plans
            .iter()
            .all(|plan| plan.is_valid() && plan.current.duration == duration)
        {
            return Err(SetupError::InvalidPlan);
        }
        arm.plans = snapshot.plans;
        arm.invalidate_outputs();
        arm.check_finite()?;
        Ok(arm)
    }

    /// What [`Arm::from_snapshot`] needs to continue exactly from here.
    pub fn snapshot(&self) -> ArmSnapshot {
        ArmSnapshot {
            parameters: self.parameters.clone(),
            inputs: self.inputs,
            state: self.state,
            start_time: self.start_time,
            time: self.time,
            anchor_state: self.anchor_state,
            anchor_time: self.anchor_time,
            plans: self.plans,
        }
    }

    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    pub fn physics(&self) -> &Physics {
        &self.physics
    }

    /// Replaces the passive joints (elbow, forearm), for studies that change
    /// their properties (e.g. a frictionless joint in a test). They act from
    /// now on, like new inputs: the trajectory restarts here, human mode
    /// re-plans for the new ranges, and the outputs are recomputed. The
    /// muscles' properties are fixed: their paths and factors are derived
    /// once. Snapshots do not carry replaced joints (the parameters define
    /// the joints of a restored arm).
    pub fn set_joints(&mut self, elbow_joint: PassiveJoint, forearm_joint: PassiveJoint) {
        self.physics.elbow_joint = elbow_joint;
        self.physics.forearm_joint = forearm_joint;
        self.anchor_state = self.state;
        self.anchor_time = self.time;
        self.replan();
        self.invalidate_outputs();
    }

    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Sets the inputs held over the next steps, rejecting invalid ones
    /// (the previous inputs stay in force then).
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), SetupError> {
        inputs.validate()?;
        if inputs != self.inputs {
            // New inputs act from now on: the trajectory restarts here.
            self.anchor_state = self.state;
            self.anchor_time = self.time;
            self.inputs = inputs;
            self.replan();
            self.invalidate_outputs();
        }
        Ok(())
    }

    /// Human mode: a changed (range-clamped) target starts a new plan from
    /// where the current plan stands. The planned motion starts one reaction
    /// lead later (neural delay, and the activation time with activation
    /// dynamics): the command issued now is felt at the muscle only then.
    fn replan(&mut self) {
        let (elbow_target, forearm_target) = self.clamped_targets();
        let start = self.time + self.parameters.reaction_lead();
        let [elbow_plan, forearm_plan] = &mut self.plans;
        if elbow_plan.target() != elbow_target {
            let flexing = elbow_target > elbow_plan.at(start).angle;
            let share = if flexing {
                self.parameters.human_flexion_acceleration_share
            } else {
                self.parameters.human_extension_acceleration_share
            };
            *elbow_plan = elbow_plan.replanned(elbow_target, start, share);
        }
        if forearm_plan.target() != forearm_target {
            *forearm_plan = forearm_plan.replanned(forearm_target, start, 0.5);
        }
    }

    pub fn state(&self) -> &State {
        &self.state
    }

    /// Replaces the state (for tests and studies that start from a given
    /// motion); non-finite states are rejected.
    pub fn set_state(&mut self, state: State) -> Result<(), SetupError> {
        if !state.is_finite() {
            return Err(SetupError::NonFiniteState);
        }
        self.state = state;
        self.anchor_state = state;
        self.anchor_time = self.time;
        self.invalidate_outputs();
        Ok(())
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The outputs at the current time and state.
    pub fn outputs(&self) -> &Outputs {
        self.outputs.get_or_init(|| {
            let mut report = Outputs::default();
            self.rates(self.time, &self.state, Some(&mut report));
            report
        })
    }

    /// Advances by `h` seconds with the inputs held constant, in internal RK4
    /// steps on the global grid start + k·`solver.step_size`, from the last
    /// grid point (the anchor) and with a partial step to end exactly at
    /// t + h. A host that splits time differently gets the same trajectory,
    /// bit for bit while the inputs change only at grid points. On error the
    /// arm is left as it was.
    pub fn advance(&mut self, h: f64) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStepSize(h));
        }
        let end = self.time + h;
        let step = self.parameters.solver_step_size;
        let (mut anchor_time, mut anchor_state) = (self.anchor_time, self.anchor_state);
        // Steps from the anchor to the end: those of h, plus the anchor's lag
        // and the partial ones at both ends.
        let step_budget = ((end - anchor_time) / step).ceil() + 3.0;
        let mut steps_taken = 0.0;
        let state = loop {
            let (next, on_grid) = next_step_end(self.start_time, step, anchor_time, end);
            steps_taken += 1.0;
            if next <= anchor_time || steps_taken > step_budget {
                // Times so large that the grid is below double precision.
                return Err(StepError::TimeResolution { time: anchor_time });
            }
            let state = self.integrate(anchor_time, &anchor_state, next - anchor_time);
            if !state.is_finite() {
                return Err(StepError::NonFiniteState { time: anchor_time });
            }
            if on_grid {
                (anchor_time, anchor_state) = (next, state);
            }
            if next == end {
                break state;
            }
        };
        self.state = state;
        self.time = end;
        self.anchor_time = anchor_time;
        self.anchor_state = anchor_state;
        self.invalidate_outputs();
        Ok(())
    }

    /// One internal step of `dt` from (`time`, `state`): one RK4 step, or as
    /// many equal RK4 sub-steps as the end stops' stiffness needs when a
    /// joint is driven hard into one (large external loads), so the step
    /// stays stable. The count depends only on the state and `dt`, so the
    /// result still does not depend on how a host splits time.
    fn integrate(&self, time: f64, state: &State, dt: f64) -> State {
        let substeps = self.stiff_substeps(state, dt);
        let h = dt / substeps as f64;
        let live = self.parameters.live_parts();
        let mut state = *state;
        for k in 0..substeps {
            state = rk4_step(
                |t, s| self.rates(t, s, None),
                time + k as f64 * h,
                &state,
                h,
                live,
            );
        }
        state
    }

    /// Sub-steps for which ω·h ≤ [`MAX_STIFF_PHASE_PER_STEP`], ω the end stops'
    /// natural frequency at the deepest angle the step could reach.
    fn stiff_substeps(&self, state: &State, dt: f64) -> usize {
        let segments = &self.physics.segments;
        let frequency = |joint: &PassiveJoint, angle: f64, velocity: f64, inertia: f64| {
            let stiffness = joint
                .end_stop_stiffness(angle)
                .max(joint.end_stop_stiffness(angle + velocity * dt));
            (stiffness / inertia).sqrt()
        };
        let elbow_inertia = segments.elbow_inertia_axisymmetric;
        let omega = frequency(
            &self.physics.elbow_joint,
            state.elbow_angle,
            state.elbow_velocity,
            elbow_inertia,
        )
        .max(frequency(
            &self.physics.forearm_joint,
            state.forearm_angle,
            state.forearm_velocity,
            segments.forearm_axial_inertia,
        ));
        let needed = (omega * dt / MAX_STIFF_PHASE_PER_STEP).ceil();
        if needed.is_finite() {
            (needed as usize).clamp(1, MAX_SUBSTEPS)
        } else {
            MAX_SUBSTEPS
        }
    }

    /// Mechanical energy (J): kinetic + gravitational (zero with the forearm
    /// horizontal) + end-stop potential. Conserved without muscles, damping,
    /// friction and external loads.
    pub fn mechanical_energy(&self) -> f64 {
        let s = &self.state;
        let segments = &self.physics.segments;
        kinetic_energy(
            segments,
            s.forearm_angle,
            s.elbow_velocity,
            s.forearm_velocity,
        ) + gravity_energy(segments, self.parameters.shoulder_flexion + s.elbow_angle)
            + self.physics.elbow_joint.end_stop_energy(s.elbow_angle)
            + self.physics.forearm_joint.end_stop_energy(s.forearm_angle)
    }

    /// The specified angles clamped to the range of motion (rad).
    fn clamped_targets(&self) -> (f64, f64) {
        let elbow_range = self.physics.elbow_joint.range;
        let forearm_range = self.physics.forearm_joint.range;
        (
            self.inputs.elbow_target.clamp(elbow_range.0, elbow_range.1),
            self.inputs
                .forearm_target
                .clamp(forearm_range.0, forearm_range.1),
        )
    }

    /// The feedback's reference minus the actual angles (rad): the clamped
    /// target (paper mode) or the plan at `time` (human mode).
    fn angle_errors(&self, time: f64, state: &State) -> (f64, f64) {
        let (elbow_reference, forearm_reference) = match self.parameters.controller_mode {
            ControllerMode::Paper => self.clamped_targets(),
            ControllerMode::Human => (self.plans[0].at(time).angle, self.plans[1].at(time).angle),
        };
        (
            elbow_reference - state.elbow_angle,
            forearm_reference - state.forearm_angle,
        )
    }

    /// Human mode's feedforward excitation of each muscle at `time`: the
    /// internal model's active states for the plan one neural delay ahead,
    /// and, with activation dynamics, the excitations that make the active
    /// states follow them (the activation dynamics inverted).
    fn feedforward(&self, time: f64) -> [f64; MUSCLE_COUNT] {
        let p = &self.parameters;
        if p.controller_mode != ControllerMode::Human {
            return [0.0; MUSCLE_COUNT];
        }
        let active_at = |t: f64| {
            feedforward(
                &self.physics,
                p.shoulder_flexion,
                p.muscle_strength_scale,
                self.inputs.cocontraction,
                &self.plans[0].at(t),
                &self.plans[1].at(t),
            )
        };
        let ahead = time + p.neural_delay;
        if !p.activation_dynamics_enabled {
            return active_at(ahead);
        }
        let before = active_at(ahead - FEEDFORWARD_DIFFERENCE_STEP);
        let after = active_at(ahead + FEEDFORWARD_DIFFERENCE_STEP);
        let mut excitation = [0.0; MUSCLE_COUNT];
        for m in 0..MUSCLE_COUNT {
            let active = 0.5 * (before[m] + after[m]);
            let rate = (after[m] - before[m]) / (2.0 * FEEDFORWARD_DIFFERENCE_STEP);
            excitation[m] = excitation_for(
                active,
                rate,
                p.activation_time_constant,
                p.deactivation_time_constant,
            );
        }
        excitation
    }

    /// Marks the outputs for recomputation after a change of time, state or inputs.
    fn invalidate_outputs(&mut self) {
        self.outputs = OnceCell::new();
    }

    /// Rates of change of the whole state at `time`; with `report`, also
    /// fills the outputs.
    pub fn rates(&self, time: f64, state: &State, report: Option<&mut Outputs>) -> State {
        let p = &self.parameters;
        let physics = &self.physics;
        let mut rate = State::zero();

        // Controller: one PID per DOF on the angle error, plus (human mode)
        // the feedforward of the internal model.
        let (elbow_gains, forearm_gains) = p.feedback_gains();
        let feedforward = self.feedforward(time);
        let (elbow_error, forearm_error) = self.angle_errors(time, state);
        let elbow_pid = pid_output(
            &elbow_gains,
            p.pid_derivative_filter_time,
            elbow_error,
            state.elbow_error_integral,
            state.elbow_filtered_error,
        );
        let forearm_pid = pid_output(
            &forearm_gains,
            p.pid_derivative_filter_time,
            forearm_error,
            state.forearm_error_integral,
            state.forearm_filtered_error,
        );
        rate.elbow_error_integral = elbow_pid.integral_rate;
        rate.forearm_error_integral = forearm_pid.integral_rate;
        rate.elbow_filtered_error = elbow_pid.filtered_error_rate;
        rate.forearm_filtered_error = forearm_pid.filtered_error_rate;
        let excitation = match p.controller_mode {
            ControllerMode::Paper => excitations(
                elbow_pid.output,
                forearm_pid.output,
                self.inputs.cocontraction,
            ),
            ControllerMode::Human => {
                // Feedforward (co-contraction included) and feedback add in
                // each muscle's command.
                let feedback = excitations(elbow_pid.output, forearm_pid.output, 0.0);
                std::array::from_fn(|m| (feedforward[m] + feedback[m]).clamp(0.0, 1.0))
            }
        };

        // Neural delay, then activation dynamics: the state's live parts.
        let live = p.live_parts();
        let delayed = if live.delayed_excitation {
            rate.delayed_excitation =
                delay_rates(&excitation, &state.delayed_excitation, p.neural_delay);
            state.delayed_excitation[DELAY_STAGES - 1]
        } else {
            excitation
        };
        let active = if live.active_state {
            for ((rate, &excitation), &active_state) in rate
                .active_state
                .iter_mut()
                .zip(&delayed)
                .zip(&state.active_state)
            {
                *rate = activation_rate(
                    excitation,
                    active_state,
                    p.activation_time_constant,
                    p.deactivation_time_constant,
                );
            }
            state.active_state.map(|a| a.clamp(0.0, 1.0))
        } else {
            delayed
        };

        // Muscles: tension along each path, moments by its moment arms.
        let mut force = [0.0; MUSCLE_COUNT];
        let (mut elbow_muscle_moment, mut forearm_muscle_moment) = (0.0, 0.0);
        let paths = physics
            .paths
            .at_pose(&Pose::new(state.elbow_angle, state.forearm_angle));
        for (m, (muscle, path)) in physics.muscles.iter().zip(&paths).enumerate() {
            let lengthening_velocity = -(path.elbow_moment_arm * state.elbow_velocity
                + path.forearm_moment_arm * state.forearm_velocity);
            let tension = muscle_force(
                muscle,
                active[m],
                path.length,
                lengthening_velocity,
                p.muscle_strength_scale,
            )
            .tension;
            force[m] = tension;
            elbow_muscle_moment += tension * path.elbow_moment_arm;
            forearm_muscle_moment += tension * path.forearm_moment_arm;
        }

        // Passive joints, gravity, vehicle motion and hand loads; then motion.
        let total_flexion = p.shoulder_flexion + state.elbow_angle;
        let (elbow_external, forearm_external) = external_moments(
            &physics.segments,
            total_flexion,
            &self.inputs.shoulder_acceleration,
            &self.inputs.hand_force,
            &self.inputs.hand_moment,
        );
        let elbow_moment = elbow_muscle_moment
            + physics
                .elbow_joint
                .moment(state.elbow_angle, state.elbow_velocity)
            + elbow_external;
        let forearm_moment = forearm_muscle_moment
            + physics
                .forearm_joint
                .moment(state.forearm_angle, state.forearm_velocity)
            + forearm_external;
        let (elbow_acceleration, forearm_acceleration) = accelerations(
            &physics.segments,
            state.forearm_angle,
            state.elbow_velocity,
            state.forearm_velocity,
            elbow_moment,
            forearm_moment,
        );
        rate.elbow_angle = state.elbow_velocity;
        rate.forearm_angle = state.forearm_velocity;
        rate.elbow_velocity = elbow_acceleration;
        rate.forearm_velocity = forearm_acceleration;

        if let Some(out) = report {
            let hand = forearm_axis(total_flexion) * physics.segments.hand_distance;
            *out = Outputs {
                elbow_angle: state.elbow_angle,
                elbow_velocity: state.elbow_velocity,
                forearm_angle: state.forearm_angle,
                forearm_velocity: state.forearm_velocity,
                activation: active,
                excitation,
                force,
                hand_position: [hand.x, hand.y, hand.z],
                controller_elbow_output: elbow_pid.output,
                controller_forearm_output: forearm_pid.output,
                elbow_muscle_moment,
                forearm_muscle_moment,
            };
        }
        rate
    }
}
