//! The diagnosis serializes to the SPEC §6 report keys, 1-based.

use crate::common::diagnose_lags;
use causality::{GrangerSettings, NoiseReference};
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
    let diagnosis = diagnose_lags(
        &causality::Data::new(&ds, &inputs),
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
    let paper_keys = ["var_arx_paper1", "var_arx_paper2"];
    for key in test_support::SPEC_GRANGER_PAIR_KEYS
        .iter()
        .chain(&paper_keys)
    {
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

fn wood_berry(settings: &GrangerSettings) -> causality::Diagnosis {
    let table = read_csv(&format!("{DIR}data.csv"));
    let ds = vec![column(&table, "ds_y1"), column(&table, "ds_y2")];
    let inputs = vec![column(&table, "u1"), column(&table, "u2")];
    diagnose_lags(
        &causality::Data::new(&ds, &inputs),
        &[vec![2, 4], vec![8, 4]],
        &NoiseReference::Configured(vec![vec![0.8], vec![0.9]]),
        settings,
    )
    .unwrap()
}

#[test]
fn every_orders_coefficients_only_on_request() {
    let lean = wood_berry(&GrangerSettings::default());
    let full = wood_berry(&GrangerSettings {
        coefficients: true,
        ..GrangerSettings::default()
    });
    let n_t = lean.settings.test_order;
    for (a, b) in lean.granger.iter().zip(&full.granger) {
        // The decisions and curves do not depend on keeping the coefficients.
        assert_eq!(a.sweep.full.p_value, b.sweep.full.p_value);
        assert_eq!(a.causal, b.causal);
        assert!(a.sweep.ar_coefficients.is_empty() && a.sweep.full.ar_coefficients.is_empty());
        assert_eq!(b.sweep.full.ar_coefficients.len(), 20);
        assert_eq!(
            a.test_ar_coefficients,
            b.sweep.full.ar_coefficients[n_t - 1]
        );
    }
    let lean_json = serde_json::to_value(&lean).unwrap();
    let full_json = serde_json::to_value(&full).unwrap();
    assert!(lean_json["granger"][2].get("coefficients").is_none());
    assert_eq!(
        lean_json["granger"][2]["ar_coefficients_test"]
            .as_array()
            .unwrap()
            .len(),
        n_t
    );
    let full_ar = &full_json["granger"][2]["coefficients"]["full"]["ar"];
    assert_eq!(full_ar.as_array().unwrap().len(), 20);
    let (lean_len, full_len) = (lean_json.to_string().len(), full_json.to_string().len());
    assert!(full_len > 4 * lean_len, "{lean_len} vs {full_len} bytes");
}

#[test]
fn accessors_read_the_test_order() {
    let d = wood_berry(&GrangerSettings::default());
    let pair = d.pair(causality::Channel::new(1, 0)).unwrap();
    let n_t = d.settings.test_order;
    assert_eq!(pair.channel(), causality::Channel::new(1, 0));
    assert_eq!(
        pair.p_value().to_bits(),
        pair.sweep.full.p_value[n_t - 1].to_bits()
    );
    assert_eq!(
        pair.f_stat().to_bits(),
        pair.sweep.full.f_stat[n_t - 1].to_bits()
    );
    assert_eq!(
        pair.residual_variance().to_bits(),
        pair.sweep.full.residual_variance[n_t - 1].to_bits()
    );
    // In closed loop both inputs of the mismatched output test causal; the Wald
    // rule picks G21.
    let (g21, g22) = (causality::Channel::new(1, 0), causality::Channel::new(1, 1));
    assert_eq!(d.causal_channels(), vec![g21, g22]);
    assert_eq!(d.located.granger_wald, vec![g21]);
    let verdicts = causality::VerdictSettings::default();
    assert_eq!(
        d.verdicts(&verdicts),
        causality::granger_verdicts(&d, &d.settings, &verdicts)
    );
}

/// The pairs on the rayon pool and one after the other give the same report,
/// byte for byte (with every coefficient kept, so nothing is hidden).
#[test]
fn parallel_and_sequential_diagnoses_serialize_to_the_same_bytes() {
    let parallel = GrangerSettings {
        coefficients: true,
        ..GrangerSettings::default()
    };
    let sequential = GrangerSettings {
        parallel: false,
        ..parallel.clone()
    };
    let a = serde_json::to_vec(&wood_berry(&parallel)).unwrap();
    let b = serde_json::to_vec(&wood_berry(&sequential)).unwrap();
    assert!(a.len() > 100_000, "{} bytes", a.len());
    assert!(a == b, "the parallel and sequential reports differ");
}

/// Every reported F test carries its degrees of freedom: the p-value is the F
/// survival at them (statrs, independent of the crate's own distribution code),
/// `df_num` is the window's input lags, and `df_num + df_denom` is `N_eff`
/// less the restricted model's parameters (one intercept and `n` own lags).
#[test]
fn every_pair_reports_the_degrees_of_freedom_of_its_f_tests() {
    use statrs::distribution::{ContinuousCDF, FisherSnedecor};
    let report = diagnosis_json(&NoiseReference::Configured(vec![vec![0.8], vec![0.9]]));
    let n_eff = report["effective_samples"].as_u64().unwrap();
    for pair in report["granger"].as_array().unwrap() {
        for window in ["", "_paper1", "_paper2"] {
            let num = pair[format!("df_num{window}")].as_array().unwrap();
            let denom = pair[format!("df_denom{window}")].as_array().unwrap();
            let f = pair[format!("f_stat{window}")].as_array().unwrap();
            let p = pair[format!("p_value{window}")].as_array().unwrap();
            assert_eq!(num.len(), 20);
            for (k, order) in (1..=20u64).enumerate() {
                let (m, d) = (num[k].as_u64().unwrap(), denom[k].as_u64().unwrap());
                assert_eq!(m + d, n_eff - 1 - order, "{window} order {order}");
                if window.is_empty() {
                    // The full window's input lags are the AR order's.
                    assert_eq!(m, order);
                }
                let law = FisherSnedecor::new(m as f64, d as f64).unwrap();
                let expected = law.sf(f[k].as_f64().unwrap());
                let got = p[k].as_f64().unwrap();
                assert!(
                    (got - expected).abs() <= 1e-9 * expected.max(1e-300) + 1e-300,
                    "{window} order {order}: {got} vs {expected}"
                );
            }
        }
    }
}
