//! Stability of the closed loop at rest: the arm, its controller and the
//! neural delay linearised about the settled start state, and the growth
//! rate of its least stable mode.
//!
//! The rates are differentiated numerically (central differences) with
//! respect to the state's live components and to the delayed command; the
//! pure delay is replaced by a chain of [`DELAY_STAGES`] first-order stages
//! per command channel (an Erlang-type approximation: its phase lag is
//! within 1 % of the delay's up to ωd = 2 and its gain falls off above, so
//! modes much faster than 1/d are judged slightly optimistically; the
//! simulations over the posture grid check the same configurations in
//! full). The joints' Coulomb friction is left out: its slope at rest is a
//! stiction that holds only micro-motions, and keeping it would hide an
//! oscillation of visible size. In paper mode the excitation clamps are
//! also linearised through their describing functions at a few
//! oscillation amplitudes, and the least stable result counts
//! ([`analyse`]).

use nalgebra::DMatrix;

use super::arm::Arm;
use super::delay_line::{Command, DelayLine, COMMAND_SIZE};
use super::joint::PassiveJoint;
use super::matrix_exponential;
use super::parameters::ControllerMode;

/// Stages of the delay's approximation in the analysis.
pub const DELAY_STAGES: usize = 8;
/// Amplitudes (of a muscle's command, 0–1) of the oscillations at which
/// paper mode's analysis also linearises the excitation clamps ([`analyse`]):
/// about the command swing of an oscillation at the stability grid's limit
/// of visibility (0.005 rad peak to peak, with the feedback gains scaled for
/// a physiological delay) and of one several times larger. Chosen on the
/// stability grid (in sample): the exact analysis alone held 475/478/471
/// (literal) and 484/485/482 (with the additions) postures of 486 at
/// 15/25/50 ms; adding 0.01 alone, 477/478/471 and 485/485/482; adding
/// both of these, 478/478/471 and 485/485/483, none lost. A single
/// amplitude instead of the exact analysis gained at one delay and lost at
/// another (0.005: 475/478/470 and 485/485/481).
pub const DESCRIBING_AMPLITUDES: [f64; 2] = [0.005, 0.03];
/// Relative size of the finite-difference perturbations.
const PERTURBATION: f64 = 1.0e-6;
/// Step (s) whose exponential is squared, and the number of squarings:
/// a horizon of 0.01·2¹⁴ ≈ 164 s, so the growth rate is resolved to about
/// ln(10⁶)/164 ≈ 0.08 1/s.
const GROWTH_STEP: f64 = 0.01;
const GROWTH_SQUARINGS: usize = 14;
/// Difference of growth rates (1/s) the analysis does not resolve:
/// ln(10⁶) over its horizon (above).
pub const GROWTH_RESOLUTION: f64 = 0.084;

/// The least stable mode of the linearised closed loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stability {
    /// Largest real part of the eigenvalues (1/s): negative = stable, and
    /// every perturbation then decays at least as e^(growth_rate·t).
    pub growth_rate: f64,
}

impl Stability {
    /// The result when the analysis could not be completed (non-finite).
    pub const UNKNOWN: Stability = Stability {
        growth_rate: f64::NAN,
    };

    /// True when every mode decays.
    pub fn is_stable(&self) -> bool {
        self.growth_rate < 0.0
    }
}

/// The linearised closed loop of `arm` at its current state, assumed at
/// rest with the delay line settled (as [`Arm::new`] leaves it): the system
/// matrix over the live state and the delay chain's stages.
pub fn linearised_system(arm: &Arm) -> DMatrix<f64> {
    linearised_system_at(arm, 0.0)
}

