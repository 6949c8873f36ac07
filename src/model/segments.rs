//! Forearm and hand: mass, centre of mass and inertia, and the mass matrix of
//! the two rotations.
//!
//! Source: de Leva 1996 (J Biomech 29:1223), Table 4, male (73 kg, a
//! 50th-percentile adult male): forearm 1.62 % of body mass, length 268.9 mm,
//! CoM at 45.74 % from the elbow, radii of gyration 27.6 (sagittal), 26.5
//! (transverse), 12.1 % (longitudinal); hand 0.61 %, length 86.2 mm (wrist to
//! 3rd metacarpale), CoM at 79.00 % from the wrist, radii 62.8, 51.3, 40.1 %.
//!
//! Two bodies: the ulna half of the forearm turns only about the elbow; the
//! radius half and the hand (with any payload) also turn about the forearm
//! long axis. All centres of mass lie on that axis, so pronation moves no
//! mass and gravity acts on the elbow only. The hand is flat (its sagittal
//! and transverse inertias differ), so the elbow's inertia depends on the
//! pronation angle: that is the inertial coupling of the two rotations.

use serde::{Deserialize, Serialize};

use super::body::BodyScale;

/// Body mass of the de Leva 1996 male subject (kg): the reference body.
pub const BODY_MASS: f64 = super::body::REFERENCE_BODY_MASS;
/// Forearm: mass fraction, length (m), CoM fraction from the elbow, radii of
/// gyration (fraction of length) — de Leva 1996, Table 4, male.
pub const FOREARM_MASS_FRACTION: f64 = 0.0162;
pub const FOREARM_LENGTH: f64 = 0.2689;
pub const FOREARM_COM_FRACTION: f64 = 0.4574;
pub const FOREARM_GYRATION_TRANSVERSE: f64 = 0.265;
pub const FOREARM_GYRATION_LONGITUDINAL: f64 = 0.121;
/// Hand — de Leva 1996, Table 4, male.
pub const HAND_MASS_FRACTION: f64 = 0.0061;
pub const HAND_LENGTH: f64 = 0.0862;
pub const HAND_COM_FRACTION: f64 = 0.79;
pub const HAND_GYRATION_SAGITTAL: f64 = 0.628;
pub const HAND_GYRATION_TRANSVERSE: f64 = 0.513;
pub const HAND_GYRATION_LONGITUDINAL: f64 = 0.401;
/// Upper arm length, shoulder to elbow joint centre (m): de Leva 1996,
/// Table 4, male. Only the elbow's path about a moving shoulder uses it.
pub const UPPER_ARM_LENGTH: f64 = 0.2817;
/// Share of the forearm's mass that turns with the radius in pronation.
/// Assumption: radius and ulna of similar mass; no measured split is cited.
pub const RADIUS_SHARE_OF_FOREARM: f64 = 0.5;

/// Inertial properties of forearm + hand (+ payload) about the elbow.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SegmentInertia {
    /// Total mass distal to the elbow, payload included (kg).
    pub mass: f64,
    /// First moment of mass about the elbow along the forearm axis, m·d (kg·m).
    pub mass_moment: f64,
    /// Distance of the hand centre (payload and hand-load point) from the elbow (m).
    pub hand_distance: f64,
    /// Elbow-axis inertia of all parts, the hand's transverse-sagittal
    /// difference excluded (kg·m²): the part independent of pronation.
    pub elbow_inertia_axisymmetric: f64,
    /// Hand inertia about the elbow flexion axis at neutral minus that at
    /// ±90° pronation (kg·m²): I_sag − I_trans of the hand.
    pub elbow_inertia_pronation_variation: f64,
    /// Inertia of the pronating parts about the forearm long axis (kg·m²).
    pub forearm_axial_inertia: f64,
    /// Distance from the shoulder joint centre to the elbow centre (m).
    pub upper_arm_length: f64,
}

impl SegmentInertia {
    /// de Leva's male segments, masses scaled by `mass_scale`, with a point
    /// payload (kg) at the hand centre.
    pub fn new(mass_scale: f64, payload_mass: f64) -> Self {
        SegmentInertia::of_body(&BodyScale::REFERENCE, mass_scale, payload_mass)
    }

    /// [`SegmentInertia::new`] for a body of another size: de Leva's
    /// fractions of its body mass, his lengths times its length scale.
    pub fn of_body(body: &BodyScale, mass_scale: f64, payload_mass: f64) -> Self {
        let body_mass = BODY_MASS * body.mass;
        let forearm_length = FOREARM_LENGTH * body.length;
        let hand_length = HAND_LENGTH * body.length;
        let forearm_mass = FOREARM_MASS_FRACTION * body_mass * mass_scale;
        let hand_mass = HAND_MASS_FRACTION * body_mass * mass_scale;
        let forearm_com = FOREARM_COM_FRACTION * forearm_length;
        let hand_com = forearm_length + HAND_COM_FRACTION * hand_length;
        let forearm_elbow_inertia = forearm_mass
            * ((FOREARM_GYRATION_TRANSVERSE * forearm_length).powi(2) + forearm_com.powi(2));
        // At neutral pronation (thumb up) the elbow axis is the hand's sagittal
        // (antero-posterior in anatomical position) axis; at ±90° its transverse one.
        let hand_sagittal = hand_mass * (HAND_GYRATION_SAGITTAL * hand_length).powi(2);
        let hand_transverse = hand_mass * (HAND_GYRATION_TRANSVERSE * hand_length).powi(2);
        let hand_axial = hand_mass * (HAND_GYRATION_LONGITUDINAL * hand_length).powi(2);
        let forearm_axial = forearm_mass * (FOREARM_GYRATION_LONGITUDINAL * forearm_length).powi(2);
        SegmentInertia {
            mass: forearm_mass + hand_mass + payload_mass,
            mass_moment: forearm_mass * forearm_com + (hand_mass + payload_mass) * hand_com,
            hand_distance: hand_com,
            elbow_inertia_axisymmetric: forearm_elbow_inertia
                + hand_transverse
                + (hand_mass + payload_mass) * hand_com.powi(2),
            elbow_inertia_pronation_variation: hand_sagittal - hand_transverse,
            forearm_axial_inertia: RADIUS_SHARE_OF_FOREARM * forearm_axial + hand_axial,
            upper_arm_length: UPPER_ARM_LENGTH * body.length,
        }
    }

    /// Inertia about the elbow flexion axis at a pronation angle (kg·m²), and
    /// its derivative with respect to that angle (kg·m²/rad).
    pub fn elbow_inertia(&self, forearm_angle: f64) -> (f64, f64) {
        let (s, c) = forearm_angle.sin_cos();
        (
            self.elbow_inertia_axisymmetric + self.elbow_inertia_pronation_variation * c * c,
            -2.0 * self.elbow_inertia_pronation_variation * s * c,
        )
    }
}
