//! Smooth versions of steps, shared by the controller and the delay line.

/// 0 below 0, 1 above 1, and 3x² − 2x³ between: a step with a continuous
/// slope (also the cubic Hermite basis function of the end value).
pub fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}
