//! Per-muscle properties of the nine muscles.
//!
//! Source of every number unless noted: MoBL-ARMS 4.1 (`MOBL_ARMS_41.osim`,
//! Saul et al. 2015, CMBBE; muscle set of Holzbaur et al. 2005, Ann Biomed
//! Eng 33:829), as tabulated in data/anatomy.md: maximum isometric force, optimal
//! fibre length, tendon slack length, pennation at optimal length, and
//! muscle-tendon length at elbow 90°, pronation 0.

use super::path::MusclePath;
use super::path_coefficients as fit;
use super::shoulder_path::ShoulderPath;
use super::{MuscleId, MUSCLE_COUNT};
use crate::model::body::BodyScale;

/// Maximum contraction velocity in optimal fibre lengths per second, the same
/// for all muscles (Thelen 2003; OpenSim Thelen/Millard default, data/anatomy.md).
pub const MAX_CONTRACTION_VELOCITY_IN_OPTIMAL_LENGTHS: f64 = 10.0;

/// Properties of one muscle, set only by [`MuscleProperties::new`], which
/// derives the factors the force evaluation uses (cos α and the normalising
/// factors), so they cannot drift apart. The cited properties are read
/// through methods of the same names.
#[derive(Debug, Clone, Copy)]
pub struct MuscleProperties {
    pub(super) id: MuscleId,
    /// Maximum isometric force F_max (N).
    pub(super) max_isometric_force: f64,
    /// Optimal fibre length l_opt (m).
    pub(super) optimal_fiber_length: f64,
    /// Tendon slack length (m); the tendon is rigid (MADYMO: no tendon element).
    pub(super) tendon_slack_length: f64,
    /// Pennation angle (rad), taken as constant.
    pub(super) pennation_angle: f64,
    /// cos(pennation_angle), used on every force evaluation.
    pub(super) cos_pennation: f64,
    /// Maximum contraction velocity (m/s).
    pub(super) max_contraction_velocity: f64,
    /// 1/(l_opt·cos α): normalised fibre length per metre of path beyond the
    /// tendon slack (1/m), so a force evaluation needs no division.
    pub(super) normalized_length_per_path_length: f64,
    /// 1/(v_max·cos α): normalised fibre velocity per m/s of path (s/m).
    pub(super) normalized_velocity_per_path_velocity: f64,
    /// Muscle-tendon path over both joints.
    pub(super) path: MusclePath,
    /// The path over the shoulder of a muscle that crosses it.
    pub(super) shoulder_path: Option<ShoulderPath>,
    /// The shoulder flexion (rad) whose length change `path` includes.
    pub(super) path_shoulder_flexion: f64,
}

impl MuscleProperties {
    /// A muscle of the given F_max (N), l_opt (m), tendon slack (m),
    /// pennation (rad) and path, with v_max from
    /// [`MAX_CONTRACTION_VELOCITY_IN_OPTIMAL_LENGTHS`] and the derived factors.
    pub fn new(
        id: MuscleId,
        max_isometric_force: f64,
        optimal_fiber_length: f64,
        tendon_slack_length: f64,
        pennation_angle: f64,
        path: MusclePath,
    ) -> Self {
        let cos_pennation = pennation_angle.cos();
        let max_contraction_velocity =
            MAX_CONTRACTION_VELOCITY_IN_OPTIMAL_LENGTHS * optimal_fiber_length;
        MuscleProperties {
            id,
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle,
            cos_pennation,
            max_contraction_velocity,
            normalized_length_per_path_length: 1.0 / (optimal_fiber_length * cos_pennation),
            normalized_velocity_per_path_velocity: 1.0 / (max_contraction_velocity * cos_pennation),
            path,
            shoulder_path: ShoulderPath::of(id),
            path_shoulder_flexion: 0.0,
        }
    }

    /// The muscle with its path taken at the upper arm flexed by
    /// `shoulder_flexion` (rad) instead: a muscle crossing the shoulder gets
    /// the length change between the two postures ([`ShoulderPath`]);
    /// others are unchanged.
    fn at_shoulder_flexion(self, shoulder_flexion: f64) -> Self {
        match self.shoulder_path {
            Some(_) => MuscleProperties {
                path: self
                    .path
                    .lengthened(self.shoulder_length_change(shoulder_flexion)),
                path_shoulder_flexion: shoulder_flexion,
                ..self
            },
            None => self,
        }
    }

    /// How much longer (m) the path is with the upper arm at
    /// `shoulder_flexion` (rad) than at the posture `path` was taken at: 0
    /// for a muscle that does not cross the shoulder.
    pub fn shoulder_length_change(&self, shoulder_flexion: f64) -> f64 {
        self.shoulder_path.map_or(0.0, |s| {
            s.length_change(shoulder_flexion) - s.length_change(self.path_shoulder_flexion)
        })
    }

    /// Moment arm about shoulder flexion (m, + = flexing) at
    /// `shoulder_flexion` (rad): 0 for a muscle that does not cross it.
    pub fn shoulder_moment_arm_at(&self, shoulder_flexion: f64) -> f64 {
        self.shoulder_path
            .map_or(0.0, |s| s.moment_arm(shoulder_flexion))
    }

