//! Muscle-tendon path length as a function of both joint angles, and the
//! moment arms that follow from it by virtual work (r = −∂l/∂θ).

use std::f64::consts::FRAC_PI_2;

/// Reference pose of the path lengths: elbow 90°, pronation 0 (data/anatomy.md).
pub const REFERENCE_POSE: (f64, f64) = (FRAC_PI_2, 0.0);

/// Highest power of either angle in a path polynomial.
const MAX_POWER: usize = 5;

/// Powers (i, j) of the monomials θe^i·θp^j a path polynomial may use:
/// i ≤ 5, j ≤ 4, 1 ≤ i + j ≤ 5 (the fit's basis, tools/fit_muscle_paths.py);
/// the constant term is the length's own. Ordered θp alone, θe alone, then
/// both, so that each group's sums run without a test per row
/// ([`PolynomialSums::at_pose`]).
pub(super) const MONOMIALS: [(usize, usize); MONOMIAL_COUNT] = [
    (0, 1),
    (0, 2),
    (0, 3),
    (0, 4),
    (1, 0),
    (2, 0),
    (3, 0),
    (4, 0),
    (5, 0),
    (1, 1),
    (1, 2),
    (1, 3),
    (1, 4),
    (2, 1),
    (2, 2),
    (2, 3),
    (3, 1),
    (3, 2),
    (4, 1),
];
/// Monomials with θp alone ([`MONOMIALS`]`[..FOREARM_ONLY]`: θp^1…θp^4, so
/// also the highest power of θp), then θe alone (up to `MIXED_START`), then
/// both.
const FOREARM_ONLY: usize = 4;
const MIXED_START: usize = 9;
pub(super) const MONOMIAL_COUNT: usize = 19;

/// The monomials of `MONOMIALS` and their two partial derivatives at one
/// pose: computed once per pose and shared by all muscles.
#[derive(Debug, Clone, Copy)]
pub struct Pose {
    pub(super) value: [f64; MONOMIAL_COUNT],
    pub(super) elbow_slope: [f64; MONOMIAL_COUNT],
    pub(super) forearm_slope: [f64; MONOMIAL_COUNT],
}

/// θ^n and its slope n·θ^(n−1) (0 for n = 0) for n = 0 … [`MAX_POWER`].
fn powers_and_slopes(angle: f64) -> ([f64; MAX_POWER + 1], [f64; MAX_POWER + 1]) {
    let mut power = [1.0; MAX_POWER + 1];
    let mut slope = [0.0; MAX_POWER + 1];
    for n in 1..=MAX_POWER {
        power[n] = power[n - 1] * angle;
        slope[n] = n as f64 * power[n - 1];
    }
    (power, slope)
}

impl Pose {
    /// The pose (elbow flexion, pronation) in rad.
    pub fn new(elbow_angle: f64, forearm_angle: f64) -> Self {
        let (elbow, elbow_slope) = powers_and_slopes(elbow_angle);
        let (forearm, forearm_slope) = powers_and_slopes(forearm_angle);
        let mut pose = Pose {
            value: [0.0; MONOMIAL_COUNT],
            elbow_slope: [0.0; MONOMIAL_COUNT],
            forearm_slope: [0.0; MONOMIAL_COUNT],
        };
        // The groups of [`MONOMIALS`] in their order, as loops the compiler
        // unrolls with every index folded (a loop over the table itself was
        // not: twice the instructions of the whole path sum);
        // `the_pose_holds_each_monomial_of_the_table` checks the two agree.
        pose.value[..FOREARM_ONLY].copy_from_slice(&forearm[1..=FOREARM_ONLY]);
        pose.forearm_slope[..FOREARM_ONLY].copy_from_slice(&forearm_slope[1..=FOREARM_ONLY]);
        pose.value[FOREARM_ONLY..MIXED_START].copy_from_slice(&elbow[1..]);
        pose.elbow_slope[FOREARM_ONLY..MIXED_START].copy_from_slice(&elbow_slope[1..]);
        let mut k = MIXED_START;
        for i in 1..MAX_POWER {
            for j in 1..=(MAX_POWER - i).min(FOREARM_ONLY) {
                pose.value[k] = elbow[i] * forearm[j];
                pose.elbow_slope[k] = elbow_slope[i] * forearm[j];
                pose.forearm_slope[k] = elbow[i] * forearm_slope[j];
                k += 1;
            }
        }
        pose
    }
}

