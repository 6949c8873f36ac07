//! The voluntary servo that drives the internal model toward the specified
//! angle: a braking-curve velocity reference (the fastest speed from which
//! the joint can still stop at the target with a chosen deceleration, linear
//! near it) tracked by a velocity loop, on the motion predicted a short time
//! ahead so that the activation still to come (the active state's decay
//! after the command drops) is allowed for.

use serde::{Deserialize, Serialize};

/// Gains of one degree of freedom's servo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ServoGains {
    /// Velocity reference per rad of remaining distance near the target (1/s).
    pub position_gain: f64,
    /// Acceleration per rad/s of velocity error (1/s).
    pub velocity_gain: f64,
    /// Largest acceleration asked in the positive direction (flexion,
    /// pronation), rad/s²: to start a positive motion or stop a negative one.
    pub positive_acceleration: f64,
    /// Largest acceleration asked in the negative direction (extension,
    /// supination), rad/s².
    pub negative_acceleration: f64,
    /// Largest speed asked in the positive direction (rad/s).
    pub positive_speed: f64,
    /// Largest speed asked in the negative direction (rad/s): a return by
    /// extension is planned to a moderate speed, so gravity does most of it
    /// and the triceps is not driven against its force–velocity limit.
    pub negative_speed: f64,
}

/// The FMU names of a servo's six gains (`dof`: "elbow" or "forearm"), in
/// [`ServoGains`] field order.
pub fn servo_variable_names(dof: &str) -> [&'static str; 6] {
    if dof == "elbow" {
        [
            "human.servo.elbow.position_gain",
            "human.servo.elbow.velocity_gain",
            "human.servo.elbow.flexion_acceleration",
            "human.servo.elbow.extension_acceleration",
            "human.servo.elbow.flexion_speed",
            "human.servo.elbow.extension_speed",
        ]
    } else {
        [
            "human.servo.forearm.position_gain",
            "human.servo.forearm.velocity_gain",
            "human.servo.forearm.pronation_acceleration",
            "human.servo.forearm.supination_acceleration",
            "human.servo.forearm.pronation_speed",
            "human.servo.forearm.supination_speed",
        ]
    }
}

/// Time constant (s) of the filter whose lag estimates the specified
/// angle's velocity.
pub const TARGET_FILTER_TIME: f64 = 0.05;
/// Lag (rad) beyond which the target is taken to have jumped rather than
/// moved: the estimate's weight is exp(−(lag/this)²), so a smoothly moving
/// target (lag = velocity·T, 0.06 rad at 1.26 rad/s) is followed nearly
/// without lag while a step adds no velocity of its own.
pub const TARGET_JUMP_LAG: f64 = 0.15;

/// The specified angle's velocity estimated from its filtered value (rad/s).
pub fn target_velocity(target: f64, estimate: f64) -> f64 {
    let lag = target - estimate;
    lag / TARGET_FILTER_TIME * (-(lag / TARGET_JUMP_LAG).powi(2)).exp()
}

/// The joint's motion as the servo sees it (rad, rad/s, rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoInput {
    pub target: f64,
    /// Estimated velocity of the target (rad/s).
    pub target_velocity: f64,
    pub angle: f64,
    pub velocity: f64,
    pub acceleration: f64,
}

/// The acceleration (rad/s²) the servo asks of the joint, looking
/// `prediction_time` seconds ahead: toward the braking curve of the opposite
/// direction's acceleration limit and below the direction's speed limit,
/// within both acceleration limits.
pub fn desired_acceleration(gains: &ServoGains, input: &ServoInput, prediction_time: f64) -> f64 {
    let t = prediction_time;
    let angle = input.angle + input.velocity * t + 0.5 * input.acceleration * t * t;
    let velocity = input.velocity + input.acceleration * t;
    let remaining = input.target - angle;
    let (deceleration, speed_limit) = if remaining >= 0.0 {
        (gains.negative_acceleration, gains.positive_speed)
    } else {
        (gains.positive_acceleration, gains.negative_speed)
    };
    let distance = remaining.abs();
    let speed = smooth_min(
        smooth_min(
            gains.position_gain * distance,
            (2.0 * deceleration * distance).sqrt(),
        ),
        speed_limit,
    );
    let asked =
        gains.velocity_gain * (input.target_velocity + remaining.signum() * speed - velocity);
    let (upper, lower) = (gains.positive_acceleration, gains.negative_acceleration);
    if asked >= 0.0 {
        soft_limit(asked, upper, ACCELERATION_KNEE * upper)
    } else {
        -soft_limit(-asked, lower, ACCELERATION_KNEE * lower)
    }
}

/// Share of an acceleration limit over which the asked acceleration bends
/// to it ([`soft_limit`]): no corner where the limit takes over.
const ACCELERATION_KNEE: f64 = 0.1;
/// Exponent of [`smooth_min`].
const SMOOTH_MIN_EXPONENT: i32 = 8;