    /// The path over the shoulder, for a muscle that crosses it.
    pub fn shoulder_path(&self) -> Option<&ShoulderPath> {
        self.shoulder_path.as_ref()
    }

    /// The shoulder flexion (rad) at which [`MuscleProperties::path`] was taken.
    pub fn path_shoulder_flexion(&self) -> f64 {
        self.path_shoulder_flexion
    }

    pub fn id(&self) -> MuscleId {
        self.id
    }

    /// Maximum isometric force F_max (N).
    pub fn max_isometric_force(&self) -> f64 {
        self.max_isometric_force
    }

    /// Optimal fibre length l_opt (m).
    pub fn optimal_fiber_length(&self) -> f64 {
        self.optimal_fiber_length
    }

    /// Tendon slack length (m).
    pub fn tendon_slack_length(&self) -> f64 {
        self.tendon_slack_length
    }

    /// Pennation angle (rad).
    pub fn pennation_angle(&self) -> f64 {
        self.pennation_angle
    }

    /// Maximum contraction velocity (m/s).
    pub fn max_contraction_velocity(&self) -> f64 {
        self.max_contraction_velocity
    }

    /// Muscle-tendon path over both joints.
    pub fn path(&self) -> &MusclePath {
        &self.path
    }

    /// Moment arm about shoulder flexion (m, + = flexing) at the shoulder
    /// posture the path was taken at.
    pub fn shoulder_moment_arm(&self) -> f64 {
        self.shoulder_moment_arm_at(self.path_shoulder_flexion)
    }

    /// The muscle of a body of another size ([`crate::model::body`]): its
    /// lengths (path, moment arms, optimal fibre, tendon slack; so v_max)
    /// times `scale.length`, its maximum isometric force times `scale.mass`.
    pub fn scaled(self, scale: &BodyScale) -> Self {
        let mut muscle = MuscleProperties::new(
            self.id,
            self.max_isometric_force * scale.mass,
            self.optimal_fiber_length * scale.length,
            self.tendon_slack_length * scale.length,
            self.pennation_angle,
            self.path.scaled(scale.length),
        );
        muscle.shoulder_path = self.shoulder_path.map(|s| s.scaled(scale.length));
        muscle.path_shoulder_flexion = self.path_shoulder_flexion;
        muscle
    }
}

/// One row of the table: name, F_max (N), l_opt (m), tendon slack (m),
/// pennation (deg), muscle-tendon length at elbow 90°/pronation 0 (m), fit.
type Row = (
    MuscleId,
    f64,
    f64,
    f64,
    f64,
    f64,
    &'static [(i32, i32, f64)],
);

// [model: MOBL_ARMS_41.osim] via data/anatomy.md; lengths at 90°/0 likewise.
const TABLE: [Row; MUSCLE_COUNT] = [
    (
        MuscleId::BIClong,
        525.1,
        0.1157,
        0.2723,
        0.0,
        0.3872,
        fit::BICLONG,
    ),
    (
        MuscleId::BICshort,
        316.8,
        0.1321,
        0.1923,
        0.0,
        0.3061,
        fit::BICSHORT,
    ),
    (
        MuscleId::TRIlong,
        771.8,
        0.1340,
        0.1430,
        12.0,
        0.3122,
        fit::TRILONG,
    ),
    (
        MuscleId::TRIlat,
        717.5,
        0.1138,
        0.0980,
        9.0,
        0.2012,
        fit::TRILAT,
    ),
    (
        MuscleId::TRImed,
        717.5,
        0.1138,
        0.0908,
        9.0,
        0.1888,
        fit::TRIMED,
    ),
    (
        MuscleId::BRA,
        1177.37,
        0.0858,
        0.0535,
        0.0,
        0.1224,
        fit::BRA,
    ),
    (MuscleId::BRD, 276.0, 0.1726, 0.1330, 0.0, 0.2622, fit::BRD),
    (MuscleId::PT, 557.2, 0.0492, 0.0980, 10.0, 0.1408, fit::PT),
    (MuscleId::SUP, 379.6, 0.0330, 0.0280, 0.0, 0.0641, fit::SUP),
];

/// The nine muscles' properties with the upper arm flexed by
/// `shoulder_flexion` (rad), in [`MuscleId::ALL`] order.
pub fn muscles_at_shoulder_flexion(shoulder_flexion: f64) -> [MuscleProperties; MUSCLE_COUNT] {
    table_muscles().map(|m| m.at_shoulder_flexion(shoulder_flexion))
}

/// The nine muscles' properties, upper arm hanging, in [`MuscleId::ALL`] order.
pub fn muscles() -> [MuscleProperties; MUSCLE_COUNT] {
    muscles_at_shoulder_flexion(0.0)
}

/// The muscles of the table, before the shoulder posture is applied.
fn table_muscles() -> [MuscleProperties; MUSCLE_COUNT] {
    TABLE.map(
        |(id, f_max, l_opt, l_slack, pennation_deg, l_ref, coefficients)| {
            MuscleProperties::new(
                id,
                f_max,
                l_opt,
                l_slack,
                pennation_deg.to_radians(),
                MusclePath::new(l_ref, coefficients),
            )
        },
    )
}
