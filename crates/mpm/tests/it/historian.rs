//! `mpm diagnose` on data as a historian records them: engineering units, time
//! stamps, gaps, missing values, constant inputs, other CSV dialects.

use std::fs;
use std::path::{Path, PathBuf};

use plant::{DiscretePlant, Fopdt, NoiseGenerator, NoiseModel, TransferMatrix};
use serde_json::Value;
use signal::Arma;

use crate::{assert_bad_input, mpm, path, stderr, stdout};

pub const INPUTS: [&str; 3] = ["FIC-101", "TIC-202", "PIC-303"];
pub const OUTPUTS: [&str; 2] = ["TI-1", "AI-2"];
const OPERATING_POINT_U: [f64; 3] = [45.0, 85.0, 3.2];
const OPERATING_POINT_Y: [f64; 2] = [151.0, 7.5];

/// A 3-input, 2-output model; `mismatch_g11` multiplies the plant's G11 gain.
fn matrix(g11: f64) -> TransferMatrix {
    let c = |gain, time_constant, dead_time| Fopdt {
        gain,
        time_constant,
        dead_time,
    };
    TransferMatrix::new(
        vec![
            vec![c(0.8 * g11, 6.0, 2.0), c(-0.5, 9.0, 1.0), c(1.5, 4.0, 3.0)],
            vec![c(0.3, 8.0, 4.0), c(0.9, 5.0, 2.0), c(-1.1, 7.0, 1.0)],
        ],
        1.0,
    )
    .unwrap()
}

pub fn model_toml(extra: &str) -> String {
    format!(
        "name = \"unit-7\"\nsample_time = 1.0\n[model]\n\
         inputs = [\"FIC-101\", \"TIC-202\", \"PIC-303\"]\noutputs = [\"TI-1\", \"AI-2\"]\n\
         gain = [[0.8, -0.5, 1.5], [0.3, 0.9, -1.1]]\n\
         tau = [[6.0, 9.0, 4.0], [8.0, 5.0, 7.0]]\n\
         delay = [[2.0, 1.0, 3.0], [4.0, 2.0, 1.0]]\n\
         [noise]\nar = [[0.8], [0.6]]\nvariance = [0.01, 0.0004]\n{extra}"
    )
}

/// Rows of open-loop data in engineering units: inputs wander (AR(1)) about the
/// operating point, the plant (settled at the operating point before the record
/// starts) adds its response, the outputs carry AR noise and their own offset.
/// Returns `[t, u…, y…]` per row.
pub fn rows(seed: u64, count: usize, g11: f64) -> Vec<[f64; 6]> {
    let noise = NoiseModel::new(
        vec![
            Arma::autoregressive(vec![0.8]).unwrap(),
            Arma::autoregressive(vec![0.6]).unwrap(),
        ],
        vec![0.01, 0.0004],
    )
    .unwrap();
    let input_noise = NoiseModel::new(
        vec![Arma::autoregressive(vec![0.7]).unwrap(); 3],
        vec![1.0, 0.5, 0.02],
    )
    .unwrap();
    let mut v = NoiseGenerator::new(&noise, seed);
    let mut w = NoiseGenerator::new(&input_noise, seed.wrapping_add(1000));
    let mut plant = DiscretePlant::new(matrix(g11).discretize());
    plant.set_steady_state(&OPERATING_POINT_U).unwrap();
    let k_u0: Vec<f64> = (0..2)
        .map(|i| {
            let m = matrix(g11);
            (0..3)
                .map(|j| {
                    m.channel(plant::Channel::new(i, j))
                        .steady_state_gain()
                        .unwrap()
                        * OPERATING_POINT_U[j]
                })
                .sum::<f64>()
        })
        .collect();
    let mut out = Vec::with_capacity(count);
    let (mut y, mut vn, mut wn) = ([0.0; 2], [0.0; 2], [0.0; 3]);
    for k in 0..count {
        plant.output(&mut y).unwrap();
        v.next_sample(&mut vn);
        w.next_sample(&mut wn);
        let u: Vec<f64> = (0..3).map(|j| OPERATING_POINT_U[j] + wn[j]).collect();
        let ys: Vec<f64> = (0..2)
            .map(|i| y[i] - k_u0[i] + OPERATING_POINT_Y[i] + vn[i])
            .collect();
        out.push([k as f64, u[0], u[1], u[2], ys[0], ys[1]]);
        plant.advance(&u);
    }
    out
}

