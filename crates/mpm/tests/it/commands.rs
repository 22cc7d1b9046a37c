use serde_json::Value;

use crate::{mpm, path, stderr, stdout};

#[test]
fn run_without_arguments_prints_the_paper_table() {
    let output = mpm(&["run"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.contains("Summary: located channels by method"),
        "{text}"
    );
    for name in [
        "wood-berry-healthy",
        "wood-berry-g21-gain",
        "wood-berry-g12-gain-g21-tau",
    ] {
        assert!(text.contains(name), "{name} missing from:\n{text}");
    }
    // Each summary row, split into its cells (columns are separated by 2+ spaces).
    let summary = text.split("Summary:").nth(1).unwrap();
    let cells = |name: &str| -> Vec<String> {
        let row = summary
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{name} ")))
            .unwrap_or_else(|| panic!("no summary row for {name}:\n{summary}"));
        row.trim()
            .split("  ")
            .map(str::trim)
            .filter(|c| !c.is_empty())
            .map(str::to_owned)
            .collect()
    };
    // scenario, truth, Granger+paper, Granger+Wald, Granger+joint, partial corr.,
    // decussation, decussation LOO, paper: …
    assert_eq!(cells("wood-berry-healthy")[1..4], ["none", "none", "none"]);
    assert_eq!(cells("wood-berry-g21-gain")[1..4], ["G21", "G21", "G21"]);
    assert_eq!(
        cells("wood-berry-g12-gain-g21-tau")[1..4],
        ["G12, G21", "G12, G21", "G12, G21"]
    );
    assert_eq!(
        cells("wood-berry-g21-gain")[8],
        "G21",
        "the paper's Granger outcome"
    );
    assert_eq!(
        cells("wood-berry-g21-gain")[4..8],
        [
            "not computed",
            "G21",
            // The MQI rules' ambiguous output, never a bare channel name.
            "y2?",
            "y2?"
        ]
    );
    assert_eq!(cells("wood-berry-g12-gain-g21-tau")[5], "G12, G21");
    // One verdict line per output and method.
    assert!(
        text.contains("y2: Wald rule: G21 (Wald 15.4 vs 201.2 for G22: located)"),
        "{text}"
    );
    assert!(
        text.contains("y2: decussation: none (ambiguous — collect more data"),
        "{text}"
    );
}

#[test]
fn json_report_has_the_spec_keys() {
    let output = mpm(&["run", "wood-berry-g21-gain", "--json", "--samples", "2000"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let report: Value = serde_json::from_str(&stdout(&output)).unwrap();
    for key in [
        "scenario",
        "samples",
        "effective_samples",
        "truth",
        "granger",
        "assistant",
        "decussation",
        "located",
        "controller",
        "joint",
        "partial_correlation",
        "leave_one_out",
        "verdicts",
    ] {
        assert!(report.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(report["verdicts"]["granger_wald"][0]["verdict"], "located");
    assert!(
        report["verdicts"]["granger_wald"][0]["margin"]
            .as_f64()
            .unwrap()
            > 2.0
    );
    assert_eq!(report["samples"], 2000);
    assert_eq!(report["truth"], serde_json::json!([[2, 1]]));
    assert_eq!(
        report["located"]["granger_wald"],
        serde_json::json!([[2, 1]])
    );
    let pair = &report["granger"][2];
    assert_eq!(
        (pair["output"].as_u64(), pair["input"].as_u64()),
        (Some(2), Some(1))
    );
    for key in test_support::SPEC_GRANGER_PAIR_KEYS {
        assert!(pair.get(key).is_some(), "granger pair lacks {key}");
    }
    for key in [
        "qp_solves",
        "fast_path",
        "warm_starts",
        "polish_fallbacks",
        "failed_steps",
    ] {
        assert!(
            report["controller"].get(key).is_some(),
            "controller lacks {key}"
        );
    }
    // Several scenarios give an array in the order asked.
    let output = mpm(&[
        "run",
        "wood-berry-g21-gain",
        "wood-berry-healthy",
        "--json",
        "--samples",
        "1000",
    ]);
    let reports: Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(reports[0]["scenario"], "wood-berry-g21-gain");
    assert_eq!(reports[1]["scenario"], "wood-berry-healthy");
}

#[test]
fn simulate_then_diagnose_reproduces_run() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data.csv");
    let healthy = dir.path().join("healthy.csv");
    let model = dir.path().join("model.toml");
    let args = ["--samples", "3000"];
    let shown = mpm(&["scenarios", "--show", "wood-berry-g12-gain-g21-tau"]);
    std::fs::write(&model, stdout(&shown)).unwrap();
    let sim = mpm(&[
        &[
            "simulate",
            "wood-berry-g12-gain-g21-tau",
            "--out",
            path(&data),
        ],
        &args[..],
    ]
    .concat());
    assert!(sim.status.success(), "{}", stderr(&sim));
    let sim = mpm(&[
        &[
            "simulate",
            "wood-berry-g12-gain-g21-tau",
            "--baseline",
            "--out",
            path(&healthy),
        ],
        &args[..],
    ]
    .concat());
    assert!(sim.status.success(), "{}", stderr(&sim));
    let header = std::fs::read_to_string(&data)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_owned();
    assert_eq!(
        header,
        "t,r_y1,r_y2,u1,u2,y1,y2,v_y1,v_y2,ds_y1,ds_y2,dither_u1,dither_u2,load_y1,load_y2"
    );

    let out = dir.path().join("out");
    let diagnosed = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data),
        "--baseline",
        path(&healthy),
        "--skip",
        "500",
        "--json",
        "--out",
        path(&out),
    ]);
    assert!(diagnosed.status.success(), "{}", stderr(&diagnosed));
    let run = mpm(&[&["run", "wood-berry-g12-gain-g21-tau", "--json"], &args[..]].concat());
    let from_run: Value = serde_json::from_str(&stdout(&run)).unwrap();
    let from_file: Value = serde_json::from_str(&stdout(&diagnosed)).unwrap();
    // `mpm run` simulates from rest and knows it; `diagnose` starts its model from
    // the steady state of u(0). After the 500-sample burn-in the difference, the
    // decayed start-up transient, is below 1e-9 of ds.
    let simulated = std::fs::read_to_string(&data).unwrap();
    let written = std::fs::read_to_string(out.join("ds.csv")).unwrap();
    let mut rows = 0;
    for (sim, ds) in simulated.lines().skip(501).zip(written.lines().skip(1)) {
        let sim: Vec<f64> = sim.split(',').map(|c| c.parse().unwrap()).collect();
        let ds: Vec<f64> = ds.split(',').map(|c| c.parse().unwrap()).collect();
        // ds.csv: line, t, segment, ds_y1, ds_y2; the simulation: …, ds_y1, ds_y2.
        assert_eq!(ds[1].to_bits(), sim[0].to_bits(), "same sample");
        for i in 0..2 {
            let (a, b) = (ds[3 + i], sim[9 + i]);
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                "t = {}: {a} vs {b}",
                ds[1]
            );
        }
        rows += 1;
    }
    assert_eq!(rows, 3000);
    for key in [
        "located",
        "effective_samples",
        "samples",
        "mismatched_outputs",
    ] {
        assert_eq!(from_run[key], from_file[key], "{key} differs");
    }
    assert_close(&from_run["granger"], &from_file["granger"], 1e-6);
    assert_close(&from_run["assistant"], &from_file["assistant"], 1e-6);
    assert_close(&from_run["decussation"], &from_file["decussation"], 1e-6);
    // The run report also knows the truth and the controller; diagnose cannot, and
    // says so with null under the same keys.
    assert!(from_file["truth"].is_null() && from_file["controller"].is_null());
    assert!(!from_run["truth"].is_null() && !from_run["controller"].is_null());
}

