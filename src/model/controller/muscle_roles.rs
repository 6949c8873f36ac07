//! How the two PID signals reach each muscle: the paper splits each DOF's
//! signal into its two antagonist groups and, for two DOFs, adds or
//! subtracts the signals per muscle by its role.

use crate::model::muscle::{MuscleId, MUSCLE_COUNT};

/// A muscle's role in each DOF: +1 agonist of the positive direction
/// (flexion, pronation), −1 of the negative one (extension, supination), 0 none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleRole {
    pub elbow: f64,
    pub forearm: f64,
}

const fn role(elbow: f64, forearm: f64) -> MuscleRole {
    MuscleRole { elbow, forearm }
}

/// Roles in [`MuscleId::ALL`] order, by each muscle's main moment arms
/// (data/anatomy.md): BIC flexes and supinates; TRI extends; BRA flexes; BRD
/// flexes (its pronation arm changes sign near +16°, so it takes no
/// pronation role); PT flexes and pronates; SUP only supinates.
pub const MUSCLE_ROLES: [MuscleRole; MUSCLE_COUNT] = [
    role(1.0, -1.0), // BIClong
    role(1.0, -1.0), // BICshort
    role(-1.0, 0.0), // TRIlong
    role(-1.0, 0.0), // TRIlat
    role(-1.0, 0.0), // TRImed
    role(1.0, 0.0),  // BRA
    role(1.0, 0.0),  // BRD
    role(1.0, 1.0),  // PT
    role(0.0, -1.0), // SUP
];

/// Each muscle's excitation (0–1): co-contraction plus the role-signed sum of
/// the two clamped PID outputs, clamped to [0, 1].
pub fn excitations(
    elbow_output: f64,
    forearm_output: f64,
    cocontraction: f64,
) -> [f64; MUSCLE_COUNT] {
    MUSCLE_ROLES.map(|r| {
        (cocontraction + r.elbow * elbow_output + r.forearm * forearm_output).clamp(0.0, 1.0)
    })
}

/// The role of one muscle.
pub fn muscle_role(muscle: MuscleId) -> MuscleRole {
    MUSCLE_ROLES[muscle.index()]
}
