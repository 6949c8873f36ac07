//! The forearm's motion under its muscles, passive joints, gravity and
//! external loads: one function shared by the simulated arm and the
//! controller's internal model of it (which sees only the loads it knows).

use super::arm::Physics;
use super::dynamics::{accelerations, external_moments};
use super::muscle::{muscle_force, tension_parts, PathPoint, Pose, TensionParts, MUSCLE_COUNT};
use super::upper_arm::UpperArmMotion;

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

/// Each muscle's path at one motion's pose and its tension parts at that
/// motion's speed: what the internal model's response and its allocation
/// both need, evaluated once per motion (the path polynomials and the
/// force curves are most of a rate evaluation's cost).
#[derive(Debug, Clone, Copy)]
pub struct MuscleStates {
    pub paths: [PathPoint; MUSCLE_COUNT],
    pub tension: [TensionParts; MUSCLE_COUNT],
}

impl MuscleStates {
    /// The muscles of `physics` (strength scaled by `strength_scale`) in
    /// `motion`, the upper arm in `upper_arm`.
    pub fn new(
        physics: &Physics,
        strength_scale: f64,
        upper_arm: &UpperArmMotion,
        motion: &JointMotion,
    ) -> Self {
        let paths = physics.paths().at_pose(
            &Pose::new(motion.elbow_angle, motion.forearm_angle),
            upper_arm.flexion,
        );
        let tension = std::array::from_fn(|m| {
            let path = &paths[m];
            let (_, _, parts) = tension_parts(
                &physics.muscles()[m],
                path.length,
                lengthening_velocity(path, upper_arm, motion),
                strength_scale,
            );
            parts
        });
        MuscleStates { paths, tension }
    }
}

/// A path's lengthening velocity (m/s) in `motion`, the upper arm in
/// `upper_arm`.
fn lengthening_velocity(path: &PathPoint, upper_arm: &UpperArmMotion, motion: &JointMotion) -> f64 {
    -(path.elbow_moment_arm * motion.elbow_velocity
        + path.forearm_moment_arm * motion.forearm_velocity
        + path.shoulder_moment_arm * upper_arm.flexion_velocity)
}

/// [`response`] with the muscles' paths and tension parts in `motion`
/// already evaluated (`muscles`, of [`MuscleStates::new`] for the same
/// physics, strength and motion): the same result.
pub fn response_with(
    physics: &Physics,
    upper_arm: &UpperArmMotion,
    motion: &JointMotion,
    muscles: &MuscleStates,
    active: &[f64; MUSCLE_COUNT],
    loads: &ExternalLoads,
) -> Response {
    // As muscle_force: a·(active part at full activation) + passive.
    let force = std::array::from_fn(|m| {
        let parts = &muscles.tension[m];
        active[m] * parts.active_at_full_activation + parts.passive
    });
    motion_under(physics, upper_arm, motion, &muscles.paths, force, loads)
}

/// The response of an arm (`physics`, its muscles' strength scaled by
/// `strength_scale`, the upper arm moving as `upper_arm`) in `motion` with
/// the muscles' active states `active` (0–1) under `loads`.
pub fn response(
    physics: &Physics,
    strength_scale: f64,
    upper_arm: &UpperArmMotion,
    motion: &JointMotion,
    active: &[f64; MUSCLE_COUNT],
    loads: &ExternalLoads,
) -> Response {
    // Muscles: tension along each path (the active part skipped where the
    // muscle is inactive).
    let paths = physics.paths().at_pose(
        &Pose::new(motion.elbow_angle, motion.forearm_angle),
        upper_arm.flexion,
    );
    let force = std::array::from_fn(|m| {
        let path = &paths[m];
        muscle_force(
            &physics.muscles()[m],
            active[m],
            path.length,
            lengthening_velocity(path, upper_arm, motion),
            strength_scale,
        )
        .tension
    });
    motion_under(physics, upper_arm, motion, &paths, force, loads)
}

/// The response in `motion` with the muscles' tensions `force` (N) along
/// `paths`: their net moments by the moment arms, the passive joints,
/// gravity, vehicle motion and hand loads added, then the accelerations.
/// The upper arm's rotation enters as the elbow centre's acceleration
/// (beside the shoulder's) and in the forearm's absolute flexion rate
/// ψ̇ = q̇ + θ̇e and acceleration, which the inertial terms follow.
fn motion_under(
    physics: &Physics,
    upper_arm: &UpperArmMotion,
    motion: &JointMotion,
    paths: &[PathPoint; MUSCLE_COUNT],
    force: [f64; MUSCLE_COUNT],
    loads: &ExternalLoads,
) -> Response {
    let (mut elbow_muscle_moment, mut forearm_muscle_moment) = (0.0, 0.0);
    for (tension, path) in force.iter().zip(paths) {
        elbow_muscle_moment += tension * path.elbow_moment_arm;
        forearm_muscle_moment += tension * path.forearm_moment_arm;
    }
    // Passive joints, gravity, vehicle motion and hand loads; then motion.
    let elbow_centre_acceleration = upper_arm.elbow_centre_acceleration(
        &loads.shoulder_acceleration,
        physics.segments.upper_arm_length,
    );
    let (elbow_external, forearm_external) = external_moments(
        &physics.segments,
        upper_arm.flexion + motion.elbow_angle,
        &elbow_centre_acceleration,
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
    let (flexion_acceleration, forearm_acceleration) = accelerations(
        &physics.segments,
        motion.forearm_angle,
        motion.elbow_velocity + upper_arm.flexion_velocity,
        motion.forearm_velocity,
        elbow_moment,
        forearm_moment,
    );
    Response {
        elbow_acceleration: flexion_acceleration - upper_arm.flexion_acceleration,
        forearm_acceleration,
        force,
        elbow_muscle_moment,
        forearm_muscle_moment,
    }
}