/// [`linearised_system`] with paper mode's excitation clamps seen by an
/// oscillation of the muscle commands with amplitude `amplitude` (0: the
/// exact clamps; see [`describing_excitations`]).
///
/// [`describing_excitations`]: crate::model::controller::describing_excitations
pub fn linearised_system_at(arm: &Arm, amplitude: f64) -> DMatrix<f64> {
    let mut arm = arm.clone().with_describing_amplitude(amplitude);
    let frictionless = |joint: &PassiveJoint| PassiveJoint {
        friction_moment: 0.0,
        ..*joint
    };
    let physics = arm.physics();
    let (elbow, forearm) = (
        frictionless(&physics.elbow_joint),
        frictionless(&physics.forearm_joint),
    );
    arm.set_joints(elbow, forearm);
    let parameters = arm.parameters();
    let live = parameters.live_parts();
    let delay = parameters.neural_delay;
    let time = arm.time();
    let state = *arm.state();
    let x0 = state.live_components(live);
    let z0 = arm.delay_line().latest().1.to_array();
    let nx = x0.len();

    // f(x, z): rates (live components) and the command sent, with z the
    // command arriving through the delay.
    let evaluate = |x: &[f64], z: &[f64; COMMAND_SIZE]| {
        let mut s = state;
        s.set_live_components(live, x);
        let line = DelayLine::settled(time - 1.0, Command::from_array(z), 2);
        let (rate, command) = arm.evaluate(time, &s, &line, None);
        (rate.live_components(live), command.to_array())
    };
    // One matrix over both outputs of f: the rates (rows of A) and the
    // command sent (rows of C).
    let joint = |x: &[f64]| {
        let (rates, command) = evaluate(x, &z0);
        [rates, command.to_vec()].concat()
    };
    let ac = central_jacobian(&x0, PERTURBATION, joint);
    let a = ac.rows(0, nx).into_owned();
    let c = ac.rows(nx, COMMAND_SIZE).into_owned();
    if delay <= 0.0 {
        // Without a delay the rates use the command at once: A says it all.
        return a;
    }
    let delayed = |z: &[f64]| {
        let z: [f64; COMMAND_SIZE] = z.try_into().expect("one value per channel");
        let (rates, command) = evaluate(&x0, &z);
        [rates, command.to_vec()].concat()
    };
    let bd = central_jacobian(&z0, PERTURBATION, delayed);
    let b = bd.rows(0, nx).into_owned();
    let d = bd.rows(nx, COMMAND_SIZE).into_owned();

    // Channels the loop uses: read by the rates or by the command.
    let used: Vec<usize> = (0..COMMAND_SIZE)
        .filter(|&j| {
            b.column(j)
                .iter()
                .chain(d.column(j).iter())
                .any(|v| *v != 0.0)
        })
        .collect();
    let n = DELAY_STAGES;
    let stage_rate = n as f64 / delay;
    let size = nx + used.len() * n;
    let stage = |k: usize, s: usize| nx + k * n + s;
    let mut m = DMatrix::zeros(size, size);
    m.view_mut((0, 0), (nx, nx)).copy_from(&a);
    for (k, &j) in used.iter().enumerate() {
        // The rates read the chain's last stage.
        for i in 0..nx {
            m[(i, stage(k, n - 1))] += b[(i, j)];
        }
        // The first stage follows the command: c_j = C_j·x + D_j·z_delayed.
        for i in 0..nx {
            m[(stage(k, 0), i)] += stage_rate * c[(j, i)];
        }
        for (l, &jj) in used.iter().enumerate() {
            m[(stage(k, 0), stage(l, n - 1))] += stage_rate * d[(j, jj)];
        }
        for s in 0..n {
            m[(stage(k, s), stage(k, s))] -= stage_rate;
            if s > 0 {
                m[(stage(k, s), stage(k, s - 1))] += stage_rate;
            }
        }
    }
    m
}

/// The Jacobian of `f` at `x0` by central differences, each component
/// perturbed by `relative` × max(|x|, 1): row i, column j is ∂f_i/∂x_j.
pub fn central_jacobian(x0: &[f64], relative: f64, f: impl Fn(&[f64]) -> Vec<f64>) -> DMatrix<f64> {
    let mut jacobian: Option<DMatrix<f64>> = None;
    for j in 0..x0.len() {
        let h = relative * x0[j].abs().max(1.0);
        let (mut plus, mut minus) = (x0.to_vec(), x0.to_vec());
        plus[j] += h;
        minus[j] -= h;
        let (up, down) = (f(&plus), f(&minus));
        let matrix = jacobian.get_or_insert_with(|| DMatrix::zeros(up.len(), x0.len()));
        for i in 0..up.len() {
            matrix[(i, j)] = (up[i] - down[i]) / (2.0 * h);
        }
    }
    jacobian.unwrap_or_else(|| DMatrix::zeros(0, 0))
}

