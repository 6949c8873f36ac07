//! The model's continuous state: everything the integrator advances.

use serde::{Deserialize, Serialize};

use super::activation::DELAY_STAGES;
use super::muscle::MUSCLE_COUNT;

/// The full continuous state (SI units). Rates of change use the same type.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Elbow flexion angle (rad).
    pub elbow_angle: f64,
    /// Elbow flexion velocity (rad/s).
    pub elbow_velocity: f64,
    /// Pronation angle (rad).
    pub forearm_angle: f64,
    /// Pronation velocity (rad/s).
    pub forearm_velocity: f64,
    /// Integral of the elbow angle error (rad·s).
    pub elbow_error_integral: f64,
    /// Integral of the pronation angle error (rad·s).
    pub forearm_error_integral: f64,
    /// Low-pass filtered elbow error, the derivative filter's state (rad).
    pub elbow_filtered_error: f64,
    /// Low-pass filtered pronation error (rad).
    pub forearm_filtered_error: f64,
    /// Active state of each muscle (1), used when activation dynamics are on.
    pub active_state: [f64; MUSCLE_COUNT],
    /// Stages of the neural delay chain of each muscle's excitation (1).
    pub delayed_excitation: [[f64; MUSCLE_COUNT]; DELAY_STAGES],
}

/// Which optional parts of the state evolve. A part that does not (its
/// dynamics switched off) has rate 0 and keeps its value, so the integrator
/// skips it: the paper's default evolves 8 of the 53 components.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LiveParts {
    /// `active_state` (activation dynamics on).
    pub active_state: bool,
    /// `delayed_excitation` (a neural delay).
    pub delayed_excitation: bool,
}

impl LiveParts {
    /// Every part.
    pub const ALL: LiveParts = LiveParts {
        active_state: true,
        delayed_excitation: true,
    };
}

impl State {
    /// Applies `f` to each pair of corresponding components of `self` and
    /// `other` in the `live` parts.
    fn zip_with(&mut self, other: &State, live: LiveParts, mut f: impl FnMut(&mut f64, f64)) {
        f(&mut self.elbow_angle, other.elbow_angle);
        f(&mut self.elbow_velocity, other.elbow_velocity);
        f(&mut self.forearm_angle, other.forearm_angle);
        f(&mut self.forearm_velocity, other.forearm_velocity);
        f(&mut self.elbow_error_integral, other.elbow_error_integral);
        f(
            &mut self.forearm_error_integral,
            other.forearm_error_integral,
        );
        f(&mut self.elbow_filtered_error, other.elbow_filtered_error);
        f(
            &mut self.forearm_filtered_error,
            other.forearm_filtered_error,
        );
        if live.active_state {
            for (a, b) in self.active_state.iter_mut().zip(other.active_state) {
                f(a, b);
            }
        }
        if live.delayed_excitation {
            for (stage, other_stage) in self
                .delayed_excitation
                .iter_mut()
                .zip(other.delayed_excitation)
            {
                for (a, b) in stage.iter_mut().zip(other_stage) {
                    f(a, b);
                }
            }
        }
    }

    /// `self + h·rate` in the `live` parts; the others are copied.
    pub fn add_scaled(&self, rate: &State, h: f64, live: LiveParts) -> State {
        let mut sum = *self;
        sum.accumulate(rate, h, live);
        sum
    }

    /// `self += h·rate` in the `live` parts.
    pub fn accumulate(&mut self, rate: &State, h: f64, live: LiveParts) {
        self.zip_with(rate, live, |a, r| *a += h * r);
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        let mut copy = *self;
        let mut finite = true;
        copy.zip_with(self, LiveParts::ALL, |_, v| finite &= v.is_finite());
        finite
    }

    /// A state of all zeros (also the zero rate).
    pub fn zero() -> State {
        State {
            elbow_angle: 0.0,
            elbow_velocity: 0.0,
            forearm_angle: 0.0,
            forearm_velocity: 0.0,
            elbow_error_integral: 0.0,
            forearm_error_integral: 0.0,
            elbow_filtered_error: 0.0,
            forearm_filtered_error: 0.0,
            active_state: [0.0; MUSCLE_COUNT],
            delayed_excitation: [[0.0; MUSCLE_COUNT]; DELAY_STAGES],
        }
    }
}
