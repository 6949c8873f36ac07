//! The nine Hill-type muscles: their properties, paths over both joints and
//! force (contractile element ∥ parallel elastic element, as in MADYMO).

pub mod hill;
pub mod path;
mod path_coefficients;
pub mod path_geometry;
pub mod properties;
mod shoulder_coefficients;
pub mod shoulder_path;

pub use hill::{muscle_force, tension_parts, MuscleForce, TensionParts};
pub use path::{MusclePath, PathPoint, PathPolynomial, Pose};
pub use path_geometry::PathGeometry;
pub use properties::{muscles, muscles_at_shoulder_flexion, MuscleProperties};
pub use shoulder_path::ShoulderPath;

/// Number of muscles in the model.
pub const MUSCLE_COUNT: usize = 9;

/// The muscles, in the order of every per-muscle array of the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MuscleId {
    BIClong,
    BICshort,
    TRIlong,
    TRIlat,
    TRImed,
    BRA,
    BRD,
    PT,
    SUP,
}

impl MuscleId {
    /// All muscles in array order.
    pub const ALL: [MuscleId; MUSCLE_COUNT] = [
        MuscleId::BIClong,
        MuscleId::BICshort,
        MuscleId::TRIlong,
        MuscleId::TRIlat,
        MuscleId::TRImed,
        MuscleId::BRA,
        MuscleId::BRD,
        MuscleId::PT,
        MuscleId::SUP,
    ];

    /// The muscle's name as in OpenSim/MoBL and in the FMU variable names.
    pub const fn name(self) -> &'static str {
        match self {
            MuscleId::BIClong => "BIClong",
            MuscleId::BICshort => "BICshort",
            MuscleId::TRIlong => "TRIlong",
            MuscleId::TRIlat => "TRIlat",
            MuscleId::TRImed => "TRImed",
            MuscleId::BRA => "BRA",
            MuscleId::BRD => "BRD",
            MuscleId::PT => "PT",
            MuscleId::SUP => "SUP",
        }
    }

    /// Index into per-muscle arrays.
    pub const fn index(self) -> usize {
        self as usize
    }
}
