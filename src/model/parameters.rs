//! The model's parameters: one typed set with cited defaults, validated on
//! construction of an [`Arm`](super::Arm). Field names follow the FMU
//! variable names (`pid.elbow.kp` is `pid_elbow.kp`).

use serde::{Deserialize, Serialize};

use super::body::{BodyPreset, BodyScale, REFERENCE_BODY_MASS, REFERENCE_STATURE};
use super::controller::{PidOptions, ServoGains};
use super::error::ParameterError;
use super::side::ArmSide;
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
    /// Human-like: a voluntary servo (`human.servo.*`) drives an internal
    /// model of the arm toward the specified angles; its command goes to the
    /// model at once and to the muscles one neural delay later, and
    /// reflex-like PID feedback (`human.pid.*`) acts on the difference
    /// between the model's delayed angles and the arm's.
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
    /// `pid.derivative_filter`: filter the derivative term (time constant
    /// `pid.derivative_filter_time`); false: the plain derivative (the paper).
    pub pid_derivative_filter: bool,
    /// `pid.anti_windup`: conditional-integration anti-windup; false: the
    /// paper's plain integral.
    pub pid_anti_windup: bool,
    /// `controller.mode`.
    pub controller_mode: ControllerMode,
    /// `arm.side`: the right arm, or the left (its mirror image).
    pub arm_side: ArmSide,
    /// `body.preset`: a body size, or [`BodyPreset::Custom`] for
    /// `body.stature` and `body.mass`.
    pub body_preset: BodyPreset,
    /// `body.stature` (m), used with `body.preset` = custom.
    pub body_stature: f64,
    /// `body.mass` (kg), used with `body.preset` = custom.
    pub body_mass: f64,
    /// `controller.adapt_gains`: at initialization, scale the mode's
    /// feedback gains when the linearised closed loop at the start posture
    /// would not decay (see `Arm::initialized`); false: use them as given.
    pub controller_adapt_gains: bool,
    /// `controller.check_vehicle_loads`: at initialization, also analyse the
    /// hold under a sustained 1 g braking and push ([`crate::model::arm::FORE_AFT_LOADS`]),
    /// warn where it grows and, with `controller_adapt_gains`, require the
    /// braking hold to decay; false: the start posture only (two analyses
    /// fewer).
    pub controller_check_vehicle_loads: bool,
    /// `human.max_excitation` (1): the voluntary command's soft upper limit.
    pub human_max_excitation: f64,
    /// `human.activation_tracking_time` (s): time constant in which the
    /// voluntary command brings the internal model's active states to the
    /// ones its servo asks for (through the inverted activation dynamics).
    pub human_activation_tracking_time: f64,
    /// `human.prediction_time` (s): how far ahead the servo predicts the
    /// model's motion (the activation still to come).
    pub human_prediction_time: f64,
    /// `human.servo.elbow.*`, `human.servo.forearm.*`: the voluntary servos.
    pub human_servo_elbow: ServoGains,
    pub human_servo_forearm: ServoGains,
    /// `human.pid.elbow.*`, `human.pid.forearm.*`: reflex-like feedback
    /// gains on (model angle one delay ago − actual angle).
    pub human_pid_elbow: PidGains,
    pub human_pid_forearm: PidGains,
    /// `human.reflex_cocontraction_gain` (1): the feedback gains grow by
    /// this factor per unit co-contraction (reflex gain rises with the
    /// motoneuron pool's activity: automatic gain scaling).
    pub human_reflex_cocontraction_gain: f64,
    /// `hand.payload_mass` (kg): a point mass held at the hand centre.
    pub hand_payload_mass: f64,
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
    /// `solver.step_size` (s): the internal step on the global time grid
    /// (split into sub-steps where the stiffness or, without neural delay,
    /// the local error estimate asks, and in paper mode behind a delay into
    /// sub-steps of at most 0.25 ms, with `solver.error_control`).
    pub solver_step_size: f64,
    /// `solver.error_control`: without neural delay, redo an internal step
    /// with more sub-steps where its local error estimate exceeds the
    /// tolerance; in paper mode behind a delay, split every step into
    /// sub-steps of at most 0.25 ms; false: only the stiffness decides the
    /// sub-steps (a fixed cost per step, for a real-time host).
    pub solver_error_control: bool,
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
            pid_derivative_filter: true,
            pid_anti_windup: true,
            // The most human configuration is the default (issue 10).
            controller_mode: ControllerMode::Human,
            arm_side: ArmSide::Right,
            // The reference subject (de Leva 1996), whose anatomy this is.
            body_preset: BodyPreset::Custom,
            body_stature: REFERENCE_STATURE,
            body_mass: REFERENCE_BODY_MASS,
            controller_adapt_gains: true,
            controller_check_vehicle_loads: true,
            human_max_excitation: 0.9,
            // 0.8 ms (0.4 ms before, 10 ms before the servo planned with
            // its own asked acceleration): planned directly, the active
            // states' lag is T itself, a mode at −1/T. At 0.4 ms (−2500 1/s)
            // the default 0.5 ms RK4 step resolved it poorly (h/T = 1.25):
            // the two-DOF tracking was 1.1e-4 rad off a 100× finer step. At
            // 0.8 ms (−1250 1/s) it is within 2e-6 rad; the price is the
            // pronation held in the fast flexions with 0.5 kg: 0.049 rad in
            // sample (0.045 at 0.4 ms; 0.07 at 2 ms; limit 0.05), 0.046
            // out of sample (0.042).
            human_activation_tracking_time: 0.0008,
            // Human-mode servo: model assumptions, tuned by hand on the
            // conditions the scenario files mark in sample for human mode
            // (the prediction time on the steps with 0.5 kg and shoulder
            // 0.5 rad; the flexion acceleration on the fast flexion from
            // 0.5 rad; the extension speed on the fast flexion from 0.05 rad
            // with 0.5 kg).
            human_prediction_time: 0.055,
            human_servo_elbow: ServoGains {
                position_gain: 30.0,
                velocity_gain: 60.0,
                positive_acceleration: 450.0,
                negative_acceleration: 40.0,
                // The return by extension is planned to at most 8 rad/s, so
                // that gravity does most of it; flexion is not limited below
                // what the arm reaches (7.4 rad/s in the fast flexion).
                positive_speed: 20.0,
                negative_speed: 8.0,
            },
            // Forearm gains 300/800 (80/250 before the servo planned with
            // its own asked acceleration, 50/150 before the paths were
            // fitted on MoBL's whole grid, issue 11): tuned on the in-sample
            // fast flexions with 0.5 kg and shoulder 0.5 rad, where PT
            // saturates against the flexors' supination; the pronation held
            // there deviated by 0.051 rad with 80/250 (limit 0.05), now
            // 0.049. Without the prediction's loop the gains no longer set
            // the integrator's step.
            human_servo_forearm: ServoGains {
                position_gain: 300.0,
                velocity_gain: 800.0,
                positive_acceleration: 3000.0,
                negative_acceleration: 3000.0,
                positive_speed: 20.0,
                negative_speed: 20.0,
            },
            // kd 0.035 (0.05 before the muscles got MoBL's curves, issue 11):
            // at 0.05 the relaxed impedance step overshot by only 0.6–0.8 %,
            // at 0.03 the 1 kg drop and the relaxed braking did not recover
            // in time (scenarios 3, 6, 8; in sample for this choice).
            human_pid_elbow: PidGains {
                kp: 0.5,
                ki: 1.5,
                kd: 0.035,
            },
            human_pid_forearm: PidGains {
                kp: 0.5,
                ki: 2.0,
                kd: 0.03,
            },
            human_reflex_cocontraction_gain: 3.0,
            hand_payload_mass: 0.0,
            // Physiological by default: activation dynamics on.
            activation_dynamics_enabled: true,
            // τ_act 10 ms, τ_deact 40 ms: Zajac 1989; OpenSim arm26 (Thelen 2003).
            activation_time_constant: 0.010,
            deactivation_time_constant: 0.040,
            // 25 ms: the short-latency stretch reflex of the elbow muscles,
            // 20–30 ms (data/anatomy.md; Pruszynski & Scott 2012: 20–50 ms).
            neural_delay: 0.025,
            muscle_strength_scale: 1.0,
            segment_mass_scale: 1.0,
            // 0.5 ms: the delay (25 ms) is a whole number of steps, so every
            // RK4 stage receives the command the same stage sent one delay
            // earlier (the delay line's stage records) and the run is as
            // accurate as without a delay: both angles within 6.5e-6 rad of
            // a 100× finer run in the fast flexion. 1 sub-step (the
            // tracking's −1/T and the muscles' damping at full activation).
            solver_step_size: 0.0005,
            solver_error_control: true,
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
    /// The internal model's activation tracking: a controller time, not a
    /// muscle's (the sub-steps follow its rate 1/time).
    pub const ACTIVATION_TRACKING_TIME: (f64, f64) = (1.0e-4, 0.2);
    /// Up to the longest reflex loops: long-latency reflexes reach 100 ms
    /// (data/anatomy.md).
    pub const NEURAL_DELAY: (f64, f64) = (0.0, 0.2);
    pub const MUSCLE_STRENGTH_SCALE: (f64, f64) = (0.0, 10.0);
    pub const SEGMENT_MASS_SCALE: (f64, f64) = (0.1, 10.0);
    /// Adult statures and body masses: wider than the 1st-percentile
    /// female to the 99th-percentile male (about 1.45–1.95 m, 40–130 kg).
    pub const BODY_STATURE: (f64, f64) = (1.3, 2.2);
    pub const BODY_MASS: (f64, f64) = (30.0, 200.0);
    /// Below, cost without accuracy gain; above, the stiff end stops are no
    /// longer resolved.
    pub const SOLVER_STEP_SIZE: (f64, f64) = (1.0e-6, 2.0e-3);
    pub const HUMAN_MAX_EXCITATION: (f64, f64) = (0.05, 1.0);
    pub const HUMAN_TIME: (f64, f64) = (0.0, 0.2);
    pub const HUMAN_SERVO_GAIN: (f64, f64) = (0.0, 1.0e3);
    pub const HUMAN_ACCELERATION: (f64, f64) = (1.0e-3, 1.0e4);
    pub const HUMAN_SPEED: (f64, f64) = (1.0e-3, 100.0);
    pub const HUMAN_REFLEX_COCONTRACTION_GAIN: (f64, f64) = (0.0, 100.0);
}

