//! How finely the explicit RK4 integrator must step this configuration.
//!
//! The rate function is linearised (its Jacobian by central differences,
//! the delayed command held as the integrator holds it within a step) at
//! probe states, and a sub-step h is accepted when RK4's amplification
//! matrix R(hA) = I + hA + (hA)²/2 + (hA)³/6 + (hA)⁴/24 grows no faster per
//! second than the linearised motion itself, e^{At}: then no mode is
//! amplified by the step (the test needs no eigenvalues: nalgebra's Schur
//! iteration fails to converge, or converges wrongly, on these
//! Jacobians). The count is checked at [`MARGIN`] × h, since the probes do
//! not visit every state a run reaches.
//!
//! Fast modes come from the muscles' force–velocity damping (larger with
//! activation, `muscle.strength_scale`, and with a smaller
//! `segment.mass_scale`), the joints' friction smoothing, the PID's gains
//! and derivative filter, short activation time constants, and human mode's
//! internal model (its activation tracking). This count is fixed for a run
//! (a function of the parameters and the chosen gains; an FMU state carries
//! it); the end stops and, without neural delay, the local error control
//! add sub-steps that depend only on a step's start and width, so the
//! trajectory does not depend on how a host splits time. Paper mode behind
//! a delay has a fixed floor for accuracy (`Arm::fixed_substeps`).

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::arm::Arm;
use super::matrix_exponential;
use super::stability::central_jacobian;
use super::state::State;

/// Relative size of the finite-difference perturbations of the Jacobian.
const PERTURBATION: f64 = 1.0e-7;
/// Factor on the sub-step at which its stability is checked: velocities,
/// loads and postures between the probes shift the fast modes by tens of
/// per cent.
pub const MARGIN: f64 = 1.5;
/// Most sub-steps of one internal step; a configuration needing more is refused.
pub const MAX_SUBSTEPS: u32 = 4096;
/// Sub-step counts searched for the message of a refusal.
const SEARCHED_SUBSTEPS: u32 = 1 << 24;
/// Time span (s) over which the step's growth is measured; and the growth
/// rate (1/s) by which it may exceed the motion's own (the resolution of
/// ‖R^k‖^(1/k) over that span for the Jacobians met here).
const HORIZON: f64 = 20.0;
const GROWTH_TOLERANCE: f64 = 0.5;

/// The sub-steps one internal step of `solver.step_size` is split into.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepStiffness {
    /// Equal RK4 sub-steps per `solver.step_size` (1 = none).
    pub substeps: u32,
}

impl StepStiffness {
    /// No sub-stepping.
    pub const NONE: StepStiffness = StepStiffness { substeps: 1 };

    /// True when the count is in its range (a restored state).
    pub fn is_valid(&self) -> bool {
        (1..=MAX_SUBSTEPS).contains(&self.substeps)
    }
}

/// The Jacobian of the rates of the live state components at `state` (the
/// arm's delay line held), by central differences.
pub fn rate_jacobian(arm: &Arm, state: &State) -> DMatrix<f64> {
    let live = arm.parameters().live_parts();
    let time = arm.time();
    let line = arm.delay_line();
    let x0 = state.live_components(live);
    let rates = |x: &[f64]| {
        let mut s = *state;
        s.set_live_components(live, x);
        arm.evaluate(time, &s, line, None).0.live_components(live)
    };
    central_jacobian(&x0, PERTURBATION, rates)
}

/// RK4's amplification matrix for the linear system ẋ = A·x and step `h`.
fn rk4_amplification(jacobian: &DMatrix<f64>, h: f64) -> DMatrix<f64> {
    let n = jacobian.nrows();
    let z = jacobian * h;
    let identity = DMatrix::<f64>::identity(n, n);
    // Horner: I + z(I + z(I/2 + z(I/6 + z/24))).
    let inner = &identity / 6.0 + &z / 24.0;
    let inner = &identity / 2.0 + &z * inner;
    let inner = &identity + &z * inner;
    identity + z * inner
}

