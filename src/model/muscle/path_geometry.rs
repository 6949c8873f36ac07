//! All nine paths at one pose in one pass. The distinct path polynomials
//! (the two heads of biceps share one fit, as do the three heads of
//! triceps: their MoBL moment arms are equal) are stored by monomial across polynomials, so
//! each monomial of the pose multiplies one row of coefficients: a
//! matrix-vector product the compiler vectorises, 6 polynomials for 9 paths.
//! The sums are [`PolynomialSums::at_pose`], which each muscle's own
//! `path.at_pose` uses too, so the results agree bit for bit.

use super::path::{PathPoint, PathPolynomial, PolynomialSums, Pose, MONOMIAL_COUNT};
use super::{MuscleProperties, MUSCLE_COUNT};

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
        }
    }

    /// How many distinct polynomials the nine paths need.
    pub fn polynomial_count(&self) -> usize {
        self.polynomial_count
    }

    /// Every muscle's length and moment arms at a pose.
    pub fn at_pose(&self, pose: &Pose) -> [PathPoint; MUSCLE_COUNT] {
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
