//! Muscle-tendon path length as a function of both joint angles, and the
//! moment arms that follow from it by virtual work (r = −∂l/∂θ).

use std::f64::consts::FRAC_PI_2;

/// Reference pose of the path lengths: elbow 90°, pronation 0 (anatomy.md).
pub const REFERENCE_POSE: (f64, f64) = (FRAC_PI_2, 0.0);

/// Highest power of either angle in a path polynomial.
const MAX_POWER: usize = 4;

/// A polynomial path: l(θe, θp) = l_ref − Σ c_ij (θe^i θp^j − θe_ref^i θp_ref^j).
#[derive(Debug, Clone, Copy)]
pub struct MusclePath {
    /// Muscle-tendon length at the reference pose (m).
    length_at_reference: f64,
    /// (i, j, c_ij), c_ij in m/rad^(i+j).
    coefficients: &'static [(i32, i32, f64)],
    /// Σ c_ij θe_ref^i θp_ref^j, computed once.
    sum_at_reference: f64,
}

/// Length and moment arms of one muscle at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Muscle-tendon length (m).
    pub length: f64,
    /// Elbow moment arm (m), + = flexion.
    pub elbow_moment_arm: f64,
    /// Pronation moment arm (m), + = pronation.
    pub forearm_moment_arm: f64,
}

/// Powers 0..=MAX_POWER of an angle.
fn powers(angle: f64) -> [f64; MAX_POWER + 1] {
    let mut p = [1.0; MAX_POWER + 1];
    for k in 1..=MAX_POWER {
        p[k] = p[k - 1] * angle;
    }
    p
}

impl MusclePath {
    /// A path with the given length at [`REFERENCE_POSE`] and coefficients.
    pub fn new(length_at_reference: f64, coefficients: &'static [(i32, i32, f64)]) -> Self {
        let mut path = MusclePath {
            length_at_reference,
            coefficients,
            sum_at_reference: 0.0,
        };
        path.sum_at_reference = path.polynomial(REFERENCE_POSE.0, REFERENCE_POSE.1).0;
        path
    }

    /// The sum S(θ) = Σ c_ij θe^i θp^j and its two partial derivatives.
    fn polynomial(&self, elbow_angle: f64, forearm_angle: f64) -> (f64, f64, f64) {
        let pe = powers(elbow_angle);
        let pp = powers(forearm_angle);
        let (mut sum, mut d_elbow, mut d_forearm) = (0.0, 0.0, 0.0);
        for &(i, j, c) in self.coefficients {
            let (i, j) = (i as usize, j as usize);
            sum += c * pe[i] * pp[j];
            if i > 0 {
                d_elbow += c * i as f64 * pe[i - 1] * pp[j];
            }
            if j > 0 {
                d_forearm += c * j as f64 * pe[i] * pp[j - 1];
            }
        }
        (sum, d_elbow, d_forearm)
    }

    /// Length and moment arms at the pose (elbow flexion, pronation) in rad.
    pub fn at(&self, elbow_angle: f64, forearm_angle: f64) -> PathPoint {
        let (sum, d_elbow, d_forearm) = self.polynomial(elbow_angle, forearm_angle);
        PathPoint {
            length: self.length_at_reference - (sum - self.sum_at_reference),
            elbow_moment_arm: d_elbow,
            forearm_moment_arm: d_forearm,
        }
    }
}
