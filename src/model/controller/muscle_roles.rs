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

/// [`excitations`] as an oscillation of the commands with amplitude
/// `amplitude` sees them: each clamp (at 0 and at 1) replaced by the
/// function whose slope is the clamp's describing function at that
/// amplitude (the gain of the first harmonic of a clamped sinusoidal swing
/// about the command). The stability analysis linearises this version: a
/// muscle whose command rests just beyond a clamp takes part in an
/// oscillation of visible size, which the exact clamps' slope (0) hides,
/// and one just inside it takes part only in half of the swing.
pub fn describing_excitations(
    elbow_output: f64,
    forearm_output: f64,
    cocontraction: f64,
    amplitude: f64,
) -> [f64; MUSCLE_COUNT] {
    let ramp = |x: f64| amplitude * describing_ramp(x / amplitude);
    MUSCLE_ROLES.map(|r| {
        let command = cocontraction + r.elbow * elbow_output + r.forearm * forearm_output;
        ramp(command) - ramp(command - 1.0)
    })
}

/// The integral of the describing function of max(x, 0) at amplitude 1 and
/// bias r: 0 for r ≤ −1, r for r ≥ 1, and between them
/// r/2 + (r·asin r + √(1−r²) − (1−r²)^{3/2}/3)/π, whose slope
/// 1/2 + (asin r + r√(1−r²))/π is the first-harmonic gain of
/// max(r + sin θ, 0).
fn describing_ramp(r: f64) -> f64 {
    if r <= -1.0 {
        0.0
    } else if r >= 1.0 {
        r
    } else {
        let root = (1.0 - r * r).sqrt();
        0.5 * r + (r * r.asin() + root - root * root * root / 3.0) / std::f64::consts::PI
    }
}

/// The role of one muscle.
pub fn muscle_role(muscle: MuscleId) -> MuscleRole {
    MUSCLE_ROLES[muscle.index()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_describing_ramp_has_the_clamps_describing_function_as_slope() {
        // Slope by central differences against the first-harmonic gain of
        // max(r + sin θ, 0), (1/π)∫ max(r + sin θ, 0) sin θ dθ, by
        // quadrature.
        let first_harmonic_gain = |r: f64| {
            let n = 200_000;
            let dtheta = std::f64::consts::TAU / n as f64;
            (0..n)
                .map(|k| {
                    let theta = (k as f64 + 0.5) * dtheta;
                    (r + theta.sin()).max(0.0) * theta.sin()
                })
                .sum::<f64>()
                * dtheta
                / std::f64::consts::PI
        };
        for r in [-1.5, -0.9, -0.5, -0.1, 0.0, 0.3, 0.7, 0.99, 2.0] {
            let h = 1e-6;
            let slope = (describing_ramp(r + h) - describing_ramp(r - h)) / (2.0 * h);
            assert!(
                (slope - first_harmonic_gain(r)).abs() < 1e-4,
                "r {r}: slope {slope}"
            );
            // Above the clamp's ramp, and equal to it beyond the swing.
            assert!(describing_ramp(r) >= r.max(0.0) - 1e-15, "r {r}");
        }
        for r in [-1.0, 1.0] {
            let (below, above) = (describing_ramp(r - 1e-12), describing_ramp(r + 1e-12));
            assert!((below - above).abs() < 1e-9, "jump at {r}");
        }
    }

    #[test]
    fn describing_excitations_tend_to_the_clamped_ones() {
        for (elbow, forearm, cocontraction) in [(0.3, -0.2, 0.0), (-0.8, 0.5, 0.1), (0.9, 0.4, 0.2)]
        {
            let exact = excitations(elbow, forearm, cocontraction);
            let small = describing_excitations(elbow, forearm, cocontraction, 1e-6);
            let wide = describing_excitations(elbow, forearm, cocontraction, 0.3);
            for m in 0..MUSCLE_COUNT {
                assert!(
                    (small[m] - exact[m]).abs() < 1e-6,
                    "{m}: {small:?} {exact:?}"
                );
                assert!((0.0..=1.0).contains(&wide[m]), "{m}: {wide:?}");
            }
            // A wide swing sees a command beyond a clamp as partly inside.
            assert!(wide != exact);
        }
    }
}
