//! The factor against the normal equations.

use super::factor::{QR_BLOCK_ROWS, split_rows};
use super::*;
use crate::error::CausalityError;
use crate::sample::{Column, Design, MeanHandling, Segments};
use approx::assert_relative_eq;
use test_support::normal_equations;

/// The QR of plain columns over all their rows.
fn whole_factor(
    columns: &[&[f64]],
    target: &[f64],
    name: &dyn Fn(usize) -> String,
) -> Result<NestedFactor, CausalityError> {
    let design = Design::new(&Segments::whole(target.len()), 0, MeanHandling::Demean);
    let columns: Vec<Column<'_>> = columns
        .iter()
        .map(|c| Column::Lag { series: c, lag: 0 })
        .collect();
    NestedFactor::new(
        &columns,
        Column::Lag {
            series: target,
            lag: 0,
        },
        &design,
        "test",
        name,
    )
}

#[test]
fn prefixes_match_normal_equations() {
    let n = 200;
    let columns_owned: Vec<Vec<f64>> = (0..4)
        .map(|c| {
            (0..n)
                .map(|t| ((t * (c + 3)) as f64 * 0.37).sin() + 0.1 * c as f64)
                .collect()
        })
        .collect();
    let target: Vec<f64> = (0..n).map(|t| (t as f64 * 0.11).cos()).collect();
    let columns: Vec<&[f64]> = columns_owned.iter().map(Vec::as_slice).collect();
    let qr = whole_factor(&columns, &target, &|k| k.to_string()).unwrap();
    for k in 1..=4 {
        let (beta, rss) = normal_equations(&columns[..k], &target);
        assert_relative_eq!(qr.rss(k), rss, max_relative = 1e-10);
        for (a, b) in qr.coefficients(k).iter().zip(&beta) {
            assert_relative_eq!(a, b, max_relative = 1e-9);
        }
    }
    let total: f64 = target.iter().map(|v| v * v).sum();
    assert_relative_eq!(qr.rss(0), total, max_relative = 1e-12);
}

/// Several row blocks (the TSQR path), pieces of two segments in one block.
#[test]
fn blocked_factorization_matches_normal_equations() {
    let n = 3 * QR_BLOCK_ROWS + 123;
    let columns_owned: Vec<Vec<f64>> = (0..3)
        .map(|c| {
            (0..n)
                .map(|t| ((t * (c + 2)) as f64 * 0.013).sin() + 0.05 * c as f64)
                .collect()
        })
        .collect();
    let target: Vec<f64> = (0..n).map(|t| (t as f64 * 0.007).cos()).collect();
    let columns: Vec<&[f64]> = columns_owned.iter().map(Vec::as_slice).collect();
    let qr = whole_factor(&columns, &target, &|k| k.to_string()).unwrap();
    assert!(split_rows(&[(0, 0..n)], QR_BLOCK_ROWS).len() == 4);
    for k in 1..=3 {
        let (beta, rss) = normal_equations(&columns[..k], &target);
        assert_relative_eq!(qr.rss(k), rss, max_relative = 1e-8);
        for (a, b) in qr.coefficients(k).iter().zip(&beta) {
            assert_relative_eq!(a, b, max_relative = 1e-7);
        }
    }
    let split = split_rows(&[(0, 0..4000), (1, 5000..5200)], QR_BLOCK_ROWS);
    assert_eq!(
        split,
        vec![vec![(0, 0..4000), (1, 5000..5096)], vec![(1, 5096..5200)]]
    );
}

#[test]
fn covariance_is_inverse_gram() {
    let n = 50;
    let c0: Vec<f64> = (0..n).map(|t| (t as f64 * 0.3).sin()).collect();
    let c1: Vec<f64> = (0..n).map(|t| (t as f64 * 0.7).cos() + 0.2).collect();
    let y: Vec<f64> = (0..n).map(|t| t as f64 * 0.01).collect();
    let qr = whole_factor(&[&c0, &c1], &y, &|k| k.to_string()).unwrap();
    let inv = qr.unscaled_covariance(2);
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let gram = [dot(&c0, &c0), dot(&c0, &c1), dot(&c1, &c0), dot(&c1, &c1)];
    // gram · inv = I
    for i in 0..2 {
        for j in 0..2 {
            let v: f64 = (0..2).map(|k| gram[i * 2 + k] * inv[k * 2 + j]).sum();
            let expected = if i == j { 1.0 } else { 0.0 };
            approx::assert_abs_diff_eq!(v, expected, epsilon = 1e-10);
        }
    }
}

#[test]
fn dependent_column_is_named() {
    let c0: Vec<f64> = (0..30).map(|t| (t as f64).sin()).collect();
    let c1: Vec<f64> = c0.iter().map(|v| 2.0 * v).collect();
    let y: Vec<f64> = (0..30).map(|t| (t as f64).cos()).collect();
    let err = whole_factor(&[&c0, &c1], &y, &|k| format!("col{k}")).unwrap_err();
    match err {
        CausalityError::RankDeficient { column, .. } => assert_eq!(column, "col1"),
        other => panic!("unexpected {other:?}"),
    }
}

/// A design too wide for the memory limit is refused by name before anything is
/// allocated: 12 000 columns in blocks of 4 096 rows would stack 1.56 GB.
#[test]
fn a_factor_over_the_memory_limit_is_refused_by_name() {
    let len = 30_000;
    let x: Vec<f64> = (0..len).map(|t| (t as f64 * 0.37).sin()).collect();
    let design = Design::new(&Segments::whole(len), 12_000, MeanHandling::Demean);
    let columns: Vec<Column<'_>> = (1..=12_000)
        .map(|lag| Column::Lag { series: &x, lag })
        .collect();
    let target = Column::Lag { series: &x, lag: 0 };
    let err =
        NestedFactor::new(&columns, target, &design, "ARX(wide)", &|k| k.to_string()).unwrap_err();
    assert_eq!(
        err,
        CausalityError::MemoryLimit {
            model: "ARX(wide)".to_owned(),
            structure: "a QR of 12001 columns in blocks of 4096 rows".to_owned(),
            bytes: ((12_001usize + 4_096) * 12_001 * 8).to_string(),
            limit: crate::MEMORY_LIMIT_BYTES,
        }
    );
    assert!(
        err.to_string().contains("causality::MEMORY_LIMIT_BYTES"),
        "{err}"
    );
    // 4 001 columns stack 0.26 GB: under the limit.
    assert!(check_qr_memory("ARX(narrow)", 4_001, 26_000).is_ok());
    // Fewer rows than a block: the block is the rows. 10 000 columns over 5 000
    // rows stack 1.13 GB, over 100 rows 0.81 GB.
    assert!(check_qr_memory("ARX", 10_000, 5_000).is_err());
    assert!(check_qr_memory("ARX", 10_000, 100).is_ok());
}

/// The one size test: exactly the limit fits, one `f64` more does not, and a
/// count past `usize` does not; a Gram matrix of 11 585² entries fits, 11 586²
/// not (so [`NestedFactor::from_lagged_sums`] leaves that design to QR).
#[test]
fn the_memory_limit_is_exact_at_its_boundary() {
    let most = crate::MEMORY_LIMIT_BYTES / 8;
    assert!(within_memory_limit(Some(most)));
    assert!(!within_memory_limit(Some(most + 1)));
    assert!(!within_memory_limit(None));
    assert!(!within_memory_limit(Some(usize::MAX / 4)));
    assert!(within_memory_limit(Some(11_585 * 11_585)));
    assert!(!within_memory_limit(Some(11_586 * 11_586)));
}
