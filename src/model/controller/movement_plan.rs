//! The human-like controller's internal plan: when the specified angle steps,
//! a minimum-jerk movement (Flash & Hogan 1985) from where the plan stood to
//! the new target, over a planned movement time. Its acceleration and
//! deceleration halves may take different times (a skewed velocity profile):
//! each half is half of a minimum-jerk profile, joined at the peak velocity
//! with continuous velocity and (zero) acceleration.

use serde::{Deserialize, Serialize};

/// A movement from `start_angle` at `start_time` to `target`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MovementPlan {
    pub start_angle: f64,
    pub target: f64,
    pub start_time: f64,
    /// Planned movement time (s).
    pub duration: f64,
    /// Share of the movement time spent accelerating (0.5: symmetric).
    pub acceleration_share: f64,
}

/// Planned angle (rad), velocity (rad/s) and acceleration (rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedMotion {
    pub angle: f64,
    pub velocity: f64,
    pub acceleration: f64,
}

/// The normalised minimum-jerk profile m(s) = 10s³ − 15s⁴ + 6s⁵ on [0, 1]
/// and its first two derivatives.
fn minimum_jerk(s: f64) -> (f64, f64, f64) {
    let (s2, s3) = (s * s, s * s * s);
    (
        10.0 * s3 - 15.0 * s3 * s + 6.0 * s3 * s2,
        30.0 * s2 - 60.0 * s3 + 30.0 * s2 * s2,
        60.0 * s - 180.0 * s2 + 120.0 * s3,
    )
}

impl MovementPlan {
    /// A plan resting at `angle`.
    pub fn resting(angle: f64, time: f64, duration: f64) -> Self {
        MovementPlan {
            start_angle: angle,
            target: angle,
            start_time: time,
            duration,
            acceleration_share: 0.5,
        }
    }

    /// The planned motion at `time`; before the start and after the end the
    /// plan rests at its start and target.
    pub fn at(&self, time: f64) -> PlannedMotion {
        let distance = self.target - self.start_angle;
        let accelerating = self.acceleration_share * self.duration;
        let decelerating = self.duration - accelerating;
        let elapsed = (time - self.start_time).clamp(0.0, self.duration);
        // Each half covers a share of the distance in proportion to its time,
        // so that both reach the same peak velocity at the join.
        let (half_distance, half_time, s, offset) = if elapsed <= accelerating {
            let d = distance * self.acceleration_share;
            (d, accelerating, 0.5 * elapsed / accelerating, 0.0)
        } else {
            let d = distance * (1.0 - self.acceleration_share);
            (
                d,
                decelerating,
                0.5 + 0.5 * (elapsed - accelerating) / decelerating,
                distance * self.acceleration_share - d,
            )
        };
        // Half h of the profile spans s in a half-interval: scale by 2·d over 2·T.
        let (m, dm, ddm) = minimum_jerk(s);
        let scale = 2.0 * half_distance;
        let period = 2.0 * half_time;
        PlannedMotion {
            angle: self.start_angle + offset + scale * m,
            velocity: scale * dm / period,
            acceleration: scale * ddm / (period * period),
        }
    }

    /// A new plan towards `target` from wherever this plan stands at `time`,
    /// spending `acceleration_share` of its time accelerating.
    pub fn replanned(&self, target: f64, time: f64, acceleration_share: f64) -> Self {
        MovementPlan {
            start_angle: self.at(time).angle,
            target,
            start_time: time,
            duration: self.duration,
            acceleration_share,
        }
    }
}