/// Same structure, numbers within `relative` (or 1e-12 absolute).
fn assert_close(a: &Value, b: &Value, relative: f64) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= relative * x.abs().max(y.abs()) + 1e-12,
                "{x} vs {y}"
            );
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len());
            x.iter()
                .zip(y)
                .for_each(|(x, y)| assert_close(x, y, relative));
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len());
            for (key, value) in x {
                assert_close(value, &y[key], relative);
            }
        }
        _ => assert_eq!(a, b),
    }
}

#[test]
fn diagnose_without_noise_or_baseline_still_reports_granger() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data.csv");
    let model = dir.path().join("model.toml");
    std::fs::write(
        &model,
        "sample_time = 1.0\n[model]\ninputs = [\"u1\", \"u2\"]\noutputs = [\"y1\", \"y2\"]\n\
         gain = [[12.8, -18.9], [6.6, -19.4]]\ntau = [[16.7, 21.0], [10.9, 14.4]]\n\
         delay = [[1.0, 3.0], [7.0, 3.0]]\n",
    )
    .unwrap();
    let sim = mpm(&[
        "simulate",
        "wood-berry-g21-gain",
        "--out",
        path(&data),
        "--samples",
        "3000",
    ]);
    assert!(sim.status.success(), "{}", stderr(&sim));
    let out = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data),
        "--skip",
        "500",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("Granger tests at order 20"), "{text}");
    assert!(text.contains("needs a noise reference"), "{text}");
    assert!(text.contains("decussation: not computed"), "{text}");
    // The mismatched output is still reported although no rule can locate its input.
    assert!(
        text.contains("Mismatched outputs (some causal pair): y2"),
        "{text}"
    );
    assert!(
        text.contains("Granger + paper rule: not computed"),
        "{text}"
    );
    let json = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data),
        "--skip",
        "500",
        "--json",
    ]);
    let report: Value = serde_json::from_str(&stdout(&json)).unwrap();
    assert_eq!(report["mismatched_outputs"], serde_json::json!([2]));
    assert!(report["located"]["granger_wald"].is_null() && report["decussation"].is_null());
    assert_eq!(report["reference"], "none");
}

