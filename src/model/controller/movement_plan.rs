//! The human-like controller's internal plan: when the specified angle steps,
//! a minimum-jerk movement (Flash & Hogan 1985) from where the plan stood to
//! the new target, over a planned movement time. Its acceleration and
//! deceleration halves may take different times (a skewed velocity profile):
//! each half is half of a minimum-jerk profile, joined at the peak velocity
//! with continuous velocity and (zero) acceleration.

use serde::{Deserialize, Serialize};

/// One planned movement from `start_angle` at `start_time` to `target`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanSegment {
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

impl PlanSegment {
    /// A plan resting at `angle`.
    pub fn resting(angle: f64, time: f64, duration: f64) -> Self {
        PlanSegment {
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

    /// True when every field is finite, the duration positive and the share
    /// strictly between 0 and 1.
    pub fn is_valid(&self) -> bool {
        [
            self.start_angle,
            self.target,
            self.start_time,
            self.duration,
            self.acceleration_share,
        ]
        .iter()
        .all(|v| v.is_finite())
            && self.duration > 0.0
            && self.acceleration_share > 0.0
            && self.acceleration_share < 1.0
    }
}

/// The plan in force: the current segment from its start time on, and before
/// it the segment it replaced, so that a new plan starting one reaction time
/// after the command leaves the reference continuous until then.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MovementPlan {
    pub current: PlanSegment,
    pub previous: PlanSegment,
}

impl MovementPlan {
    /// A plan resting at `angle`.
    pub fn resting(angle: f64, time: f64, duration: f64) -> Self {
        let segment = PlanSegment::resting(angle, time, duration);
        MovementPlan {
            current: segment,
            previous: segment,
        }
    }

    /// The segment in force at `time`.
    fn segment(&self, time: f64) -> &PlanSegment {
        if time < self.current.start_time {
            &self.previous
        } else {
            &self.current
        }
    }

    /// The planned motion at `time`.
    pub fn at(&self, time: f64) -> PlannedMotion {
        self.segment(time).at(time)
    }

    /// The angle the plan is heading for.
    pub fn target(&self) -> f64 {
        self.current.target
    }

    /// A new plan towards `target` from where this plan stands at `start`
    /// (the plan in force until then is kept), spending `acceleration_share`
    /// of its time accelerating. A movement planned anew starts from rest.
    pub fn replanned(&self, target: f64, start: f64, acceleration_share: f64) -> Self {
        let before = *self.segment(start);
        MovementPlan {
            current: PlanSegment {
                start_angle: before.at(start).angle,
                target,
                start_time: start,
                duration: self.current.duration,
                acceleration_share,
            },
            previous: before,
        }
    }

    /// True when both segments are valid.
    pub fn is_valid(&self) -> bool {
        self.current.is_valid() && self.previous.is_valid()
    }
}
