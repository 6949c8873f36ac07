//! The model's parameters: one typed set with cited defaults, validated on
//! construction of an [`Arm`](super::Arm). Field names follow the FMU
//! variable names (`pid.elbow.kp` is `pid_elbow.kp`).

use serde::{Deserialize, Serialize};

use super::error::ParameterError;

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
            // Tuned on the fast-step scenarios (see tools/ and the report).
            pid_elbow: PidGains {
                kp: 10.0,
                ki: 1.0,
                kd: 0.8,
            },
            pid_forearm: PidGains {
                kp: 5.0,
                ki: 1.0,
                kd: 0.2,
            },
            pid_derivative_filter_time: 0.01,
            controller_mode: ControllerMode::Paper,
            hand_payload_mass: 0.0,
            shoulder_flexion: 0.0,
            activation_dynamics_enabled: false,
            // τ_act 10 ms, τ_deact 40 ms: Zajac 1989; OpenSim arm26 (Thelen 2003).
            activation_time_constant: 0.010,
            deactivation_time_constant: 0.040,
            neural_delay: 0.0,
            muscle_strength_scale: 1.0,
            segment_mass_scale: 1.0,
            solver_step_size: 0.0005,
        }
    }
}

/// The longest neural delay the model represents (s); long-latency reflexes
/// reach 100 ms (anatomy.md: Lacquaniti & Maioli 1989; reflex literature).
pub const MAX_NEURAL_DELAY: f64 = 0.2;
/// Bounds of the internal step (s): below, cost without accuracy gain; above,
/// the stiff end stops are no longer resolved.
pub const SOLVER_STEP_RANGE: (f64, f64) = (1.0e-5, 2.0e-3);

fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    requirement: &'static str,
) -> Result<(), ParameterError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ParameterError {
            name,
            value,
            requirement,
        })
    }
}

impl Parameters {
    /// Checks every parameter; the error names the first invalid one by its
    /// FMU variable name.
    pub fn validate(&self) -> Result<(), ParameterError> {
        use super::joint::{ELBOW_RANGE, PRONATION_RANGE};
        let p = self;
        check(
            "elbow.angle_start",
            p.elbow_angle_start,
            (ELBOW_RANGE.0..=ELBOW_RANGE.1).contains(&p.elbow_angle_start),
            "within the elbow range of motion [0, 2.5] rad",
        )?;
        check(
            "forearm.angle_start",
            p.forearm_angle_start,
            (PRONATION_RANGE.0..=PRONATION_RANGE.1).contains(&p.forearm_angle_start),
            "within the pronation range of motion [-1.4, 1.4] rad",
        )?;
        for (name, value) in [
            ("pid.elbow.kp", p.pid_elbow.kp),
            ("pid.elbow.ki", p.pid_elbow.ki),
            ("pid.elbow.kd", p.pid_elbow.kd),
            ("pid.forearm.kp", p.pid_forearm.kp),
            ("pid.forearm.ki", p.pid_forearm.ki),
            ("pid.forearm.kd", p.pid_forearm.kd),
        ] {
            check(
                name,
                value,
                (0.0..=1.0e4).contains(&value),
                "finite, >= 0 and <= 1e4",
            )?;
        }
        check(
            "pid.derivative_filter_time",
            p.pid_derivative_filter_time,
            (1.0e-4..=1.0).contains(&p.pid_derivative_filter_time),
            "between 1e-4 and 1 s",
        )?;
        check(
            "hand.payload_mass",
            p.hand_payload_mass,
            (0.0..=50.0).contains(&p.hand_payload_mass),
            "between 0 and 50 kg",
        )?;
        check(
            "shoulder.flexion",
            p.shoulder_flexion,
            (-1.0..=3.2).contains(&p.shoulder_flexion),
            "between -1 and 3.2 rad",
        )?;
        check(
            "activation_dynamics.activation_time_constant",
            p.activation_time_constant,
            (1.0e-3..=0.5).contains(&p.activation_time_constant),
            "between 1e-3 and 0.5 s",
        )?;
        check(
            "activation_dynamics.deactivation_time_constant",
            p.deactivation_time_constant,
            (1.0e-3..=0.5).contains(&p.deactivation_time_constant),
            "between 1e-3 and 0.5 s",
        )?;
        check(
            "neural_delay",
            p.neural_delay,
            (0.0..=MAX_NEURAL_DELAY).contains(&p.neural_delay),
            "between 0 and 0.2 s",
        )?;
        check(
            "muscle.strength_scale",
            p.muscle_strength_scale,
            (0.0..=10.0).contains(&p.muscle_strength_scale),
            "between 0 and 10",
        )?;
        check(
            "segment.mass_scale",
            p.segment_mass_scale,
            (0.1..=10.0).contains(&p.segment_mass_scale),
            "between 0.1 and 10",
        )?;
        check(
            "solver.step_size",
            p.solver_step_size,
            (SOLVER_STEP_RANGE.0..=SOLVER_STEP_RANGE.1).contains(&p.solver_step_size),
            "between 1e-5 and 2e-3 s",
        )?;
        Ok(())
    }
}
