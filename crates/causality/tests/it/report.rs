//! The diagnosis serializes to the SPEC §6 report keys, 1-based.

use causality::{GrangerSettings, NoiseReference, diagnose};
use serde_json::{Value, json};

use crate::common::{column, read_csv};

const DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/diagnosis-wood-berry-g21/"
);

fn diagnosis_json(reference: &NoiseReference) -> Value {
    let table = read_csv(&format!("{DIR}data.csv"));
    let ds = vec![column(&table, "ds_y1"), column(&table, "ds_y2")];
    let inputs = vec![column(&table, "u1"), column(&table, "u2")];
    let diagnosis = diagnose(
        &ds,
        &inputs,
        &[vec![2, 4], vec![8, 4]],
        reference,
        &GrangerSettings::default(),
    )
    .unwrap();
    serde_json::to_value(&diagnosis).unwrap()
}

#[test]
fn report_has_spec_keys_one_based() {
    let report = diagnosis_json(&NoiseReference::Configured(vec![vec![0.8], vec![0.9]]));
    assert_eq!(report["effective_samples"], json!(4980));
    let granger = report["granger"].as_array().unwrap();
    assert_eq!(granger.len(), 4);
    let g21 = &granger[2];
    for key in [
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
        "var_arx_paper1",
        "var_arx_paper2",
    ] {
        assert!(g21.get(key).is_some(), "missing {key}");
    }
    assert_eq!(g21["output"], json!(2));
    assert_eq!(g21["input"], json!(1));
    assert_eq!(g21["orders"].as_array().unwrap().len(), 20);
    assert_eq!(g21["orders"][0], json!(1));
    assert_eq!(g21["band"].as_array().unwrap().len(), 2);
    let assistant = report["assistant"].as_array().unwrap();
    for key in [
        "output",
        "input",
        "ar_coefficients",
        "reference",
        "over_limit",
        "wald",
        "wald_p",
        "located_paper",
        "located_wald",
    ] {
        assert!(assistant[0].get(key).is_some(), "missing {key}");
    }
    assert_eq!(assistant[0]["output"], json!(2));
    assert_eq!(
        report["located"],
        json!({"granger": [[2, 1]], "granger_wald": [[2, 1]]})
    );
    assert_eq!(report["mismatched_outputs"], json!([2]));
    assert_eq!(report["reference"], json!("configured"));
}

#[test]
fn no_reference_is_reported_and_locates_nothing() {
    let report = diagnosis_json(&NoiseReference::None);
    assert_eq!(report["reference"], json!("none"));
    assert_eq!(report["assistant"], json!([]));
    assert_eq!(
        report["located"],
        json!({"granger": [], "granger_wald": []})
    );
    assert_eq!(report["mismatched_outputs"], json!([2]));
}
