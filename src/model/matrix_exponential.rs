//! The exponential of a square matrix, for the stability analysis and the
//! step-stiffness survey, which only need e^{A·τ} of a modest matrix to
//! near machine precision.
//!
//! Scaling and squaring with a degree-12 Taylor polynomial evaluated by
//! Paterson–Stockmeyer (five products): A is scaled by 2^−s until its
//! 1-norm is at most [`SCALED_NORM`], where the truncated series is within
//! ‖B‖¹³/13! ≈ 2·10⁻¹⁴ of the exponential, and the result squared s times.
//! It takes about a fifth of the matrix products of nalgebra's Padé
//! `exp` (whose norm estimates alone cost several products) at the sizes
//! met here (about 120 × 120); the growth rates agree with it to rounding.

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

/// e^a of a square matrix; not finite where `a` is not.
pub fn exp(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let norm = one_norm(a);
    let squarings = if norm > SCALED_NORM {
        ((norm / SCALED_NORM).log2().ceil() as i32).clamp(0, MAX_SQUARINGS)
    } else {
        0
    };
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

    #[test]
    fn a_rotation_and_a_decay_are_exact() {
        // e^{[[0, -w], [w, 0]] t} is a rotation by w·t; e^{-k t} a decay.
        let (w, k) = (3.0_f64, 250.0_f64);
        let a = DMatrix::from_row_slice(3, 3, &[0.0, -w, 0.0, w, 0.0, 0.0, 0.0, 0.0, -k]);
        let e = exp(&(&a * 0.7));
        let (c, s) = ((w * 0.7).cos(), (w * 0.7).sin());
        let expected =
            DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, (-k * 0.7).exp()]);
        assert!((&e - &expected).amax() < 1e-13, "{e}");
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
        let e = exp(&DMatrix::from_element(1, 1, -100.0));
        assert!((e[(0, 0)] / (-100.0_f64).exp() - 1.0).abs() < 1e-12, "{e}");
        assert_eq!(exp(&DMatrix::zeros(0, 0)).nrows(), 0);
    }

    #[test]
    fn a_non_finite_matrix_gives_a_non_finite_result() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, f64::NAN, 0.0, -1.0]);
        assert!(exp(&a).iter().any(|v| !v.is_finite()));
    }
}
