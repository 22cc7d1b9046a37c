//! The matrix exponential of the small augmented matrices of a zero-order hold.

/// `(e^{A t}, ∫₀ᵗ e^{A η} dη B)` for a 2 × 2 `A` and a 2-vector `B`: the top blocks
/// of `exp([[A, B], [0, 0]] t)` (Van Loan), by scaling and squaring with a Taylor
/// series. The scaled matrix has norm ≤ 1, where 30 terms leave a truncation error
/// below 1e-32 relative; the squarings then lose at most a few ulps per doubling.
pub(crate) fn hold(a: [[f64; 2]; 2], b: [f64; 2], t: f64) -> ([[f64; 2]; 2], [f64; 2]) {
    let mut m = [[0.0; 3]; 3];
    for r in 0..2 {
        for c in 0..2 {
            m[r][c] = a[r][c] * t;
        }
        m[r][2] = b[r] * t;
    }
    let norm = m
        .iter()
        .map(|row| row.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 1.0 {
        scale *= 0.5;
        squarings += 1;
    }
    for row in &mut m {
        for x in row {
            *x *= scale;
        }
    }
    let mut result = identity();
    let mut term = identity();
    for order in 1..=30 {
        term = product(&term, &m);
        for row in &mut term {
            for x in row {
                *x /= f64::from(order);
            }
        }
        for (r, row) in result.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x += term[r][c];
            }
        }
    }
    for _ in 0..squarings {
        result = product(&result, &result);
    }
    (
        [[result[0][0], result[0][1]], [result[1][0], result[1][1]]],
        [result[0][2], result[1][2]],
    )
}

fn identity() -> [[f64; 3]; 3] {
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
}

fn product(x: &[[f64; 3]; 3], y: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for (r, row) in out.iter_mut().enumerate() {
        for (c, value) in row.iter_mut().enumerate() {
            *value = (0..3).map(|k| x[r][k] * y[k][c]).sum();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diagonal_matrix_gives_the_scalar_exponentials_and_integrals() {
        // A = diag(−1/2, −3), B = (1, 2), t = 1.7: e^{λt} and (e^{λt} − 1)/λ · b.
        let (phi, gamma) = hold([[-0.5, 0.0], [0.0, -3.0]], [1.0, 2.0], 1.7);
        for (k, (lambda, b)) in [(-0.5_f64, 1.0), (-3.0, 2.0)].into_iter().enumerate() {
            let e = (lambda * 1.7).exp();
            // Five squarings (‖M‖ = 8.5): a few ulps each.
            assert!((phi[k][k] - e).abs() < 1e-14 * e, "{} vs {e}", phi[k][k]);
            assert!((gamma[k] - (e - 1.0) / lambda * b).abs() < 1e-14);
        }
        assert!(phi[0][1].abs() < 1e-300 && phi[1][0].abs() < 1e-300);
    }

    #[test]
    fn a_nilpotent_matrix_gives_its_finite_series() {
        // A = [[0, 1], [0, 0]]: e^{At} = [[1, t], [0, 1]], ∫ e^{Aη} B = (t²/2, t) for B = (0, 1).
        let (phi, gamma) = hold([[0.0, 1.0], [0.0, 0.0]], [0.0, 1.0], 40.0);
        assert!((phi[0][1] - 40.0).abs() < 1e-12);
        assert!((phi[0][0] - 1.0).abs() < 1e-14 && (phi[1][1] - 1.0).abs() < 1e-14);
        assert!((gamma[0] - 800.0).abs() < 1e-10 && (gamma[1] - 40.0).abs() < 1e-12);
    }
}
