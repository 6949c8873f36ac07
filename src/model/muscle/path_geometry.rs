//! All nine paths at one pose in one pass. The distinct path polynomials
//! (the two heads of biceps share one fit, as do the three heads of
//! triceps: their MoBL moment arms are equal) are stored by monomial across polynomials, so
//! each monomial of the pose multiplies one row of coefficients: a
//! matrix-vector product the compiler vectorises, 6 polynomials for 9 paths.
//! The sums are `PolynomialSums::at_pose`, which each muscle's own
//! `path.at_pose` uses too, so the results agree bit for bit. The muscles
//! crossing the shoulder add their length change with its flexion.

use super::path::{PathPoint, PathPolynomial, PolynomialSums, Pose, MONOMIAL_COUNT};
use super::{MuscleProperties, ShoulderPath, MUSCLE_COUNT};

/// Polynomial lanes evaluated when the distinct polynomials fit in them (an
/// even count, for two-wide vector registers); otherwise all nine are.
const NARROW_LANES: usize = 6;

/// The muscles' paths: coefficients by monomial (row) and distinct
/// polynomial (column), and each muscle's polynomial and length constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathGeometry {
    coefficients: [[f64; MUSCLE_COUNT]; MONOMIAL_COUNT],
    polynomial_count: usize,
    polynomial_of: [usize; MUSCLE_COUNT],
    length_constant: [f64; MUSCLE_COUNT],
    /// Each biarticular muscle's shoulder path and its length change at the
    /// shoulder posture its path was taken at (m).
    shoulder: [Option<(ShoulderPath, f64)>; MUSCLE_COUNT],
}

impl PathGeometry {
    /// The geometry of the muscles' paths.
    pub fn new(muscles: &[MuscleProperties; MUSCLE_COUNT]) -> Self {
        let mut distinct: Vec<PathPolynomial> = Vec::with_capacity(MUSCLE_COUNT);
        let polynomial_of = muscles.map(|muscle| {
            let polynomial = muscle.path.polynomial;
            distinct
                .iter()
                .position(|p| *p == polynomial)
                .unwrap_or_else(|| {
                    distinct.push(polynomial);
                    distinct.len() - 1
                })
        });
        PathGeometry {
            coefficients: std::array::from_fn(|k| {
                std::array::from_fn(|lane| distinct.get(lane).map_or(0.0, |p| p.coefficients[k]))
            }),
            polynomial_count: distinct.len(),
            polynomial_of,
            length_constant: muscles.map(|m| m.path.length_constant),
            shoulder: muscles.map(|m| {
                m.shoulder_path
                    .map(|s| (s, s.length_change(m.path_shoulder_flexion)))
            }),
        }
    }

    /// How many distinct polynomials the nine paths need.
    pub fn polynomial_count(&self) -> usize {
        self.polynomial_count
    }

    /// Every muscle's length and moment arms at a pose, the upper arm
    /// flexed by `shoulder_flexion` (rad).
    pub fn at_pose(&self, pose: &Pose, shoulder_flexion: f64) -> [PathPoint; MUSCLE_COUNT] {
        let mut points = self.at_elbow_and_forearm(pose);
        for (point, shoulder) in points.iter_mut().zip(&self.shoulder) {
            if let Some((path, length_change_of_path)) = shoulder {
                point.length += path.length_change(shoulder_flexion) - length_change_of_path;
                point.shoulder_moment_arm = path.moment_arm(shoulder_flexion);
            }
        }
        points
    }

    /// The paths over elbow and forearm alone (the shoulder as the
    /// muscles' paths were taken).
    fn at_elbow_and_forearm(&self, pose: &Pose) -> [PathPoint; MUSCLE_COUNT] {
        if self.polynomial_count <= NARROW_LANES {
            self.paths(&PolynomialSums::<NARROW_LANES>::at_pose(
                &self.coefficients,
                pose,
            ))
        } else {
            self.paths(&PolynomialSums::<MUSCLE_COUNT>::at_pose(
                &self.coefficients,
                pose,
            ))
        }
    }

    /// Each muscle's path point from its polynomial's sums.
    fn paths<const L: usize>(&self, sums: &PolynomialSums<L>) -> [PathPoint; MUSCLE_COUNT] {
        std::array::from_fn(|m| sums.path_point(self.polynomial_of[m], self.length_constant[m]))
    }
}
