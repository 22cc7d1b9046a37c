//! Bad input gives typed errors that say what is wrong and where.

use crate::common::diagnose_lags;
use causality::{
    ArSpec, ArxSpec, CausalityError, Channel, Data, GrangerSettings, InputLags, LagMatrix,
    MAX_ORDER, NoiseReference, Problem, SweepSpec, diagnose, fit_ar, fit_arx, order_sweep,
};
use signal::SignalError;

use crate::common::simulate_arx;

fn data(n: usize) -> (Vec<f64>, Vec<f64>) {
    simulate_arx(5, n, &[0.5], &[1.0], 1, 0.5)
}

fn run(ds: Vec<f64>, u: Vec<f64>, settings: &GrangerSettings) -> Result<(), CausalityError> {
    diagnose_lags(
        &causality::Data::new(&[ds], &[u]),
        &[vec![2]],
        &NoiseReference::None,
        settings,
    )
    .map(|_| ())
}

#[test]
fn different_lengths_name_both_series() {
    let (x, mut z) = data(1000);
    z.pop();
    let err = run(x, z, &GrangerSettings::default()).unwrap_err();
    assert_eq!(
        err,
        CausalityError::Signal(SignalError::LengthMismatch {
            left: "ds_1".into(),
            left_len: 1000,
            right: "u_1".into(),
            right_len: 999,
        })
    );
    let (x, z) = data(100);
    assert!(matches!(
        fit_arx(
            &x,
            &z[1..],
            &ArxSpec {
                order: 1,
                input_lags: InputLags { first: 1, count: 1 },
                largest_lag: 1
            }
        ),
        Err(CausalityError::Signal(SignalError::LengthMismatch { .. }))
    ));
}