fn check(name: &'static str, value: f64, range: (f64, f64)) -> Result<(), ParameterError> {
    if value.is_finite() && value >= range.0 && value <= range.1 {
        Ok(())
    } else {
        Err(ParameterError { name, value, range })
    }
}

impl Parameters {
    /// The relaxed forearm from `elbow_angle_start` (rad): the paper's
    /// controller with every gain 0 and no activation dynamics or delay, so
    /// every muscle has active state 0 and only passive forces act.
    pub fn relaxed(elbow_angle_start: f64) -> Self {
        let zero = PidGains {
            kp: 0.0,
            ki: 0.0,
            kd: 0.0,
        };
        Parameters {
            controller_mode: ControllerMode::Paper,
            controller_adapt_gains: false,
            activation_dynamics_enabled: false,
            neural_delay: 0.0,
            pid_elbow: zero,
            pid_forearm: zero,
            elbow_angle_start,
            ..Parameters::default()
        }
    }

    /// Stature (m) and body mass (kg): the preset's, or the given ones.
    pub fn body_size(&self) -> (f64, f64) {
        self.body_preset
            .size()
            .unwrap_or((self.body_stature, self.body_mass))
    }

    /// The factors the body size scales the reference arm by.
    pub fn body_scale(&self) -> BodyScale {
        let (stature, mass) = self.body_size();
        BodyScale::of(stature, mass)
    }

