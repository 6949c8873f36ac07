//! Equations of motion of the two rotations (Lagrange), in a frame with its
//! origin at the elbow centre and its axes fixed in the world: the elbow
//! centre's acceleration (the shoulder's with the vehicle, plus the upper
//! arm's rotation about the shoulder) enters as an inertial (d'Alembert)
//! load beside gravity, and the forearm's flexion is taken absolutely,
//! ψ = shoulder flexion + elbow flexion.

use nalgebra::Vector3;

use super::segments::SegmentInertia;
use super::GRAVITY;

/// Unit vector along the forearm from the elbow, world frame, at the total
/// flexion angle ψ = shoulder flexion + elbow flexion.
pub fn forearm_axis(total_flexion: f64) -> Vector3<f64> {
    let (s, c) = total_flexion.sin_cos();
    Vector3::new(s, 0.0, -c)
}

/// d(forearm_axis)/dψ: the direction the hand moves as the elbow flexes.
pub fn forearm_axis_derivative(total_flexion: f64) -> Vector3<f64> {
    let (s, c) = total_flexion.sin_cos();
    Vector3::new(c, 0.0, s)
}

/// The elbow flexion axis in the world frame (flexion is a rotation about −y).
pub const FLEXION_AXIS: Vector3<f64> = Vector3::new(0.0, -1.0, 0.0);

/// Generalised forces (N·m) on (elbow, pronation) from gravity, the elbow
/// centre's acceleration (m/s²) and the external hand force and moment.
pub fn external_moments(
    segments: &SegmentInertia,
    total_flexion: f64,
    elbow_centre_acceleration: &[f64; 3],
    hand_force: &[f64; 3],
    hand_moment: &[f64; 3],
) -> (f64, f64) {
    let axis = forearm_axis(total_flexion);
    let hand_direction = forearm_axis_derivative(total_flexion);
    // Effective gravity in the frame translating with the elbow: g − a_E.
    let effective_gravity = Vector3::new(
        -elbow_centre_acceleration[0],
        -elbow_centre_acceleration[1],
        -GRAVITY - elbow_centre_acceleration[2],
    );
    let force = Vector3::from(*hand_force);
    let moment = Vector3::from(*hand_moment);
    // Pronation of a right forearm turns about the axis from wrist to elbow.
    let pronation_axis = -axis;
    let elbow = segments.mass_moment * hand_direction.dot(&effective_gravity)
        + segments.hand_distance * hand_direction.dot(&force)
        + FLEXION_AXIS.dot(&moment);
    let forearm = pronation_axis.dot(&moment);
    (elbow, forearm)
}

/// Angular accelerations (rad/s²) of (flexion, pronation) under generalised
/// forces (N·m), from M(θp)·q̈ + c(θp, q̇) = Q with the elbow inertia varying
/// with pronation (flat hand) and the centrifugal/Coriolis terms it brings.
/// `flexion_velocity` and the flexion acceleration returned are the
/// forearm's absolute ones, ψ̇ and ψ̈ (the upper arm's rate included).
pub fn accelerations(
    segments: &SegmentInertia,
    forearm_angle: f64,
    flexion_velocity: f64,
    forearm_velocity: f64,
    elbow_moment: f64,
    forearm_moment: f64,
) -> (f64, f64) {
    let (elbow_inertia, elbow_inertia_slope) = segments.elbow_inertia(forearm_angle);
    let flexion =
        (elbow_moment - elbow_inertia_slope * flexion_velocity * forearm_velocity) / elbow_inertia;
    let forearm = (forearm_moment
        + 0.5 * elbow_inertia_slope * flexion_velocity * flexion_velocity)
        / segments.forearm_axial_inertia;
    (flexion, forearm)
}

/// Kinetic energy (J) of the forearm and hand.
pub fn kinetic_energy(
    segments: &SegmentInertia,
    forearm_angle: f64,
    elbow_velocity: f64,
    forearm_velocity: f64,
) -> f64 {
    let (elbow_inertia, _) = segments.elbow_inertia(forearm_angle);
    0.5 * elbow_inertia * elbow_velocity * elbow_velocity
        + 0.5 * segments.forearm_axial_inertia * forearm_velocity * forearm_velocity
}

/// Gravitational potential energy (J), zero with the forearm horizontal.
pub fn gravity_energy(segments: &SegmentInertia, total_flexion: f64) -> f64 {
    -segments.mass_moment * GRAVITY * total_flexion.cos()
}
