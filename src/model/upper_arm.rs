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

    /// Neither turning nor accelerating.
    fn is_still(&self) -> bool {
        self.flexion_velocity == 0.0 && self.flexion_acceleration == 0.0
    }

    /// The motion `elapsed` seconds on, at constant acceleration until the
    /// rate reaches the accepted limit (then at that rate), and held still
    /// where the angle reaches `flexion_range`: so a long communication step
    /// cannot carry it anywhere absurd, and angle, rate and acceleration
    /// always agree.
    pub fn after(&self, elapsed: f64, flexion_range: (f64, f64)) -> Self {
        if elapsed == 0.0 {
            return *self;
        }
        if self.is_still() {
            // The usual case: the same as below, without the arithmetic of
            // every rate evaluation.
            return UpperArmMotion::held(self.flexion.clamp(flexion_range.0, flexion_range.1));
        }
        let (q, w, a) = (
            self.flexion,
            self.flexion_velocity,
            self.flexion_acceleration,
        );
        let limit = MAX_SHOULDER_FLEXION_VELOCITY;
        let free = w + a * elapsed;
        let moving = if free.abs() <= limit {
            UpperArmMotion {
                flexion: q + elapsed * (w + 0.5 * a * elapsed),
                flexion_velocity: free,
                flexion_acceleration: a,
            }
        } else {
            // Reaches ±limit after (±limit − w)/a, then goes on at it.
            let rate = limit.copysign(free);
            let ramp = ((rate - w) / a).clamp(0.0, elapsed);
            UpperArmMotion {
                flexion: q + ramp * (w + 0.5 * a * ramp) + rate * (elapsed - ramp),
                flexion_velocity: rate,
                flexion_acceleration: 0.0,
            }
        };
        if (flexion_range.0..=flexion_range.1).contains(&moving.flexion) {
            moving
        } else {
            UpperArmMotion::held(moving.flexion.clamp(flexion_range.0, flexion_range.1))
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
        // Held still (the usual case): exactly zero, without the sine and
        // cosine of the flexion (a twelfth of a rate evaluation).
        if self.is_still() {
            return Vector3::zeros();
        }
        (forearm_axis_derivative(self.flexion) * self.flexion_acceleration
            - self.axis() * (self.flexion_velocity * self.flexion_velocity))
            * length
    }

    /// The elbow centre's acceleration (m/s², world frame): the shoulder
    /// joint centre's, `shoulder_acceleration`, plus this rotation's
    /// ([`UpperArmMotion::elbow_acceleration`]).
    pub fn elbow_centre_acceleration(
        &self,
        shoulder_acceleration: &[f64; 3],
        length: f64,
    ) -> [f64; 3] {
        (Vector3::from(*shoulder_acceleration) + self.elbow_acceleration(length)).into()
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
        // A long step: at the accepted rate from when it is reached, the
        // angle going on linearly; at the range's end it stops.
        let fast = UpperArmMotion {
            flexion: 0.0,
            flexion_velocity: 90.0,
            flexion_acceleration: 1000.0,
        };
        let wide = (-1e3, 1e3);
        let later = fast.after(0.02, wide);
        assert_eq!(later.flexion_velocity, MAX_SHOULDER_FLEXION_VELOCITY);
        assert_eq!(later.flexion_acceleration, 0.0);
        // 10 ms to reach 100 rad/s (0.95 rad), then 10 ms at it (1 rad).
        assert!((later.flexion - 1.95).abs() < 1e-12, "{}", later.flexion);
        let far = m.after(1e3, range);
        assert_eq!(far, UpperArmMotion::held(-3.0));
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