/// CSV text with header `t,<inputs>,<outputs>`.
pub fn csv(rows: &[[f64; 6]], delimiter: char) -> String {
    let d = delimiter.to_string();
    let mut text = ["t"]
        .iter()
        .chain(INPUTS.iter())
        .chain(OUTPUTS.iter())
        .copied()
        .collect::<Vec<_>>()
        .join(&d);
    text.push('\n');
    for row in rows {
        let cells: Vec<String> = row.iter().map(f64::to_string).collect();
        text.push_str(&cells.join(&d));
        text.push('\n');
    }
    text
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p
}

fn diagnose_json(model: &Path, data: &Path, extra: &[&str]) -> Value {
    crate::diagnose_report(model, data, extra)
}

fn located(report: &Value) -> (Value, Value) {
    (
        report["located"]["granger"].clone(),
        report["located"]["granger_wald"].clone(),
    )
}

#[test]
fn a_healthy_plant_in_engineering_units_locates_nothing_at_skip_0() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", &model_toml(""));
    for seed in 0..20 {
        let data = write(dir.path(), "data.csv", &csv(&rows(seed, 2000, 1.0), ','));
        let report = diagnose_json(&model, &data, &["--skip", "0"]);
        assert_eq!(
            report["mismatched_outputs"],
            Value::Array(vec![]),
            "seed {seed}"
        );
        assert_eq!(
            report["located"]["granger"],
            Value::Array(vec![]),
            "seed {seed}"
        );
        assert_eq!(report["located"]["granger_wald"], Value::Array(vec![]));
    }
}

#[test]
fn data_at_twice_the_models_interval_are_refused_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", &model_toml(""));
    let mut data = rows(1, 1500, 1.0);
    data.iter_mut().for_each(|r| r[0] *= 2.0);
    let file = write(dir.path(), "slow.csv", &csv(&data, ','));
    let out = mpm(&["diagnose", "--model", path(&model), "--data", path(&file)]);
    assert_bad_input(
        &out,
        &["slow.csv", "every 2 time units", "sample_time is 1"],
    );
}

#[test]
fn dropped_and_repeated_rows_gaps_and_empty_cells_give_the_clean_answer() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", &model_toml(""));
    let clean = rows(4, 3000, 1.6);
    let clean_file = write(dir.path(), "clean.csv", &csv(&clean, ','));
    let clean_report = diagnose_json(&model, &clean_file, &[]);
    assert_eq!(
        clean_report["located"]["granger_wald"],
        serde_json::json!([[1, 1]])
    );

    let mut text: Vec<String> = csv(&clean, ',').lines().map(str::to_owned).collect();
    // Data row r is text line r + 1 (after the header). From the end backwards so the
    // indices stay valid: 5 empty cells, a gap of 30 samples, a repeated row, a
    // dropped row.
    for (row, col) in [(2600, 4), (2400, 5), (2200, 1), (2000, 2), (1800, 3)] {
        let mut cells: Vec<String> = text[row + 1].split(',').map(str::to_owned).collect();
        cells[col] = String::new();
        text[row + 1] = cells.join(",");
    }
    text.drain(1500 + 1..1530 + 1);
    let repeated = text[1000 + 1].clone();
    text.insert(1000 + 2, repeated);
    text.remove(500 + 1);
    let damaged = write(dir.path(), "damaged.csv", &(text.join("\n") + "\n"));
    let report = diagnose_json(&model, &damaged, &[]);
    assert_eq!(located(&report), located(&clean_report));
    let segments = &report["segments"]["data"];
    // Breaks: the dropped row (a one-sample gap), the 30-sample gap, 5 empty cells.
    assert_eq!(segments["used"].as_array().unwrap().len(), 8, "{segments}");
    assert_eq!(segments["lost"]["missing_value"], 5);
    assert_eq!(segments["lost"]["gap_samples"], 31);
    let notes = report["notes"].to_string();
    assert!(notes.contains("repeat"), "{notes}");
    // ds.csv holds only analysed rows, segment by segment.
    let out = dir.path().join("out");
    let run = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&damaged),
        "--out",
        path(&out),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let ds = fs::read_to_string(out.join("ds.csv")).unwrap();
    assert_eq!(ds.lines().next().unwrap(), "line,t,segment,ds_TI-1,ds_AI-2");
    assert_eq!(
        ds.lines().count() - 1,
        segments["rows_used"].as_u64().unwrap() as usize
    );
    assert!(out.join("report.json").is_file() && out.join("report.txt").is_file());
}

