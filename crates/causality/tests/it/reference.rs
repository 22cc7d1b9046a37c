//! The diagnosis reproduces the independent numpy/scipy implementation on the
//! Wood-Berry G21-gain data (test_data/diagnosis-wood-berry-g21, README there).

use crate::common::diagnose_lags;
use approx::assert_relative_eq;
use causality::{GrangerSettings, MeanHandling, NoiseReference};
use serde_json::Value;

use crate::common::{column, read_csv};

const DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/diagnosis-wood-berry-g21/"
);

fn floats(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .expect("an array")
        .iter()
        .map(|v| v.as_f64().expect("a number"))
        .collect()
}

/// 1-based `[[o, i], …]` as 0-based pairs.
fn channels(value: &Value) -> Vec<causality::Channel> {
    value
        .as_array()
        .expect("an array")
        .iter()
        .map(|pair| {
            causality::Channel::new(
                pair[0].as_u64().expect("output") as usize - 1,
                pair[1].as_u64().expect("input") as usize - 1,
            )
        })
        .collect()
}

/// Wood-Berry dead times 1, 3 / 7, 3 samples: `s = d + 1`.
fn nominal_lags() -> Vec<Vec<usize>> {
    vec![vec![2, 4], vec![8, 4]]
}

fn data() -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let table = read_csv(&format!("{DIR}data.csv"));
    (
        vec![column(&table, "ds_y1"), column(&table, "ds_y2")],
        vec![column(&table, "u1"), column(&table, "u2")],
    )
}

#[test]
fn diagnosis_matches_reference_implementation() {
    let expected: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{DIR}expected.json")).expect("expected.json"),
    )
    .expect("valid json");
    let (ds, inputs) = data();
    let reference = NoiseReference::Configured(vec![vec![0.8], vec![0.9]]);
    let diagnosis = diagnose_lags(
        &causality::Data::new(&ds, &inputs),
        &nominal_lags(),
        &reference,
        // The reference implementation demeans and fits no intercept.
        &GrangerSettings {
            mean: MeanHandling::Demean,
            ..GrangerSettings::default()
        },
    )
    .expect("diagnosis");

    assert_eq!(
        diagnosis.effective_samples as u64,
        expected["effective_samples"].as_u64().unwrap()
    );
    let pairs = expected["granger"].as_array().unwrap();
    assert_eq!(diagnosis.granger.len(), pairs.len());
    for (got, want) in diagnosis.granger.iter().zip(pairs) {
        assert_eq!(got.output as u64 + 1, want["output"].as_u64().unwrap());
        assert_eq!(got.input as u64 + 1, want["input"].as_u64().unwrap());
        let sweep = &got.sweep;
        let pairs = [
            (&sweep.ar_variance, "var_ar"),
            (&sweep.full.residual_variance, "var_arx"),
            (&sweep.full.f_stat, "f_stat"),
        ];
        for (values, key) in pairs {
            for (g, w) in values.iter().zip(floats(&want[key])) {
                assert_relative_eq!(*g, w, max_relative = 1e-9);
            }
        }
        for (g, w) in sweep.full.p_value.iter().zip(floats(&want["p_value"])) {
            if w > 1e-300 {
                assert_relative_eq!(*g, w, max_relative = 1e-6);
            }
        }
        for (g, w) in got.band.iter().zip(floats(&want["band"])) {
            assert_relative_eq!(*g, w, max_relative = 1e-9);
        }
        assert_eq!(got.causal, want["causal"].as_bool().unwrap());
        assert_eq!(got.band_causal, want["band_causal"].as_bool().unwrap());
    }

    let assistant = expected["assistant"].as_array().unwrap();
    assert_eq!(diagnosis.assistant.len(), assistant.len());
    for (got, want) in diagnosis.assistant.iter().zip(assistant) {
        assert_eq!(got.output as u64 + 1, want["output"].as_u64().unwrap());
        assert_eq!(got.input as u64 + 1, want["input"].as_u64().unwrap());
        assert_eq!(got.over_limit as u64, want["over_limit"].as_u64().unwrap());
        assert_relative_eq!(
            got.wald,
            want["wald"].as_f64().unwrap(),
            max_relative = 1e-6
        );
        assert_relative_eq!(
            got.wald_p,
            want["wald_p"].as_f64().unwrap(),
            max_relative = 1e-6
        );
    }
    assert_eq!(
        diagnosis.located.granger,
        channels(&expected["located"]["granger"])
    );
    assert_eq!(
        diagnosis.located.granger_wald,
        channels(&expected["located"]["granger_wald"])
    );
}

/// On these stationary data the default, an intercept per segment, moves the
/// statistics by far less than their sampling error and changes no decision.
#[test]
fn intercept_default_keeps_the_reference_decisions_on_stationary_data() {
    let expected: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{DIR}expected.json")).expect("expected.json"),
    )
    .expect("valid json");
    let (ds, inputs) = data();
    let reference = NoiseReference::Configured(vec![vec![0.8], vec![0.9]]);
    let settings = GrangerSettings::default();
    assert_eq!(settings.mean, MeanHandling::Intercept);
    let diagnosis = diagnose_lags(
        &causality::Data::new(&ds, &inputs),
        &nominal_lags(),
        &reference,
        &settings,
    )
    .expect("diagnosis");
    let pairs = expected["granger"].as_array().unwrap();
    for (got, want) in diagnosis.granger.iter().zip(pairs) {
        for (values, key) in [
            (&got.sweep.ar_variance, "var_ar"),
            (&got.sweep.full.residual_variance, "var_arx"),
        ] {
            for (g, w) in values.iter().zip(floats(&want[key])) {
                assert_relative_eq!(*g, w, max_relative = 1e-4);
            }
        }
        assert_eq!(got.causal, want["causal"].as_bool().unwrap());
        assert_eq!(got.band_causal, want["band_causal"].as_bool().unwrap());
    }
    for (got, want) in diagnosis
        .assistant
        .iter()
        .zip(expected["assistant"].as_array().unwrap())
    {
        assert_eq!(got.over_limit as u64, want["over_limit"].as_u64().unwrap());
        assert_relative_eq!(
            got.wald,
            want["wald"].as_f64().unwrap(),
            max_relative = 1e-2
        );
    }
    assert_eq!(
        diagnosis.located.granger,
        channels(&expected["located"]["granger"])
    );
    assert_eq!(
        diagnosis.located.granger_wald,
        channels(&expected["located"]["granger_wald"])
    );
}
