//! All nine paths at one pose in one pass: the coefficients are stored by
//! monomial across the muscles, so each monomial of the pose multiplies a row
//! of nine coefficients (a matrix-vector product the compiler vectorises).
//! The sums run in the same order as [`PathPolynomial::at_pose`], so every
//! muscle's result equals its own `path.at_pose` bit for bit.

use super::path::{PathPoint, Pose, MONOMIALS, MONOMIAL_COUNT};
use super::{MuscleProperties, MUSCLE_COUNT};

#[cfg(doc)]
use super::path::PathPolynomial;

/// The muscles' paths, coefficients by monomial (row) and muscle (column).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathGeometry {
    coefficients: [[f64; MUSCLE_COUNT]; MONOMIAL_COUNT],
    length_constant: [f64; MUSCLE_COUNT],
}

impl PathGeometry {
    /// The geometry of the muscles' paths.
    pub fn new(muscles: &[MuscleProperties; MUSCLE_COUNT]) -> Self {
        PathGeometry {
            coefficients: std::array::from_fn(|k| {
                muscles.map(|m| m.path.polynomial.coefficients[k])
            }),
            length_constant: muscles.map(|m| m.path.length_constant),
        }
    }

    /// Every muscle's length and moment arms at a pose.
    pub fn at_pose(&self, pose: &Pose) -> [PathPoint; MUSCLE_COUNT] {
        let mut value = [0.0; MUSCLE_COUNT];
        let mut elbow_slope = [0.0; MUSCLE_COUNT];
        let mut forearm_slope = [0.0; MUSCLE_COUNT];
        for (k, row) in self.coefficients.iter().enumerate() {
            let (elbow_power, forearm_power) = MONOMIALS[k];
            for m in 0..MUSCLE_COUNT {
                value[m] += row[m] * pose.value[k];
            }
            if elbow_power > 0 {
                for m in 0..MUSCLE_COUNT {
                    elbow_slope[m] += row[m] * pose.elbow_slope[k];
                }
            }
            if forearm_power > 0 {
                for m in 0..MUSCLE_COUNT {
                    forearm_slope[m] += row[m] * pose.forearm_slope[k];
                }
            }
        }
        std::array::from_fn(|m| PathPoint {
            length: self.length_constant[m] - value[m],
            elbow_moment_arm: elbow_slope[m],
            forearm_moment_arm: forearm_slope[m],
        })
    }
}