/// The growth rate (1/s) of the linearised motion, max Re λ(A): from
/// ‖e^{Aτ·k}‖ over the [`HORIZON`] by repeated squaring of e^{Aτ}, τ short
/// beside the fastest mode so that the exponential stays representable.
fn motion_growth(jacobian: &DMatrix<f64>) -> f64 {
    let tau = (1.0 / jacobian.norm()).min(0.01);
    power_growth(matrix_exponential::exp(&(jacobian * tau)), tau)
}

/// ln ρ(M)/τ for a matrix `power` = M of one span τ, from ‖M^k‖ with
/// k = 2^m ≥ [`HORIZON`]/τ by repeated squaring, renormalised. Infinite
/// when the powers overflow or are not finite.
fn power_growth(mut power: DMatrix<f64>, tau: f64) -> f64 {
    let mut log_scale = 0.0;
    let mut span = tau;
    while span < HORIZON {
        let squared = &power * &power;
        let norm = squared.norm();
        if !norm.is_finite() {
            return f64::INFINITY;
        }
        if norm == 0.0 {
            return f64::NEG_INFINITY;
        }
        power = squared / norm;
        log_scale = 2.0 * log_scale + norm.ln();
        span *= 2.0;
    }
    log_scale / span
}

/// ln ρ(R)/h, the growth rate (1/s) of repeated RK4 steps of `h`.
fn step_growth(jacobian: &DMatrix<f64>, h: f64) -> f64 {
    power_growth(rk4_amplification(jacobian, h), h)
}

/// The fewest sub-steps of `step` (≤ `most`) for which RK4 on the
/// linearisation `jacobian` grows no faster than the linearised motion,
/// checked at [`MARGIN`] × the sub-step; `None` when even `most` do not
/// suffice or the Jacobian is not finite.
fn fewest_substeps(jacobian: &DMatrix<f64>, step: f64, most: u32) -> Option<u32> {
    if !jacobian.iter().all(|v| v.is_finite()) {
        return None;
    }
    let motion = motion_growth(jacobian);
    if !motion.is_finite() {
        return None;
    }
    let allowed = motion.max(0.0) + GROWTH_TOLERANCE;
    let stable = |n: u32| step_growth(jacobian, MARGIN * step / f64::from(n)) <= allowed;
    if stable(1) {
        return Some(1);
    }
    // Doubling, then bisection on the first stable count (stability is
    // monotone in n for RK4's region along every ray into the left half-plane).
    let mut high = 2;
    while !stable(high) {
        if high >= most {
            return None;
        }
        high = (high * 2).min(most);
    }
    let mut low = high / 2;
    while high - low > 1 {
        let middle = low + (high - low) / 2;
        if stable(middle) {
            high = middle;
        } else {
            low = middle;
        }
    }
    Some(high)
}

/// Why a configuration cannot be stepped stably.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TooStiff {
    /// `solver.step_size` (s).
    pub step: f64,
    /// Sub-steps it would need (`None`: more than can be searched, or a
    /// linearisation that is not finite).
    pub needed: Option<u32>,
}

impl std::fmt::Display for TooStiff {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "solver.step_size = {:e} s cannot be stepped stably for this configuration: its fastest \
             mode (muscle damping, activation or derivative-filter time constants, PID gains, \
             muscle.strength_scale over segment.mass_scale) needs ",
            self.step
        )?;
        match self.needed {
            Some(n) => write!(
                f,
                "{n} sub-steps, more than the {MAX_SUBSTEPS} allowed: choose solver.step_size <= {:.3e} s \
                 or a less stiff configuration",
                self.step * f64::from(MAX_SUBSTEPS) / f64::from(n)
            ),
            None => write!(
                f,
                "more than {SEARCHED_SUBSTEPS} sub-steps (or its linearisation is not finite): choose a \
                 less stiff configuration"
            ),
        }
    }
}