    /// The feedback gains in force for the controller mode.
    pub fn feedback_gains(&self) -> (PidGains, PidGains) {
        match self.controller_mode {
            ControllerMode::Paper => (self.pid_elbow, self.pid_forearm),
            ControllerMode::Human => (self.human_pid_elbow, self.human_pid_forearm),
        }
    }

    /// The PID additions switched on.
    pub fn pid_options(&self) -> PidOptions {
        PidOptions {
            derivative_filter_time: self
                .pid_derivative_filter
                .then_some(self.pid_derivative_filter_time),
            anti_windup: self.pid_anti_windup,
        }
    }

    /// The parts of the state that evolve under these parameters: the
    /// activation dynamics', and the internal model's in human mode. The
    /// rates and the integrator both take them from here.
    pub fn live_parts(&self) -> LiveParts {
        let human = self.controller_mode == ControllerMode::Human;
        LiveParts {
            active_state: self.activation_dynamics_enabled,
            internal_model: human,
            model_active_state: human && self.activation_dynamics_enabled,
        }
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
            "human.max_excitation",
            p.human_max_excitation,
            ranges::HUMAN_MAX_EXCITATION,
        )?;
        check("body.stature", p.body_stature, ranges::BODY_STATURE)?;
        check("body.mass", p.body_mass, ranges::BODY_MASS)?;
        check(
            "human.activation_tracking_time",
            p.human_activation_tracking_time,
            ranges::ACTIVATION_TRACKING_TIME,
        )?;
        check(
            "human.prediction_time",
            p.human_prediction_time,
            ranges::HUMAN_TIME,
        )?;
        for (dof, servo) in [
            ("elbow", &p.human_servo_elbow),
            ("forearm", &p.human_servo_forearm),
        ] {
            let names = super::controller::voluntary::servo_variable_names(dof);
            check(names[0], servo.position_gain, ranges::HUMAN_SERVO_GAIN)?;
            check(names[1], servo.velocity_gain, ranges::HUMAN_SERVO_GAIN)?;
            check(
                names[2],
                servo.positive_acceleration,
                ranges::HUMAN_ACCELERATION,
            )?;
            check(
                names[3],
                servo.negative_acceleration,
                ranges::HUMAN_ACCELERATION,
            )?;
            check(names[4], servo.positive_speed, ranges::HUMAN_SPEED)?;
            check(names[5], servo.negative_speed, ranges::HUMAN_SPEED)?;
        }
        check(
            "human.reflex_cocontraction_gain",
            p.human_reflex_cocontraction_gain,
            ranges::HUMAN_REFLEX_COCONTRACTION_GAIN,
        )?;
        Ok(())
    }
}