/// A smooth minimum of two non-negative speeds, a·b/(a⁸ + b⁸)^(1/8): the
/// smaller where they differ (within 1 % once they differ by a factor
/// 1.4), 8 % below them where they are equal, 0 where either is.
fn smooth_min(a: f64, b: f64) -> f64 {
    if a <= 0.0 || b <= 0.0 {
        return 0.0;
    }
    let (small, large) = if a < b { (a, b) } else { (b, a) };
    let ratio = small / large;
    small / (1.0 + ratio.powi(SMOOTH_MIN_EXPONENT)).powf(1.0 / f64::from(SMOOTH_MIN_EXPONENT))
}

/// A smooth upper limit: `u` unchanged up to `limit − knee`, then bending
/// over to approach `limit` (continuous slope), so a strong command reaches
/// the limit without a corner.
pub fn soft_limit(u: f64, limit: f64, knee: f64) -> f64 {
    let start = limit - knee;
    if u <= start {
        u
    } else {
        limit - knee * (-(u - start) / knee).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_servo_rests_at_its_target_and_brakes_on_the_curve() {
        let gains = ServoGains {
            position_gain: 100.0,
            velocity_gain: 30.0,
            positive_acceleration: 100.0,
            negative_acceleration: 50.0,
            positive_speed: 20.0,
            negative_speed: 20.0,
        };
        let at_rest = ServoInput {
            target: 1.0,
            target_velocity: 0.0,
            angle: 1.0,
            velocity: 0.0,
            acceleration: 0.0,
        };
        assert_eq!(desired_acceleration(&gains, &at_rest, 0.02), 0.0);
        // Moving at the braking curve's speed toward the target (stopping a
        // flexion uses the extension-side limit, 50): no change asked (to
        // the smooth minimum's rounding, far from the linear branch here).
        let distance: f64 = 0.5;
        let on_curve = ServoInput {
            target: 1.0,
            target_velocity: 0.0,
            angle: 1.0 - distance,
            velocity: (2.0 * 50.0 * distance).sqrt(),
            acceleration: 0.0,
        };
        assert!(desired_acceleration(&gains, &on_curve, 0.0).abs() < 0.01);
        // Far from the target the speed limit holds: moving at it, no
        // acceleration is asked; slower, it accelerates at nearly the limit.
        let slow_return = ServoGains {
            negative_speed: 2.0,
            ..gains
        };
        let far = ServoInput {
            target: -1.0,
            angle: 1.0,
            velocity: -2.0,
            ..at_rest
        };
        assert!(desired_acceleration(&slow_return, &far, 0.0).abs() < 0.01);
        let starting = ServoInput {
            velocity: 0.0,
            ..far
        };
        let accelerating = desired_acceleration(&slow_return, &starting, 0.0);
        assert!((-50.0..-49.0).contains(&accelerating), "{accelerating}");
    }

    #[test]
    fn the_servo_has_no_corner_where_its_limits_take_over() {
        // The default elbow servo.
        let gains = crate::model::Parameters::default().human_servo_elbow;
        // Second differences of the asked acceleration along the distance
        // and along the velocity stay of the order of the step squared
        // times the curvature: no jump of the slope anywhere in a sweep that
        // crosses the braking curve's branch point, the speed limit and both
        // acceleration limits (the limits' knees are C1: their curvature
        // jumps, which costs h² · slope²/knee ≈ 8e-3 here, far below a
        // corner's h · slope jump ≈ 0.1).
        let asked = |distance: f64, velocity: f64| {
            desired_acceleration(
                &gains,
                &ServoInput {
                    target: 0.0,
                    target_velocity: 0.0,
                    angle: distance,
                    velocity,
                    acceleration: 0.0,
                },
                0.0,
            )
        };
        let h = 1e-4;
        let mut largest: f64 = 0.0;
        for i in 1..20_000 {
            let d = 0.05 + i as f64 * 1e-4;
            for v in [-12.0, -8.0, -4.0, 0.0, 2.0] {
                let along_d = asked(d + h, v) - 2.0 * asked(d, v) + asked(d - h, v);
                let along_v = asked(d, v + h) - 2.0 * asked(d, v) + asked(d, v - h);
                largest = largest.max(along_d.abs()).max(along_v.abs());
            }
        }
        assert!(largest < 0.03, "largest second difference {largest}");
    }

    #[test]
    fn the_soft_limit_is_smooth_and_bounded() {
        assert_eq!(soft_limit(0.3, 0.9, 0.2), 0.3);
        assert!(soft_limit(5.0, 0.9, 0.2) < 0.9);
        let (a, b) = (
            soft_limit(0.7 - 1e-9, 0.9, 0.2),
            soft_limit(0.7 + 1e-9, 0.9, 0.2),
        );
        assert!(((b - a) / 2e-9 - 1.0).abs() < 1e-5);
    }
}
