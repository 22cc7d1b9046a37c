//! The precision-matrix partial correlations against hand-derived values and
//! against the per-regressor Gram–Schmidt residual basis they replaced.

use super::*;
use approx::assert_abs_diff_eq;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// The algorithm before the precision matrix, kept as the reference: the Pearson
/// correlation of the residuals of `x` and `y` after an orthonormal basis of the
/// centred controls (classical Gram–Schmidt, re-orthogonalized), one basis per
/// call.
fn reference_given(x: &[f64], y: &[f64], controls: &[&[f64]]) -> f64 {
    fn dot(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum()
    }
    fn project_out(v: &mut [f64], basis: &[Vec<f64>]) {
        for _ in 0..2 {
            for q in basis {
                let c = dot(q, v);
                v.iter_mut().zip(q).for_each(|(x, q)| *x -= c * q);
            }
        }
    }
    let mut basis: Vec<Vec<f64>> = Vec::new();
    for c in controls {
        let mut v = centred(c);
        project_out(&mut v, &basis);
        let rest = dot(&v, &v).sqrt();
        v.iter_mut().for_each(|e| *e /= rest);
        basis.push(v);
    }
    let residual = |v: &[f64]| {
        let mut r = centred(v);
        project_out(&mut r, &basis);
        let norm = dot(&r, &r).sqrt();
        (r, norm)
    };
    let (rx, nx) = residual(x);
    let (ry, ny) = residual(y);
    dot(&rx, &ry) / (nx * ny)
}

/// Orthogonal, centred, each of norm 2.
const E1: [f64; 4] = [1.0, 1.0, -1.0, -1.0];
const E2: [f64; 4] = [1.0, -1.0, 1.0, -1.0];
const E3: [f64; 4] = [1.0, -1.0, -1.0, 1.0];

fn combine(weights: [f64; 3]) -> Vec<f64> {
    (0..4)
        .map(|t| weights[0] * E1[t] + weights[1] * E2[t] + weights[2] * E3[t])
        .collect()
}

#[test]
fn three_variables_by_hand() {
    // t = e1 − e2 + e3 (+ a constant, which centring removes), u1 = e1 + e2,
    // u2 = e1. Given u2 = e1: t leaves −e2 + e3 and u1 leaves e2, so
    // r(t, u1 | u2) = −4 / (2√2 · 2) = −1/√2. Given u1: t·u1 = 4 − 4 = 0, so t
    // stays whole, and u2 leaves e1 − ½(e1 + e2) = ½(e1 − e2), so
    // r(t, u2 | u1) = (½·4 + ½·4) / (√12 · √2) = √(2/3).
    let t: Vec<f64> = combine([1.0, -1.0, 1.0]).iter().map(|v| v + 3.0).collect();
    let u1 = combine([1.0, 1.0, 0.0]);
    let u2 = combine([1.0, 0.0, 0.0]);
    let r = each_given_the_others(&t, &[&u1, &u2], &["u1", "u2", "t"]).unwrap();
    assert_abs_diff_eq!(r[0], -0.5f64.sqrt(), epsilon = 1e-14);
    assert_abs_diff_eq!(r[1], (2.0f64 / 3.0).sqrt(), epsilon = 1e-14);
    // The textbook formula from the pairwise correlations agrees for r[0]:
    // r_tu1 = 0, r_tu2 = 4/(√12·2) = 1/√3, r_u1u2 = 4/(√8·2) = 1/√2,
    // (0 − 1/√6) / √((1 − 1/3)(1 − 1/2)) = −(1/√6)·√3 = −1/√2.
    let x = [t.as_slice(), &u1, &u2];
    let given_u2 = given(x[0], x[1], &[x[2]], &["u2", "u1", "t"]).unwrap();
    assert_abs_diff_eq!(given_u2, -0.5f64.sqrt(), epsilon = 1e-14);
}

#[test]
fn equals_the_gram_schmidt_reference_on_random_data() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut draw = move || -> f64 { StandardNormal.sample(&mut rng) };
    for (samples, k) in [(60, 1), (500, 6), (2000, 15)] {
        // Correlated regressors (each mixes in its predecessor) and a target that
        // depends on some of them, so the correlations are far from 0 and ±1.
        let mut regressors: Vec<Vec<f64>> = Vec::new();
        for j in 0..k {
            let column: Vec<f64> = (0..samples)
                .map(|t| {
                    let mix = if j > 0 {
                        0.7 * regressors[j - 1][t]
                    } else {
                        0.0
                    };
                    mix + draw() + 2.0
                })
                .collect();
            regressors.push(column);
        }
        let target: Vec<f64> = (0..samples)
            .map(|t| {
                (0..k)
                    .map(|j| 0.3 * (j % 3) as f64 * regressors[j][t])
                    .sum::<f64>()
                    + draw()
            })
            .collect();
        let refs: Vec<&[f64]> = regressors.iter().map(Vec::as_slice).collect();
        let names = vec!["column"; k + 1];
        let fast = each_given_the_others(&target, &refs, &names).unwrap();
        for j in 0..k {
            let others: Vec<&[f64]> = (0..k).filter(|&l| l != j).map(|l| refs[l]).collect();
            let expected = reference_given(&target, refs[j], &others);
            assert_abs_diff_eq!(fast[j], expected, epsilon = 1e-10);
            let pair = given(&target, refs[j], &others, &names).unwrap();
            assert_abs_diff_eq!(pair, expected, epsilon = 1e-10);
        }
    }
}

#[test]
fn a_combination_of_earlier_columns_is_refused_by_its_name() {
    let a: Vec<f64> = (0..40).map(|t| (t as f64 * 0.7).sin()).collect();
    let b: Vec<f64> = (0..40).map(|t| (t as f64 * 1.3).cos()).collect();
    let c: Vec<f64> = a.iter().zip(&b).map(|(a, b)| 2.0 * a - b + 1.0).collect();
    let x: Vec<f64> = (0..40).map(|t| (t as f64 * 0.3).sin()).collect();
    let err = each_given_the_others(&x, &[&a, &b, &c], &["a", "b", "c", "x"]).unwrap_err();
    assert!(err.to_string().starts_with("c is"), "{err}");
    // A target the regressors explain exactly.
    let err = each_given_the_others(&c, &[&a, &b], &["a", "b", "x"]).unwrap_err();
    assert!(err.to_string().starts_with("x is"), "{err}");
}
