//! The human-like controller's feedforward: an internal model (Wolpert &
//! Kawato 1998) of the arm's own inertia, gravity, passive tissue and muscle
//! capacity turns the planned motion into each muscle's active state that
//! would produce it. Unexpected loads (hand force, vehicle motion) are not in
//! it: feedback deals with those.

use super::movement_plan::PlannedMotion;
use super::muscle_roles::MUSCLE_ROLES;
use crate::model::arm::Physics;
use crate::model::dynamics::external_moments;
use crate::model::muscle::{tension_parts, MuscleId, Pose, MUSCLE_COUNT};

/// The active state (0–1) of each muscle for the planned motion, on top of
/// the co-contraction level every muscle holds (whose net moment the model
/// knows too): the elbow's agonist group shares the moment still needed at
/// one common level (as the paper's groups do); the pronation moment still
/// missing, after the side effect of that group (biceps supinates, PT
/// pronates), comes from the pure pronator (PT) or supinator (SUP), so biceps
/// is not switched off to hold the forearm.
pub fn feedforward(
    physics: &Physics,
    shoulder_flexion: f64,
    strength_scale: f64,
    cocontraction: f64,
    elbow: &PlannedMotion,
    forearm: &PlannedMotion,
) -> [f64; MUSCLE_COUNT] {
    let segments = &physics.segments;
    let (elbow_inertia, _) = segments.elbow_inertia(forearm.angle);
    let (gravity, _) = external_moments(
        segments,
        shoulder_flexion + elbow.angle,
        &[0.0; 3],
        &[0.0; 3],
        &[0.0; 3],
    );
    let mut elbow_needed = elbow_inertia * elbow.acceleration
        - gravity
        - physics.elbow_joint.moment(elbow.angle, elbow.velocity);
    let mut forearm_needed = segments.forearm_axial_inertia * forearm.acceleration
        - physics
            .forearm_joint
            .moment(forearm.angle, forearm.velocity);

    // Moments of each muscle's active force at full activation, at the
    // planned pose and speed; the passive forces and the co-contraction's
    // share come for free.
    let mut active_moments = [(0.0, 0.0); MUSCLE_COUNT];
    let paths = physics
        .paths()
        .at_pose(&Pose::new(elbow.angle, forearm.angle));
    for (m, (muscle, path)) in physics.muscles().iter().zip(&paths).enumerate() {
        let velocity =
            -(path.elbow_moment_arm * elbow.velocity + path.forearm_moment_arm * forearm.velocity);
        let (_, _, tension) = tension_parts(muscle, path.length, velocity, strength_scale);
        let (active, passive) = (tension.active_at_full_activation, tension.passive);
        let baseline = passive + cocontraction * active;
        elbow_needed -= baseline * path.elbow_moment_arm;
        forearm_needed -= baseline * path.forearm_moment_arm;
        active_moments[m] = (
            active * path.elbow_moment_arm,
            active * path.forearm_moment_arm,
        );
    }

    // The elbow group in the needed direction, at a common level.
    let direction = elbow_needed.signum();
    let group = |m: usize| MUSCLE_ROLES[m].elbow * direction > 0.0;
    let capacity: f64 = (0..MUSCLE_COUNT)
        .filter(|&m| group(m))
        .map(|m| active_moments[m].0.abs())
        .sum();
    let level = if capacity > 0.0 {
        (elbow_needed.abs() / capacity).min(1.0 - cocontraction)
    } else {
        0.0
    };
    let mut active = [cocontraction; MUSCLE_COUNT];
    for (m, a) in active.iter_mut().enumerate() {
        if group(m) {
            *a += level;
        }
    }

    // The pronation moment still missing, from PT or SUP.
    let side_effect: f64 = (0..MUSCLE_COUNT)
        .map(|m| (active[m] - cocontraction) * active_moments[m].1)
        .sum();
    let missing = forearm_needed - side_effect;
    let corrector = if missing >= 0.0 {
        MuscleId::PT
    } else {
        MuscleId::SUP
    }
    .index();
    let corrector_capacity = active_moments[corrector].1.abs();
    if corrector_capacity > 0.0 {
        active[corrector] = (active[corrector] + missing.abs() / corrector_capacity).min(1.0);
    }
    active
}
