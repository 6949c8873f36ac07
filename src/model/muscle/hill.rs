//! Hill-type muscle force: contractile element ∥ parallel elastic element on
//! a rigid tendon, as in MADYMO: F = F_max·(a·f_L(l̃)·f_V(ṽ) + f_PE(l̃)).

use super::MuscleProperties;

/// Width of the Gaussian active force-length curve, exp(−(l̃−1)²/γ):
/// γ = 0.5 (OpenSim Thelen2003Muscle KshapeActive, as in arm26; anatomy.md).
pub const FORCE_LENGTH_SHAPE: f64 = 0.5;
/// Passive force-length exponent k_PE = 4 and strain at F_max ε0 = 0.6
/// (Thelen 2003, J Biomech Eng 125:70).
pub const PASSIVE_SHAPE: f64 = 4.0;
pub const PASSIVE_STRAIN_AT_MAX_FORCE: f64 = 0.6;
/// e^k_PE − 1, so that f_PE reaches 1 at the strain ε0.
const PASSIVE_NORMALIZER: f64 = 53.598_150_033_144_236;
/// Hill's curvature constant of the concentric force-velocity branch,
/// a/F_max = 0.25 (Hill 1938; MADYMO and Thelen 2003 default).
pub const HILL_CURVATURE: f64 = 0.25;
/// Eccentric force plateau f_V(∞) = 1.5 F_max (anatomy.md: 1.4–1.8; Thelen
/// 2003 uses 1.4, Millard 2013 1.4–1.8).
pub const ECCENTRIC_FORCE_PLATEAU: f64 = 1.5;

/// Active force-length factor f_L of the normalised fibre length.
pub fn active_force_length(normalized_fiber_length: f64) -> f64 {
    let strain = normalized_fiber_length - 1.0;
    (-strain * strain * (1.0 / FORCE_LENGTH_SHAPE)).exp()
}

/// Passive force-length factor f_PE (0 below the optimal length).
pub fn passive_force_length(normalized_fiber_length: f64) -> f64 {
    let strain = normalized_fiber_length - 1.0;
    if strain <= 0.0 {
        0.0
    } else {
        ((PASSIVE_SHAPE / PASSIVE_STRAIN_AT_MAX_FORCE) * strain).exp_m1()
            * (1.0 / PASSIVE_NORMALIZER)
    }
}

/// Force-velocity factor f_V of the normalised fibre velocity ṽ = v/v_max
/// (negative when shortening). Concentric: Hill's hyperbola
/// (1 + ṽ)/(1 − ṽ/k), zero at ṽ ≤ −1. Eccentric: a hyperbola rising to the
/// plateau with the same slope at ṽ = 0, so f_V is C¹ there.
pub fn force_velocity(normalized_fiber_velocity: f64) -> f64 {
    let v = normalized_fiber_velocity;
    if v <= -1.0 {
        0.0
    } else if v <= 0.0 {
        (1.0 + v) / (1.0 - v / HILL_CURVATURE)
    } else {
        // slope at 0 of the concentric branch: 1 + 1/k
        let c = (ECCENTRIC_FORCE_PLATEAU - 1.0) / (1.0 + 1.0 / HILL_CURVATURE);
        (ECCENTRIC_FORCE_PLATEAU * v + c) / (v + c)
    }
}

/// The state of one muscle's force at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MuscleForce {
    /// Fibre length (m).
    pub fiber_length: f64,
    /// Fibre velocity (m/s), + = lengthening.
    pub fiber_velocity: f64,
    /// Force along the muscle-tendon path (N), ≥ 0.
    pub tension: f64,
}

/// The two parts of a muscle's tension along its path (N): what the
/// contractile element gives at full activation, and the parallel elastic
/// element's force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionParts {
    pub active_at_full_activation: f64,
    pub passive: f64,
}

/// A muscle's fibre on a rigid tendon at a path length (m) and lengthening
/// velocity (m/s): fibre length (m) and velocity (m/s), and both normalised.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Fiber {
    length: f64,
    velocity: f64,
    normalized_length: f64,
    normalized_velocity: f64,
}

impl Fiber {
    fn new(muscle: &MuscleProperties, path_length: f64, path_velocity: f64) -> Self {
        let beyond_slack = (path_length - muscle.tendon_slack_length).max(0.0);
        Fiber {
            length: beyond_slack / muscle.cos_pennation,
            velocity: path_velocity / muscle.cos_pennation,
            normalized_length: beyond_slack * muscle.normalized_length_per_path_length,
            normalized_velocity: path_velocity * muscle.normalized_velocity_per_path_velocity,
        }
    }
}

/// The tension parts of a fibre (N), F_max·strength·cos α times each
/// curve; `resting` (active state 0) skips the contractile element's curves,
/// whose tension would be multiplied by 0.
fn fiber_tension_parts(
    muscle: &MuscleProperties,
    fiber: &Fiber,
    strength_scale: f64,
    resting: bool,
) -> TensionParts {
    let scale = muscle.max_isometric_force * strength_scale * muscle.cos_pennation;
    TensionParts {
        active_at_full_activation: if resting {
            0.0
        } else {
            scale
                * active_force_length(fiber.normalized_length)
                * force_velocity(fiber.normalized_velocity)
        },
        passive: scale * passive_force_length(fiber.normalized_length),
    }
}

/// Fibre length and velocity of a muscle on a rigid tendon, and its
/// tension parts, at a path length (m) and lengthening velocity (m/s).
/// `strength_scale` multiplies F_max.
pub fn tension_parts(
    muscle: &MuscleProperties,
    path_length: f64,
    path_velocity: f64,
    strength_scale: f64,
) -> (f64, f64, TensionParts) {
    let fiber = Fiber::new(muscle, path_length, path_velocity);
    let parts = fiber_tension_parts(muscle, &fiber, strength_scale, false);
    (fiber.length, fiber.velocity, parts)
}

/// Force of a muscle at the given active state (0–1), path length (m) and
/// path lengthening velocity (m/s). `strength_scale` multiplies F_max.
pub fn muscle_force(
    muscle: &MuscleProperties,
    active_state: f64,
    path_length: f64,
    path_velocity: f64,
    strength_scale: f64,
) -> MuscleForce {
    let fiber = Fiber::new(muscle, path_length, path_velocity);
    let parts = fiber_tension_parts(muscle, &fiber, strength_scale, active_state == 0.0);
    MuscleForce {
        fiber_length: fiber.length,
        fiber_velocity: fiber.velocity,
        tension: active_state * parts.active_at_full_activation + parts.passive,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passive_normalizer_is_e_to_the_shape_minus_one() {
        assert_eq!(PASSIVE_NORMALIZER, PASSIVE_SHAPE.exp() - 1.0);
        let at_max = passive_force_length(1.0 + PASSIVE_STRAIN_AT_MAX_FORCE);
        // (1 + ε0) − 1 is itself off by an ulp of 1: a few ulps of tolerance.
        assert!((at_max - 1.0).abs() < 4e-15, "{at_max}");
    }
}