/// A polynomial P(θe, θp) = Σ c_ij θe^i θp^j over `MONOMIALS` (m), with a
/// coefficient for every monomial (zero where the fit has none): a fixed,
/// branch-free sum the compiler unrolls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPolynomial {
    /// c_ij (m/rad^(i+j)) of each monomial of [`MONOMIALS`].
    pub(super) coefficients: [f64; MONOMIAL_COUNT],
}

/// P, ∂P/∂θe and ∂P/∂θp of `L` polynomials at one pose (m, m/rad).
pub(super) struct PolynomialSums<const L: usize> {
    pub(super) value: [f64; L],
    pub(super) elbow_slope: [f64; L],
    pub(super) forearm_slope: [f64; L],
}

impl<const L: usize> PolynomialSums<L> {
    /// The sums of the first `L` polynomials whose coefficients stand by
    /// monomial (row) and polynomial (lane), at a pose. The one summation of
    /// every path evaluation, so all agree bit for bit.
    // Index loops over constant ranges: they unroll with the indices folded
    // (the iterator form clippy suggests cost 3-5 % more instructions per
    // simulated second).
    #[allow(clippy::needless_range_loop)]
    pub(super) fn at_pose<const W: usize>(
        coefficients: &[[f64; W]; MONOMIAL_COUNT],
        pose: &Pose,
    ) -> Self {
        let [mut value, mut elbow_slope, mut forearm_slope] = [[0.0; L]; 3];
        // A monomial without θe (θp) has no slope in it: its group skips
        // that sum rather than adding zeros.
        let add = |sums: &mut [f64; L], row: &[f64; W], factor: f64| {
            for lane in 0..L {
                sums[lane] += row[lane] * factor;
            }
        };
        for k in 0..FOREARM_ONLY {
            add(&mut value, &coefficients[k], pose.value[k]);
            add(&mut forearm_slope, &coefficients[k], pose.forearm_slope[k]);
        }
        for k in FOREARM_ONLY..MIXED_START {
            add(&mut value, &coefficients[k], pose.value[k]);
            add(&mut elbow_slope, &coefficients[k], pose.elbow_slope[k]);
        }
        for k in MIXED_START..MONOMIAL_COUNT {
            add(&mut value, &coefficients[k], pose.value[k]);
            add(&mut elbow_slope, &coefficients[k], pose.elbow_slope[k]);
            add(&mut forearm_slope, &coefficients[k], pose.forearm_slope[k]);
        }
        PolynomialSums {
            value,
            elbow_slope,
            forearm_slope,
        }
    }

    /// The length and moment arms of the path of polynomial `lane` with the
    /// given length constant: l = constant − P, r = ∂P/∂θ.
    pub(super) fn path_point(&self, lane: usize, length_constant: f64) -> PathPoint {
        PathPoint {
            length: length_constant - self.value[lane],
            elbow_moment_arm: self.elbow_slope[lane],
            forearm_moment_arm: self.forearm_slope[lane],
            shoulder_moment_arm: 0.0,
        }
    }
}

impl PathPolynomial {
    /// The polynomial of the coefficients (i, j, c_ij); panics on a
    /// monomial outside `MONOMIALS` or on a repeated one.
    pub fn new(terms: &[(i32, i32, f64)]) -> Self {
        let mut coefficients = [0.0; MONOMIAL_COUNT];
        let mut seen = [false; MONOMIAL_COUNT];
        for &(i, j, c) in terms {
            let index = MONOMIALS
                .iter()
                .position(|&m| m == (i as usize, j as usize))
                .unwrap_or_else(|| panic!("no monomial θe^{i}·θp^{j} in a path polynomial"));
            assert!(!seen[index], "θe^{i}·θp^{j} repeated in a path polynomial");
            seen[index] = true;
            coefficients[index] = c;
        }
        PathPolynomial { coefficients }
    }

