//! The loads the forearm, hand (with payload) and the muscles crossing the
//! elbow exert on the upper arm, at the elbow centre, in the world frame:
//! what a host applies to its own upper arm or torso.
//!
//! From Newton–Euler on the forearm system as a whole, so the split between
//! joint contact and muscle forces (not modelled as lines of action) does
//! not enter: the upper arm's action on it is what its momentum change
//! needs beyond gravity and the hand loads, and the reaction is minus that.
//! - Force: F = m·g + F_hand − m·a_c, with a_c the combined centre of mass's
//!   acceleration: the elbow centre's a_E (the shoulder's,
//!   `shoulder.acceleration`, plus the upper arm's rotation about it) plus
//!   the forearm's rotation about the elbow at its absolute flexion rate
//!   ψ̇ = q̇ + θ̇e.
//! - Moment about the elbow centre E (moving with the upper arm):
//!   M = r_c × m·g + r_hand × F_hand + M_hand − dH_E/dt − r_c × m·a_E, with
//!   H_E the angular momentum relative to E of the ulna half (turning about
//!   the flexion axis f) and of the radius half and hand (also about the
//!   pronation axis p): H_E = ψ̇·(I_sym·f + ΔI·cos θp·s) + I_ax·θ̇p·p, where
//!   s = cos θp·f + sin θp·(p × f) is the flat hand's sagittal axis, ΔI its
//!   sagittal minus transverse inertia (the tensor whose f-component is the
//!   elbow inertia I_sym + ΔI·cos²θp of [`SegmentInertia::elbow_inertia`]).
//!   Its f and p components are the muscles' and passive joints' moments of
//!   the equations of motion (Euler's equation about f and p is the
//!   Lagrange equation of each joint): those are taken as the model applies
//!   them, exactly, so that no load enters them by rounding; Euler gives the
//!   third, n = p × f, the hinge's constraint moment.
//!
//! Right-arm (model) frame; [`crate::model::ArmSide`] mirrors it for a left arm.

use nalgebra::Vector3;

use super::dynamics::{forearm_axis, forearm_axis_derivative, FLEXION_AXIS};
use super::segments::SegmentInertia;
use super::GRAVITY;

/// Force (N) and moment (N·m) on the upper arm at the elbow centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElbowReaction {
    pub force: [f64; 3],
    pub moment: [f64; 3],
}

/// The motion the reaction follows from: the forearm's absolute flexion
/// ψ (shoulder + elbow, rad), its rate ψ̇ (rad/s) and acceleration ψ̈
/// (rad/s²), with the upper arm's rotation included; pronation (rad), its
/// velocity (rad/s) and acceleration (rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForearmMotion {
    pub total_flexion: f64,
    pub forearm_angle: f64,
    pub flexion_velocity: f64,
    pub forearm_velocity: f64,
    pub flexion_acceleration: f64,
    pub forearm_acceleration: f64,
}

/// Linear momentum (kg·m/s) and angular momentum about the elbow centre
/// (kg·m²/s) of the forearm system relative to the elbow centre (its motion
/// as seen by an observer translating with the elbow): what the reaction's
/// balance is tested against.
pub fn momenta(segments: &SegmentInertia, motion: &ForearmMotion) -> ([f64; 3], [f64; 3]) {
    let frame = Frame::at(motion.total_flexion, motion.forearm_angle);
    let linear = frame.axis_rate * (segments.mass_moment * motion.flexion_velocity);
    let variation = segments.elbow_inertia_pronation_variation;
    let angular = frame.flexion * (segments.elbow_inertia_axisymmetric * motion.flexion_velocity)
        + frame.sagittal * (variation * frame.cos * motion.flexion_velocity)
        + frame.pronation * (segments.forearm_axial_inertia * motion.forearm_velocity);
    (linear.into(), angular.into())
}

