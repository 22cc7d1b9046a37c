//! Open-loop Wood-Berry data with a gain error in G21.

use causality::Verdict;
use partial_correlation::{Data, LagMatrix, PartialCorrelationSettings, Problem, diagnose};
use plant::{Channel, Mismatch, NoiseGenerator, NoiseModel, TransferMatrix};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// `ds` and `u` of an open-loop run: independent white inputs, the Wood-Berry
/// noise, the plant with `mismatch`.
fn open_loop(mismatch: &[Mismatch], samples: usize, seed: u64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let model = TransferMatrix::wood_berry();
    let plant = model.with_mismatch(mismatch).unwrap().discretize();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let inputs: Vec<Vec<f64>> = (0..2)
        .map(|_| {
            (0..samples)
                .map(|_| StandardNormal.sample(&mut rng))
                .collect()
        })
        .collect();
    let clean = plant::simulate(&plant, &inputs).unwrap();
    let mut noise = NoiseGenerator::new(&NoiseModel::wood_berry(), seed + 1);
    let mut v = [0.0; 2];
    let mut outputs = clean;
    let (first, second) = outputs.split_at_mut(1);
    for (y1, y2) in first[0].iter_mut().zip(second[0].iter_mut()) {
        noise.next_sample(&mut v);
        *y1 += v[0];
        *y2 += v[1];
    }
    let ds = plant::estimated_disturbance(&model.discretize(), &inputs, &outputs).unwrap();
    (ds, inputs)
}

#[test]
fn locates_g21_and_nothing_else_in_open_loop() {
    let g21 = Mismatch {
        gain: 1.5,
        ..Mismatch::none(Channel::new(1, 0))
    };
    let (ds, u) = open_loop(&[g21], 3000, 5);
    let lags = TransferMatrix::wood_berry().discretize().nominal_lags();
    let problem = Problem::new(Data::new(&ds, &u), lags).unwrap();
    let result = diagnose(&problem, &PartialCorrelationSettings::default()).unwrap();
    assert_eq!(
        result.located,
        vec![partial_correlation::Channel::new(1, 0)],
        "{:#?}",
        result.channels
    );
    assert_eq!(result.verdicts[1].verdict, Verdict::Located);
    assert_eq!(result.verdicts[1].inputs, vec![0]);
    assert_eq!(result.verdicts[0].verdict, Verdict::None);
    let g21_channel = &result.channels[2];
    assert!(g21_channel.r > 0.1, "{g21_channel:?}");
    // JSON keys are 1-based.
    let json = serde_json::to_value(&result).unwrap();
    assert_eq!(json["located"], serde_json::json!([[2, 1]]));
    assert_eq!(json["channels"][2]["output"], 2);
}

#[test]
fn healthy_open_loop_locates_nothing() {
    let (ds, u) = open_loop(&[], 3000, 9);
    let lags = TransferMatrix::wood_berry().discretize().nominal_lags();
    let problem = Problem::new(Data::new(&ds, &u), lags).unwrap();
    let result = diagnose(&problem, &PartialCorrelationSettings::default()).unwrap();
    assert!(result.located.is_empty(), "{:#?}", result.channels);
}

#[test]
fn bad_settings_and_lags_are_named() {
    let (ds, u) = open_loop(&[], 400, 1);
    let settings = PartialCorrelationSettings {
        whitening_order: 0,
        ..Default::default()
    };
    let lags = LagMatrix::new(vec![vec![1, 1], vec![1, 1]]).unwrap();
    let problem = Problem::new(Data::new(&ds, &u), lags).unwrap();
    let err = diagnose(&problem, &settings).unwrap_err();
    assert!(err.to_string().contains("whitening_order"), "{err}");
    // A zero lag and a lag matrix of another size are refused before any method
    // runs, naming the channel and the part.
    let err = LagMatrix::new(vec![vec![1, 0], vec![1, 1]]).unwrap_err();
    assert!(err.to_string().contains("G12"), "{err}");
    let one_row = LagMatrix::new(vec![vec![1, 1]]).unwrap();
    let err = Problem::new(Data::new(&ds, &u), one_row).unwrap_err();
    assert!(err.to_string().contains("nominal lags (outputs)"), "{err}");
}
