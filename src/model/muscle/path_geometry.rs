//! All nine paths at one pose in one pass. The distinct path polynomials
//! (the two heads of biceps share one fit, as do the three heads of
//! triceps: their MoBL moment arms are equal) are stored by monomial across polynomials, so
//! each monomial of the pose multiplies one row of coefficients: a
//! matrix-vector product the compiler vectorises, 6 polynomials for 9 paths.
//! Those with mixed terms (θe^i·θp^j, both powers > 0: BIC, BRD and PT,
//! whose are rounding noise of its fit, ~1e-14) come first, then the other
//! one with terms in θp (SUP), then those of the elbow alone (TRI, BRA): the
//! ten mixed rows and the four rows in θp alone are summed over the first
//! four lanes only (two vector registers).
//! The sums are `PolynomialSums::at_pose`, which each muscle's own
//! `path.at_pose` uses too, so the results agree bit for bit. The muscles
//! crossing the shoulder add their length change with its flexion.

use super::path::{PathPoint, PathPolynomial, PolynomialSums, Pose, MONOMIAL_COUNT};
use super::{MuscleProperties, ShoulderPath, MUSCLE_COUNT};

/// Polynomial lanes evaluated when the distinct polynomials fit in them (an
/// even count, for two-wide vector registers), and of them the lanes whose
/// mixed terms are summed, when those with mixed terms fit in them;
/// otherwise all nine lanes are, mixed terms and all.
const NARROW_LANES: usize = 6;
const NARROW_MIXED_LANES: usize = 4;
const NARROW_FOREARM_LANES: usize = 4;

/// The muscles' paths: coefficients by monomial (row) and distinct
/// polynomial (column), and each muscle's polynomial and length constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathGeometry {
    coefficients: [[f64; MUSCLE_COUNT]; MONOMIAL_COUNT],
    polynomial_count: usize,
    /// How many of the polynomials (the first ones) have mixed terms, and
    /// how many (again the first ones) have mixed terms or terms in θp
    /// alone.
    mixed_count: usize,
    forearm_count: usize,
    polynomial_of: [usize; MUSCLE_COUNT],
    length_constant: [f64; MUSCLE_COUNT],
    /// Each biarticular muscle's shoulder path and its length change at the
    /// shoulder posture its path was taken at (m).
    shoulder: [Option<(ShoulderPath, f64)>; MUSCLE_COUNT],
    /// The shoulder's terms at the flexion the upper arm is held at
    /// ([`PathGeometry::hold_shoulder_at`]): while it is held, every
    /// evaluation uses them instead of evaluating the shoulder paths again.
    held_shoulder: ShoulderTerms,
}

/// What the shoulder's posture adds to each muscle's path at one flexion:
/// the length change from the posture the path was taken at (m) and the
/// shoulder moment arm (m), both 0 for a muscle that does not cross it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ShoulderTerms {
    /// Shoulder flexion (rad) the terms are of.
    flexion: f64,
    length_change: [f64; MUSCLE_COUNT],
    moment_arm: [f64; MUSCLE_COUNT],
}

impl PathGeometry {
    /// The geometry of the muscles' paths.
    pub fn new(muscles: &[MuscleProperties; MUSCLE_COUNT]) -> Self {
        // The distinct polynomials: those with mixed terms first, then
        // those with terms in θp alone.
        let mut distinct: Vec<PathPolynomial> = Vec::with_capacity(MUSCLE_COUNT);
        for muscle in muscles {
            if !distinct.contains(&muscle.path.polynomial) {
                distinct.push(muscle.path.polynomial);
            }
        }
        distinct.sort_by_key(|p| (!p.has_mixed_terms(), !p.has_forearm_terms()));
        let polynomial_of = muscles.map(|muscle| {
            distinct
                .iter()
                .position(|p| *p == muscle.path.polynomial)
                .expect("every muscle's polynomial is among the distinct ones")
        });
        let shoulder = muscles.map(|m| {
            m.shoulder_path
                .map(|s| (s, s.length_change(m.path_shoulder_flexion)))
        });
        PathGeometry {
            coefficients: std::array::from_fn(|k| {
                std::array::from_fn(|lane| distinct.get(lane).map_or(0.0, |p| p.coefficients[k]))
            }),
            polynomial_count: distinct.len(),
            mixed_count: distinct.iter().filter(|p| p.has_mixed_terms()).count(),
            forearm_count: distinct
                .iter()
                .filter(|p| p.has_mixed_terms() || p.has_forearm_terms())
                .count(),
            polynomial_of,
            length_constant: muscles.map(|m| m.path.length_constant),
            shoulder,
            held_shoulder: shoulder_terms(&shoulder, 0.0),
        }
    }

    /// The upper arm is held at `shoulder_flexion` (rad) for now: its
    /// shoulder terms are kept for the evaluations at that flexion. Any
    /// other flexion is still evaluated, so this changes speed, never
    /// results.
    pub fn hold_shoulder_at(&mut self, shoulder_flexion: f64) {
        if shoulder_flexion != self.held_shoulder.flexion {
            self.held_shoulder = shoulder_terms(&self.shoulder, shoulder_flexion);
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
        let moved;
        let shoulder = if shoulder_flexion == self.held_shoulder.flexion {
            &self.held_shoulder
        } else {
            moved = shoulder_terms(&self.shoulder, shoulder_flexion);
            &moved
        };
        for (m, point) in points.iter_mut().enumerate() {
            point.length += shoulder.length_change[m];
            point.shoulder_moment_arm = shoulder.moment_arm[m];
        }
        points
    }

    /// The paths over elbow and forearm alone (the shoulder as the
    /// muscles' paths were taken).
    fn at_elbow_and_forearm(&self, pose: &Pose) -> [PathPoint; MUSCLE_COUNT] {
        if self.polynomial_count <= NARROW_LANES
            && self.mixed_count <= NARROW_MIXED_LANES
            && self.forearm_count <= NARROW_FOREARM_LANES
        {
            self.paths(&PolynomialSums::<NARROW_LANES>::at_pose::<
                MUSCLE_COUNT,
                NARROW_MIXED_LANES,
                NARROW_FOREARM_LANES,
            >(&self.coefficients, pose))
        } else {
            self.paths(&PolynomialSums::<MUSCLE_COUNT>::at_pose::<
                MUSCLE_COUNT,
                MUSCLE_COUNT,
                MUSCLE_COUNT,
            >(&self.coefficients, pose))
        }
    }

    /// Each muscle's path point from its polynomial's sums.
    fn paths<const L: usize>(&self, sums: &PolynomialSums<L>) -> [PathPoint; MUSCLE_COUNT] {
        std::array::from_fn(|m| sums.path_point(self.polynomial_of[m], self.length_constant[m]))
    }
}

/// The shoulder's terms of the muscles with the shoulder paths `shoulder`
/// (each with its length change at the posture its path was taken at) at
/// `shoulder_flexion` (rad).
fn shoulder_terms(
    shoulder: &[Option<(ShoulderPath, f64)>; MUSCLE_COUNT],
    shoulder_flexion: f64,
) -> ShoulderTerms {
    let mut terms = ShoulderTerms {
        flexion: shoulder_flexion,
        length_change: [0.0; MUSCLE_COUNT],
        moment_arm: [0.0; MUSCLE_COUNT],
    };
    for (m, path) in shoulder.iter().enumerate() {
        if let Some((path, length_change_of_path)) = path {
            terms.length_change[m] = path.length_change(shoulder_flexion) - length_change_of_path;
            terms.moment_arm[m] = path.moment_arm(shoulder_flexion);
        }
    }
    terms
}
