//! The model's parameters: one typed set with cited defaults, validated on
//! construction of an [`Arm`](super::Arm). Field names follow the FMU
//! variable names (`pid.elbow.kp` is `pid_elbow.kp`).

use serde::{Deserialize, Serialize};

use super::error::ParameterError;
use super::state::LiveParts;

/// Gains of one PID element: output (1) per rad of error, per rad·s, per rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PidGains {
    /// Proportional gain (1/rad).
    pub kp: f64,
    /// Integral gain (1/(rad·s)).
    pub ki: f64,
    /// Derivative gain (s/rad).
    pub kd: f64,
}

/// How the controller turns the specified angles into muscle commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControllerMode {
    /// The paper's controller: one PID per DOF on (specified − actual angle),
    /// muscles set directly by the clamped PID signals.
    Paper,
    /// Human-like: a step of the specified angle starts a minimum-jerk plan
    /// (`human.movement_time`); an internal model's feedforward issues the
    /// command that plan needs, ahead by the neural delay and activation
    /// time; PID feedback (`human.pid.*`) tracks the plan.
    Human,
}

/// All parameters of the model. Defaults: see each field's comment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// `elbow.angle_start` (rad): elbow flexion angle at t = start time.
    pub elbow_angle_start: f64,
    /// `forearm.angle_start` (rad): pronation angle at start (+ pronation).
    pub forearm_angle_start: f64,
    /// `pid.elbow.*`: gains of the elbow PID element (PID1 of the paper).
    pub pid_elbow: PidGains,
    /// `pid.forearm.*`: gains of the pronation/supination PID element (PID2).
    pub pid_forearm: PidGains,
    /// `pid.derivative_filter_time` (s): time constant of the first-order
    /// filter on the derivative term of both PID elements.
    pub pid_derivative_filter_time: f64,
    /// `controller.mode`.
    pub controller_mode: ControllerMode,
    /// `human.movement_time` (s): planned duration of a movement in human mode.
    pub human_movement_time: f64,
    /// `human.flexion_acceleration_share`, `human.extension_acceleration_share`
    /// (1): share of a planned elbow flexion (extension) spent accelerating.
    /// Below 0.5 for flexion and above for extension, the stronger flexors
    /// take the short intense phases — accelerating a flexion, braking an
    /// extension — and the weaker extensors, helped by gravity, the long
    /// gentle ones.
    pub human_flexion_acceleration_share: f64,
    pub human_extension_acceleration_share: f64,
    /// `human.pid.elbow.*`, `human.pid.forearm.*`: feedback gains of human mode.
    pub human_pid_elbow: PidGains,
    pub human_pid_forearm: PidGains,
    /// `hand.payload_mass` (kg): a point mass held at the hand centre.
    pub hand_payload_mass: f64,
    /// `shoulder.flexion` (rad): upper-arm flexion about −y (0 = hanging).
    pub shoulder_flexion: f64,
    /// `activation_dynamics.enabled`: first-order excitation → active state
    /// dynamics; off = the paper's direct setting of the active state.
    pub activation_dynamics_enabled: bool,
    /// `activation_dynamics.activation_time_constant` (s).
    pub activation_time_constant: f64,
    /// `activation_dynamics.deactivation_time_constant` (s).
    pub deactivation_time_constant: f64,
    /// `neural_delay` (s): mean delay between the controller's command
    /// (excitation) and its arrival at the muscle; 0 = none.
    pub neural_delay: f64,
    /// `muscle.strength_scale` (1): multiplies every maximum isometric force.
    pub muscle_strength_scale: f64,
    /// `segment.mass_scale` (1): multiplies forearm and hand mass and inertia.
    pub segment_mass_scale: f64,
    /// `solver.step_size` (s): the internal fixed step on the global time grid.
    pub solver_step_size: f64,
}

