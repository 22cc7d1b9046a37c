//! Same seed → the same bytes: the reports, CSV and sweep files of every built-in
//! and of the historian example, compared with the files committed under
//! `tests/golden/`. A reshaping of the code must change none of them; a change of
//! results is a deliberate act: `MPM_BLESS=1 cargo test -p mpm golden` rewrites the
//! files, and the diff shows what changed.

use std::path::{Path, PathBuf};

use crate::{mpm, path, stderr};

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Compares `actual` with the golden file `name` (or writes it under `MPM_BLESS`).
/// On a difference the message names the first differing line of both.
fn check(name: &str, actual: &str) -> Result<(), String> {
    let file = golden_dir().join(name);
    if std::env::var_os("MPM_BLESS").is_some() {
        std::fs::create_dir_all(golden_dir()).unwrap();
        std::fs::write(&file, actual).unwrap();
        return Ok(());
    }
    let expected = std::fs::read_to_string(&file)
        .map_err(|e| format!("{name}: {e} (bless with MPM_BLESS=1)"))?;
    if expected == actual {
        return Ok(());
    }
    let (line, (want, got)) = expected
        .lines()
        .zip(actual.lines())
        .enumerate()
        .find(|(_, (a, b))| a != b)
        .map_or_else(
            || {
                let n = expected.lines().count().min(actual.lines().count());
                (n, ("<end or more lines>", "<end or more lines>"))
            },
            |(i, pair)| (i, pair),
        );
    Err(format!(
        "{name} differs from the golden file at line {}:\n  golden: {want}\n  actual: {got}",
        line + 1
    ))
}

/// Runs `args`, expects success, returns standard output.
fn output_of(args: &[&str]) -> String {
    let output = mpm(args);
    assert!(
        output.status.success(),
        "mpm {}: {}",
        args.join(" "),
        stderr(&output)
    );
    String::from_utf8(output.stdout).expect("mpm prints UTF-8")
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// Every failure at once, so one run shows all that changed.
fn all_ok(results: Vec<Result<(), String>>) {
    let failures: Vec<String> = results.into_iter().filter_map(Result::err).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_builtin_report_is_unchanged() {
    let list = output_of(&["scenarios"]);
    let names: Vec<&str> = list
        .lines()
        .filter_map(|line| line.split_whitespace().next())
        .filter(|name| name.contains('-'))
        .collect();
    assert!(names.len() >= 9, "built-ins listed: {names:?}");
    let mut results = Vec::new();
    for name in &names {
        let json = output_of(&["run", name, "--json"]);
        results.push(check(&format!("run-{name}.json"), &json));
        let text = output_of(&["run", name]);
        results.push(check(&format!("run-{name}.txt"), &text));
    }
    // The main job as the README shows it: the paper's cases at their defaults.
    results.push(check("run-paper.txt", &output_of(&["run"])));
    all_ok(results);
}

#[test]
fn simulated_csv_is_unchanged() {
    let data = output_of(&[
        "simulate",
        "wood-berry-g12-gain-g21-tau",
        "--samples",
        "500",
        "--out",
        "-",
    ]);
    let baseline = output_of(&[
        "simulate",
        "wood-berry-setpoint-steps",
        "--samples",
        "500",
        "--baseline",
        "--out",
        "-",
    ]);
    all_ok(vec![
        check("simulate-two-mismatch.csv", &data),
        check("simulate-setpoint-steps-baseline.csv", &baseline),
    ]);
}

#[test]
fn recorded_data_reports_are_unchanged() {
    let root = repository();
    let historian = root.join("examples/historian");
    let mut results = Vec::new();
    // Paths relative to the working directory, so the report's `files` are the same
    // on every machine.
    let run = |args: &[&str], cwd: &Path| -> String {
        let output = std::process::Command::new(env!("CARGO_BIN_EXE_mpm"))
            .args(args)
            .current_dir(cwd)
            .output()
            .expect("the mpm binary starts");
        assert!(output.status.success(), "{}", stderr(&output));
        String::from_utf8(output.stdout).unwrap()
    };
    for json in [true, false] {
        let mut args = vec![
            "diagnose",
            "--model",
            "model.toml",
            "--data",
            "unit-7.csv",
            "--baseline",
            "unit-7-healthy.csv",
        ];
        if json {
            args.push("--json");
        }
        let ext = if json { "json" } else { "txt" };
        results.push(check(
            &format!("diagnose-historian.{ext}"),
            &run(&args, &historian),
        ));
    }
    all_ok(results);
}

#[test]
fn a_sweep_is_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    output_of(&[
        "sweep",
        "--scenario",
        "two-mismatch",
        "--magnitudes",
        "1.0,2.0",
        "--samples",
        "1000,2000",
        "--runs",
        "3",
        "--seed=11",
        "--threads",
        "2",
        "--out",
        path(dir.path()),
    ]);
    all_ok(vec![
        check("sweep-rates.json", &read(dir.path(), "rates.json")),
        check("sweep-rates.csv", &read(dir.path(), "rates.csv")),
        check("sweep-counts.json", &read(dir.path(), "counts.json")),
    ]);
}
