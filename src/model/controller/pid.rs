//! One continuous-time PID element. Beyond the paper's plain PID it can
//! filter its derivative and stop integrating while saturated
//! (conditional-integration anti-windup, made continuous); both additions
//! are switchable (`pid.derivative_filter`, `pid.anti_windup`). Its states
//! (error integral, filtered error) are part of the model state.

use crate::model::PidGains;

/// Width of the raw output beyond ±1 over which integration fades out.
const ANTI_WINDUP_BAND: f64 = 0.1;

/// The additions to the plain PID that are switched on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidOptions {
    /// Derivative through a first-order filter of this time constant (s);
    /// None: the plain derivative of the error.
    pub derivative_filter_time: Option<f64>,
    /// Conditional-integration anti-windup.
    pub anti_windup: bool,
}

/// The PID element's output and the rates of its two states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidOutput {
    /// Output clamped to [−1, 1].
    pub output: f64,
    /// Output before the clamp.
    pub raw: f64,
    /// d/dt of the error integral (rad): the error, faded to 0 with
    /// anti-windup while the output is saturated and the error drives it further.
    pub integral_rate: f64,
    /// d/dt of the filtered error (rad/s); 0 without the filter.
    pub filtered_error_rate: f64,
}

/// Evaluates a PID element. `error` = reference − actual angle (rad) and
/// `error_rate` its time derivative (rad/s); `error_integral` and
/// `filtered_error` are its states. With the filter the derivative term is
/// kd·(error − filtered_error)/T_f, i.e. kd·s/(T_f·s + 1) applied to the
/// error; without it, kd·error_rate.
pub fn pid_output(
    gains: &PidGains,
    options: &PidOptions,
    error: f64,
    error_rate: f64,
    error_integral: f64,
    filtered_error: f64,
) -> PidOutput {
    let (error_derivative, filtered_error_rate) = match options.derivative_filter_time {
        Some(time) => {
            let derivative = (error - filtered_error) / time;
            (derivative, derivative)
        }
        None => (error_rate, 0.0),
    };
    let raw = gains.kp * error + gains.ki * error_integral + gains.kd * error_derivative;
    let output = raw.clamp(-1.0, 1.0);
    // Conditional integration: stop integrating while saturated in the
    // error's direction, faded in over ANTI_WINDUP_BAND of the raw output so
    // the rate stays continuous in the state (RK4 keeps its order).
    let integral_rate = if options.anti_windup && error * raw > 0.0 {
        let saturation = ((raw.abs() - 1.0) / ANTI_WINDUP_BAND).clamp(0.0, 1.0);
        error * (1.0 - saturation)
    } else {
        error
    };
    PidOutput {
        output,
        raw,
        integral_rate,
        filtered_error_rate,
    }
}
