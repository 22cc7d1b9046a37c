//! The assistant noise model's Wald rule equals a direct computation from separate
//! fits, with a configured and with a baseline reference.

use crate::common::diagnose_lags;
use approx::assert_relative_eq;
use causality::{
    ArSpec, ArxSpec, GrangerSettings, InputLags, NoiseReference, ReferenceKind,
    chi_square_survival, fit_ar, fit_arx,
};

use crate::common::{column, read_csv};

const DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/diagnosis-wood-berry-g21/"
);

fn load(file: &str) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let table = read_csv(&format!("{DIR}{file}"));
    (
        vec![column(&table, "ds_y1"), column(&table, "ds_y2")],
        vec![column(&table, "u1"), column(&table, "u2")],
    )
}

/// `δᵀ C⁻¹ δ` by Gauss-Jordan elimination.
fn quadratic_form(delta: &[f64], c: &[f64]) -> f64 {
    let n = delta.len();
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let mut row = c[i * n..(i + 1) * n].to_vec();
            row.push(delta[i]);
            row
        })
        .collect();
    for col in 0..n {
        let pivot_row = a[col].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / pivot_row[col];
                for (v, p) in row.iter_mut().zip(&pivot_row).skip(col) {
                    *v -= f * p;
                }
            }
        }
    }
    (0..n).map(|i| delta[i] * a[i][n] / a[i][i]).sum()
}

/// Where the test takes `α^ref` from, independently of the code under test.
enum Expected<'a> {
    /// The configured AR coefficients per output, zero-padded here to `n_t`.
    Configured(&'a [Vec<f64>]),
    /// Baseline series: `α^ref` and its covariance from a separate AR(n_t) fit.
    Baseline(&'a [Vec<f64>]),
}

fn check(reference: &NoiseReference, expected: Expected<'_>) {
    let (ds, inputs) = load("data.csv");
    // The direct fits below demean and fit no intercept.
    let settings = GrangerSettings {
        mean: causality::MeanHandling::Demean,
        ..GrangerSettings::default()
    };
    let lags = vec![vec![2, 4], vec![8, 4]];
    let diagnosis = diagnose_lags(
        &causality::Data::new(&ds, &inputs),
        &lags,
        reference,
        &settings,
    )
    .unwrap();
    let n_t = settings.test_order;
    let start = diagnosis.largest_lag;
    assert!(!diagnosis.assistant.is_empty());
    for pair in &diagnosis.assistant {
        let fit = fit_arx(
            &ds[pair.output],
            &inputs[pair.input],
            &ArxSpec {
                order: n_t,
                input_lags: InputLags {
                    first: 1,
                    count: n_t,
                },
                largest_lag: start,
            },
        )
        .unwrap();
        let k = 2 * n_t;
        let mut c: Vec<f64> = (0..n_t * n_t)
            .map(|e| fit.covariance[(e / n_t) * k + e % n_t])
            .collect();
        let alpha_ref: Vec<f64> = match expected {
            Expected::Baseline(baseline) => {
                let ar = fit_ar(
                    &baseline[pair.output],
                    &ArSpec {
                        order: n_t,
                        largest_lag: start,
                    },
                )
                .unwrap();
                c.iter_mut().zip(&ar.covariance).for_each(|(c, r)| *c += r);
                ar.coefficients
            }
            Expected::Configured(coefficients) => {
                let mut padded = vec![0.0; n_t];
                padded[..coefficients[pair.output].len()]
                    .copy_from_slice(&coefficients[pair.output]);
                padded
            }
        };
        for (a, b) in pair.reference.iter().zip(&alpha_ref) {
            assert_relative_eq!(a, b, max_relative = 1e-9, epsilon = 1e-12);
        }
        for (a, b) in pair.ar_coefficients.iter().zip(&fit.ar_coefficients) {
            assert_relative_eq!(a, b, max_relative = 1e-8, epsilon = 1e-11);
        }
        let delta: Vec<f64> = fit
            .ar_coefficients
            .iter()
            .zip(&alpha_ref)
            .map(|(a, r)| a - r)
            .collect();
        let wald = quadratic_form(&delta, &c);
        assert_relative_eq!(pair.wald, wald, max_relative = 1e-8);
        assert_relative_eq!(
            pair.wald_p,
            chi_square_survival(wald, n_t as f64),
            max_relative = 1e-6
        );
        let over = delta.iter().filter(|d| d.abs() > 0.05).count();
        assert_eq!(pair.over_limit, over);
        assert_eq!(pair.located_paper, over <= settings.max_over_limit);
    }
}

#[test]
fn wald_with_configured_reference_equals_direct_computation() {
    let configured = vec![vec![0.8], vec![0.9]];
    let reference = NoiseReference::Configured(configured.clone());
    check(&reference, Expected::Configured(&configured));
}

#[test]
fn wald_with_baseline_reference_adds_its_covariance() {
    let (baseline, _) = load("baseline.csv");
    let reference = NoiseReference::Baseline(causality::Panel::new(&baseline));
    check(&reference, Expected::Baseline(&baseline));
    let (ds, inputs) = load("data.csv");
    let diagnosis = diagnose_lags(
        &causality::Data::new(&ds, &inputs),
        &[vec![2, 4], vec![8, 4]],
        &reference,
        &GrangerSettings {
            mean: causality::MeanHandling::Demean,
            ..GrangerSettings::default()
        },
    )
    .unwrap();
    assert_eq!(diagnosis.reference, ReferenceKind::Baseline);
    // The G21 mismatch is located by the Wald rule with a baseline reference too.
    assert_eq!(
        diagnosis.located.granger_wald,
        vec![causality::Channel::new(1, 0)]
    );
}