#[test]
fn run_out_writes_data_baseline_and_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let run = mpm(&[
        "run",
        "wood-berry-healthy",
        "--samples",
        "1000",
        "--out",
        path(&out),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    for file in [
        "wood-berry-healthy.csv",
        "wood-berry-healthy-baseline.csv",
        "wood-berry-healthy.json",
    ] {
        assert!(out.join(file).is_file(), "{file} not written");
    }
    let report: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("wood-berry-healthy.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(report["scenario"], "wood-berry-healthy");
    let rows = std::fs::read_to_string(out.join("wood-berry-healthy.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 1500);
}

#[test]
fn scenarios_lists_and_shows_the_builtins() {
    let list = stdout(&mpm(&["scenarios"]));
    assert_eq!(list.lines().count(), 12, "{list}");
    for name in [
        "wood-berry-constrained",
        "wood-berry-noise-change",
        "wood-berry-setpoint-steps",
        "wood-berry-g21-onset",
        "wood-berry-g11-tau",
        "siso-dither",
        "column-level-g22-slope",
        "sopdt-3x3-g22-tau-g31-missing",
        "random-8x8-g34-gain",
    ] {
        assert!(list.contains(name), "{name} missing from {list}");
    }
    let shown = stdout(&mpm(&["scenarios", "--show", "wood-berry-healthy"]));
    assert!(shown.contains("prediction_horizon = 100"));
    // The shown text documents every table and is still a valid scenario.
    for table in [
        "[plant_noise]",
        "[[setpoint]]",
        "[[setpoint_prbs]]",
        "[[dither]]",
        "[[load]]",
        "[[mismatch]]",
    ] {
        assert!(shown.contains(table), "{table} undocumented in --show");
    }
    scenarios::Scenario::from_toml(&shown, "shown.toml").unwrap();
}

#[test]
fn simulate_writes_the_dither_and_load_columns() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("siso.csv");
    let sim = mpm(&[
        "simulate",
        "siso-dither",
        "--out",
        path(&data),
        "--samples",
        "500",
    ]);
    assert!(sim.status.success(), "{}", stderr(&sim));
    let text = std::fs::read_to_string(&data).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t,r_y1,u1,y1,v_y1,ds_y1,dither_u1,load_y1")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1000);
    // PRBS of amplitude 2 in blocks of 5 samples; no load.
    let bits = |x: f64| x.to_bits();
    assert!(
        rows.iter()
            .all(|r| bits(r[6].abs()) == bits(2.0) && bits(r[7]) == bits(0.0))
    );
    assert!(
        rows.chunks(5)
            .all(|b| b.iter().all(|r| bits(r[6]) == bits(b[0][6])))
    );
}

#[test]
fn an_onset_run_diagnoses_the_window_after_at_and_diagnose_skip_reproduces_it() {
    let run = mpm(&["run", "wood-berry-g21-onset", "--json"]);
    assert!(run.status.success(), "{}", stderr(&run));
    let report: Value = serde_json::from_str(&stdout(&run)).unwrap();
    assert_eq!(report["samples"], 5000);
    assert_eq!(
        report["located"]["granger_wald"],
        serde_json::json!([[2, 1]])
    );
    let notes = report["notes"].to_string();
    assert!(notes.contains("sample 3000"), "{notes}");

    let dir = tempfile::tempdir().unwrap();
    let (data, healthy, model) = (
        dir.path().join("data.csv"),
        dir.path().join("healthy.csv"),
        dir.path().join("model.toml"),
    );
    let shown = mpm(&["scenarios", "--show", "wood-berry-g21-onset"]);
    std::fs::write(&model, stdout(&shown)).unwrap();
    let sim = mpm(&["simulate", "wood-berry-g21-onset", "--out", path(&data)]);
    assert!(stderr(&sim).contains("--skip 3000"), "{}", stderr(&sim));
    let base = [
        "simulate",
        "wood-berry-g21-onset",
        "--baseline",
        "--out",
        path(&healthy),
    ];
    assert!(mpm(&base).status.success());
    let diagnosed = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data),
        "--baseline",
        path(&healthy),
        "--skip",
        "3000",
        "--json",
    ]);
    assert!(diagnosed.status.success(), "{}", stderr(&diagnosed));
    let from_files: Value = serde_json::from_str(&stdout(&diagnosed)).unwrap();
    assert_eq!(from_files["granger"], report["granger"]);
    assert_eq!(from_files["located"], report["located"]);

    // --skip overrides the onset, and the report says so.
    let skipped = mpm(&["run", "wood-berry-g21-onset", "--skip", "500", "--json"]);
    assert!(skipped.status.success(), "{}", stderr(&skipped));
    let report: Value = serde_json::from_str(&stdout(&skipped)).unwrap();
    assert_eq!(report["samples"], 7500);
    assert!(report["notes"].to_string().contains("--skip 500"));
    let too_late = mpm(&["run", "wood-berry-g21-onset", "--skip", "7900"]);
    assert_eq!(too_late.status.code(), Some(2), "{}", stderr(&too_late));
}

