//! How the three muscles that cross the shoulder (BIClong, BICshort,
//! TRIlong) change length with `shoulder.flexion`. MoBL-ARMS 4.1's shoulder
//! and elbow moment arms are separable (data/anatomy.md), so the shoulder adds a
//! length change of its own angle to the elbow/pronation path.

use super::shoulder_coefficients as fit;
use super::MuscleId;

/// The shoulder flexion range the fits were made on (rad): MoBL's 0–90°,
/// the FMU's usual range. Outside it the path continues as a straight line
/// with the moment arm at the nearer end (C¹), so that an arm extended
/// behind the body or raised above the head keeps bounded, plausible lengths
/// instead of a quartic's.
pub const FITTED_SHOULDER_RANGE: (f64, f64) = (0.0, std::f64::consts::FRAC_PI_2);

/// A biarticular muscle's path over the shoulder: its length change from
/// the hanging arm Δl(q) = Σ_{k=1..4} b_k q^k (m) inside
/// [`FITTED_SHOULDER_RANGE`], fitted to MoBL's lengths, and the moment arm
/// about shoulder flexion r_s = −dΔl/dq that follows from it (m, + =
/// shortens as the arm flexes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShoulderPath {
    /// b_1..b_4 (m/rad^k).
    length_coefficients: [f64; 4],
}

impl ShoulderPath {
    /// The shoulder path of a muscle, `None` for one that does not cross the
    /// shoulder (fits: tools/fit_shoulder_paths.py, MoBL's flexion plane).
    pub fn of(muscle: MuscleId) -> Option<Self> {
        let length_coefficients = match muscle {
            MuscleId::BIClong => fit::BICLONG,
            MuscleId::BICshort => fit::BICSHORT,
            MuscleId::TRIlong => fit::TRILONG,
            _ => return None,
        };
        Some(ShoulderPath {
            length_coefficients,
        })
    }

    /// The same path for a body whose lengths are `factor` times the
    /// reference's (every length change and moment arm times `factor`).
    pub fn scaled(self, factor: f64) -> Self {
        ShoulderPath {
            length_coefficients: self.length_coefficients.map(|b| b * factor),
        }
    }

    /// Path length change from the hanging arm (m) at the flexion angle (rad).
    pub fn length_change(&self, shoulder_flexion: f64) -> f64 {
        let fitted = shoulder_flexion.clamp(FITTED_SHOULDER_RANGE.0, FITTED_SHOULDER_RANGE.1);
        self.fitted_length_change(fitted)
            - self.fitted_moment_arm(fitted) * (shoulder_flexion - fitted)
    }

    /// Moment arm about shoulder flexion (m) at the flexion angle (rad).
    pub fn moment_arm(&self, shoulder_flexion: f64) -> f64 {
        self.fitted_moment_arm(
            shoulder_flexion.clamp(FITTED_SHOULDER_RANGE.0, FITTED_SHOULDER_RANGE.1),
        )
    }

    /// Δl(q) of the fit.
    fn fitted_length_change(&self, q: f64) -> f64 {
        self.length_coefficients
            .iter()
            .rev()
            .fold(0.0, |sum, &b| sum * q + b)
            * q
    }

    /// −dΔl/dq of the fit.
    fn fitted_moment_arm(&self, q: f64) -> f64 {
        -self
            .length_coefficients
            .iter()
            .enumerate()
            .rev()
            .fold(0.0, |sum, (k, &b)| sum * q + (k as f64 + 1.0) * b)
    }
}
