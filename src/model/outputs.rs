//! What the model reports at the current time (computed on request).

use serde::{Deserialize, Serialize};

use super::muscle::MUSCLE_COUNT;

/// Outputs (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Outputs {
    /// `elbow.angle` (rad), `elbow.velocity` (rad/s).
    pub elbow_angle: f64,
    pub elbow_velocity: f64,
    /// `forearm.angle` (rad), `forearm.velocity` (rad/s).
    pub forearm_angle: f64,
    pub forearm_velocity: f64,
    /// `activation.M` (1): active state of each muscle.
    pub activation: [f64; MUSCLE_COUNT],
    /// `excitation.M` (1): the controller's command before delay and dynamics.
    pub excitation: [f64; MUSCLE_COUNT],
    /// `force.M` (N): tension along each muscle's path.
    pub force: [f64; MUSCLE_COUNT],
    /// `hand.position.x/y/z` (m): hand centre relative to the elbow, world frame.
    pub hand_position: [f64; 3],
    /// `controller.elbow.output`, `controller.forearm.output` (1): clamped PID signals.
    pub controller_elbow_output: f64,
    pub controller_forearm_output: f64,
    /// Net muscle moments about the elbow and forearm axes (N·m).
    pub elbow_muscle_moment: f64,
    pub forearm_muscle_moment: f64,
    /// `shoulder.muscle_moment` (N·m, + = flexing the shoulder): the
    /// biarticular muscles' (BIClong, BICshort, TRIlong) moment about the
    /// shoulder's flexion axis, which the elbow reaction does not carry.
    pub shoulder_muscle_moment: f64,
    /// `elbow.reaction.force.x/y/z` (N), `elbow.reaction.moment.x/y/z`
    /// (N·m): the load of the forearm, hand and muscles on the upper arm at
    /// the elbow centre, world frame ([`crate::model::reaction`]).
    pub elbow_reaction_force: [f64; 3],
    pub elbow_reaction_moment: [f64; 3],
}

impl Outputs {
    /// True when every output is finite.
    pub fn is_finite(&self) -> bool {
        let scalars = [
            self.elbow_angle,
            self.elbow_velocity,
            self.forearm_angle,
            self.forearm_velocity,
            self.controller_elbow_output,
            self.controller_forearm_output,
            self.elbow_muscle_moment,
            self.forearm_muscle_moment,
            self.shoulder_muscle_moment,
        ];
        scalars
            .iter()
            .chain(&self.activation)
            .chain(&self.excitation)
            .chain(&self.force)
            .chain(&self.hand_position)
            .chain(&self.elbow_reaction_force)
            .chain(&self.elbow_reaction_moment)
            .all(|v| v.is_finite())
    }
}
