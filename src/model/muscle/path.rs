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

/// The powers of both angles at one pose and their slopes, from which the
/// monomials of `MONOMIALS` and their partial derivatives are formed where
/// they are summed (`PolynomialSums::at_pose`): computed once per pose
/// and shared by all muscles.
#[derive(Debug, Clone, Copy)]
pub struct Pose {
    /// θe^n and n·θe^(n−1) for n = 0 … [`MAX_POWER`].
    elbow: [f64; MAX_POWER + 1],
    elbow_slope: [f64; MAX_POWER + 1],
    /// θp^n and n·θp^(n−1).
    forearm: [f64; MAX_POWER + 1],
    forearm_slope: [f64; MAX_POWER + 1],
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
        Pose {
            elbow,
            elbow_slope,
            forearm,
            forearm_slope,
        }
    }

    /// Monomial `k` of [`MONOMIALS`], θe^i·θp^j, and its partial
    /// derivatives (∂/∂θe, ∂/∂θp).
    #[inline(always)]
    fn monomial(&self, k: usize) -> [f64; 3] {
        let (i, j) = MONOMIALS[k];
        [
            self.elbow[i] * self.forearm[j],
            self.elbow_slope[i] * self.forearm[j],
            self.elbow[i] * self.forearm_slope[j],
        ]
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
    /// monomial (row) and polynomial (lane), at a pose, of which only the
    /// first `M` have mixed terms (θe^i·θp^j with i, j > 0; the others'
    /// are zero: [`PathPolynomial::has_mixed_terms`]) and only the first
    /// `F` terms in θp alone ([`PathPolynomial::has_forearm_terms`]). The
    /// one summation of every path evaluation, so all agree bit for bit (a
    /// lane's sum skips only terms that would add an exact zero).
    // Index loops over constant ranges: they unroll with the indices folded
    // (the iterator form clippy suggests cost 3-5 % more instructions per
    // simulated second).
    #[allow(clippy::needless_range_loop)]
    pub(super) fn at_pose<const W: usize, const M: usize, const F: usize>(
        coefficients: &[[f64; W]; MONOMIAL_COUNT],
        pose: &Pose,
    ) -> Self {
        const { assert!(M <= L && F <= L && L <= W) };
        let [mut value, mut elbow_slope, mut forearm_slope] = [[0.0; L]; 3];
        // A monomial without θe (θp) has no slope in it: its group skips
        // that sum rather than adding zeros; so does a lane without mixed
        // terms in the mixed group.
        let add = |sums: &mut [f64; L], row: &[f64; W], factor: f64, lanes: usize| {
            for lane in 0..lanes {
                sums[lane] += row[lane] * factor;
            }
        };
        // A single power (θe^0 or θp^0 = 1) is taken as it is, not
        // multiplied by 1.0.
        for k in 0..FOREARM_ONLY {
            let j = MONOMIALS[k].1;
            add(&mut value, &coefficients[k], pose.forearm[j], F);
            add(
                &mut forearm_slope,
                &coefficients[k],
                pose.forearm_slope[j],
                F,
            );
        }
        for k in FOREARM_ONLY..MIXED_START {
            let i = MONOMIALS[k].0;
            add(&mut value, &coefficients[k], pose.elbow[i], L);
            add(&mut elbow_slope, &coefficients[k], pose.elbow_slope[i], L);
        }
        for k in MIXED_START..MONOMIAL_COUNT {
            let [monomial, elbow_derivative, forearm_derivative] = pose.monomial(k);
            add(&mut value, &coefficients[k], monomial, M);
            add(&mut elbow_slope, &coefficients[k], elbow_derivative, M);
            add(&mut forearm_slope, &coefficients[k], forearm_derivative, M);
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

    /// Whether any monomial with both angles (θe^i·θp^j, i, j > 0) has a
    /// coefficient: not for a muscle crossing one joint only.
    pub fn has_mixed_terms(&self) -> bool {
        self.coefficients[MIXED_START..].iter().any(|&c| c != 0.0)
    }

    /// Whether any monomial in θp alone has a coefficient: not for a muscle
    /// crossing the elbow only.
    pub fn has_forearm_terms(&self) -> bool {
        self.coefficients[..FOREARM_ONLY].iter().any(|&c| c != 0.0)
    }

    /// P, ∂P/∂θe and ∂P/∂θp at a pose.
    fn at_pose(&self, pose: &Pose) -> PolynomialSums<1> {
        PolynomialSums::at_pose::<1, 1, 1>(&self.coefficients.map(|c| [c]), pose)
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
            let got = pose.monomial(k);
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
