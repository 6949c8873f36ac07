//! Muscle-tendon path length as a function of both joint angles, and the
//! moment arms that follow from it by virtual work (r = −∂l/∂θ).

use std::f64::consts::FRAC_PI_2;

/// Reference pose of the path lengths: elbow 90°, pronation 0 (anatomy.md).
pub const REFERENCE_POSE: (f64, f64) = (FRAC_PI_2, 0.0);

/// Highest power of either angle in a path polynomial.
const MAX_POWER: usize = 4;

/// Most terms of a path polynomial (i + j ≤ 4 and i ≤ 1 or j ≤ 1: 14).
const MAX_TERMS: usize = 15;

/// One term c·θe^i·θp^j of a path polynomial, with its derivatives'
/// coefficients i·c and j·c and the lowered powers they multiply.
#[derive(Debug, Clone, Copy, Default)]
struct Term {
    elbow_power: usize,
    forearm_power: usize,
    coefficient: f64,
    elbow_derivative: f64,
    lowered_elbow_power: usize,
    forearm_derivative: f64,
    lowered_forearm_power: usize,
}

/// A polynomial path: l(θe, θp) = l_ref − Σ c_ij (θe^i θp^j − θe_ref^i θp_ref^j).
/// The length and both moment arms come out of one pass over the terms.
#[derive(Debug, Clone, Copy)]
pub struct MusclePath {
    /// l_ref + Σ c_ij θe_ref^i θp_ref^j, the constant of the length (m).
    length_constant: f64,
    terms: [Term; MAX_TERMS],
    term_count: usize,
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

/// Length of the power tables: a power of two above MAX_POWER, so that an
/// index masked with `POWER_MASK` needs no bounds check on the hot path.
const POWER_SLOTS: usize = 8;
const POWER_MASK: usize = POWER_SLOTS - 1;

/// The powers 0..=4 of both joint angles at one pose, shared by all muscles.
#[derive(Debug, Clone, Copy)]
pub struct Pose {
    elbow: [f64; POWER_SLOTS],
    forearm: [f64; POWER_SLOTS],
}

impl Pose {
    pub fn new(elbow_angle: f64, forearm_angle: f64) -> Self {
        let powers = |angle: f64| {
            let mut p = [0.0; POWER_SLOTS];
            p[0] = 1.0;
            for k in 1..=MAX_POWER {
                p[k] = p[k - 1] * angle;
            }
            p
        };
        Pose {
            elbow: powers(elbow_angle),
            forearm: powers(forearm_angle),
        }
    }
}

impl MusclePath {
    /// A path with the given length at [`REFERENCE_POSE`] and coefficients
    /// (i, j, c_ij), i, j ≤ 4, at most 15 terms.
    pub fn new(length_at_reference: f64, coefficients: &[(i32, i32, f64)]) -> Self {
        assert!(
            coefficients.len() <= MAX_TERMS,
            "a path has at most {MAX_TERMS} terms"
        );
        let mut terms = [Term::default(); MAX_TERMS];
        for (term, &(i, j, c)) in terms.iter_mut().zip(coefficients) {
            let (i, j) = (i as usize, j as usize);
            assert!(i <= MAX_POWER && j <= MAX_POWER, "powers up to {MAX_POWER}");
            *term = Term {
                elbow_power: i,
                forearm_power: j,
                coefficient: c,
                elbow_derivative: c * i as f64,
                lowered_elbow_power: i.saturating_sub(1),
                forearm_derivative: c * j as f64,
                lowered_forearm_power: j.saturating_sub(1),
            };
        }
        let mut path = MusclePath {
            length_constant: 0.0,
            terms,
            term_count: coefficients.len(),
        };
        let reference = path.at_pose(&Pose::new(REFERENCE_POSE.0, REFERENCE_POSE.1));
        path.length_constant = length_at_reference - reference.length;
        path
    }

    /// Length and moment arms at a pose.
    pub fn at_pose(&self, pose: &Pose) -> PathPoint {
        let (mut sum, mut elbow_moment_arm, mut forearm_moment_arm) = (0.0, 0.0, 0.0);
        for t in &self.terms[..self.term_count] {
            let elbow = pose.elbow[t.elbow_power & POWER_MASK];
            let forearm = pose.forearm[t.forearm_power & POWER_MASK];
            sum += t.coefficient * elbow * forearm;
            elbow_moment_arm +=
                t.elbow_derivative * pose.elbow[t.lowered_elbow_power & POWER_MASK] * forearm;
            forearm_moment_arm +=
                t.forearm_derivative * elbow * pose.forearm[t.lowered_forearm_power & POWER_MASK];
        }
        PathPoint {
            length: self.length_constant - sum,
            elbow_moment_arm,
            forearm_moment_arm,
        }
    }

    /// Length and moment arms at the pose (elbow flexion, pronation) in rad.
    pub fn at(&self, elbow_angle: f64, forearm_angle: f64) -> PathPoint {
        self.at_pose(&Pose::new(elbow_angle, forearm_angle))
    }
}
