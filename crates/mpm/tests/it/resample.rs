//! Issue 22: exports whose stamps are not the controller's grid — compressed
//! (irregular) stamps, ±20 s jitter, missing rows — read with `[data] resample =
//! "linear"`. Each row is the sample of its nearest grid time, so jitter costs
//! nothing: the wrong channel is located as on the complete file. Made samples
//! are refilled (the input's conditional expectation, the model's path plus the
//! residual's line), which keeps the Granger tests clean on an open-loop unit,
//! but a file with more than 1 % made still gets no confident location by any
//! method: on a healthy file with historian faults and 10 % rows missing the
//! leave-one-out MQI and the F-test located channels. Under a controller (the
//! Wood-Berry column under MPC) the note also names the feedback. Without
//! `resample` the files are refused with a message naming the key.

use std::path::Path;

use serde_json::Value;

use crate::screen::{diagnose, located, model_toml, rows};
use crate::{diagnose_report, mpm, path, stderr};

/// How an export moves the stamps of one-minute rows.
#[derive(Debug, Clone, Copy)]
enum Export {
    /// Rows kept 1, 2 or 3 minutes apart (exception-based storage).
    Compressed,
    /// Each stamp off by up to ±20 s (a third of the interval).
    Jitter,
    /// Rows dropped at random with this probability.
    MissingRows(f64),
}

/// A seeded splitmix64 stream of uniforms in [0, 1).
struct Uniform(u64);

impl Uniform {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The CSV of `rows` (one a minute) as `export` writes it, stamps in minutes.
fn csv(rows: &[[f64; 6]], export: Export, seed: u64) -> String {
    let mut rng = Uniform(seed);
    let mut text = String::from("t,FIC-101,TIC-202,PIC-303,TI-101,AI-201,PI-301\n");
    let mut next_kept = 0usize;
    for (k, row) in rows.iter().enumerate() {
        let stamp = match export {
            Export::Compressed => {
                if k != next_kept {
                    continue;
                }
                next_kept += 1 + (rng.next() * 3.0) as usize;
                k as f64
            }
            Export::Jitter => k as f64 + (rng.next() - 0.5) * 2.0 / 3.0,
            Export::MissingRows(share) => {
                if k > 0 && rng.next() < share {
                    continue;
                }
                k as f64
            }
        };
        text.push_str(&format!("{stamp:.4}"));
        for v in row {
            text.push_str(&format!(",{v:.6}"));
        }
        text.push('\n');
    }
    text
}

fn setup(dir: &Path) {
    let model = format!("{}[data]\nresample = \"linear\"\n", model_toml());
    std::fs::write(dir.join("model.toml"), model).unwrap();
}

/// The reports of `export` over 10 seeds, both cores busy.
fn reports(dir: &Path, export: Export, wrong: Option<(usize, usize, f64)>) -> Vec<Value> {
    let run = |seed: u64| -> Value {
        let data = rows(500 + seed, wrong);
        let name = format!("{export:?}-{seed}-{}.csv", wrong.is_some());
        diagnose(dir, &name, &csv(&data, export, seed), &[])
    };
    let reports: Vec<Value> = std::thread::scope(|s| {
        let odd = s.spawn(|| (1..10).step_by(2).map(run).collect::<Vec<_>>());
        let even: Vec<Value> = (0..10).step_by(2).map(run).collect();
        let odd = odd.join().unwrap();
        even.into_iter()
            .zip(odd)
            .flat_map(|(a, b)| [a, b])
            .collect()
    });
    for report in &reports {
        let resampled = &report["segments"]["data"]["resampled"];
        assert_eq!(resampled["method"], "linear", "{resampled}");
        // Jittered rows are moved to their grid times; the others leave samples to make.
        let changed = match export {
            Export::Jitter => resampled["moved_rows"].as_u64().unwrap(),
            _ => resampled["interpolated"].as_u64().unwrap(),
        };
        assert!(changed > 0, "{resampled}");
    }
    reports
}

/// Exports that leave samples to make.
const FILLED: [Export; 2] = [Export::Compressed, Export::MissingRows(0.1)];

#[test]
fn jittered_exports_locate_the_wrong_channel_and_a_healthy_plant_nothing() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    let wrong: Vec<Vec<String>> = reports(dir.path(), Export::Jitter, Some((1, 2, 2.0)))
        .iter()
        .map(|r| located(r, "granger_wald"))
        .collect();
    let exact = wrong.iter().filter(|l| l.as_slice() == ["G23"]).count();
    assert!(exact >= 9, "G23 exactly in {exact} of 10: {wrong:?}");
    let healthy: Vec<Vec<String>> = reports(dir.path(), Export::Jitter, None)
        .iter()
        .map(|r| located(r, "granger_wald"))
        .collect();
    assert!(healthy.iter().all(Vec::is_empty), "{healthy:?}");
}

