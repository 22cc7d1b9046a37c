//! `mpm sweep`: a small sweep end to end, the same rates for any thread count and
//! shard split, bad flags, Ctrl-C.

use std::path::Path;
use std::sync::OnceLock;

use serde_json::Value;

use crate::{assert_bad_input, mpm, path, stderr, stdout};

/// The small sweep of the tests: G21 gain at magnitudes 1 and 1.5, 8 runs,
/// N = 2 000.
const SMALL: [&str; 10] = [
    "sweep",
    "--scenario",
    "g21-gain",
    "--magnitudes",
    "1.0,1.5",
    "--samples",
    "2000",
    "--runs",
    "8",
    "--seed=3",
];

fn sweep_into(dir: &Path, extra: &[&str]) -> std::process::Output {
    let mut args: Vec<&str> = SMALL.to_vec();
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", path(dir)]);
    mpm(&args)
}

/// The one-thread run, shared by the tests.
fn one_thread() -> &'static (tempfile::TempDir, String) {
    static RUN: OnceLock<(tempfile::TempDir, String)> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let output = sweep_into(dir.path(), &["--threads", "1"]);
        assert!(output.status.success(), "{}", stderr(&output));
        let text = stdout(&output);
        (dir, text)
    })
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn row<'a>(rows: &'a [Value], method: &str, magnitude: f64) -> &'a Value {
    rows.iter()
        .find(|r| {
            r["method"] == method && (r["magnitude"].as_f64().unwrap() - magnitude).abs() < 1e-9
        })
        .unwrap_or_else(|| panic!("no row {method} at {magnitude}"))
}

#[test]
fn a_small_sweep_writes_rates_with_intervals_a_table_and_plots() {
    let (dir, text) = one_thread();
    let dir = dir.path();
    let rows: Vec<Value> = serde_json::from_str(&read(dir, "rates.json")).unwrap();
    // 2 cells × 8 methods.
    assert_eq!(rows.len(), 16);
    let keys = [
        "method",
        "scenario",
        "magnitude",
        "samples",
        "runs",
        "detected",
        "detected_lo",
        "detected_hi",
        "exact",
        "exact_lo",
        "exact_hi",
        "false_channel",
        "false_channel_lo",
        "false_channel_hi",
        "ambiguous",
        "ambiguous_lo",
        "ambiguous_hi",
        "confident_false",
        "confident_false_lo",
        "confident_false_hi",
    ];
    for r in &rows {
        let object = r.as_object().unwrap();
        assert_eq!(object.len(), keys.len(), "{r}");
        for key in keys {
            assert!(object.contains_key(key), "{key} missing in {r}");
        }
        assert_eq!(r["scenario"], "wood-berry-g21-gain");
        assert_eq!(r["samples"], 2000);
        if r["runs"].as_u64().unwrap() > 0 {
            for rate in [
                "detected",
                "exact",
                "false_channel",
                "ambiguous",
                "confident_false",
            ] {
                let (v, lo, hi) = (
                    r[rate].as_f64().unwrap(),
                    r[format!("{rate}_lo")].as_f64().unwrap(),
                    r[format!("{rate}_hi")].as_f64().unwrap(),
                );
                assert!(
                    lo <= v && v <= hi && (0.0..=1.0).contains(&lo) && hi <= 1.0,
                    "{r}"
                );
            }
        } else {
            assert!(r["exact"].is_null(), "{r}");
        }
    }
    // G21 × 1.5 at N = 2000: the Wald rule locates it; the healthy plant is never
    // "detected" (a flag there is a false channel) and the F-test rarely fires.
    let wald = row(&rows, "granger_wald", 1.5);
    assert_eq!(wald["runs"], 8);
    assert!(wald["exact"].as_f64().unwrap() >= 0.75, "{wald}");
    let healthy = row(&rows, "f_test", 1.0);
    assert_eq!(healthy["detected"].as_f64(), Some(0.0));
    assert!(
        healthy["false_channel"].as_f64().unwrap() <= 0.25,
        "{healthy}"
    );
    // Seven of eight exact: the Wilson interval of 7/8 (hand-computed 0.5291, 0.9776).
    let seven = rows.iter().find(|r| r["exact"].as_f64() == Some(0.875));
    if let Some(r) = seven {
        assert!(
            (r["exact_lo"].as_f64().unwrap() - 0.5291).abs() < 1e-4,
            "{r}"
        );
        assert!(
            (r["exact_hi"].as_f64().unwrap() - 0.9776).abs() < 1e-4,
            "{r}"
        );
    }

    // The CSV has the same rows and columns.
    let csv = read(dir, "rates.csv");
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), keys.join(","));
    assert_eq!(lines.count(), rows.len());
    // The markdown table: a row per method and cell with intervals.
    assert!(
        text.contains("| scenario | magnitude | N | method | runs |"),
        "{text}"
    );
    assert!(
        text.contains("| wood-berry-g21-gain | 1.5 | 2000 | Granger+Wald | 8 |"),
        "{text}"
    );
    assert!(!text.contains("PARTIAL"));
    // Plots: one per rate, with the panel per length and the legend.
    for rate in ["detected", "exact", "false-channel", "ambiguous"] {
        let svg = read(dir, &format!("wood-berry-g21-gain-{rate}.svg"));
        assert!(svg.contains("N = 2000 samples, 8 runs"), "{rate}");
        assert!(
            svg.contains("Granger+Wald") && svg.contains("Wilson 95 %"),
            "{rate}"
        );
        assert!(
            dir.join(format!("wood-berry-g21-gain-{rate}.png"))
                .is_file()
        );
    }
    let counts: Value = serde_json::from_str(&read(dir, "counts.json")).unwrap();
    assert_eq!(counts["partial"], false);
    assert_eq!(counts["run_range"], serde_json::json!([0, 8]));
}

