//! `--out DIR` charts of `mpm diagnose` and `mpm run`.

use std::path::{Path, PathBuf};

use crate::{mpm, path, stderr};

/// The independent reference data set (`test_data/diagnosis-wood-berry-g21/`)
/// holds `u1, u2, ds_y1, ds_y2`; `mpm diagnose` reads inputs and outputs, so the
/// outputs are rebuilt as `y = ds + Ĝu` (the nominal model from zero state, the
/// inverse of SPEC §2.6).
fn reference_data_with_outputs(dir: &Path) -> PathBuf {
    let source = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../test_data/diagnosis-wood-berry-g21/data.csv");
    let text = std::fs::read_to_string(&source).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("u1,u2,ds_y1,ds_y2"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let column = |c: usize| -> Vec<f64> { rows.iter().map(|r| r[c]).collect() };
    let inputs = vec![column(0), column(1)];
    let model = scenarios::builtin("wood-berry-g21-gain").unwrap().model;
    let y_hat = plant::simulate(&model.matrix.discretize(), &inputs).unwrap();
    let mut csv = "u1,u2,y1,y2\n".to_owned();
    for (k, row) in rows.iter().enumerate() {
        csv.push_str(&format!(
            "{},{},{},{}\n",
            row[0],
            row[1],
            row[2] + y_hat[0][k],
            row[3] + y_hat[1][k]
        ));
    }
    let data = dir.join("data.csv");
    std::fs::write(&data, csv).unwrap();
    data
}

fn assert_chart(dir: &Path, stem: &str, needles: &[&str]) {
    let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg")))
        .unwrap_or_else(|err| panic!("{stem}.svg: {err}"));
    assert!(svg.starts_with("<svg"), "{stem}.svg");
    for needle in needles {
        assert!(svg.contains(needle), "{stem}.svg lacks `{needle}`");
    }
    let png = std::fs::read(dir.join(format!("{stem}.png"))).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{stem}.png");
}

#[test]
fn diagnose_out_writes_one_chart_set_per_pair_on_the_reference_data() {
    let dir = tempfile::tempdir().unwrap();
    let data = reference_data_with_outputs(dir.path());
    let model = dir.path().join("model.toml");
    std::fs::write(
        &model,
        crate::stdout(&mpm(&["scenarios", "--show", "wood-berry-g21-gain"])),
    )
    .unwrap();
    let charts = dir.path().join("charts");
    let output = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data),
        "--out",
        path(&charts),
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let report: serde_json::Value = serde_json::from_str(&crate::stdout(&output)).unwrap();
    let pairs = report["granger"].as_array().unwrap();
    assert_eq!(pairs.len(), 4);
    for pair in pairs {
        let (o, i) = (
            pair["output"].as_u64().unwrap(),
            pair["input"].as_u64().unwrap(),
        );
        let stem = format!("G{o}{i}-y{o}-u{i}");
        let channel = format!("G{o}{i} (u{i} → y{o})");
        let regression = format!("ds_y{o} ~ u{i}");
        assert_chart(
            dir.path().join("charts").as_path(),
            &format!("{stem}-variance"),
            &[
                &channel,
                &regression,
                "model order n (lags, samples)",
                "wood-berry-g21-gain",
            ],
        );
        assert_chart(
            &charts,
            &format!("{stem}-coefficients"),
            &[
                &channel,
                "coefficient index k (lag, samples)",
                "reference α_k (noise model)",
            ],
        );
    }
    // The Wald chart has a bar per causal pair: G21 and G22 in the reference data.
    assert_chart(
        &charts,
        "wald",
        &["G21 (u1 → y2)", "G22 (u2 → y2)", "critical value"],
    );
    // Charts only: `--out` also writes report.json, report.txt and ds.csv there.
    let files = std::fs::read_dir(&charts)
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            let name = name.to_string_lossy();
            name.ends_with(".svg") || name.ends_with(".png")
        })
        .count();
    assert_eq!(
        files,
        2 * (2 * 4 + 1),
        "variance + coefficients per pair, one Wald chart"
    );
}

#[test]
fn run_out_writes_charts_named_by_scenario_channel_and_tags() {
    let dir = tempfile::tempdir().unwrap();
    let output = mpm(&[
        "run",
        "wood-berry-g21-gain",
        "--samples",
        "1000",
        "--out",
        path(dir.path()),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    for stem in [
        "wood-berry-g21-gain-G11-y1-u1-variance",
        "wood-berry-g21-gain-G12-y1-u2-coefficients",
        "wood-berry-g21-gain-G21-y2-u1-variance",
        "wood-berry-g21-gain-wald",
    ] {
        assert_chart(dir.path(), stem, &["wood-berry-g21-gain"]);
    }
}
