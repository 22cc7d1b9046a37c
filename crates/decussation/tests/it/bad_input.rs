//! Bad input gives typed errors that name the series, never NaN in a result.

use crate::support::diagnose_data;
use crate::support::{noise, white, wood_berry_noise};
use decussation::{DecussationError, DecussationResult, DecussationSettings, Whitening};
use signal::{Arma, SignalError};

const N: usize = 400;

struct Case {
    ds: Vec<Vec<f64>>,
    inputs: Vec<Vec<f64>>,
    baseline_ds: Vec<Vec<f64>>,
    baseline_inputs: Vec<Vec<f64>>,
    filters: Vec<Arma>,
    variances: Vec<f64>,
    settings: DecussationSettings,
}

impl Case {
    fn healthy() -> Self {
        let filters = wood_berry_noise();
        Self {
            ds: vec![noise(&filters[0], 1.0, 1, N), noise(&filters[1], 1.0, 2, N)],
            inputs: vec![white(3, N), white(4, N)],
            baseline_ds: vec![noise(&filters[0], 1.0, 5, N), noise(&filters[1], 1.0, 6, N)],
            baseline_inputs: vec![white(7, N), white(8, N)],
            filters,
            variances: vec![1.0, 1.0],
            settings: DecussationSettings::default(),
        }
    }

    fn run(&self) -> Result<DecussationResult, DecussationError> {
        diagnose_data(
            &decussation::Data::new(&self.ds, &self.inputs),
            &decussation::Data::new(&self.baseline_ds, &self.baseline_inputs),
            &Whitening::Configured {
                filters: &self.filters,
                variances: &self.variances,
            },
            &self.settings,
        )
    }
}

#[test]
fn the_healthy_case_runs_and_a_shorter_baseline_is_fine() {
    let mut case = Case::healthy();
    assert!(case.run().is_ok());
    for series in case.baseline_ds.iter_mut().chain(&mut case.baseline_inputs) {
        series.truncate(N / 2);
    }
    let result = case.run().unwrap();
    assert!(result.mqi.iter().all(|x| x.is_finite()));
}

#[test]
fn different_lengths_name_both_series() {
    let mut case = Case::healthy();
    case.inputs[1].pop();
    let err = case.run().unwrap_err();
    assert!(
        matches!(
            &err,
            DecussationError::Signal(SignalError::LengthMismatch { right, right_len, .. })
                if right == "u_2" && *right_len == N - 1
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("ds_1 has"), "{err}");

    let mut case = Case::healthy();
    case.baseline_ds[1].push(0.0);
    let err = case.run().unwrap_err();
    assert!(err.to_string().contains("baseline ds_2"), "{err}");
}

#[test]
fn non_finite_values_name_the_series_and_index() {
    let mut case = Case::healthy();
    case.inputs[1][7] = f64::NAN;
    let err = case.run().unwrap_err();
    assert!(
        matches!(
            &err,
            DecussationError::Signal(SignalError::NonFinite { what, index: 7, .. })
                if what == "u_2"
        ),
        "{err:?}"
    );

    let mut case = Case::healthy();
    case.baseline_ds[0][N - 1] = f64::INFINITY;
    let err = case.run().unwrap_err();
    assert!(err.to_string().contains("baseline ds_1"), "{err}");
    assert!(err.to_string().contains(&format!("{}", N - 1)), "{err}");
}

#[test]
fn a_constant_series_is_refused_because_its_correlation_is_undefined() {
    let mut case = Case::healthy();
    case.inputs[0] = vec![2.5; N];
    let err = case.run().unwrap_err();
    assert_eq!(
        err,
        DecussationError::ConstantSeries {
            series: "u_1".to_owned()
        }
    );

    let mut case = Case::healthy();
    case.baseline_ds[1] = vec![0.0; N];
    let err = case.run().unwrap_err();
    assert_eq!(
        err,
        DecussationError::ConstantSeries {
            series: "baseline ds_2".to_owned()
        }
    );
}

#[test]
fn a_vanishingly_small_series_is_constant_and_named() {
    // u(t) = 1e-300 · noise: its squares underflow, so `signal::check_varying`
    // (the rule `causality` uses too) calls it constant; the error names the
    // series, never a bare "x".
    let mut case = Case::healthy();
    case.inputs[1] = white(9, N).iter().map(|v| v * 1e-300).collect();
    let err = case.run().unwrap_err();
    assert_eq!(
        err,
        DecussationError::ConstantSeries {
            series: "u_2".to_owned()
        }
    );
    assert!(err.to_string().starts_with("u_2: "), "{err}");

    // The relative rule: an offset of 1e6 with a wiggle of 1e-9 is constant.
    let mut case = Case::healthy();
    case.baseline_ds[0] = white(10, N).iter().map(|v| 1e6 + 1e-9 * v).collect();
    assert_eq!(
        case.run().unwrap_err(),
        DecussationError::ConstantSeries {
            series: "baseline ds_1".to_owned()
        }
    );
}

#[test]
fn counts_lengths_and_noise_models_are_checked() {
    let mut case = Case::healthy();
    case.baseline_inputs.pop();
    assert!(matches!(
        case.run().unwrap_err(),
        DecussationError::SeriesCount {
            what: "baseline inputs",
            expected: 2,
            found: 1
        }
    ));

    let mut case = Case::healthy();
    case.ds.clear();
    assert!(matches!(
        case.run().unwrap_err(),
        DecussationError::Signal(SignalError::NoSeries { .. })
    ));

    let mut case = Case::healthy();
    case.variances = vec![1.0];
    assert!(matches!(
        case.run().unwrap_err(),
        DecussationError::SeriesCount {
            what: "noise variances",
            ..
        }
    ));

    let mut case = Case::healthy();
    case.variances[1] = 0.0;
    assert!(matches!(
        case.run().unwrap_err(),
        DecussationError::InvalidNoiseVariance { output: 2, .. }
    ));

    let mut case = Case::healthy();
    case.filters[0] = Arma::new(vec![], vec![1.5]).unwrap();
    assert!(matches!(
        case.run().unwrap_err(),
        DecussationError::NoiseModel { output: 1, .. }
    ));

    let mut case = Case::healthy();
    case.settings.skip = N - 1;
    assert!(matches!(
        case.run().unwrap_err(),
        DecussationError::TooShort { samples: N, .. }
    ));

    let mut case = Case::healthy();
    case.settings.caid_threshold = f64::NAN;
    assert!(matches!(
        case.run().unwrap_err(),
        DecussationError::InvalidSetting {
            field: "caid_threshold",
            ..
        }
    ));
}
