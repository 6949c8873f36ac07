//! The upper arm's motion as the host drives it: its flexion in the
//! sagittal plane about the shoulder (a rotation about −y, as the elbow's
//! flexion; 0 = hanging), with its rate and acceleration. The shoulder joint
//! centre itself translates with `shoulder.acceleration`.
//!
//! The host sets the three at communication points. Between them the model
//! continues the flexion at the given acceleration (a quadratic in time), so
//! the angle it uses and the rate it uses agree, and a coarse communication
//! step gives no staircase of angles.

use nalgebra::Vector3;

use super::dynamics::{forearm_axis, forearm_axis_derivative};

/// Largest accepted shoulder flexion rate (rad/s) and acceleration
/// (rad/s²): well beyond an occupant's upper arm in a crash pulse (tens of
/// rad/s and a few thousand rad/s²), so they only reject corrupt values.
pub const MAX_SHOULDER_FLEXION_VELOCITY: f64 = 100.0;
pub const MAX_SHOULDER_FLEXION_ACCELERATION: f64 = 1.0e4;

/// Upper arm flexion (rad), its rate (rad/s) and acceleration (rad/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct UpperArmMotion {
    pub flexion: f64,
    pub flexion_velocity: f64,
    pub flexion_acceleration: f64,
}

impl UpperArmMotion {
    /// Held still at `flexion` (rad).
    pub fn held(flexion: f64) -> Self {
        UpperArmMotion {
            flexion,
            flexion_velocity: 0.0,
            flexion_acceleration: 0.0,
        }
    }

    /// The motion `elapsed` seconds on, at constant acceleration; the angle
    /// and the rate are kept within `flexion_range` and the accepted rate,
    /// so that a long communication step cannot carry them anywhere absurd.
    pub fn after(&self, elapsed: f64, flexion_range: (f64, f64)) -> Self {
        if elapsed == 0.0 {
            return *self;
        }
        let a = self.flexion_acceleration;
        let velocity = self.flexion_velocity + a * elapsed;
        UpperArmMotion {
            flexion: (self.flexion + elapsed * (self.flexion_velocity + 0.5 * a * elapsed))
                .clamp(flexion_range.0, flexion_range.1),
            flexion_velocity: velocity.clamp(
                -MAX_SHOULDER_FLEXION_VELOCITY,
                MAX_SHOULDER_FLEXION_VELOCITY,
            ),
            flexion_acceleration: a,
        }
    }

    /// Unit vector from the shoulder to the elbow centre (right-arm frame).
    pub fn axis(&self) -> Vector3<f64> {
        forearm_axis(self.flexion)
    }

    /// Acceleration (m/s²) of the elbow centre relative to the shoulder
    /// joint centre, for an upper arm `length` (m) long: L·(q̈·u′ − q̇²·u),
    /// tangential and centripetal.
    pub fn elbow_acceleration(&self, length: f64) -> Vector3<f64> {
        (forearm_axis_derivative(self.flexion) * self.flexion_acceleration
            - self.axis() * (self.flexion_velocity * self.flexion_velocity))
            * length
    }

    /// Velocity (m/s) of the elbow centre relative to the shoulder joint
    /// centre: L·q̇·u′.
    pub fn elbow_velocity(&self, length: f64) -> Vector3<f64> {
        forearm_axis_derivative(self.flexion) * (self.flexion_velocity * length)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_continued_motion_is_consistent_and_bounded() {
        let m = UpperArmMotion {
            flexion: 0.3,
            flexion_velocity: 2.0,
            flexion_acceleration: -4.0,
        };
        let range = (-3.0, 3.0);
        let (t, h) = (0.01, 1e-6);
        let rate = (m.after(t + h, range).flexion - m.after(t - h, range).flexion) / (2.0 * h);
        assert!((rate - m.after(t, range).flexion_velocity).abs() < 1e-8);
        assert_eq!(m.after(0.0, range), m);
        // A very long step stops at the range and at the accepted rate.
        let far = m.after(1e3, range);
        assert_eq!(far.flexion, -3.0);
        assert_eq!(far.flexion_velocity, -MAX_SHOULDER_FLEXION_VELOCITY);
    }

    #[test]
    fn the_elbow_acceleration_is_the_second_derivative_of_its_position() {
        let (length, h) = (0.28, 1e-4);
        let flexion = |t: f64| 0.4 + 1.5 * t + 3.0 * t * t;
        let at = |t: f64| UpperArmMotion {
            flexion: flexion(t),
            flexion_velocity: 1.5 + 6.0 * t,
            flexion_acceleration: 6.0,
        };
        let position = |t: f64| at(t).axis() * length;
        let numeric = (position(0.1 + h) - position(0.1) * 2.0 + position(0.1 - h)) / (h * h);
        assert!((numeric - at(0.1).elbow_acceleration(length)).norm() < 1e-5);
        let velocity = (position(0.1 + h) - position(0.1 - h)) / (2.0 * h);
        assert!((velocity - at(0.1).elbow_velocity(length)).norm() < 1e-6);
    }
}
