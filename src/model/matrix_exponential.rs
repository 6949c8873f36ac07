//! The exponential of a square matrix, for the stability analysis and the
//! step-stiffness survey, which need e^{A·τ} of a modest matrix (about
//! 120 × 120 in human mode) far more accurately than the growth rates they
//! derive from it are reported, and often.
//!
//! Scaling and squaring with a degree-12 Taylor polynomial evaluated by
//! Paterson–Stockmeyer (five products): A is scaled by 2^−s until its
//! 1-norm is at most [`SCALED_NORM`], where the truncated series is within
//! about ‖B‖¹³/13! ≈ 2·10⁻¹⁴ (relative) of the exponential, and the result
//! squared s times. With the 1-norm this takes more squarings than
//! nalgebra's Padé `exp` (which scales by estimates of ‖A^k‖^{1/k}), but no
//! linear solve: for the default human-mode system 1.46 against 2.03 ms,
//! the Padé denominator's LU solve with 120 right-hand sides alone costing
//! about seven products. The growth rates agree with nalgebra's to six
//! decimals.

use nalgebra::DMatrix;

/// 1-norm up to which the Taylor polynomial is used unscaled.
const SCALED_NORM: f64 = 0.5;
/// Most squarings (a norm beyond 0.5·2^60 is not a matrix of this model).
const MAX_SQUARINGS: i32 = 60;

/// 1/k! for k = 0..=12.
const INVERSE_FACTORIALS: [f64; 13] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
];

/// The largest absolute column sum of `a`.
fn one_norm(a: &DMatrix<f64>) -> f64 {
    a.column_iter()
        .map(|column| column.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// e^a of a square matrix; not finite where `a` is not, nor where its norm
/// is beyond what [`MAX_SQUARINGS`] squarings can scale down.
pub fn exp(a: &DMatrix<f64>) -> DMatrix<f64> {
    assert!(a.is_square(), "the exponential of a square matrix");
    let n = a.nrows();
    let norm = one_norm(a);
    let squarings = if norm > SCALED_NORM {
        (norm.log2() - SCALED_NORM.log2()).ceil() as i32
    } else {
        0
    };
    if squarings > MAX_SQUARINGS {
        return DMatrix::from_element(n, n, f64::NAN);
    }
    let b = a * 2f64.powi(-squarings);
    let b2 = &b * &b;
    let b3 = &b2 * &b;
    let b4 = &b2 * &b2;
    let identity = DMatrix::<f64>::identity(n, n);
    let c = &INVERSE_FACTORIALS;
    // Σ c_k B^k = P0 + B⁴(P1 + B⁴(P2 + c12·B⁴)), P_j = Σ_{i<4} c_{4j+i} B^i.
    let block = |j: usize| -> DMatrix<f64> {
        &identity * c[4 * j] + &b * c[4 * j + 1] + &b2 * c[4 * j + 2] + &b3 * c[4 * j + 3]
    };
    let inner = block(2) + &b4 * c[12];
    let middle = block(1) + &b4 * inner;
    let mut result = block(0) + &b4 * middle;
    for _ in 0..squarings {
        result = &result * &result;
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest elementwise difference, relative to the largest entry.
    fn relative_difference(x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
        (x - y).amax() / y.amax()
    }

    /// Relative error of a scalar exponential.
    fn scalar_error(x: f64) -> f64 {
        let e = exp(&DMatrix::from_element(1, 1, x));
        (e[(0, 0)] / x.exp() - 1.0).abs()
    }

    #[test]
    fn the_unscaled_polynomial_is_the_series_to_its_truncation() {
        // At the scaled norm no squaring: the error is the series' tail,
        // 0.5¹³/13!/e^0.5 ≈ 2e-14 (without its last term, 1/12!, 3e-13).
        assert!(scalar_error(SCALED_NORM) < 1e-13);
        assert!(scalar_error(-SCALED_NORM) < 1e-13);
    }

    #[test]
    fn growing_and_non_normal_exponentials_are_exact() {
        // A growing mode over seven squarings.
        assert!(scalar_error(50.0) < 1e-12, "{}", scalar_error(50.0));
        // A Jordan block: e^{[[λ, 1], [0, λ]] t} = e^{λt} [[1, t], [0, 1]].
        let (lambda, t) = (-40.0_f64, 0.3_f64);
        let a = DMatrix::from_row_slice(2, 2, &[lambda * t, t, 0.0, lambda * t]);
        let expected = DMatrix::from_row_slice(2, 2, &[1.0, t, 0.0, 1.0]) * (lambda * t).exp();
        assert!(relative_difference(&exp(&a), &expected) < 1e-12);
    }

    #[test]
    fn a_norm_beyond_the_squarings_is_refused_as_not_finite() {
        assert!(exp(&DMatrix::from_element(1, 1, -1e20))[(0, 0)].is_nan());
        assert!(exp(&DMatrix::from_element(1, 1, f64::MAX))[(0, 0)].is_nan());
    }

    #[test]
    fn a_rotation_and_a_decay_are_exact() {
        // e^{[[0, -w], [w, 0]] t} is a rotation by w·t; e^{-k t} a decay.
        let (w, k) = (3.0_f64, 25.0_f64);
        let a = DMatrix::from_row_slice(3, 3, &[0.0, -w, 0.0, w, 0.0, 0.0, 0.0, 0.0, -k]);
        let e = exp(&(&a * 0.7));
        let (c, s) = ((w * 0.7).cos(), (w * 0.7).sin());
        let expected =
            DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, (-k * 0.7).exp()]);
        assert!((&e - &expected).amax() < 1e-13, "{e}");
        assert!((e[(2, 2)] / expected[(2, 2)] - 1.0).abs() < 1e-12, "{e}");
    }

    #[test]
    fn it_agrees_with_nalgebras_pade_on_a_stiff_non_normal_matrix() {
        // Fast and slow modes coupled one way (as a delay chain feeds the
        // arm), entries spread over five orders of magnitude.
        let n = 40;
        let a = DMatrix::from_fn(n, n, |i, j| {
            let scale = 10f64.powi((i % 5) as i32 - 2);
            if i == j {
                -scale * (1.0 + i as f64)
            } else if j == i + 1 {
                3.0 * scale
            } else {
                0.01 * ((i * 7 + j * 3) % 11) as f64 - 0.05
            }
        });
        for tau in [1e-4, 1e-2, 0.3] {
            let ours = exp(&(&a * tau));
            let pade = (&a * tau).exp();
            assert!(
                relative_difference(&ours, &pade) < 1e-12,
                "tau {tau}: {}",
                relative_difference(&ours, &pade)
            );
        }
    }

    #[test]
    fn a_fast_decay_over_many_squarings_keeps_its_relative_accuracy() {
        // Norm 100: eight squarings of e^{-0.39}.
        assert!(scalar_error(-100.0) < 1e-12, "{}", scalar_error(-100.0));
        assert_eq!(exp(&DMatrix::zeros(0, 0)).nrows(), 0);
    }

    #[test]
    fn a_non_finite_matrix_gives_a_non_finite_result() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, f64::NAN, 0.0, -1.0]);
        assert!(exp(&a).iter().any(|v| !v.is_finite()));
    }
}
