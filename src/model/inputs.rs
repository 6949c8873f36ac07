//! The model's inputs, held constant over each communication step.

use serde::{Deserialize, Serialize};

use super::error::InputError;
use super::parameters::ranges::SHOULDER_FLEXION;
use super::upper_arm::{
    UpperArmMotion, MAX_SHOULDER_FLEXION_ACCELERATION, MAX_SHOULDER_FLEXION_VELOCITY,
};

/// Inputs (SI units, world frame: x forward, y left, z up).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// `elbow.target` (rad): specified elbow flexion angle.
    pub elbow_target: f64,
    /// `forearm.target` (rad): specified pronation angle.
    pub forearm_target: f64,
    /// `hand.force.x/y/z` (N): external force at the hand centre.
    pub hand_force: [f64; 3],
    /// `hand.moment.x/y/z` (N·m): external moment on the hand.
    pub hand_moment: [f64; 3],
    /// `shoulder.acceleration.x/y/z` (m/s²): the acceleration of the
    /// shoulder joint centre (the upper arm's origin) from the vehicle's
    /// motion.
    pub shoulder_acceleration: [f64; 3],
    /// `shoulder.flexion` (rad): upper-arm flexion about −y (0 = hanging).
    pub shoulder_flexion: f64,
    /// `shoulder.flexion_velocity` (rad/s): its rate.
    pub shoulder_flexion_velocity: f64,
    /// `shoulder.flexion_acceleration` (rad/s²): its acceleration.
    pub shoulder_flexion_acceleration: f64,
    /// `cocontraction` (1): excitation added to every muscle, 0–1.
    pub cocontraction: f64,
}

impl Default for Inputs {
    fn default() -> Self {
        // Hold the start posture of `Parameters::default()`.
        Inputs {
            elbow_target: 0.2,
            forearm_target: 0.0,
            hand_force: [0.0; 3],
            hand_moment: [0.0; 3],
            shoulder_acceleration: [0.0; 3],
            shoulder_flexion: 0.0,
            shoulder_flexion_velocity: 0.0,
            shoulder_flexion_acceleration: 0.0,
            cocontraction: 0.0,
        }
    }
}

/// Largest accepted magnitudes: a target within ±10 rad (clamped to the range
/// of motion by the model), 1e4 N, 1e3 N·m, 1e3 m/s² (≈100 g: beyond any
/// pre-crash manoeuvre).
pub const MAX_TARGET: f64 = 10.0;
pub const MAX_HAND_FORCE: f64 = 1.0e4;
pub const MAX_HAND_MOMENT: f64 = 1.0e3;
pub const MAX_SHOULDER_ACCELERATION: f64 = 1.0e3;

fn check_input(name: &'static str, value: f64, bound: f64) -> Result<(), InputError> {
    if value.is_finite() && value.abs() <= bound {
        Ok(())
    } else {
        Err(InputError {
            name,
            value,
            requirement: "finite and within the variable's min/max",
        })
    }
}

impl Inputs {
    /// Holds the given posture: targets at those angles, no loads.
    pub fn holding(elbow_angle: f64, forearm_angle: f64) -> Self {
        Inputs {
            elbow_target: elbow_angle,
            forearm_target: forearm_angle,
            ..Inputs::default()
        }
    }

    /// The upper arm's motion as set.
    pub fn upper_arm(&self) -> UpperArmMotion {
        UpperArmMotion {
            flexion: self.shoulder_flexion,
            flexion_velocity: self.shoulder_flexion_velocity,
            flexion_acceleration: self.shoulder_flexion_acceleration,
        }
    }

    /// These inputs with the upper arm moving as `motion`.
    pub fn with_upper_arm(self, motion: UpperArmMotion) -> Self {
        Inputs {
            shoulder_flexion: motion.flexion,
            shoulder_flexion_velocity: motion.flexion_velocity,
            shoulder_flexion_acceleration: motion.flexion_acceleration,
            ..self
        }
    }

    /// Checks every input; the error names the first invalid one by its FMU name.
    pub fn validate(&self) -> Result<(), InputError> {
        check_input("elbow.target", self.elbow_target, MAX_TARGET)?;
        check_input("forearm.target", self.forearm_target, MAX_TARGET)?;
        const FORCE: [&str; 3] = ["hand.force.x", "hand.force.y", "hand.force.z"];
        const MOMENT: [&str; 3] = ["hand.moment.x", "hand.moment.y", "hand.moment.z"];
        const ACCELERATION: [&str; 3] = [
            "shoulder.acceleration.x",
            "shoulder.acceleration.y",
            "shoulder.acceleration.z",
        ];
        for k in 0..3 {
            check_input(FORCE[k], self.hand_force[k], MAX_HAND_FORCE)?;
            check_input(MOMENT[k], self.hand_moment[k], MAX_HAND_MOMENT)?;
            check_input(
                ACCELERATION[k],
                self.shoulder_acceleration[k],
                MAX_SHOULDER_ACCELERATION,
            )?;
        }
        if !(self.shoulder_flexion.is_finite()
            && (SHOULDER_FLEXION.0..=SHOULDER_FLEXION.1).contains(&self.shoulder_flexion))
        {
            return Err(InputError {
                name: "shoulder.flexion",
                value: self.shoulder_flexion,
                requirement: "finite and within the variable's min/max",
            });
        }
        check_input(
            "shoulder.flexion_velocity",
            self.shoulder_flexion_velocity,
            MAX_SHOULDER_FLEXION_VELOCITY,
        )?;
        check_input(
            "shoulder.flexion_acceleration",
            self.shoulder_flexion_acceleration,
            MAX_SHOULDER_FLEXION_ACCELERATION,
        )?;
        if !(0.0..=1.0).contains(&self.cocontraction) {
            return Err(InputError {
                name: "cocontraction",
                value: self.cocontraction,
                requirement: "between 0 and 1",
            });
        }
        Ok(())
    }
}
