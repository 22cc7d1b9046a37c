//! Channel names of a 12 × 12 controller (issue 23): `G11,1` and `G1,11` are
//! two channels, and every name is one and the same in the text report, the
//! JSON report and the charts' titles and file names.

use std::collections::BTreeSet;

use serde_json::Value;

use crate::{diagnose_files, mpm, path, stderr, stdout};

const SIZE: usize = 12;

/// A 12 × 12 FOPDT model (every channel its own gain, lag and delay).
fn model_toml() -> String {
    let names = |p: &str| {
        (1..=SIZE)
            .map(|k| format!("\"{p}{k}\""))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let matrix = |f: &dyn Fn(usize, usize) -> f64| {
        let rows: Vec<String> = (0..SIZE)
            .map(|i| {
                let row: Vec<String> = (0..SIZE).map(|j| format!("{:.2}", f(i, j))).collect();
                format!("[{}]", row.join(", "))
            })
            .collect();
        format!("[{}]", rows.join(", "))
    };
    format!(
        "sample_time = 1.0\n[model]\ninputs = [{}]\noutputs = [{}]\ngain = {}\ntau = {}\ndelay = {}\n",
        names("u"),
        names("y"),
        matrix(
            &|i, j| if (i + j) % 3 == 0 { -0.4 } else { 0.3 } + 0.05 * ((i * 7 + j * 3) % 5) as f64
        ),
        matrix(&|i, j| 3.0 + ((i + 2 * j) % 5) as f64),
        matrix(&|i, j| 1.0 + ((i * j) % 3) as f64),
    )
}

/// Open-loop data: white inputs, the model's response plus noise, with the
/// channel u1 → y11 (`G11,1`) twice the model's.
fn data_csv(model: &scenarios::ModelSpec, rows: usize) -> String {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut draw = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let inputs: Vec<Vec<f64>> = (0..SIZE)
        .map(|_| (0..rows).map(|_| draw()).collect())
        .collect();
    let y = plant::simulate(&model.matrix.discretize(), &inputs).unwrap();
    // The extra half of G11,1: the model's response of y11 to u1 alone.
    let mut only_u1 = vec![vec![0.0; rows]; SIZE];
    only_u1[0].clone_from(&inputs[0]);
    let from_u1 = plant::simulate(&model.matrix.discretize(), &only_u1).unwrap();
    let mut csv = model
        .input_names
        .iter()
        .chain(&model.output_names)
        .cloned()
        .collect::<Vec<_>>()
        .join(",");
    csv.push('\n');
    for k in 0..rows {
        let mut row: Vec<String> = inputs.iter().map(|u| u[k].to_string()).collect();
        for (i, yi) in y.iter().enumerate() {
            let extra = if i == 10 { from_u1[10][k] } else { 0.0 };
            row.push((yi[k] + extra + 0.05 * draw()).to_string());
        }
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    csv
}

#[test]
fn a_12_by_12_report_names_every_channel_once_and_alike_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    let text = model_toml();
    let model_path = dir.path().join("model.toml");
    std::fs::write(&model_path, &text).unwrap();
    let model = scenarios::ModelSpec::from_toml(&text, "model.toml").unwrap();
    let data = dir.path().join("data.csv");
    std::fs::write(&data, data_csv(&model, 1500)).unwrap();
    let out = dir.path().join("out");
    let json_run = diagnose_files(&model_path, &data, &["--out", path(&out)]);
    assert!(json_run.status.success(), "{}", stderr(&json_run));
    let report: Value = serde_json::from_str(&stdout(&json_run)).unwrap();

    // The name table: 144 names, all different, `G11,1` and `G1,11` among them.
    let names: Vec<String> = report["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap().to_owned())
        .collect();
    let unique: BTreeSet<&String> = names.iter().collect();
    assert_eq!((names.len(), unique.len()), (SIZE * SIZE, SIZE * SIZE));
    assert!(unique.contains(&"G11,1".to_owned()) && unique.contains(&"G1,11".to_owned()));
    // Every pair row names its channel as the table does, by its indices.
    let granger = report["granger"].as_array().unwrap();
    assert_eq!(granger.len(), SIZE * SIZE);
    for pair in granger {
        let (o, i) = (
            pair["output"].as_u64().unwrap(),
            pair["input"].as_u64().unwrap(),
        );
        let expected = if o < 10 && i < 10 {
            format!("G{o}{i}")
        } else {
            format!("G{o},{i}")
        };
        assert_eq!(pair["channel"], expected.as_str());
        assert_eq!(names[((o - 1) * SIZE as u64 + (i - 1)) as usize], expected);
        assert_eq!(pair["output_tag"], format!("y{o}").as_str());
        assert_eq!(pair["input_tag"], format!("u{i}").as_str());
    }
    // Without a noise model the Wald rule does not run; partial correlation
    // locates the channel, by its name.
    let located = &report["located_channels"]["partial_correlation"];
    assert_eq!(
        located[0]["channel"], "G11,1",
        "{}",
        report["located_channels"]
    );

    // The text report writes the same names: each pair's row starts with it.
    let text_run = mpm(&[
        "diagnose",
        "--model",
        path(&model_path),
        "--data",
        path(&data),
    ]);
    assert!(text_run.status.success(), "{}", stderr(&text_run));
    let text = stdout(&text_run);
    assert!(text.contains("G11,1"), "{text}");
    for name in &names {
        assert!(
            text.lines()
                .any(|l| l.trim_start().starts_with(&format!("{name} "))),
            "the text report has no row for {name}"
        );
    }

    // The charts: one variance and one coefficient chart per channel, the file
    // named by the channel and its tags, the title by the channel.
    let files: BTreeSet<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f.ends_with("-variance.svg"))
        .collect();
    assert_eq!(files.len(), SIZE * SIZE);
    for pair in granger {
        let (o, i) = (
            pair["output"].as_u64().unwrap(),
            pair["input"].as_u64().unwrap(),
        );
        let name = pair["channel"].as_str().unwrap();
        let stem = format!("{}-y{o}-u{i}", name.replace(',', "_"));
        let svg = std::fs::read_to_string(out.join(format!("{stem}-variance.svg")))
            .unwrap_or_else(|err| panic!("{stem}: {err}"));
        assert!(
            svg.contains(&format!(": {name}")) || svg.contains(name),
            "{stem}"
        );
    }
}
