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
    desired_acceleration_and_slope(gains, input, prediction_time).0
}

/// [`desired_acceleration`] and its derivative with respect to the
/// acceleration the servo predicts with (`input.acceleration`; 1), which
/// is never positive: a faster predicted motion asks for less.
fn desired_acceleration_and_slope(
    gains: &ServoGains,
    input: &ServoInput,
    prediction_time: f64,
) -> (f64, f64) {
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
    // The braking-curve speed and its slope with the distance.
    let by_gain = gains.position_gain * distance;
    let by_braking = (2.0 * deceleration * distance).sqrt();
    let (near, near_by_gain, near_by_braking) = smooth_min_and_slopes(by_gain, by_braking);
    let (speed, speed_by_near, _) = smooth_min_and_slopes(near, speed_limit);
    let speed_slope = if by_braking > 0.0 {
        speed_by_near
            * (near_by_gain * gains.position_gain + near_by_braking * deceleration / by_braking)
    } else {
        // At the target the speed starts as position_gain · distance.
        gains.position_gain
    };
    let asked =
        gains.velocity_gain * (input.target_velocity + remaining.signum() * speed - velocity);
    // d distance/da = −sign(remaining)·t²/2, so d(sign·speed)/da = −slope·t²/2.
    let asked_slope = -gains.velocity_gain * (speed_slope * 0.5 * t * t + t);
    let (upper, lower) = (gains.positive_acceleration, gains.negative_acceleration);
    if asked >= 0.0 {
        let (value, slope) = soft_limit_and_slope(asked, upper, ACCELERATION_KNEE * upper);
        (value, slope * asked_slope)
    } else {
        let (value, slope) = soft_limit_and_slope(-asked, lower, ACCELERATION_KNEE * lower);
        (-value, slope * asked_slope)
    }
}

/// Most Newton steps of [`planned_acceleration`]'s root search (it needs
/// one to four: the first step is exact where the servo is linear).
const PLAN_ITERATIONS: usize = 40;

/// The acceleration `a` (rad/s²) the servo predicts with when the joint
/// reaches what it asks plus `shortfall` (the part of the motion the muscles
/// do not deliver: 0 where they follow the plan): the root of
/// `desired_acceleration(a) + shortfall = a` (the input's own
/// `acceleration` is ignored). The servo then asks `a − shortfall`.
///
/// This is where a servo that predicts with the joint's current
/// acceleration settles once the active states have caught up with it.
/// Found directly, the prediction is no feedback loop of its own: its gain
/// (1 + k_v·t + k_v·k_p·t²/2, about 45 for the forearm's defaults) over the
/// activation tracking time made a mode near −4500 1/s that capped the
/// integrator's step; a change of the shortfall now moves the asked
/// acceleration by a factor G/(1 + G) of it, not G.
///
/// desired_acceleration(a) − a falls strictly with a (slope ≤ −1), and the
/// asked acceleration lies within its limits, so the root is unique and
/// bracketed; Newton steps (bisection where one would leave the bracket)
/// from a = shortfall, whose first step is the linear servo's exact
/// solution, find it to rounding.
pub fn planned_acceleration(
    gains: &ServoGains,
    input: &ServoInput,
    prediction_time: f64,
    shortfall: f64,
) -> f64 {
    let t = prediction_time;
    let residual = |a: f64| {
        let at = ServoInput {
            acceleration: a,
            ..*input
        };
        let (desired, slope) = desired_acceleration_and_slope(gains, &at, t);
        (desired + shortfall - a, slope - 1.0)
    };
    let (mut low, mut high) = (
        shortfall - gains.negative_acceleration,
        shortfall + gains.positive_acceleration,
    );
    let tolerance = 1e-13 * (gains.positive_acceleration + gains.negative_acceleration);
    let mut a = shortfall;
    for _ in 0..PLAN_ITERATIONS {
        let (r, slope) = residual(a);
        if r.abs() <= tolerance {
            return a;
        }
        if r > 0.0 {
            low = a;
        } else {
            high = a;
        }
        let newton = a - r / slope;
        a = if newton > low && newton < high {
            newton
        } else {
            0.5 * (low + high)
        };
        if high - low <= tolerance {
            return a;
        }
    }
    a
}

/// Share of an acceleration limit over which the asked acceleration bends
/// to it ([`soft_limit`]): no corner where the limit takes over.
const ACCELERATION_KNEE: f64 = 0.1;
/// Exponent of [`smooth_min`].
const SMOOTH_MIN_EXPONENT: i32 = 8;

