//! Partial correlations of a Gaussian with a set precision matrix.

use partial_correlation::partial_correlation;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// For a Gaussian with precision matrix `P`, the partial correlation of
/// variables `a` and `b` given the rest is `−P_ab / √(P_aa P_bb)`.
#[test]
fn recovers_the_partial_correlations_of_a_set_precision_matrix() {
    let precision = [[2.0, 0.6, -0.4], [0.6, 1.5, 0.3], [-0.4, 0.3, 1.0]];
    // Cholesky P = L Lᵀ; x = L⁻ᵀ z has covariance P⁻¹.
    let mut l = [[0.0f64; 3]; 3];
    for i in 0..3 {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            l[i][j] = if i == j {
                (precision[i][i] - s).sqrt()
            } else {
                (precision[i][j] - s) / l[j][j]
            };
        }
    }
    let n = 100_000;
    let mut rng = ChaCha8Rng::seed_from_u64(20_09);
    let mut data = vec![vec![0.0; n]; 3];
    for t in 0..n {
        let z: [f64; 3] = std::array::from_fn(|_| StandardNormal.sample(&mut rng));
        // Back substitution on Lᵀ x = z.
        let mut x = [0.0; 3];
        for i in (0..3).rev() {
            let s: f64 = (i + 1..3).map(|k| l[k][i] * x[k]).sum();
            x[i] = (z[i] - s) / l[i][i];
        }
        for (series, value) in data.iter_mut().zip(x) {
            series[t] = value + 5.0; // a mean the method must remove
        }
    }
    for (a, b, c) in [(0, 1, 2), (0, 2, 1), (1, 2, 0)] {
        let expected = -precision[a][b] / (precision[a][a] * precision[b][b]).sqrt();
        let got = partial_correlation(&data[a], &data[b], &[&data[c]]).unwrap();
        // Standard error (1 − r²)/√N ≈ 0.003; 1e-2 is over 3 standard errors.
        assert!(
            (got - expected).abs() < 1e-2,
            "r_{a}{b}|{c} = {got}, expected {expected}"
        );
    }
    // The plain correlation differs from the partial one here, so the controls
    // matter: r_12 (no control) is far from r_12|3.
    let plain = partial_correlation(&data[0], &data[1], &[]).unwrap();
    let partial = partial_correlation(&data[0], &data[1], &[&data[2]]).unwrap();
    assert!((plain - partial).abs() > 0.05, "{plain} vs {partial}");
}