impl Default for Parameters {
    fn default() -> Self {
        Parameters {
            // Near full extension: the start of the paper's fast flexion.
            elbow_angle_start: 0.2,
            forearm_angle_start: 0.0,
            // The tuning tool's result (tools/tune_pid.py; objective in
            // validation/objective.py, values in results/tuning.json and the
            // report): fast steps with little oscillation, the fast flexion
            // within the experiment's 0.5–0.7 s, the holding error against
            // gravity ≤ 1e-3 rad, gains ≤ 50.
            pid_elbow: PidGains {
                kp: 12.5,
                ki: 5.0,
                kd: 0.8,
            },
            pid_forearm: PidGains {
                kp: 40.0,
                ki: 47.6,
                kd: 0.1,
            },
            pid_derivative_filter_time: 0.01,
            controller_mode: ControllerMode::Paper,
            // Human mode plan, chosen on the fast flexion-and-back (see the
            // validation report): the fastest plan whose feedforward keeps the
            // triceps command at the volunteers' EMG level.
            human_movement_time: 0.36,
            human_flexion_acceleration_share: 0.12,
            human_extension_acceleration_share: 0.5,
            // Feedback gains: the tuning tool's result for human mode
            // (tools/tune_pid.py, results/tuning.json).
            human_pid_elbow: PidGains {
                kp: 0.185,
                ki: 0.433,
                kd: 0.0242,
            },
            human_pid_forearm: PidGains {
                kp: 0.42,
                ki: 2.18,
                kd: 0.1,
            },
            hand_payload_mass: 0.0,
            shoulder_flexion: 0.0,
            activation_dynamics_enabled: false,
            // τ_act 10 ms, τ_deact 40 ms: Zajac 1989; OpenSim arm26 (Thelen 2003).
            activation_time_constant: 0.010,
            deactivation_time_constant: 0.040,
            neural_delay: 0.0,
            muscle_strength_scale: 1.0,
            segment_mass_scale: 1.0,
            solver_step_size: 0.00025,
        }
    }
}

/// Accepted range of each parameter (SI units); the model description's
/// min/max are these same constants.
pub mod ranges {
    use std::f64::consts::PI;

    use crate::model::joint::{ELBOW_RANGE, PRONATION_RANGE};

    pub const ELBOW_ANGLE_START: (f64, f64) = ELBOW_RANGE;
    pub const FOREARM_ANGLE_START: (f64, f64) = PRONATION_RANGE;
    pub const PID_GAIN: (f64, f64) = (0.0, 1.0e4);
    pub const PID_DERIVATIVE_FILTER_TIME: (f64, f64) = (1.0e-4, 1.0);
    pub const HAND_PAYLOAD_MASS: (f64, f64) = (0.0, 50.0);
    /// Any orientation of the upper arm in the sagittal plane.
    pub const SHOULDER_FLEXION: (f64, f64) = (-PI, PI);
    pub const ACTIVATION_TIME_CONSTANT: (f64, f64) = (1.0e-3, 0.5);
    /// Up to the longest reflex loops: long-latency reflexes reach 100 ms
    /// (anatomy.md).
    pub const NEURAL_DELAY: (f64, f64) = (0.0, 0.2);
    pub const MUSCLE_STRENGTH_SCALE: (f64, f64) = (0.0, 10.0);
    pub const SEGMENT_MASS_SCALE: (f64, f64) = (0.1, 10.0);
    /// Below, cost without accuracy gain; above, the stiff end stops are no
    /// longer resolved.
    pub const SOLVER_STEP_SIZE: (f64, f64) = (1.0e-6, 2.0e-3);
    /// From the fastest voluntary movements (≈0.1 s for 27°, Wallace & Wright
    /// 1982, anatomy.md) to slow ones.
    pub const HUMAN_MOVEMENT_TIME: (f64, f64) = (0.05, 5.0);
    pub const HUMAN_ACCELERATION_SHARE: (f64, f64) = (0.1, 0.9);
}

fn check(name: &'static str, value: f64, range: (f64, f64)) -> Result<(), ParameterError> {
    if value.is_finite() && value >= range.0 && value <= range.1 {
        Ok(())
    } else {
        Err(ParameterError { name, value, range })
    }
}