/// A smooth minimum of two non-negative speeds, a·b/(a⁸ + b⁸)^(1/8): the
/// smaller where they differ (within 1 % once they differ by a factor
/// 1.4), 8 % below them where they are equal, 0 where either is.
/// With its partial derivatives, ∂m/∂a = (m/a)⁹ and ∂m/∂b = (m/b)⁹.
fn smooth_min_and_slopes(a: f64, b: f64) -> (f64, f64, f64) {
    if a <= 0.0 || b <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let (small, large) = if a < b { (a, b) } else { (b, a) };
    let ratio = small / large;
    // The eighth root as three square roots (each correctly rounded): a
    // few instructions where `powf` took some 130, a sixth of the default
    // configuration's stepping.
    const { assert!(SMOOTH_MIN_EXPONENT == 8) };
    let m = small / (1.0 + ratio.powi(SMOOTH_MIN_EXPONENT)).sqrt().sqrt().sqrt();
    let slope = |x: f64| (m / x).powi(SMOOTH_MIN_EXPONENT + 1);
    (m, slope(a), slope(b))
}

/// A smooth upper limit: `u` unchanged up to `limit − knee`, then bending
/// over to approach `limit` (continuous slope), so a strong command reaches
/// the limit without a corner.
pub fn soft_limit(u: f64, limit: f64, knee: f64) -> f64 {
    soft_limit_and_slope(u, limit, knee).0
}

/// [`soft_limit`] and its slope with `u`.
fn soft_limit_and_slope(u: f64, limit: f64, knee: f64) -> (f64, f64) {
    let start = limit - knee;
    if u <= start {
        (u, 1.0)
    } else {
        let fall = (-(u - start) / knee).exp();
        (limit - knee * fall, fall)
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
    fn the_servos_slope_with_the_predicted_acceleration_is_its_derivative() {
        let gains = crate::model::Parameters::default().human_servo_forearm;
        let t = 0.055;
        // Near the target, on the braking curve, at the speed limit, and in
        // the soft acceleration limit, both directions.
        for (distance, velocity, acceleration) in [
            (1e-4, 0.0, 0.0),
            (0.05, 0.3, 10.0),
            (0.5, -2.0, -50.0),
            (1.5, 0.0, 0.0),
            (-0.8, 4.0, 100.0),
            (0.3, 25.0, 0.0),
        ] {
            let input = |a: f64| ServoInput {
                target: 0.0,
                target_velocity: 0.0,
                angle: -distance,
                velocity,
                acceleration: a,
            };
            let (_, slope) = desired_acceleration_and_slope(&gains, &input(acceleration), t);
            let da = 1e-4;
            let numeric = (desired_acceleration(&gains, &input(acceleration + da), t)
                - desired_acceleration(&gains, &input(acceleration - da), t))
                / (2.0 * da);
            assert!(slope <= 0.0, "slope {slope}");
            assert!(
                (slope - numeric).abs() <= 1e-5 * (1.0 + numeric.abs()),
                "at ({distance}, {velocity}, {acceleration}): {slope} vs {numeric}"
            );
        }
    }

    #[test]
    fn the_plan_asks_the_acceleration_it_predicts_with() {
        let gains = crate::model::Parameters::default().human_servo_forearm;
        let t = 0.055;
        let linear_gain = 1.0 + gains.velocity_gain * t * (1.0 + 0.5 * gains.position_gain * t);
        let input = |distance: f64, velocity: f64| ServoInput {
            target: 0.0,
            target_velocity: 0.0,
            angle: -distance,
            velocity,
            acceleration: 0.0,
        };
        // Near the target the servo is linear: the root is the constant-
        // velocity prediction's acceleration over the loop's gain (45 here).
        let near = input(1e-4, 0.0);
        let planned = planned_acceleration(&gains, &near, t, 0.0);
        let expected = desired_acceleration(&gains, &near, t) / linear_gain;
        assert!(
            (planned - expected).abs() < 1e-9 * expected.abs(),
            "{planned} vs {expected}"
        );
        assert!(linear_gain > 40.0);
        // Everywhere, including the braking curve, the speed limit and both
        // acceleration limits: a root of desired(a) = a, within the limits,
        // and continuous across them (no jump between neighbouring inputs).
        let mut previous: Option<f64> = None;
        for i in 0..=4000 {
            let distance = -2.0 + i as f64 * 1e-3;
            for velocity in [-10.0, 0.0, 3.0] {
                let at = input(distance, velocity);
                let a = planned_acceleration(&gains, &at, t, 0.0);
                let asked = desired_acceleration(
                    &gains,
                    &ServoInput {
                        acceleration: a,
                        ..at
                    },
                    t,
                );
                assert!(
                    (asked - a).abs() < 1e-9,
                    "{distance} {velocity}: {asked} vs {a}"
                );
                assert!(a <= gains.positive_acceleration && a >= -gains.negative_acceleration);
            }
            let a = planned_acceleration(&gains, &input(distance, 0.0), t, 0.0);
            if let Some(before) = previous {
                assert!(
                    (a - before).abs() < 20.0,
                    "jump at {distance}: {before} -> {a}"
                );
            }
            previous = Some(a);
        }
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