/// The stability of `arm`'s closed loop at its current (settled) state.
///
/// In paper mode the least stable of the exact linearisation and those at
/// [`DESCRIBING_AMPLITUDES`]: the paper's role split clamps each muscle's
/// command at 0, and at rest a muscle's command often lies just beyond a
/// clamp (a group whose PID output is near 0, PT below 0 where the forearm
/// PID supinates). The exact slopes leave such a muscle out of the loop (or
/// count one just inside fully), so an oscillation of visible size, which
/// switches it in for part of every swing, can grow where the exact
/// linearisation decays: paper mode with the additions at elbow 0.6 rad,
/// supinated 1 rad, 15 ms delay decayed at 0.30 1/s by the exact analysis,
/// but the grid's 0.5 N·m pulse grew into a 5 Hz swing of 0.17 rad (a
/// tenth of that pulse decayed). Human mode keeps the exact analysis alone:
/// with it, its grid holds every posture.
pub fn analyse(arm: &Arm) -> Stability {
    analyse_below(arm, f64::INFINITY)
}

/// [`analyse`], but where the exact linearisation grows at `cutoff` (1/s)
/// or faster its result alone: the describing functions can only find the
/// loop less stable, so a caller that rejects such a loop anyway (the gain
/// search, below its required decay) need not pay for them.
pub fn analyse_below(arm: &Arm, cutoff: f64) -> Stability {
    analyse_below_with_oscillations(arm, cutoff, |_| false).0
}

/// [`analyse_below`], and where `wants_oscillations` asks for it at the
/// growth rate found, [`oscillation_growth`] from the same linearisations
/// (NaN where not asked, or where the analysis stopped early): the gain
/// search needs both for a loop that decays too slowly, and a
/// linearisation costs as much as either.
pub fn analyse_below_with_oscillations(
    arm: &Arm,
    cutoff: f64,
    wants_oscillations: impl Fn(f64) -> bool,
) -> (Stability, f64) {
    let exact = without_decoupled_states(linearised_system(arm));
    let mut worst = growth_of(&exact);
    if worst.growth_rate.is_nan() || worst.growth_rate >= cutoff {
        return (worst, f64::NAN);
    }
    let mut systems = vec![exact];
    for &amplitude in describing_amplitudes(arm) {
        let system = without_decoupled_states(linearised_system_at(arm, amplitude));
        let growth = growth_of(&system);
        if growth.growth_rate.is_nan() {
            return (Stability::UNKNOWN, f64::NAN);
        }
        worst.growth_rate = worst.growth_rate.max(growth.growth_rate);
        systems.push(system);
    }
    let oscillation = if wants_oscillations(worst.growth_rate) {
        oscillation_growth_over(&systems)
    } else {
        f64::NAN
    };
    (worst, oscillation)
}

/// The describing amplitudes [`analyse`] also linearises `arm` at: paper
/// mode's; none in human mode.
fn describing_amplitudes(arm: &Arm) -> &'static [f64] {
    if arm.parameters().controller_mode == ControllerMode::Paper {
        &DESCRIBING_AMPLITUDES
    } else {
        &[]
    }
}

/// Lowest frequency (Hz) of a mode counted by [`oscillation_growth`]: a
/// swing of it shows within the stability grid's 1 s window.
pub const OSCILLATION_FREQUENCY: f64 = 0.5;

/// The largest real part (1/s) among the oscillatory modes (complex
/// eigenvalues of at least [`OSCILLATION_FREQUENCY`]) of the same
/// linearisations as [`analyse`] (the least stable counts), from the real
/// Schur form; NaN where no linearisation has such a mode or decomposes
/// (one that does not converge is left out). The gain search leaves a NaN
/// to the growth rate's rank.
/// [`analyse`]'s slowest mode is often a real one (an integral creeping
/// back, which a perturbation barely excites), and two gain sets that
/// share it can differ in how fast a swing dies out: paper mode with the
/// additions at elbow 0.2 rad, supinated 1 rad, 15 ms delay, both at −0.30
/// 1/s, one with a 6.5 Hz mode at −1.05 1/s (the grid's pulse still swings
/// 0.02 rad after 1.5 s), one at −2.6 1/s (3e-5 rad).
pub fn oscillation_growth(arm: &Arm) -> f64 {
    let systems: Vec<DMatrix<f64>> = std::iter::once(0.0)
        .chain(describing_amplitudes(arm).iter().copied())
        .map(|amplitude| without_decoupled_states(linearised_system_at(arm, amplitude)))
        .collect();
    oscillation_growth_over(&systems)
}

/// The least stable [`oscillation_growth_of`] of `systems`.
fn oscillation_growth_over(systems: &[DMatrix<f64>]) -> f64 {
    systems
        .iter()
        .map(oscillation_growth_of)
        .fold(f64::NAN, nan_aware_max)
}

/// The larger of two growth rates, a NaN (no such mode) counting as none.
fn nan_aware_max(a: f64, b: f64) -> f64 {
    if a.is_nan() {
        b
    } else if b.is_nan() {
        a
    } else {
        a.max(b)
    }
}