/// The sub-steps a configuration needs: the most any probe needs, each
/// probe an arm of the configuration and a state to linearise it about.
pub fn survey(step: f64, probes: &[(&Arm, State)]) -> Result<StepStiffness, TooStiff> {
    let mut substeps = 1;
    for (arm, probe) in probes {
        let jacobian = rate_jacobian(arm, probe);
        match fewest_substeps(&jacobian, step, MAX_SUBSTEPS) {
            Some(n) => substeps = substeps.max(n),
            None => {
                return Err(TooStiff {
                    step,
                    needed: fewest_substeps(&jacobian, step, SEARCHED_SUBSTEPS),
                })
            }
        }
    }
    Ok(StepStiffness { substeps })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diagonal(rates: &[f64]) -> DMatrix<f64> {
        DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(rates))
    }

    /// A damped oscillator ẍ = −ω²x − 2ζωẋ as a first-order system.
    fn oscillator(omega: f64, zeta: f64) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -omega * omega, -2.0 * zeta * omega])
    }

    #[test]
    fn a_decaying_mode_needs_the_substeps_of_rk4s_real_limit() {
        // Real axis: RK4 is stable to hλ = −2.785.
        let (rate, step) = (-5000.0, 1e-3);
        let n = fewest_substeps(&diagonal(&[rate, -1.0, 0.0]), step, MAX_SUBSTEPS).unwrap();
        let limit = 2.785;
        let expected = (MARGIN * step * -rate / limit).ceil() as u32;
        assert!(n.abs_diff(expected) <= 1, "{n} vs {expected}");
    }

    #[test]
    fn slow_and_growing_modes_need_no_substeps() {
        // A growing loop is the stability analysis' matter, not the step's.
        let slow = diagonal(&[-10.0, 0.3, 0.0]);
        assert_eq!(fewest_substeps(&slow, 1e-3, MAX_SUBSTEPS), Some(1));
        assert_eq!(
            fewest_substeps(&oscillator(20.0, 0.05), 1e-3, MAX_SUBSTEPS),
            Some(1)
        );
    }

    #[test]
    fn a_fast_oscillation_is_resolved_and_an_absurd_one_refused() {
        // Imaginary axis: stable to |hω| = 2√2.
        let (omega, step) = (1.0e4, 1e-3);
        let n = fewest_substeps(&oscillator(omega, 1e-3), step, MAX_SUBSTEPS).unwrap();
        let expected = MARGIN * step * omega / 8.0_f64.sqrt();
        assert!(
            (f64::from(n) - expected).abs() <= 1.0 + 0.02 * expected,
            "{n} vs {expected}"
        );
        assert_eq!(
            fewest_substeps(&diagonal(&[-1e12]), step, MAX_SUBSTEPS),
            None
        );
        assert!(fewest_substeps(&diagonal(&[-1e9]), step, SEARCHED_SUBSTEPS).is_some());
        assert_eq!(
            fewest_substeps(&diagonal(&[f64::NAN]), step, MAX_SUBSTEPS),
            None
        );
    }

    #[test]
    fn a_refusal_names_the_step_and_the_largest_that_works() {
        let (rate, step) = (-1e8, 2e-3);
        let needed = fewest_substeps(&diagonal(&[rate]), step, SEARCHED_SUBSTEPS).unwrap();
        let message = TooStiff {
            step,
            needed: Some(needed),
        }
        .to_string();
        assert!(
            message.starts_with("solver.step_size = 2e-3 s"),
            "{message}"
        );
        let limit = step * f64::from(MAX_SUBSTEPS) / f64::from(needed);
        assert!(message.contains(&format!("<= {limit:.3e} s")), "{message}");
        // That step needs at most the allowed sub-steps.
        let at_limit = fewest_substeps(&diagonal(&[rate]), limit * 0.999, MAX_SUBSTEPS);
        assert!(at_limit.is_some(), "{message}");
    }
}
