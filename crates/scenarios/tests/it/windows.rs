//! The `paper-1` / `paper-2` lag windows end to end: the nominal lags `s = d + 1`
//! that `scenarios::diagnose` derives from the model, and the regressions on them,
//! against an independent computation on the reference data.

use approx::assert_relative_eq;
use scenarios::{BUILTINS, Window, builtin, diagnose};

const DATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/diagnosis-wood-berry-g21/data.csv"
);

/// Columns of a headed CSV of numbers, by name.
fn columns(path: &str, names: &[&str]) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).expect("reference data");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let index: Vec<usize> = names
        .iter()
        .map(|n| header.iter().position(|h| h == n).expect("column"))
        .collect();
    let mut out = vec![Vec::new(); names.len()];
    for line in lines.filter(|l| !l.is_empty()) {
        let fields: Vec<&str> = line.split(',').collect();
        for (o, &i) in out.iter_mut().zip(&index) {
            o.push(fields[i].parse().expect("a number"));
        }
    }
    out
}

fn demeaned(x: &[f64]) -> Vec<f64> {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| v - mean).collect()
}

/// Residual sum of squares of `target` on `columns` by classical Gram-Schmidt with
/// one reorthogonalization (CGS2): independent of the Householder QR under test.
fn rss(columns: &[Vec<f64>], target: &[f64]) -> f64 {
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let project_out = |v: &mut Vec<f64>, basis: &[Vec<f64>]| {
        for _ in 0..2 {
            for q in basis {
                let dot: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
                v.iter_mut().zip(q).for_each(|(a, b)| *a -= dot * b);
            }
        }
    };
    for c in columns {
        let mut v = c.clone();
        project_out(&mut v, &basis);
        let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        basis.push(v.iter().map(|a| a / norm).collect());
    }
    let mut r = target.to_vec();
    project_out(&mut r, &basis);
    r.iter().map(|a| a * a).sum()
}

/// `x(t − lag)` for `t = start … N−1`.
fn lag(x: &[f64], lag: usize, start: usize) -> Vec<f64> {
    x[start - lag..x.len() - lag].to_vec()
}

/// Wood-Berry dead times from SPEC §2.1 (1, 3 / 7, 3 minutes at Ts = 1) plus one.
const WOOD_BERRY_LAGS: [[usize; 2]; 2] = [[2, 4], [8, 4]];

#[test]
fn paper_windows_start_at_the_dead_time_plus_one_and_match_separate_fits() {
    let model = builtin("wood-berry-g21-gain").unwrap().model;
    let data = columns(DATA, &["u1", "u2", "ds_y1", "ds_y2"]);
    let window = Window::from_record(&data[..2], &data[2..], 0);
    let report = diagnose(&model, &window, None).unwrap();
    let start = 20; // L = max(max_order 20, max s + 1 = 9)
    assert_eq!(report.effective_samples, data[0].len() - start);
    let n_eff = report.effective_samples as f64;
    let x_all: Vec<Vec<f64>> = data[2..].iter().map(|s| demeaned(s)).collect();
    let z_all: Vec<Vec<f64>> = data[..2].iter().map(|s| demeaned(s)).collect();
    for pair in &report.granger {
        let (i, j) = (pair.output, pair.input);
        let s = WOOD_BERRY_LAGS[i][j];
        assert_eq!(pair.sweep.nominal_lag, s, "G{}{}", i + 1, j + 1);
        let (x, z) = (&x_all[i], &z_all[j]);
        let target = &x[start..];
        for n in [1, 2, 7, 20] {
            // The default mean handling fits an intercept in every regression.
            let mut ar: Vec<Vec<f64>> = vec![vec![1.0; target.len()]];
            ar.extend((1..=n).map(|k| lag(x, k, start)));
            let rss_r = rss(&ar, target);
            for (m, sweep) in [(1, &pair.sweep.paper1), (2, &pair.sweep.paper2)] {
                let mut design: Vec<Vec<f64>> = (0..m).map(|l| lag(z, s + l, start)).collect();
                design.extend(ar.iter().cloned());
                let rss_f = rss(&design, target);
                assert_relative_eq!(
                    sweep.residual_variance[n - 1],
                    rss_f / n_eff,
                    max_relative = 1e-9
                );
                let f = ((rss_r - rss_f) / m as f64) / (rss_f / (n_eff - (n + m + 1) as f64));
                assert_relative_eq!(
                    sweep.f_stat[n - 1],
                    f.max(0.0),
                    max_relative = 1e-6,
                    epsilon = 1e-9
                );
            }
        }
    }
}

#[test]
fn a_dead_time_at_a_sample_boundary_counts_whole_and_a_hair_below_does_not() {
    // Ts = 0.1; dead times around 3 samples. 0.3 / 0.1 is 2.9999999999999996 in
    // f64 and 0.29999999999 / 0.1 is 1e-10 short of 3: both are 3 whole samples,
    // so s = d + 1 = 4. A microsecond below is 2 samples and a fraction (s = 3),
    // a microsecond above 3 and a fraction (s = 4).
    let channel = |dead_time| plant::Fopdt {
        gain: 1.0,
        time_constant: 1.0,
        dead_time,
    };
    let dead_times = [0.3 - 1e-6, 0.29999999999, 0.3, 0.3 + 1e-6, 0.4 - 1e-6];
    let matrix = plant::TransferMatrix::new(vec![dead_times.map(channel).to_vec()], 0.1).unwrap();
    assert_eq!(
        matrix.discretize().nominal_lags().to_rows(),
        vec![vec![3, 4, 4, 4, 4]]
    );
}

#[test]
fn the_wood_berry_builtins_carry_the_specs_dead_times() {
    // SPEC §2.1: 1, 3 / 7, 3 minutes at Ts = 1, so s = d + 1 = 2, 4 / 8, 4.
    for b in BUILTINS.iter().filter(|b| b.name.starts_with("wood-berry")) {
        let lags = builtin(b.name)
            .unwrap()
            .model
            .matrix
            .discretize()
            .nominal_lags();
        assert_eq!(lags.to_rows(), vec![vec![2, 4], vec![8, 4]], "{}", b.name);
    }
}