/// Iterations of the Schur decomposition before it is given up.
const SCHUR_ITERATIONS: usize = 10_000;

/// [`oscillation_growth`] of one system matrix.
fn oscillation_growth_of(system: &DMatrix<f64>) -> f64 {
    // (nalgebra's eigenvalues of an empty Schur form index below zero.)
    if system.nrows() == 0 || !system.iter().all(|v| v.is_finite()) {
        return f64::NAN;
    }
    let Some(schur) = nalgebra::linalg::Schur::try_new(system.clone(), 1e-12, SCHUR_ITERATIONS)
    else {
        return f64::NAN;
    };
    let least_angular_frequency = std::f64::consts::TAU * OSCILLATION_FREQUENCY;
    schur
        .complex_eigenvalues()
        .iter()
        .filter(|eigenvalue| eigenvalue.im.abs() >= least_angular_frequency)
        .map(|eigenvalue| eigenvalue.re)
        .fold(f64::NAN, nan_aware_max)
}

/// The system without its decoupled states, whose eigenvalue 0 is no
/// motion of the rest: those whose rates are identically zero (parts a
/// switched-off feature leaves constant: a zero row) and those no rate
/// depends on (a zero column: the integral of a PID whose output, or every
/// muscle command it reaches, is at a clamp, which winds up without acting;
/// `growth_of` saw it as a growth of ln(condition)/T ≈ 1e-5 1/s and the gain
/// search ranked candidates by that). Either leaves the other eigenvalues
/// as they are (the system is block triangular); removing one can decouple
/// another, so it is repeated.
fn without_decoupled_states(system: DMatrix<f64>) -> DMatrix<f64> {
    let mut kept: Vec<usize> = (0..system.nrows()).collect();
    loop {
        let decoupled = |i: usize| {
            kept.iter().all(|&j| system[(i, j)] == 0.0)
                || kept.iter().all(|&j| system[(j, i)] == 0.0)
        };
        let before = kept.len();
        let next: Vec<usize> = kept.iter().copied().filter(|&i| !decoupled(i)).collect();
        kept = next;
        if kept.len() == before {
            break;
        }
    }
    DMatrix::from_fn(kept.len(), kept.len(), |i, j| system[(kept[i], kept[j])])
}

/// The largest real part of the eigenvalues of `system` (1/s), from the
/// growth of ‖exp(system·T)‖ over a long horizon T (repeated squaring of
/// the exponential of a short step, renormalised each time): ln‖e^{MT}‖/T
/// tends to it, off by ln(condition)/T for a non-normal M. Unlike a QR
/// eigenvalue iteration it cannot fail to converge.
fn growth_of(system: &DMatrix<f64>) -> Stability {
    if !system.iter().all(|v| v.is_finite()) {
        return Stability::UNKNOWN;
    }
    let mut power = matrix_exponential::exp(&(system * GROWTH_STEP));
    let mut log_scale = 0.0;
    let mut horizon = GROWTH_STEP;
    for _ in 0..GROWTH_SQUARINGS {
        let squared = &power * &power;
        let norm = squared.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Stability::UNKNOWN;
        }
        power = squared / norm;
        log_scale = 2.0 * log_scale + norm.ln();
        horizon *= 2.0;
    }
    Stability {
        growth_rate: log_scale / horizon,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decoupled_states_leave_the_others_eigenvalues_and_show_no_growth() {
        // State 0 decays at 2 1/s and drives 1 (an integral no rate depends
        // on: a zero column) and 2 (which decays at 1 1/s and drives only
        // 1: kept, its mode is a motion); state 3 is constant (a zero row)
        // and drives 0.
        let system = DMatrix::from_row_slice(
            4,
            4,
            &[
                -2.0, 0.0, 0.0, 0.5, //
                1.0, 0.0, 3.0, 0.0, //
                1.0, 0.0, -1.0, 0.0, //
                0.0, 0.0, 0.0, 0.0,
            ],
        );
        let reduced = without_decoupled_states(system.clone());
        assert_eq!(
            reduced,
            DMatrix::from_row_slice(2, 2, &[-2.0, 0.0, 1.0, -1.0])
        );
        let growth = growth_of(&reduced).growth_rate;
        assert!((growth + 1.0).abs() < 0.01, "{growth}");
        // The full system's neutral modes would read as a small growth.
        assert!(growth_of(&system).growth_rate > -1e-3);
    }
}
