//! The model's continuous state: everything the integrator advances.

use serde::{Deserialize, Serialize};

use super::muscle::MUSCLE_COUNT;
use super::musculoskeletal::JointMotion;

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
    /// The human-mode controller's internal model of the arm.
    pub model: InternalModelState,
}

/// The state of the controller's internal model of the arm (human mode):
/// the motion it predicts and its muscles' active states.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InternalModelState {
    /// Elbow flexion angle (rad) and velocity (rad/s).
    pub elbow_angle: f64,
    pub elbow_velocity: f64,
    /// Pronation angle (rad) and velocity (rad/s).
    pub forearm_angle: f64,
    pub forearm_velocity: f64,
    /// Active state of each of the model's muscles (1), with activation dynamics.
    pub active_state: [f64; MUSCLE_COUNT],
    /// The specified angles low-pass filtered (rad): the servo's causal
    /// estimate of how fast the specified angles move.
    pub elbow_target_estimate: f64,
    pub forearm_target_estimate: f64,
}

impl InternalModelState {
    /// The model's joint motion.
    pub fn joint_motion(&self) -> JointMotion {
        JointMotion {
            elbow_angle: self.elbow_angle,
            elbow_velocity: self.elbow_velocity,
            forearm_angle: self.forearm_angle,
            forearm_velocity: self.forearm_velocity,
        }
    }
}

/// Which optional parts of the state evolve. A part that does not (its
/// dynamics switched off) has rate 0 and keeps its value, so the integrator
/// skips it: the paper's configuration evolves 8 of the 39 components, the
/// default (human mode, activation dynamics) 8 + 9 + 15.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LiveParts {
    /// `active_state` (activation dynamics on).
    pub active_state: bool,
    /// The internal model's motion (human mode).
    pub internal_model: bool,
    /// The internal model's active states (human mode with activation dynamics).
    pub model_active_state: bool,
}

impl LiveParts {
    /// Every part.
    pub const ALL: LiveParts = LiveParts {
        active_state: true,
        internal_model: true,
        model_active_state: true,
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
        if live.internal_model {
            let (model, other) = (&mut self.model, &other.model);
            f(&mut model.elbow_angle, other.elbow_angle);
            f(&mut model.elbow_velocity, other.elbow_velocity);
            f(&mut model.forearm_angle, other.forearm_angle);
            f(&mut model.forearm_velocity, other.forearm_velocity);
            f(
                &mut model.elbow_target_estimate,
                other.elbow_target_estimate,
            );
            f(
                &mut model.forearm_target_estimate,
                other.forearm_target_estimate,
            );
        }
        if live.model_active_state {
            for (a, b) in self
                .model
                .active_state
                .iter_mut()
                .zip(other.model.active_state)
            {
                f(a, b);
            }
        }
    }

    /// `self + h·rate` in the `live` parts; the others are copied.
    pub fn add_scaled(&self, rate: &State, h: f64, live: LiveParts) -> State {
        let mut sum = *self;
        sum.accumulate(rate, h, live);
        sum
    }

    /// Sets the `live` parts to `base + h·rate` (the others are left as
    /// they are): [`State::add_scaled`] into a state kept across RK4's
    /// stages, which copies the parts that do not evolve once per step
    /// rather than at every stage.
    pub fn set_to_sum(&mut self, base: &State, rate: &State, h: f64, live: LiveParts) {
        self.zip_with(base, live, |a, b| *a = b);
        self.accumulate(rate, h, live);
    }

    /// `self += h·rate` in the `live` parts.
    pub fn accumulate(&mut self, rate: &State, h: f64, live: LiveParts) {
        self.zip_with(rate, live, |a, r| *a += h * r);
    }

    /// The `live` components in a fixed order (for linearisation).
    pub fn live_components(&self, live: LiveParts) -> Vec<f64> {
        let mut values = Vec::new();
        let mut copy = *self;
        copy.zip_with(self, live, |_, v| values.push(v));
        values
    }

    /// Sets the `live` components from `values`, in [`State::live_components`] order.
    pub fn set_live_components(&mut self, live: LiveParts, values: &[f64]) {
        let mut next = values.iter();
        let copy = *self;
        self.zip_with(&copy, live, |a, _| {
            if let Some(&v) = next.next() {
                *a = v;
            }
        });
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        // Read through a zero state rather than a copy of this one (a copy
        // per step).
        let mut finite = true;
        State::zero().zip_with(self, LiveParts::ALL, |_, v| finite &= v.is_finite());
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
            model: InternalModelState {
                elbow_angle: 0.0,
                elbow_velocity: 0.0,
                forearm_angle: 0.0,
                forearm_velocity: 0.0,
                active_state: [0.0; MUSCLE_COUNT],
                elbow_target_estimate: 0.0,
                forearm_target_estimate: 0.0,
            },
        }
    }

    /// The arm's joint motion.
    pub fn joint_motion(&self) -> JointMotion {
        JointMotion {
            elbow_angle: self.elbow_angle,
            elbow_velocity: self.elbow_velocity,
            forearm_angle: self.forearm_angle,
            forearm_velocity: self.forearm_velocity,
        }
    }
}
