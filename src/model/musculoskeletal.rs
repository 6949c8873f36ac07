//! The forearm's motion under its muscles, passive joints, gravity and
//! external loads: one function shared by the simulated arm and the
//! controller's internal model of it (which sees only the loads it knows).

use super::arm::Physics;
use super::dynamics::{accelerations, external_moments};
use super::muscle::{muscle_force, Pose, MUSCLE_COUNT};

/// Angles (rad) and velocities (rad/s) of both joints.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointMotion {
    pub elbow_angle: f64,
    pub elbow_velocity: f64,
    pub forearm_angle: f64,
    pub forearm_velocity: f64,
}

impl JointMotion {
    /// At rest at the given angles.
    pub fn resting(elbow_angle: f64, forearm_angle: f64) -> Self {
        JointMotion {
            elbow_angle,
            elbow_velocity: 0.0,
            forearm_angle,
            forearm_velocity: 0.0,
        }
    }
}

/// Loads from outside the arm (world frame, SI units).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExternalLoads {
    /// The upper arm's acceleration (m/s²).
    pub shoulder_acceleration: [f64; 3],
    /// Force (N) at the hand centre.
    pub hand_force: [f64; 3],
    /// Moment (N·m) on the hand.
    pub hand_moment: [f64; 3],
}

/// The arm's response at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Response {
    /// Angular accelerations (rad/s²) of elbow and pronation.
    pub elbow_acceleration: f64,
    pub forearm_acceleration: f64,
    /// Tension of each muscle along its path (N).
    pub force: [f64; MUSCLE_COUNT],
    /// Net muscle moments about the elbow and forearm axes (N·m).
    pub elbow_muscle_moment: f64,
    pub forearm_muscle_moment: f64,
}

/// The response of an arm (`physics`, its muscles' strength scaled by
/// `strength_scale`, the upper arm at `shoulder_flexion`) in `motion` with
/// the muscles' active states `active` (0–1) under `loads`.
pub fn response(
    physics: &Physics,
    strength_scale: f64,
    shoulder_flexion: f64,
    motion: &JointMotion,
    active: &[f64; MUSCLE_COUNT],
    loads: &ExternalLoads,
) -> Response {
    // Muscles: tension along each path, moments by its moment arms.
    let mut force = [0.0; MUSCLE_COUNT];
    let (mut elbow_muscle_moment, mut forearm_muscle_moment) = (0.0, 0.0);
    let paths = physics
        .paths()
        .at_pose(&Pose::new(motion.elbow_angle, motion.forearm_angle));
    for (m, (muscle, path)) in physics.muscles().iter().zip(&paths).enumerate() {
        let lengthening_velocity = -(path.elbow_moment_arm * motion.elbow_velocity
            + path.forearm_moment_arm * motion.forearm_velocity);
        let tension = muscle_force(
            muscle,
            active[m],
            path.length,
            lengthening_velocity,
            strength_scale,
        )
        .tension;
        force[m] = tension;
        elbow_muscle_moment += tension * path.elbow_moment_arm;
        forearm_muscle_moment += tension * path.forearm_moment_arm;
    }

    // Passive joints, gravity, vehicle motion and hand loads; then motion.
    let (elbow_external, forearm_external) = external_moments(
        &physics.segments,
        shoulder_flexion + motion.elbow_angle,
        &loads.shoulder_acceleration,
        &loads.hand_force,
        &loads.hand_moment,
    );
    let elbow_moment = elbow_muscle_moment
        + physics
            .elbow_joint
            .moment(motion.elbow_angle, motion.elbow_velocity)
        + elbow_external;
    let forearm_moment = forearm_muscle_moment
        + physics
            .forearm_joint
            .moment(motion.forearm_angle, motion.forearm_velocity)
        + forearm_external;
    let (elbow_acceleration, forearm_acceleration) = accelerations(
        &physics.segments,
        motion.forearm_angle,
        motion.elbow_velocity,
        motion.forearm_velocity,
        elbow_moment,
        forearm_moment,
    );
    Response {
        elbow_acceleration,
        forearm_acceleration,
        force,
        elbow_muscle_moment,
        forearm_muscle_moment,
    }
}