#[test]
fn the_rates_do_not_depend_on_threads_or_shards() {
    let (one, _) = one_thread();
    let reference = read(one.path(), "rates.json");

    let two = tempfile::tempdir().unwrap();
    let output = sweep_into(two.path(), &["--threads", "2"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(read(two.path(), "rates.json"), reference);

    let first = tempfile::tempdir().unwrap();
    let second = tempfile::tempdir().unwrap();
    for (dir, shard) in [(&first, "1/2"), (&second, "2/2")] {
        let output = sweep_into(dir.path(), &["--shard", shard]);
        assert!(output.status.success(), "{}", stderr(&output));
    }
    let shard: Vec<Value> = serde_json::from_str(&read(first.path(), "rates.json")).unwrap();
    assert_eq!(row(&shard, "granger_wald", 1.5)["runs"], 4);
    let merged = tempfile::tempdir().unwrap();
    let output = mpm(&[
        "sweep",
        "--merge",
        path(first.path()),
        path(second.path()),
        "--out",
        path(merged.path()),
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(read(merged.path(), "rates.json"), reference);
    // --json prints the same rows.
    assert_eq!(stdout(&output), reference);
    assert_eq!(
        read(merged.path(), "rates.csv"),
        read(one.path(), "rates.csv")
    );

    // The same shard twice, or a missing one, is refused.
    let twice = mpm(&["sweep", "--merge", path(first.path()), path(first.path())]);
    assert_bad_input(&twice, &["run 0", "also in another shard"]);
    let missing = mpm(&["sweep", "--merge", path(first.path())]);
    assert_bad_input(&missing, &["run 4", "in none of the shards"]);
    // A partial shard is refused.
    let counts =
        read(second.path(), "counts.json").replace("\"partial\": false", "\"partial\": true");
    let partial = tempfile::tempdir().unwrap();
    std::fs::write(partial.path().join("counts.json"), counts).unwrap();
    let refused = mpm(&["sweep", "--merge", path(first.path()), path(partial.path())]);
    assert_bad_input(&refused, &["partial"]);
    // Shards of another sweep are refused.
    let other = tempfile::tempdir().unwrap();
    let mut args: Vec<&str> = SMALL.to_vec();
    args[SMALL.len() - 1] = "--seed=4";
    args.extend_from_slice(&["--shard", "2/2", "--out", path(other.path())]);
    assert!(mpm(&args).status.success());
    let mixed = mpm(&["sweep", "--merge", path(first.path()), path(other.path())]);
    assert_bad_input(&mixed, &["the seed differs"]);
}

#[test]
fn bad_sweep_flags_are_named() {
    for (flags, needles) in [
        (&["--shard", "3/2"][..], &["--shard 3/2", "K/N"][..]),
        (&["--shard", "a"][..], &["--shard a"][..]),
        (&["--magnitudes", "0"][..], &["--magnitudes 0"][..]),
        (&["--samples", "100"][..], &["--samples", "too few"][..]),
        (&["--runs", "0"][..], &["--runs 0"][..]),
        (&["--threads", "0"][..], &["--threads 0"][..]),
        (
            &["--scenario", "no-such"][..],
            &["no-such", "g21-gain", "two-mismatch"][..],
        ),
        (
            &["--merge", "/nonexistent-dir"][..],
            &["/nonexistent-dir/counts.json"][..],
        ),
    ] {
        let mut args = vec!["sweep"];
        for (flag, value) in [("--runs", "1"), ("--samples", "1000")] {
            if !flags.contains(&flag) && !flags.contains(&"--merge") {
                args.extend_from_slice(&[flag, value]);
            }
        }
        args.extend_from_slice(flags);
        assert_bad_input(&mpm(&args), needles);
    }
}

#[cfg(unix)]
#[test]
fn ctrl_c_writes_what_is_finished_marked_partial() {
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_mpm"))
        .args([
            "sweep",
            "--magnitudes",
            "1.5",
            "--samples",
            "1000",
            "--runs",
            "100000",
            "--threads",
            "1",
            "--out",
            path(dir.path()),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Not a timing test: the pause only lets the program install its handler and
    // finish some runs before the interrupt.
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130), "{}", stderr(&output));
    assert!(
        stdout(&output).contains("PARTIAL: interrupted"),
        "{}",
        stdout(&output)
    );
    let counts: Value = serde_json::from_str(&read(dir.path(), "counts.json")).unwrap();
    assert_eq!(counts["partial"], true);
    let rows: Vec<Value> = serde_json::from_str(&read(dir.path(), "rates.json")).unwrap();
    let runs = row(&rows, "granger_wald", 1.5)["runs"].as_u64().unwrap();
    assert!(runs < 100_000, "{runs}");
}

/// `--out` of a sweep keeps a manifest like `diagnose --out`: a second sweep
/// of another family into the folder removes the first one's plots, and
/// leaves a file of the user's alone.
#[test]
fn a_sweep_folder_used_again_keeps_only_this_sweeps_files() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("my-notes.txt"), "mine").unwrap();
    let first = sweep_into(dir.path(), &["--threads", "1"]);
    assert!(first.status.success(), "{}", stderr(&first));
    let old_plot = dir.path().join("wood-berry-g21-gain-exact.svg");
    assert!(old_plot.is_file());
    let manifest = read(dir.path(), "mpm-manifest.txt");
    assert!(manifest.contains("rates.json") && manifest.contains("wood-berry-g21-gain-exact.svg"));
    let second = mpm(&[
        "sweep",
        "--scenario",
        "noise-change",
        "--magnitudes",
        "1.0",
        "--samples",
        "2000",
        "--runs",
        "2",
        "--threads",
        "1",
        "--out",
        path(dir.path()),
    ]);
    assert!(second.status.success(), "{}", stderr(&second));
    assert!(!old_plot.exists(), "the first sweep's plot is still there");
    assert!(
        dir.path()
            .join("wood-berry-noise-change-exact.svg")
            .is_file()
    );
    assert_eq!(read(dir.path(), "my-notes.txt"), "mine");
}