#[test]
fn heavily_filled_exports_give_no_confident_location_by_any_method() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    let mut failures = Vec::new();
    for export in FILLED {
        for wrong in [Some((1, 2, 2.0)), None] {
            for report in reports(dir.path(), export, wrong) {
                let notes = report["notes"].to_string();
                if !(notes.contains("max_interpolated_share")
                    && notes.contains("no output's past predicts an input"))
                {
                    failures.push(format!("{export:?}: notes {notes}"));
                }
                for (method, verdicts) in report["verdicts"].as_object().unwrap() {
                    for v in verdicts.as_array().into_iter().flatten() {
                        if v["verdict"] == "located" {
                            failures.push(format!("{export:?}, wrong {wrong:?}: {method} {v}"));
                        }
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The Wood-Berry model (the paper's), resampled linearly.
const WOOD_BERRY: &str = "name = \"wb\"\nsample_time = 1.0\n[model]\ninputs = [\"u1\", \"u2\"]\n\
     outputs = [\"y1\", \"y2\"]\ngain = [[12.8, -18.9], [6.6, -19.4]]\n\
     tau = [[16.7, 21.0], [10.9, 14.4]]\ndelay = [[1.0, 3.0], [7.0, 3.0]]\n\
     [noise]\nar = [[0.8], [0.9]]\nvariance = [1.0, 1.0]\n[data]\nresample = \"linear\"\n";

#[test]
fn under_a_controller_a_heavily_filled_file_gets_no_confident_location() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("model.toml");
    std::fs::write(&model, WOOD_BERRY).unwrap();
    for (seed, baseline) in [(3u64, false), (4, true)] {
        let sim = dir.path().join(format!("sim-{seed}.csv"));
        let mut args = vec![
            "simulate",
            "wood-berry-g21-gain",
            "--samples",
            "5000",
            "--out",
            path(&sim),
        ];
        let seed_text = seed.to_string();
        args.extend(["--seed", &seed_text]);
        if baseline {
            args.push("--baseline");
        }
        let out = mpm(&args);
        assert!(out.status.success(), "{}", stderr(&out));
        // The burn-in dropped, 10 % of the rows missing.
        let text = std::fs::read_to_string(&sim).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
        let keep = [at("t"), at("u1"), at("u2"), at("y1"), at("y2")];
        let mut rng = Uniform(seed);
        let mut csv = String::from("t,u1,u2,y1,y2\n");
        for (k, line) in lines.enumerate().skip(500) {
            if k > 500 && rng.next() < 0.1 {
                continue;
            }
            let cells: Vec<&str> = line.split(',').collect();
            let row: Vec<&str> = keep.iter().map(|&c| cells[c]).collect();
            csv.push_str(&row.join(","));
            csv.push('\n');
        }
        let data = dir.path().join(format!("gappy-{seed}.csv"));
        std::fs::write(&data, csv).unwrap();
        let report = diagnose_report(&model, &data, &[]);
        let feedback = &report["segments"]["data"]["resampled"]["input_feedback"];
        assert_eq!(feedback["kind"], "found", "{feedback}");
        assert!(located(&report, "granger_wald").is_empty(), "{report:#}");
        for v in report["verdicts"]["granger_wald"].as_array().unwrap() {
            assert_ne!(v["verdict"], "located", "{v}");
        }
        let notes = report["notes"].to_string();
        assert!(
            notes.contains("a controller in the loop") && notes.contains("max_interpolated_share"),
            "{notes}"
        );
    }
}

#[test]
fn a_few_missing_rows_are_filled_and_the_wrong_channel_is_located() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    let export = Export::MissingRows(0.005);
    let wrong: Vec<Vec<String>> = reports(dir.path(), export, Some((1, 2, 2.0)))
        .iter()
        .map(|r| located(r, "granger_wald"))
        .collect();
    let exact = wrong.iter().filter(|l| l.as_slice() == ["G23"]).count();
    assert!(exact >= 9, "G23 exactly in {exact} of 10: {wrong:?}");
    let healthy: Vec<Vec<String>> = reports(dir.path(), export, None)
        .iter()
        .map(|r| located(r, "granger_wald"))
        .collect();
    assert!(healthy.iter().all(Vec::is_empty), "{healthy:?}");
}

#[test]
fn without_resample_jittered_stamps_are_refused_and_the_message_names_the_key() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("model.toml"), model_toml()).unwrap();
    let data = dir.path().join("jitter.csv");
    std::fs::write(&data, csv(&rows(1, None), Export::Jitter, 1)).unwrap();
    let model = dir.path().join("model.toml");
    let out = mpm(&["diagnose", "--model", path(&model), "--data", path(&data)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("resample"), "{}", stderr(&out));
}

#[test]
fn the_ds_csv_of_a_resampled_file_gives_each_sample_its_grid_time() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    let out = dir.path().join("out");
    let _ = diagnose(
        dir.path(),
        "few.csv",
        &csv(&rows(7, None), Export::MissingRows(0.005), 7),
        &["--out", path(&out)],
    );
    let ds = std::fs::read_to_string(out.join("ds.csv")).unwrap();
    let mut lines = ds.lines();
    assert!(
        lines.next().unwrap().starts_with("line,grid_time,segment,"),
        "{ds:.200}"
    );
    let times: Vec<f64> = lines
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!(times.len() > 9000, "{}", times.len());
    // One-minute grid: whole minutes, one apart.
    assert!(times.iter().all(|t| t.fract().abs() < 1e-9));
    assert!(times.windows(2).all(|w| ((w[1] - w[0]) - 1.0).abs() < 1e-9));
}