    /// P, ∂P/∂θe and ∂P/∂θp at a pose.
    fn at_pose(&self, pose: &Pose) -> PolynomialSums<1> {
        PolynomialSums::at_pose(&self.coefficients.map(|c| [c]), pose)
    }
}

/// A muscle's path: l(θe, θp) = l_ref − (P(θe, θp) − P(θe_ref, θp_ref)), so
/// the moment arms are r = −∂l/∂θ = ∂P/∂θ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MusclePath {
    /// l_ref + P(θe_ref, θp_ref), the constant of the length (m).
    pub(super) length_constant: f64,
    pub(super) polynomial: PathPolynomial,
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
    /// Shoulder flexion moment arm (m), + = flexing: set by
    /// [`crate::model::muscle::PathGeometry`], which knows the shoulder's
    /// posture; 0 from a [`MusclePath`] alone, which spans elbow and forearm.
    pub shoulder_moment_arm: f64,
}

impl MusclePath {
    /// A path with the given length at [`REFERENCE_POSE`] and coefficients
    /// (i, j, c_ij) of its polynomial.
    pub fn new(length_at_reference: f64, coefficients: &[(i32, i32, f64)]) -> Self {
        let polynomial = PathPolynomial::new(coefficients);
        let reference = polynomial.at_pose(&Pose::new(REFERENCE_POSE.0, REFERENCE_POSE.1));
        MusclePath {
            length_constant: length_at_reference + reference.value[0],
            polynomial,
        }
    }

    /// The same path, longer by `length_change` (m) at every pose: the
    /// shoulder's share of a biarticular muscle's length.
    pub fn lengthened(self, length_change: f64) -> Self {
        MusclePath {
            length_constant: self.length_constant + length_change,
            ..self
        }
    }

    /// The same path with every length (and so every moment arm) times
    /// `factor`: a body of another size (geometric similarity).
    pub fn scaled(self, factor: f64) -> Self {
        MusclePath {
            length_constant: self.length_constant * factor,
            polynomial: PathPolynomial {
                coefficients: self.polynomial.coefficients.map(|c| c * factor),
            },
        }
    }

    /// Length and moment arms at a pose.
    pub fn at_pose(&self, pose: &Pose) -> PathPoint {
        self.polynomial
            .at_pose(pose)
            .path_point(0, self.length_constant)
    }

    /// Length and moment arms at the pose (elbow flexion, pronation) in rad.
    pub fn at(&self, elbow_angle: f64, forearm_angle: f64) -> PathPoint {
        self.at_pose(&Pose::new(elbow_angle, forearm_angle))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pose_holds_each_monomial_of_the_table() {
        let (elbow, forearm) = (1.3_f64, -0.7_f64);
        let pose = Pose::new(elbow, forearm);
        let power = |x: f64, n: usize| x.powi(n as i32);
        let slope = |x: f64, n: usize| {
            if n == 0 {
                0.0
            } else {
                n as f64 * power(x, n - 1)
            }
        };
        for (k, &(i, j)) in MONOMIALS.iter().enumerate() {
            let expected = [
                power(elbow, i) * power(forearm, j),
                slope(elbow, i) * power(forearm, j),
                power(elbow, i) * slope(forearm, j),
            ];
            let got = [pose.value[k], pose.elbow_slope[k], pose.forearm_slope[k]];
            for (g, e) in got.iter().zip(expected) {
                assert!(
                    (g - e).abs() <= 1e-14 * e.abs().max(1.0),
                    "θe^{i}·θp^{j}: {got:?} vs {expected:?}"
                );
            }
        }
        // The groups' bounds follow the table.
        assert!(MONOMIALS[..FOREARM_ONLY]
            .iter()
            .all(|&(i, j)| i == 0 && j > 0));
        assert!(MONOMIALS[FOREARM_ONLY..MIXED_START]
            .iter()
            .all(|&(i, j)| i > 0 && j == 0));
        assert!(MONOMIALS[MIXED_START..]
            .iter()
            .all(|&(i, j)| i > 0 && j > 0));
    }
}
