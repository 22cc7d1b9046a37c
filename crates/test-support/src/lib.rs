//! Test helpers shared by the test trees of mpm: independent oracles and the
//! SPEC's key lists. A dev-dependency only (`publish = false`); no library crate
//! depends on it for its own code.
//!
//! ```
//! use test_support::{normal_equations, relative};
//! // x = 2 c exactly: β = 2, no residual.
//! let c = [1.0, -1.0, 0.5];
//! let x: Vec<f64> = c.iter().map(|v| 2.0 * v).collect();
//! let (beta, rss) = normal_equations(&[&c], &x);
//! assert!(relative(beta[0], 2.0) < 1e-15 && rss < 1e-28);
//! ```
#![warn(missing_docs)]

/// Least squares of `target` on `columns` by the normal equations
/// `XᵀX β = Xᵀx`, Gaussian elimination with partial pivoting: the coefficients
/// and the residual sum of squares. An oracle independent of the QR and
/// Cholesky code it checks (and, like them, fine for well-conditioned designs).
pub fn normal_equations(columns: &[&[f64]], target: &[f64]) -> (Vec<f64>, f64) {
    let p = columns.len();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut a: Vec<Vec<f64>> = (0..p)
        .map(|i| {
            let mut row: Vec<f64> = (0..p).map(|j| dot(columns[i], columns[j])).collect();
            row.push(dot(columns[i], target));
            row
        })
        .collect();
    for c in 0..p {
        let pivot = (c..p)
            .max_by(|&r, &s| a[r][c].abs().total_cmp(&a[s][c].abs()))
            .expect("a non-empty pivot range");
        a.swap(c, pivot);
        let pivot_row = a[c].clone();
        for row in a.iter_mut().skip(c + 1) {
            let f = row[c] / pivot_row[c];
            for (v, p) in row.iter_mut().zip(&pivot_row).skip(c) {
                *v -= f * p;
            }
        }
    }
    let mut beta = vec![0.0; p];
    for i in (0..p).rev() {
        let s: f64 = (i + 1..p).map(|j| a[i][j] * beta[j]).sum();
        beta[i] = (a[i][p] - s) / a[i][i];
    }
    let rss = (0..target.len())
        .map(|t| {
            let fit: f64 = (0..p).map(|k| beta[k] * columns[k][t]).sum();
            (target[t] - fit).powi(2)
        })
        .sum();
    (beta, rss)
}

/// `|a − b| / max(|a|, |b|)`, 0 for two equal values; values below 1e-300 (where
/// a p-value has lost its relative precision to underflow) compare as equal when
/// both are.
pub fn relative(a: f64, b: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    if a.to_bits() == b.to_bits() || scale < 1e-300 {
        0.0
    } else {
        (a - b).abs() / scale
    }
}

/// The keys of one pair of the report's `granger` list that SPEC §6 names, in its
/// order.
pub const SPEC_GRANGER_PAIR_KEYS: &[&str] = &[
    "output",
    "input",
    "orders",
    "var_ar",
    "var_arx",
    "index",
    "f_stat",
    "p_value",
    "band",
    "causal",
    "band_causal",
];
