//! One continuous-time PID element with a filtered derivative and
//! conditional-integration anti-windup (made continuous); its states (error integral, filtered
//! error) are part of the model state and advance with the integrator.

use crate::model::PidGains;

/// Width of the raw output beyond ±1 over which integration fades out.
const ANTI_WINDUP_BAND: f64 = 0.1;

/// The PID element's output and the rates of its two states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidOutput {
    /// Output clamped to [−1, 1].
    pub output: f64,
    /// d/dt of the error integral (rad): the error, faded to 0 while the
    /// output is saturated and the error drives it further (anti-windup).
    pub integral_rate: f64,
    /// d/dt of the filtered error (rad/s).
    pub filtered_error_rate: f64,
}

/// Evaluates a PID element. `error` = specified − actual angle (rad);
/// `error_integral` and `filtered_error` are its states; the derivative term
/// is kd·(error − filtered_error)/T_f, i.e. kd·s/(T_f·s + 1) applied to the error.
pub fn pid_output(
    gains: &PidGains,
    derivative_filter_time: f64,
    error: f64,
    error_integral: f64,
    filtered_error: f64,
) -> PidOutput {
    let error_derivative = (error - filtered_error) / derivative_filter_time;
    let raw = gains.kp * error + gains.ki * error_integral + gains.kd * error_derivative;
    let output = raw.clamp(-1.0, 1.0);
    // Conditional integration: stop integrating while saturated in the
    // error's direction, faded in over ANTI_WINDUP_BAND of the raw output so
    // the rate stays continuous in the state (RK4 keeps its order).
    let saturation = ((raw.abs() - 1.0) / ANTI_WINDUP_BAND).clamp(0.0, 1.0);
    let winding_up = error * raw > 0.0;
    PidOutput {
        output,
        integral_rate: if winding_up {
            error * (1.0 - saturation)
        } else {
            error
        },
        filtered_error_rate: error_derivative,
    }
}
