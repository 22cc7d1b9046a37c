//! Ill-posed fits give a reason, never numbers; bad input is an error.

use estimate::{EstimateError, EstimateSettings, IllPosed, Outcome, estimate};
use plant::{Channel, Fopdt, Sopdt, TransferMatrix};
use signal::{Data, Problem};

fn one_channel(model: TransferMatrix, u: Vec<f64>, ds: Vec<f64>) -> Result<Outcome, EstimateError> {
    let (u, ds) = (vec![u], vec![ds]);
    let problem = Problem::new(Data::new(&ds, &u), model.discretize().nominal_lags()).unwrap();
    estimate(
        &problem,
        &model,
        Channel::new(0, 0),
        &[0.5],
        &EstimateSettings::default(),
    )
}

fn fopdt() -> TransferMatrix {
    TransferMatrix::new(
        vec![vec![Fopdt {
            gain: 2.0,
            time_constant: 5.0,
            dead_time: 1.0,
        }]],
        1.0,
    )
    .unwrap()
}

fn wiggle(n: usize) -> Vec<f64> {
    (0..n).map(|t| ((t * 7919) % 13) as f64 - 6.0).collect()
}

#[test]
fn a_constant_input_has_no_excitation() {
    let outcome = one_channel(fopdt(), vec![3.0; 1000], wiggle(1000)).unwrap();
    assert_eq!(outcome, Outcome::IllPosed(IllPosed::NoExcitation));
}

#[test]
fn an_input_that_barely_moves_gives_too_little_excitation() {
    // u moves by 1e-4 of the noise: the gain interval is enormous.
    let u: Vec<f64> = (0..1000)
        .map(|t| if (t / 37) % 2 == 0 { 1e-4 } else { -1e-4 })
        .collect();
    let outcome = one_channel(fopdt(), u, wiggle(1000)).unwrap();
    assert!(
        matches!(
            outcome,
            Outcome::IllPosed(IllPosed::LittleExcitation { .. } | IllPosed::FlatObjective)
        ),
        "{outcome:?}"
    );
}

#[test]
fn a_model_channel_that_is_not_fopdt_is_not_estimated() {
    let model = TransferMatrix::new(
        vec![vec![plant::ChannelModel::from(Sopdt::from_lags(
            1.0,
            [3.0, 2.0],
            0.0,
            1.0,
        ))]],
        1.0,
    )
    .unwrap();
    let u = wiggle(1000);
    let outcome = one_channel(model, u.clone(), u).unwrap();
    assert_eq!(
        outcome,
        Outcome::IllPosed(IllPosed::UnsupportedChannel {
            model_kind: "sopdt"
        })
    );
}

#[test]
fn too_few_rows_after_the_warm_up() {
    let outcome = one_channel(fopdt(), wiggle(40), wiggle(40)).unwrap();
    assert!(matches!(
        outcome,
        Outcome::IllPosed(IllPosed::TooFewSamples { .. })
    ));
}

#[test]
fn bad_input_is_an_error_naming_what() {
    let (u, ds) = (vec![wiggle(500)], vec![wiggle(500)]);
    let model = fopdt();
    let problem = Problem::new(Data::new(&ds, &u), model.discretize().nominal_lags()).unwrap();
    let settings = EstimateSettings::default();
    let err = estimate(&problem, &model, Channel::new(1, 0), &[], &settings).unwrap_err();
    assert!(matches!(err, EstimateError::UnknownChannel { .. }), "{err}");
    let err = estimate(&problem, &model, Channel::new(0, 0), &[f64::NAN], &settings).unwrap_err();
    assert_eq!(
        err.to_string(),
        "noise filter of output 1: coefficient 1 is not finite"
    );
    let bad = EstimateSettings {
        confidence: 1.0,
        ..EstimateSettings::default()
    };
    let err = estimate(&problem, &model, Channel::new(0, 0), &[], &bad).unwrap_err();
    assert!(err.to_string().contains("confidence"), "{err}");
}
