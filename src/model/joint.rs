//! Passive joint properties: range of motion with smooth stiff end stops,
//! viscous damping and friction of the relaxed joint.

use serde::{Deserialize, Serialize};

/// Elbow flexion range (rad): 0 = full extension to 130° (2.269 rad), the
/// range of MoBL-ARMS 4.1 (Holzbaur et al. 2005) whose moment arms the muscle
/// paths are fitted to (data/mobl_grid_elbow_prosup.csv); active flexion
/// reaches ≈140° (Boone & Azen 1979), but the paths have no data there.
pub const ELBOW_RANGE: (f64, f64) = (0.0, 2.268_928_027_592_628_5);
/// Pronation range (rad), − = supination: ±1.4 rad ≈ ±80°, pronation 76–80°,
/// supination 80–82° (Boone & Azen 1979; AAOS), data/anatomy.md.
pub const PRONATION_RANGE: (f64, f64) = (-1.4, 1.4);

/// Decay lengths inside the range beyond which an end stop's exponential
/// (< e^−36 ≈ 2.3e-16) is taken as 0.
const NEGLIGIBLE_DECAY_LENGTHS: f64 = 36.0;

/// |x| beyond which tanh(x) rounds to ±1 in double precision
/// (1 − tanh 20 ≈ 8.5e-18, below half an ulp of 1).
const TANH_SATURATION: f64 = 20.0;

/// tanh(x), without the libm call where it is exactly ±1 (a moving joint).
fn saturating_tanh(x: f64) -> f64 {
    if x.abs() >= TANH_SATURATION {
        x.signum()
    } else {
        x.tanh()
    }
}

/// Passive properties of one joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PassiveJoint {
    /// Range of motion (rad).
    pub range: (f64, f64),
    /// End-stop moment at the range limit (N·m); it grows by e per
    /// `end_stop_decay` beyond the limit and decays likewise inside it.
    pub end_stop_moment: f64,
    /// Angular length of the end stop's exponential (rad).
    pub end_stop_decay: f64,
    /// Viscous damping (N·m·s/rad).
    pub damping: f64,
    /// Friction moment of the relaxed joint (N·m), smoothed by tanh.
    pub friction_moment: f64,
    /// Velocity scale of the friction smoothing (rad/s).
    pub friction_velocity: f64,
}

impl PassiveJoint {
    /// The elbow: damping 0.1 N·m·s/rad (MoBL-ARMS 4.1 \[model\], data/anatomy.md);
    /// end stop and friction: model assumptions, stiff enough to hold the range
    /// within 0.05 rad under full activation; friction 0.02 N·m, small enough
    /// that the relaxed forearm swings as a lightly damped pendulum for several
    /// periods, as in pendulum tests of the relaxed elbow (value assumed).
    pub fn elbow() -> Self {
        PassiveJoint {
            range: ELBOW_RANGE,
            end_stop_moment: 2.0,
            end_stop_decay: 0.005,
            damping: 0.1,
            friction_moment: 0.02,
            friction_velocity: 0.01,
        }
    }

    /// Pronation/supination: damping 0.1 N·m·s/rad (MoBL, data/anatomy.md); end stop
    /// and friction: assumptions as for the elbow, scaled to the smaller moments.
    pub fn forearm() -> Self {
        PassiveJoint {
            range: PRONATION_RANGE,
            end_stop_moment: 1.0,
            end_stop_decay: 0.005,
            damping: 0.1,
            friction_moment: 0.005,
            friction_velocity: 0.01,
        }
    }

    /// The two end stops' exponentials at an angle: e^((min − θ)/δ) and
    /// e^((θ − max)/δ), capped at e^50 so that no load makes them infinite.
    fn end_stop_exponentials(&self, angle: f64) -> (f64, f64) {
        (
            self.end_stop_exponential(self.range.0 - angle),
            self.end_stop_exponential(angle - self.range.1),
        )
    }

    /// e^(depth/δ) for a depth (rad) beyond a limit (negative inside the
    /// range), capped at e^50; exactly 0 deeper inside the range than
    /// [`NEGLIGIBLE_DECAY_LENGTHS`], where it is below double precision of the
    /// limit's own moment, so the usual case needs no `exp`.
    fn end_stop_exponential(&self, depth: f64) -> f64 {
        if depth < -NEGLIGIBLE_DECAY_LENGTHS * self.end_stop_decay {
            0.0
        } else {
            (depth / self.end_stop_decay).min(50.0).exp()
        }
    }

    /// End-stop moment at an angle (N·m): pushes back into the range.
    /// Smooth near the limits; exactly 0 deeper inside than 36 decay lengths
    /// (0.18 rad at the default decay), where it steps from below 1e-15 of
    /// its limit moment to 0.
    pub fn end_stop(&self, angle: f64) -> f64 {
        let (below, above) = self.end_stop_exponentials(angle);
        self.end_stop_moment * (below - above)
    }

    /// Stiffness of the end stops at an angle (N·m/rad): −d(end_stop)/dθ.
    pub fn end_stop_stiffness(&self, angle: f64) -> f64 {
        let (below, above) = self.end_stop_exponentials(angle);
        self.end_stop_moment / self.end_stop_decay * (below + above)
    }

    /// Potential energy stored in the end stops (J), with end_stop = −dV/dθ
    /// (within the exponentials' cap).
    pub fn end_stop_energy(&self, angle: f64) -> f64 {
        let (below, above) = self.end_stop_exponentials(angle);
        self.end_stop_moment * self.end_stop_decay * (below + above)
    }

    /// Damping and friction moment at an angular velocity (N·m).
    pub fn dissipation(&self, velocity: f64) -> f64 {
        -self.damping * velocity
            - self.friction_moment * saturating_tanh(velocity / self.friction_velocity)
    }

    /// Total passive moment (N·m).
    pub fn moment(&self, angle: f64, velocity: f64) -> f64 {
        self.end_stop(angle) + self.dissipation(velocity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tanh_is_exactly_one_from_the_saturation_on() {
        for x in [TANH_SATURATION, TANH_SATURATION + 1e-9, 25.0, 1e3] {
            assert_eq!(x.tanh(), 1.0);
            assert_eq!(saturating_tanh(x), x.tanh());
            assert_eq!(saturating_tanh(-x), (-x).tanh());
        }
        assert!(saturating_tanh(0.5) == 0.5f64.tanh());
    }
}