#[test]
fn windows_line_endings_and_a_byte_order_mark_read_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data.csv");
    let model = dir.path().join("model.toml");
    std::fs::write(
        &model,
        stdout(&mpm(&["scenarios", "--show", "wood-berry-g21-gain"])),
    )
    .unwrap();
    let sim = mpm(&[
        "simulate",
        "wood-berry-g21-gain",
        "--samples",
        "1000",
        "--out",
        path(&data),
    ]);
    assert!(sim.status.success(), "{}", stderr(&sim));
    let unix = std::fs::read_to_string(&data).unwrap();
    let windows = dir.path().join("windows.csv");
    std::fs::write(&windows, format!("\u{feff}{}", unix.replace('\n', "\r\n"))).unwrap();
    let diagnose = |file: &std::path::Path| {
        let out = mpm(&[
            "diagnose",
            "--model",
            path(&model),
            "--data",
            path(file),
            "--skip",
            "500",
            "--json",
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        serde_json::from_str::<Value>(&stdout(&out)).unwrap()
    };
    assert_eq!(diagnose(&data)["granger"], diagnose(&windows)["granger"]);
}

#[test]
fn a_closed_pipe_ends_the_program_quietly() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    // The JSON report is far larger than a pipe buffer, so the writer meets the
    // closed pipe (as with `mpm run --json | head`).
    let mut child = Command::new(env!("CARGO_BIN_EXE_mpm"))
        .args(["run", "wood-berry-healthy", "--json", "--samples", "1000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    let output = child.wait_with_output().unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(!stderr(&output).contains("panicked"), "{}", stderr(&output));
}

#[test]
fn every_orders_coefficients_are_reported_on_request() {
    let args = ["run", "wood-berry-g21-gain", "--json", "--samples", "1000"];
    let lean = mpm(&args);
    let full = mpm(&[&args[..], &["--coefficients"]].concat());
    assert!(lean.status.success() && full.status.success());
    let lean_report: Value = serde_json::from_str(&stdout(&lean)).unwrap();
    let full_report: Value = serde_json::from_str(&stdout(&full)).unwrap();
    let (l, f) = (&lean_report["granger"][2], &full_report["granger"][2]);
    assert!(l.get("coefficients").is_none());
    assert_eq!(l["ar_coefficients_test"].as_array().unwrap().len(), 20);
    assert_eq!(
        f["coefficients"]["full"]["ar"].as_array().unwrap().len(),
        20
    );
    assert_eq!(l["p_value"], f["p_value"]);
    assert!(stdout(&full).len() > 3 * stdout(&lean).len());
}

#[test]
fn simulate_streams_the_same_bytes_to_a_file_and_to_standard_output() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("run.csv");
    let args = ["simulate", "siso-dither", "--samples", "700", "--seed", "9"];
    let written = mpm(&[&args[..], &["--out", path(&file)]].concat());
    assert!(written.status.success(), "{}", stderr(&written));
    let printed = mpm(&[&args[..], &["--out", "-"]].concat());
    assert!(printed.status.success(), "{}", stderr(&printed));
    let bytes = std::fs::read(&file).unwrap();
    assert_eq!(bytes, printed.stdout);
    // The header and one row per sample, burn-in (500) included.
    assert_eq!(bytes.iter().filter(|&&b| b == b'\n').count(), 1 + 500 + 700);
    let only: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(only.len(), 1, "no temporary file is left beside it");
}

#[test]
fn a_simulation_that_diverges_midway_leaves_no_file() {
    // The rows before the divergence were already streamed into the temporary
    // file; it is removed and the target never appears.
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("unstable.toml");
    let shown = mpm(&["scenarios", "--show", "wood-berry-g21-gain"]);
    std::fs::write(
        &scenario,
        stdout(&shown).replace("gain = 1.5", "gain = -3.0"),
    )
    .unwrap();
    let out = dir.path().join("data.csv");
    let run = mpm(&["simulate", path(&scenario), "--out", path(&out)]);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("diverged at sample"),
        "{}",
        stderr(&run)
    );
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("unstable.toml")]);
}