#[test]
fn non_finite_value_names_series_and_index() {
    let (x, mut z) = data(1000);
    z[417] = f64::NAN;
    match run(x, z, &GrangerSettings::default()).unwrap_err() {
        CausalityError::Signal(SignalError::NonFinite { what, index, .. }) => {
            assert_eq!(what, "u_1");
            assert_eq!(index, 417);
        }
        other => panic!("unexpected {other:?}"),
    }
    let (mut x, _) = data(100);
    x[3] = f64::INFINITY;
    let err = fit_ar(
        &x,
        &ArSpec {
            order: 1,
            largest_lag: 1,
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("index 3"), "{err}");
}

#[test]
fn too_few_samples_says_how_many_are_needed() {
    let (x, z) = data(400);
    match run(x, z, &GrangerSettings::default()).unwrap_err() {
        CausalityError::TooFewSamples {
            regressors,
            samples,
            needed_samples,
            needed_effective,
            start,
            ..
        } => {
            // ARX(20, full): 40 regressors, N_eff ≥ 400, L = 20.
            assert_eq!(regressors, 40);
            assert_eq!(samples, 400);
            assert_eq!(start, 20);
            assert_eq!(needed_effective, 400);
            assert_eq!(needed_samples, 420);
        }
        other => panic!("unexpected {other:?}"),
    }
    // Absurd orders and lags are too long a window, not an overflow.
    let (x, z) = data(1000);
    assert!(matches!(
        diagnose_lags(
            &causality::Data::new(std::slice::from_ref(&x), std::slice::from_ref(&z)),
            &[vec![usize::MAX]],
            &NoiseReference::None,
            &GrangerSettings::default(),
        ),
        Err(CausalityError::TooFewSamples { .. })
    ));
    assert!(matches!(
        fit_arx(
            &x,
            &z,
            &ArxSpec {
                order: usize::MAX,
                input_lags: InputLags { first: 1, count: 1 },
                largest_lag: usize::MAX
            }
        ),
        Err(CausalityError::TooFewSamples { .. })
    ));
    let (x, _) = data(60);
    let err = fit_ar(
        &x,
        &ArSpec {
            order: 5,
            largest_lag: 20,
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("N ≥ 70"), "{err}");
}

#[test]
fn constant_regressor_is_named() {
    let (x, _) = data(1000);
    let err = run(x, vec![2.5; 1000], &GrangerSettings::default()).unwrap_err();
    assert_eq!(
        err,
        CausalityError::ConstantSeries {
            series: "u_1".into()
        }
    );
    assert!(matches!(
        fit_ar(
            &[1.0; 100],
            &ArSpec {
                order: 1,
                largest_lag: 1
            }
        ),
        Err(CausalityError::ConstantSeries { .. })
    ));
}

#[test]
fn a_vanishingly_small_regressor_is_constant_and_named() {
    // u(t) = 1e-300 · noise: its squares underflow, so `signal::check_varying`
    // (the rule `decussation` uses too) calls it constant, naming the series.
    let (x, z) = data(1000);
    let tiny: Vec<f64> = z.iter().map(|v| v * 1e-300).collect();
    let err = run(x.clone(), tiny.clone(), &GrangerSettings::default()).unwrap_err();
    assert_eq!(
        err,
        CausalityError::ConstantSeries {
            series: "u_1".into()
        }
    );
    assert_eq!(
        signal::check_varying(&tiny, "u_1"),
        Err(SignalError::Constant { what: "u_1".into() })
    );
    // Same for the output, and with the relative rule (offset 1e6, wiggle 1e-9).
    let flat: Vec<f64> = x.iter().map(|v| 1e6 + 1e-9 * v).collect();
    let err = run(flat, z, &GrangerSettings::default()).unwrap_err();
    assert_eq!(
        err,
        CausalityError::ConstantSeries {
            series: "ds_1".into()
        }
    );
}

#[test]
fn collinear_regressor_is_rank_deficient() {
    // z(t) = x(t+1): after demeaning each series, z(t−k) = x(t−k+1) + c with one
    // constant c, so z(t−3) − x(t−2) = z(t−2) − x(t−1): in the `full` order
    // x1, z1, x2, z2, x3, z3 the column z(t−3) is the first dependent one.
    let (x, _) = data(1000);
    let mut z = x[1..].to_vec();
    z.push(0.3);
    match order_sweep(
        &x,
        &z,
        &SweepSpec {
            max_order: 3,
            nominal_lag: 2,
            largest_lag: 4,
        },
    )
    .unwrap_err()
    {
        CausalityError::RankDeficient { column, .. } => assert_eq!(column, "z(t−3)"),
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn max_order_above_the_cap_is_refused_before_any_work() {
    let at_cap = GrangerSettings {
        max_order: MAX_ORDER,
        test_order: MAX_ORDER,
        ..GrangerSettings::default()
    };
    assert!(at_cap.validate().is_ok());
    for max_order in [MAX_ORDER + 1, usize::MAX] {
        let settings = GrangerSettings {
            max_order,
            test_order: max_order,
            ..GrangerSettings::default()
        };
        let err = settings.validate().unwrap_err();
        assert!(
            matches!(
                &err,
                CausalityError::InvalidSetting { field: "max_order", value, .. }
                    if *value == max_order.to_string()
            ),
            "{err:?}"
        );
        assert!(
            err.to_string()
                .contains(&format!("MAX_ORDER = {MAX_ORDER}")),
            "{err}"
        );
        // diagnose refuses it the same way, on a short window that a huge order
        // would otherwise try to size its design by.
        let (x, z) = data(100);
        assert_eq!(run(x, z, &settings).unwrap_err(), err);
    }
}

#[test]
fn max_order_zero_and_other_settings_name_the_field() {
    let (x, z) = data(1000);
    let cases = [
        (
            GrangerSettings {
                max_order: 0,
                ..GrangerSettings::default()
            },
            "max_order",
        ),
        (
            GrangerSettings {
                test_order: 21,
                ..GrangerSettings::default()
            },
            "test_order",
        ),
        (
            GrangerSettings {
                alpha: 1.5,
                ..GrangerSettings::default()
            },
            "alpha",
        ),
        (
            GrangerSettings {
                band_z: f64::NAN,
                ..GrangerSettings::default()
            },
            "band_z",
        ),
        (
            GrangerSettings {
                band_orders: 0,
                ..GrangerSettings::default()
            },
            "band_orders",
        ),
        (
            GrangerSettings {
                coefficient_tolerance: -1.0,
                ..GrangerSettings::default()
            },
            "coefficient_tolerance",
        ),
    ];
    for (settings, name) in cases {
        match run(x.clone(), z.clone(), &settings).unwrap_err() {
            CausalityError::InvalidSetting { field, .. } => assert_eq!(field, name),
            other => panic!("unexpected {other:?}"),
        }
    }
    assert!(matches!(
        order_sweep(
            &x,
            &z,
            &SweepSpec {
                max_order: 0,
                nominal_lag: 1,
                largest_lag: 2
            }
        ),
        Err(CausalityError::InvalidSetting {
            field: "max_order",
            ..
        })
    ));
    assert!(matches!(
        fit_ar(
            &x,
            &ArSpec {
                order: 0,
                largest_lag: 1
            }
        ),
        Err(CausalityError::InvalidSetting { field: "order", .. })
    ));
}

#[test]
fn dimensions_and_lags_are_checked() {
    let (x, z) = data(1000);
    let settings = GrangerSettings::default();
    let one = || Data::new(std::slice::from_ref(&x), std::slice::from_ref(&z));
    // Lags of another size than the data, and a zero lag, are refused by the
    // problem, naming the part or the channel.
    let err = Problem::new(one(), LagMatrix::new(vec![vec![2, 3]]).unwrap()).unwrap_err();
    assert!(matches!(
        err,
        SignalError::Dimension {
            got: 2,
            expected: 1,
            ..
        }
    ));
    assert_eq!(
        LagMatrix::new(vec![vec![0]]).unwrap_err(),
        SignalError::ZeroLag {
            channel: Channel::new(0, 0)
        }
    );
    // One noise reference per output.
    let problem = Problem::new(one(), LagMatrix::new(vec![vec![2]]).unwrap()).unwrap();
    let err = diagnose(&problem, &NoiseReference::Configured(vec![]), &settings).unwrap_err();
    assert!(matches!(
        err,
        CausalityError::Dimension {
            got: 0,
            expected: 1,
            ..
        }
    ));
    assert!(matches!(
        Problem::new(
            Data::new(&[] as &[Vec<f64>], std::slice::from_ref(&z)),
            LagMatrix::new(vec![vec![1]]).unwrap()
        ),
        Err(SignalError::NoSeries { .. })
    ));
    assert!(matches!(
        fit_ar(
            &x,
            &ArSpec {
                order: 5,
                largest_lag: 3
            }
        ),
        Err(CausalityError::StartBeforeLag {
            start: 3,
            max_lag: 5
        })
    ));
}

#[test]
fn a_target_explained_exactly_is_refused_not_read_as_not_causal() {
    // x(t) = z(t−2) exactly: the paper windows' models ([z(t−2), x(t−1)] and
    // [z(t−2), z(t−3), x(t−1)], whose last two differ by the constant that demeaning
    // leaves) explain x to rounding while their columns are independent, so F would
    // be a ratio of rounding errors (main read it as an enormous F). It is refused by
    // name.
    let (_, z) = data(1000);
    let mut x = vec![0.0; 1000];
    x[2..].copy_from_slice(&z[..998]);
    x[0] = 0.3;
    x[1] = -0.2;
    match order_sweep(
        &x,
        &z,
        &SweepSpec {
            max_order: 1,
            nominal_lag: 2,
            largest_lag: 3,
        },
    )
    .unwrap_err()
    {
        CausalityError::ExactFit { model, ratio } => {
            assert!(model.starts_with("ARX(1, paper-"), "{model}");
            assert!(ratio < 1e-10, "{ratio}");
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn data_whose_squares_overflow_are_refused_by_name() {
    let (x, z) = data(1000);
    let huge: Vec<f64> = z.iter().map(|v| v * 1e160).collect();
    match run(x, huge, &GrangerSettings::default()).unwrap_err() {
        CausalityError::Overflow { series, largest } => {
            assert_eq!(series, "u_1");
            assert!(largest > 1e159, "{largest}");
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn defaults_validate_with_a_short_sweep_and_its_band_averages_every_order() {
    let settings = GrangerSettings {
        max_order: 3,
        test_order: 3,
        ..GrangerSettings::default()
    };
    settings
        .validate()
        .expect("the defaults validate at any max_order");
    assert_eq!(settings.band_orders_used(), 3);
    assert_eq!(GrangerSettings::default().band_orders_used(), 5);
    // The band's benchmark is then the mean of σ²_R(1..3).
    let (x, z) = data(1000);
    let d = diagnose_lags(
        &causality::Data::new(&[x], &[z]),
        &[vec![2]],
        &NoiseReference::None,
        &settings,
    )
    .unwrap();
    let p = &d.granger[0];
    let benchmark = p.sweep.ar_variance.iter().sum::<f64>() / 3.0;
    let half = 3.0 * (2.0 / d.effective_samples as f64).sqrt();
    assert!((p.band[0] - benchmark * (1.0 - half)).abs() < 1e-12 * benchmark);
    assert!((p.band[1] - benchmark * (1.0 + half)).abs() < 1e-12 * benchmark);
}
