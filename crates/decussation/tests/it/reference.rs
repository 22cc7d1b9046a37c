//! Differential test against the independent numpy implementation
//! (`test_data/diagnosis-wood-berry-g21`, tolerance 1e-9 relative).

use crate::support::analyse_wood_berry;
use approx::assert_relative_eq;

const DATA: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/diagnosis-wood-berry-g21/data.csv"
));
const BASELINE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/diagnosis-wood-berry-g21/baseline.csv"
));
const EXPECTED: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/diagnosis-wood-berry-g21/expected.json"
));

/// Columns `u1,u2,ds_y1,ds_y2` as `(inputs, ds)`.
fn parse(csv: &str) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, ["u1", "u2", "ds_y1", "ds_y2"]);
    let mut columns = vec![Vec::new(); 4];
    for line in lines.filter(|l| !l.trim().is_empty()) {
        for (column, field) in columns.iter_mut().zip(line.split(',')) {
            column.push(field.trim().parse::<f64>().unwrap());
        }
    }
    let ds = columns.split_off(2);
    (columns, ds)
}

fn as_vec(value: &serde_json::Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn wood_berry_g21_matches_the_reference() {
    let (inputs, ds) = parse(DATA);
    let (baseline_inputs, baseline_ds) = parse(BASELINE);
    assert_eq!(ds[0].len(), 5000);
    let result = analyse_wood_berry(&ds, &inputs, &baseline_ds, &baseline_inputs);

    let expected: serde_json::Value = serde_json::from_str(EXPECTED).unwrap();
    let reference = &expected["decussation"];
    for (got, want) in result.mqi.iter().zip(as_vec(&reference["mqi"])) {
        assert_relative_eq!(*got, want, max_relative = 1e-9);
    }
    for key in ["caid", "caid_baseline"] {
        let rows = reference[key].as_array().unwrap();
        let ours = if key == "caid" {
            &result.caid
        } else {
            &result.caid_baseline
        };
        assert_eq!(ours.len(), rows.len());
        for (row, want_row) in ours.iter().zip(rows) {
            for (got, want) in row.iter().zip(as_vec(want_row)) {
                assert_relative_eq!(*got, want, max_relative = 1e-9);
            }
        }
    }
    // MQI_2 ≈ 0.935 flags row 2, but no CAID column moves by more than 0.1.
    assert_eq!(result.abnormal_rows, vec![1]);
    assert!(result.abnormal_columns.is_empty());
    let json = serde_json::to_value(&result).unwrap();
    assert_eq!(json["located"], expected["located"]["decussation"]);
}
