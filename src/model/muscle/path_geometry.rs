//! All nine paths at one pose in one pass. The distinct path polynomials
//! (the two heads of biceps share one fit, as do TRIlat and TRImed: their
//! MoBL moment arms are equal) are stored by monomial across polynomials, so
//! each monomial of the pose multiplies one row of coefficients: a
//! matrix-vector product the compiler vectorises, 7 polynomials for 9 paths.
//! The sums run in the same order as [`PathPolynomial::at_pose`], so every
//! muscle's result equals its own `path.at_pose` bit for bit.

use super::path::{PathPoint, PathPolynomial, Pose, MONOMIALS, MONOMIAL_COUNT};
use super::{MuscleProperties, MUSCLE_COUNT};

/// Polynomial lanes evaluated when the distinct polynomials fit in them (an
/// even count, for two-wide vector registers); otherwise all nine are.
const NARROW_LANES: usize = 8;

/// P, ∂P/∂θe and ∂P/∂θp of `L` polynomials at one pose (m, m/rad).
struct PolynomialSums<const L: usize> {
    value: [f64; L],
    elbow_slope: [f64; L],
    forearm_slope: [f64; L],
}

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
            self.paths(&self.sums::<NARROW_LANES>(pose))
        } else {
            self.paths(&self.sums::<MUSCLE_COUNT>(pose))
        }
    }

    /// The first `L` polynomials' values and slopes at a pose.
    fn sums<const L: usize>(&self, pose: &Pose) -> PolynomialSums<L> {
        let [mut value, mut elbow_slope, mut forearm_slope] = [[0.0; L]; 3];
        for (k, row) in self.coefficients.iter().enumerate() {
            let (elbow_power, forearm_power) = MONOMIALS[k];
            for lane in 0..L {
                value[lane] += row[lane] * pose.value[k];
            }
            if elbow_power > 0 {
                for lane in 0..L {
                    elbow_slope[lane] += row[lane] * pose.elbow_slope[k];
                }
            }
            if forearm_power > 0 {
                for lane in 0..L {
                    forearm_slope[lane] += row[lane] * pose.forearm_slope[k];
                }
            }
        }
        PolynomialSums {
            value,
            elbow_slope,
            forearm_slope,
        }
    }

    /// Each muscle's path point from its polynomial's sums.
    fn paths<const L: usize>(&self, sums: &PolynomialSums<L>) -> [PathPoint; MUSCLE_COUNT] {
        std::array::from_fn(|m| {
            let lane = self.polynomial_of[m];
            PathPoint {
                length: self.length_constant[m] - sums.value[lane],
                elbow_moment_arm: sums.elbow_slope[lane],
                forearm_moment_arm: sums.forearm_slope[lane],
            }
        })
    }
}