#[test]
fn a_constant_input_is_named_and_the_others_are_diagnosed() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", &model_toml(""));
    let mut data = rows(2, 2500, 1.6);
    // PIC-303 saturated: held at its limit for the whole record.
    data.iter_mut().for_each(|r| r[3] = 3.5);
    let file = write(dir.path(), "stuck.csv", &csv(&data, ','));
    let report = diagnose_json(&model, &file, &[]);
    assert_eq!(report["untestable_inputs"][0]["name"], "PIC-303");
    assert_eq!(report["untestable_inputs"][0]["input"], 3);
    assert_eq!(report["granger"].as_array().unwrap().len(), 4);
    assert!(
        report["granger"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p["input"] != 3)
    );
    assert_eq!(
        report["located"]["granger_wald"],
        serde_json::json!([[1, 1]])
    );
    let text = mpm(&["diagnose", "--model", path(&model), "--data", path(&file)]);
    assert!(
        stdout(&text).contains("not testable: PIC-303"),
        "{}",
        stdout(&text)
    );
}

#[test]
fn semicolon_tab_and_standard_input_read_the_same_as_commas() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", &model_toml(""));
    let data = rows(3, 1500, 1.6);
    let comma = write(dir.path(), "comma.csv", &csv(&data, ','));
    let semi = write(dir.path(), "semi.csv", &csv(&data, ';'));
    let tab = write(dir.path(), "tab.csv", &csv(&data, '\t'));
    let reference = diagnose_json(&model, &comma, &[]);
    let strip = |mut v: Value| {
        v["notes"] = Value::Null;
        v["files"] = Value::Null;
        v
    };
    for file in [&semi, &tab] {
        let report = diagnose_json(&model, file, &[]);
        assert!(report["notes"].to_string().contains("-separated"));
        assert_eq!(strip(report), strip(reference.clone()));
    }
    let explicit = diagnose_json(&model, &semi, &["--delimiter", ";"]);
    assert_eq!(strip(explicit), strip(reference.clone()));
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_mpm"))
        .args(["diagnose", "--model", path(&model), "--data", "-", "--json"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(csv(&data, ',').as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let from_stdin: Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(from_stdin["files"]["data"], "standard input");
    assert_eq!(strip(from_stdin), strip(reference));
}

#[test]
fn the_report_names_tags_channels_settings_files_and_version() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", &model_toml(""));
    let file = write(dir.path(), "d.csv", &csv(&rows(5, 1500, 1.0), ','));
    let report = diagnose_json(
        &model,
        &file,
        &["--skip", "30", "--from", "10", "--to", "1400"],
    );
    assert_eq!(report["inputs"], serde_json::json!(INPUTS));
    assert_eq!(report["outputs"], serde_json::json!(OUTPUTS));
    assert_eq!(report["channels"].as_array().unwrap().len(), 6);
    assert_eq!(
        report["channels"][3],
        serde_json::json!({"name": "G21", "output": "AI-2", "input": "FIC-101"})
    );
    let s = &report["settings"];
    for key in [
        "skip",
        "baseline_skip",
        "from",
        "to",
        "alpha",
        "test_order",
        "max_order",
        "largest_lag",
        "lag_window",
        "mean",
        "solver",
        "settling_samples",
    ] {
        assert!(s.get(key).is_some(), "settings.{key} missing: {s}");
    }
    assert_eq!(s["skip"], 30);
    assert_eq!(s["from"], "10");
    assert_eq!(s["mean"], "intercept");
    assert_eq!(s["solver"], "gram");
    // 5 × (θ + τ) of the slowest channel (G12: 1 + 9 … G21: 4 + 8 = 12) = 60.
    assert_eq!(s["settling_samples"], 60);
    assert_eq!(report["files"]["data"], path(&file));
    assert_eq!(report["files"]["model"], path(&model));
    assert_eq!(report["version"], env!("CARGO_PKG_VERSION"));
    let seg = &report["segments"]["data"];
    assert_eq!(seg["rows"], 1391);
    assert_eq!(seg["used"][0]["first_line"], 12);
    let text = stdout(&mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&file),
    ]));
    for needle in [
        "G21 = FIC-101 → AI-2",
        "inputs: FIC-101, TIC-202, PIC-303",
        "mean intercept",
    ] {
        assert!(text.contains(needle), "`{needle}` missing from:\n{text}");
    }
}

