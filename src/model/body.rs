//! Body size: the occupant's stature and body mass, from a preset or given,
//! and the factors they scale the arm by.
//!
//! The reference is the subject the anatomy comes from: de Leva's (1996)
//! adult male, 1.741 m and 73.0 kg, whose segment fractions the forearm and
//! hand use (MoBL-ARMS 4.1's paths are taken as his: Holzbaur et al. 2005
//! built it for a 50th-percentile male). Scaling rules:
//! - lengths (segments, muscle paths, moment arms, optimal fibre and tendon
//!   slack lengths) with stature: geometric similarity, as de Leva's segment
//!   lengths are fractions of stature;
//! - segment masses with body mass (de Leva's mass fractions), so inertias
//!   with mass × stature²;
//! - maximum isometric forces with body mass: upper-limb muscle volume
//!   grows with height × mass (Holzbaur, Murray, Gold & Delp 2007, J Biomech
//!   40:742), and PCSA = volume / fibre length, fibre length ∝ height.
//!
//! Presets: the Hybrid III dummy family's statures and masses (NHTSA's
//! Hybrid III specifications, from the anthropometry of Schneider et al.
//! 1983, UMTRI-83-53): 5th-percentile female 1.501 m (59.1 in), 49.0 kg
//! (108 lb); 50th-percentile male 1.753 m (69.0 in), 78.2 kg (172.3 lb);
//! 95th-percentile male 1.88 m (74 in), 101.2 kg (223 lb). The female keeps
//! the male segment fractions, as the Hybrid III small female is a scaled
//! male.

use serde::{Deserialize, Serialize};

/// de Leva's (1996) male subjects: stature (m) and body mass (kg).
pub const REFERENCE_STATURE: f64 = 1.741;
pub const REFERENCE_BODY_MASS: f64 = 73.0;

/// `body.preset`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BodyPreset {
    /// `body.stature` and `body.mass` as given.
    Custom,
    Female5th,
    Male50th,
    Male95th,
}

impl BodyPreset {
    /// (stature m, body mass kg) of a preset; `None` for [`BodyPreset::Custom`].
    pub fn size(self) -> Option<(f64, f64)> {
        match self {
            BodyPreset::Custom => None,
            // Hybrid III family, NHTSA specifications (see the module doc).
            BodyPreset::Female5th => Some((1.501, 49.0)),
            BodyPreset::Male50th => Some((1.753, 78.2)),
            BodyPreset::Male95th => Some((1.880, 101.2)),
        }
    }
}

/// The factors a body size scales the reference arm by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyScale {
    /// Lengths (1): stature / reference stature.
    pub length: f64,
    /// Masses and maximum isometric forces (1): body mass / reference mass.
    pub mass: f64,
}

impl BodyScale {
    /// The scale of a stature (m) and body mass (kg).
    pub fn of(stature: f64, body_mass: f64) -> Self {
        BodyScale {
            length: stature / REFERENCE_STATURE,
            mass: body_mass / REFERENCE_BODY_MASS,
        }
    }

    /// The reference subject's (all factors 1).
    pub const REFERENCE: BodyScale = BodyScale {
        length: 1.0,
        mass: 1.0,
    };
}