/// The forearm's frame: flexion axis f, pronation axis p (wrist to elbow),
/// n = p × f, the hand's sagittal axis s, and dψ(axis)/dψ.
struct Frame {
    flexion: Vector3<f64>,
    pronation: Vector3<f64>,
    normal: Vector3<f64>,
    sagittal: Vector3<f64>,
    axis: Vector3<f64>,
    axis_rate: Vector3<f64>,
    sin: f64,
    cos: f64,
}

impl Frame {
    fn at(total_flexion: f64, forearm_angle: f64) -> Self {
        let axis = forearm_axis(total_flexion);
        let axis_rate = forearm_axis_derivative(total_flexion);
        let pronation = -axis;
        let normal = pronation.cross(&FLEXION_AXIS);
        let (sin, cos) = forearm_angle.sin_cos();
        Frame {
            flexion: FLEXION_AXIS,
            pronation,
            normal,
            sagittal: FLEXION_AXIS * cos + normal * sin,
            axis,
            axis_rate,
            sin,
            cos,
        }
    }
}

/// The reaction on the upper arm for the motion, the elbow centre's
/// acceleration (the shoulder's plus the upper arm's rotation about it) and
/// the hand loads, all in the model's frame;
/// `joint_moments` are the moments (N·m) the muscles and the passive joints
/// apply to the forearm about the flexion and the pronation axis.
pub fn elbow_reaction(
    segments: &SegmentInertia,
    motion: &ForearmMotion,
    joint_moments: (f64, f64),
    elbow_centre_acceleration: &[f64; 3],
    hand_force: &[f64; 3],
    hand_moment: &[f64; 3],
) -> ElbowReaction {
    let frame = Frame::at(motion.total_flexion, motion.forearm_angle);
    let (de, dp) = (motion.flexion_velocity, motion.forearm_velocity);
    let (dde, ddp) = (motion.flexion_acceleration, motion.forearm_acceleration);
    let gravity = Vector3::new(0.0, 0.0, -GRAVITY);
    let elbow_acceleration = Vector3::from(*elbow_centre_acceleration);
    let hand_force = Vector3::from(*hand_force);
    // m·r_c (kg·m) and its second derivative in the upper arm's frame.
    let mass_moment = frame.axis * segments.mass_moment;
    let relative = (frame.axis_rate * dde - frame.axis * (de * de)) * segments.mass_moment;
    let centre_acceleration_times_mass = elbow_acceleration * segments.mass + relative;
    let force = gravity * segments.mass + hand_force - centre_acceleration_times_mass;

    // dH_E/dt (see the module doc), with ṗ = −ψ̇·(d axis/dψ), ṅ = ṗ × f and
    // ṡ = θ̇p·(−sin θp·f + cos θp·n) + sin θp·ṅ.
    let pronation_rate = -frame.axis_rate * de;
    let normal_rate = pronation_rate.cross(&frame.flexion);
    let sagittal_rate =
        (frame.normal * frame.cos - frame.flexion * frame.sin) * dp + normal_rate * frame.sin;
    let variation = segments.elbow_inertia_pronation_variation;
    let angular_momentum_rate = frame.flexion * (segments.elbow_inertia_axisymmetric * dde)
        + frame.sagittal * (variation * (dde * frame.cos - de * frame.sin * dp))
        + sagittal_rate * (variation * de * frame.cos)
        + frame.pronation * (segments.forearm_axial_inertia * ddp)
        + pronation_rate * (segments.forearm_axial_inertia * dp);
    let hand = frame.axis * segments.hand_distance;
    // The upper arm's moment on the forearm system, by Euler's equation;
    // about f and p the joints' own (the same, up to rounding).
    let euler = angular_momentum_rate + mass_moment.cross(&elbow_acceleration)
        - mass_moment.cross(&gravity)
        - hand.cross(&hand_force)
        - Vector3::from(*hand_moment);
    let on_forearm = frame.flexion * joint_moments.0
        + frame.pronation * joint_moments.1
        + frame.normal * frame.normal.dot(&euler);
    let moment = -on_forearm;
    ElbowReaction {
        force: force.into(),
        moment: moment.into(),
    }
}