#[test]
fn date_time_stamps_need_a_time_unit_and_then_read_like_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let data = rows(6, 1500, 1.0);
    let numbers = write(dir.path(), "n.csv", &csv(&data, ','));
    let mut text = csv(&data, ',');
    // One minute per sample from 2024-03-01T00:00:00Z.
    let stamped: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(k, line)| {
            if k == 0 {
                line.to_owned()
            } else {
                let rest = line.split_once(',').unwrap().1;
                let minutes = k - 1;
                format!(
                    "2024-03-{:02}T{:02}:{:02}:00Z,{rest}",
                    1 + minutes / 1440,
                    (minutes / 60) % 24,
                    minutes % 60
                )
            }
        })
        .collect();
    text = stamped.join("\n") + "\n";
    let dated = write(dir.path(), "dated.csv", &text);
    let plain = write(dir.path(), "m.toml", &model_toml(""));
    let out = mpm(&["diagnose", "--model", path(&plain), "--data", path(&dated)]);
    assert_bad_input(&out, &["dated.csv", "line 2", "time_unit"]);
    let minutes = write(
        dir.path(),
        "min.toml",
        &model_toml("[analysis]\ntime_unit = \"min\"\n"),
    );
    let a = diagnose_json(&minutes, &numbers, &[]);
    let b = diagnose_json(&minutes, &dated, &[]);
    assert_eq!(a["granger"], b["granger"]);
    let window = diagnose_json(
        &minutes,
        &dated,
        &[
            "--from",
            "2024-03-01T01:00:00Z",
            "--to",
            "2024-03-01T20:00:00+00:00",
        ],
    );
    assert_eq!(window["segments"]["data"]["rows"], 19 * 60 + 1);
}

/// The worked example of docs/real-data.md says what this run gives.
#[test]
fn the_committed_historian_example_gives_what_the_docs_say() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/historian/");
    let out = mpm(&[
        "diagnose",
        "--model",
        &format!("{dir}model.toml"),
        "--data",
        &format!("{dir}unit-7.csv"),
        "--baseline",
        &format!("{dir}unit-7-healthy.csv"),
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report: Value = serde_json::from_str(&stdout(&out)).unwrap();
    let g11 = serde_json::json!([[1, 1]]);
    assert_eq!(report["located"]["granger"], g11);
    assert_eq!(report["located"]["granger_wald"], g11);
    // AI-2 is a held analyzer: not tested, so decussation (every output
    // together) is not computed.
    assert_eq!(report["located"]["decussation"], Value::Null);
    let ai2 = report["verdicts"]["granger_wald"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["output"] == 2)
        .unwrap()
        .clone();
    assert_eq!(ai2["verdict"], "not tested");
    let kinds: Vec<(String, String, u64)> = report["quality"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["column"].as_str().unwrap().to_owned(),
                r["kind"].as_str().unwrap().to_owned(),
                r["first_line"].as_u64().unwrap(),
            )
        })
        .collect();
    let row = |c: &str, k: &str, l: u64| (c.to_owned(), k.to_owned(), l);
    assert_eq!(
        kinds,
        vec![
            row("FIC-101", "bad_value", 2671),
            row("TIC-202", "empty", 1771),
            row("AI-2", "spike", 601),
            row("AI-2", "spike", 2012),
            row("AI-2", "status", 2371),
            row("AI-2", "hold", 2),
        ]
    );
    let data = &report["segments"]["data"];
    assert_eq!(data["used"].as_array().unwrap().len(), 5);
    assert_eq!(data["rows_used"], 2667);
    assert_eq!(data["lost"]["missing_value"], 2);
    assert_eq!(data["lost"]["gap_samples"], 31);
    assert_eq!(report["settings"]["settling_samples"], 60);
}