impl Parameters {
    /// The feedback gains in force for the controller mode.
    pub fn feedback_gains(&self) -> (PidGains, PidGains) {
        match self.controller_mode {
            ControllerMode::Paper => (self.pid_elbow, self.pid_forearm),
            ControllerMode::Human => (self.human_pid_elbow, self.human_pid_forearm),
        }
    }

    /// The parts of the state that evolve under these parameters: the
    /// activation dynamics' and the neural delay's, when switched on. The
    /// rates and the integrator both take them from here.
    pub fn live_parts(&self) -> LiveParts {
        LiveParts {
            active_state: self.activation_dynamics_enabled,
            delayed_excitation: self.neural_delay > 0.0,
        }
    }

    /// The time from a command to the muscle's response (s): the neural
    /// delay, plus the activation time constant with activation dynamics.
    pub fn reaction_lead(&self) -> f64 {
        let activation = if self.activation_dynamics_enabled {
            self.activation_time_constant
        } else {
            0.0
        };
        self.neural_delay + activation
    }

    /// Checks every parameter; the error names the first invalid one by its
    /// FMU variable name.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let p = self;
        check(
            "elbow.angle_start",
            p.elbow_angle_start,
            ranges::ELBOW_ANGLE_START,
        )?;
        check(
            "forearm.angle_start",
            p.forearm_angle_start,
            ranges::FOREARM_ANGLE_START,
        )?;
        for (name, value) in [
            ("pid.elbow.kp", p.pid_elbow.kp),
            ("pid.elbow.ki", p.pid_elbow.ki),
            ("pid.elbow.kd", p.pid_elbow.kd),
            ("pid.forearm.kp", p.pid_forearm.kp),
            ("pid.forearm.ki", p.pid_forearm.ki),
            ("pid.forearm.kd", p.pid_forearm.kd),
            ("human.pid.elbow.kp", p.human_pid_elbow.kp),
            ("human.pid.elbow.ki", p.human_pid_elbow.ki),
            ("human.pid.elbow.kd", p.human_pid_elbow.kd),
            ("human.pid.forearm.kp", p.human_pid_forearm.kp),
            ("human.pid.forearm.ki", p.human_pid_forearm.ki),
            ("human.pid.forearm.kd", p.human_pid_forearm.kd),
        ] {
            check(name, value, ranges::PID_GAIN)?;
        }
        check(
            "pid.derivative_filter_time",
            p.pid_derivative_filter_time,
            ranges::PID_DERIVATIVE_FILTER_TIME,
        )?;
        check(
            "hand.payload_mass",
            p.hand_payload_mass,
            ranges::HAND_PAYLOAD_MASS,
        )?;
        check(
            "shoulder.flexion",
            p.shoulder_flexion,
            ranges::SHOULDER_FLEXION,
        )?;
        check(
            "activation_dynamics.activation_time_constant",
            p.activation_time_constant,
            ranges::ACTIVATION_TIME_CONSTANT,
        )?;
        check(
            "activation_dynamics.deactivation_time_constant",
            p.deactivation_time_constant,
            ranges::ACTIVATION_TIME_CONSTANT,
        )?;
        check("neural_delay", p.neural_delay, ranges::NEURAL_DELAY)?;
        check(
            "muscle.strength_scale",
            p.muscle_strength_scale,
            ranges::MUSCLE_STRENGTH_SCALE,
        )?;
        check(
            "segment.mass_scale",
            p.segment_mass_scale,
            ranges::SEGMENT_MASS_SCALE,
        )?;
        check(
            "solver.step_size",
            p.solver_step_size,
            ranges::SOLVER_STEP_SIZE,
        )?;
        check(
            "human.movement_time",
            p.human_movement_time,
            ranges::HUMAN_MOVEMENT_TIME,
        )?;
        check(
            "human.flexion_acceleration_share",
            p.human_flexion_acceleration_share,
            ranges::HUMAN_ACCELERATION_SHARE,
        )?;
        check(
            "human.extension_acceleration_share",
            p.human_extension_acceleration_share,
            ranges::HUMAN_ACCELERATION_SHARE,
        )?;
        Ok(())
    }
}
