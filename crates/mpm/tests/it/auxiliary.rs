//! An auxiliary method (joint rule, partial correlation, decussation,
//! leave-one-out) that cannot run on the data is a note naming it; the Granger
//! diagnosis is still reported and the exit code is 0.

use std::fs;

use serde_json::Value;

use crate::historian::{csv, model_toml, rows};
use crate::{mpm, path, stderr, stdout};

/// `mpm diagnose --json` with a baseline; the report and the exit status.
fn diagnose(data: &[[f64; 6]], baseline: &[[f64; 6]]) -> (Value, String) {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("model.toml");
    fs::write(&model, model_toml("")).unwrap();
    let data_file = dir.path().join("data.csv");
    fs::write(&data_file, csv(data, ',')).unwrap();
    let base_file = dir.path().join("baseline.csv");
    fs::write(&base_file, csv(baseline, ',')).unwrap();
    let out = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data_file),
        "--baseline",
        path(&base_file),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    (serde_json::from_str(&stdout(&out)).unwrap(), stderr(&out))
}

fn notes(report: &Value) -> Vec<String> {
    report["notes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_owned())
        .collect()
}

/// Rows with a 50-sample gap in the stamps after every `length` rows.
fn in_segments(rows: &[[f64; 6]], length: usize) -> Vec<[f64; 6]> {
    rows.iter()
        .enumerate()
        .filter(|(k, _)| k % (length + 50) < length)
        .map(|(_, r)| *r)
        .collect()
}

#[test]
fn short_segments_skip_the_auxiliary_methods_with_notes_and_keep_granger() {
    // Six 150-row segments (90 analysed rows each after the settling time): the
    // longest is too short for partial correlation's whitening and for the
    // leave-one-out MQI's AR refits, but together they hold enough rows for the
    // pairwise Granger tests.
    let data = in_segments(&rows(5, 6 * 200, 1.6), 150);
    let baseline = rows(6, 3000, 1.0);
    let (report, _) = diagnose(&data, &baseline);
    assert_eq!(
        report["segments"]["data"]["used"].as_array().unwrap().len(),
        6
    );
    assert_eq!(report["granger"].as_array().unwrap().len(), 6);
    assert!(
        report["located"]["granger_wald"].is_array(),
        "{}",
        report["located"]
    );
    let notes = notes(&report);
    for method in [
        "partial correlation",
        "leave-one-out MQI",
        "joint Granger rule",
    ] {
        assert!(
            notes
                .iter()
                .any(|n| n.contains(method) && n.contains("not computed")),
            "no note names {method}: {notes:?}"
        );
    }
    assert!(report["partial_correlation"].is_null());
    assert!(report["leave_one_out"].is_null());
    assert!(report["located"]["decussation_loo"].is_null());
}

#[test]
fn an_input_constant_in_the_longest_segment_only_is_a_note() {
    // Two segments; PIC-303 moves in the short one and is held in the long one,
    // so it is tested by the segment-wise Granger tests but is constant where the
    // continuous-window methods run.
    let mut data = rows(7, 4200, 1.6);
    data.drain(900..1000);
    for row in &mut data[900..] {
        row[3] = 3.5;
    }
    let baseline = rows(8, 3000, 1.0);
    let (report, _) = diagnose(&data, &baseline);
    assert_eq!(
        report["segments"]["data"]["used"].as_array().unwrap().len(),
        2
    );
    assert!(report["untestable_inputs"].as_array().unwrap().is_empty());
    assert_eq!(report["granger"].as_array().unwrap().len(), 6);
    let notes = notes(&report);
    assert!(
        notes
            .iter()
            .any(|n| n.contains("partial correlation") && n.contains("not computed")),
        "{notes:?}"
    );
    assert!(
        notes
            .iter()
            .any(|n| n.contains("decussation") && n.contains("not computed")),
        "{notes:?}"
    );
}
