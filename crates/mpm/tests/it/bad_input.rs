//! Every bad input gives exit code 2 and one message naming the place.

use std::fs;
use std::path::{Path, PathBuf};

use crate::{assert_bad_input, mpm, path, stderr, stdout};

const G21: &str = include_str!("../../../scenarios/scenarios/wood-berry-g21-gain.toml");

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_scenario_files_name_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "syntax.toml",
            G21.replace("seed = 1", "seed = "),
            vec!["syntax.toml", "line "],
        ),
        (
            "unknown.toml",
            G21.replace("seed = 1", "seed = 1\nsed = 2"),
            vec!["unknown.toml", "sed"],
        ),
        (
            "ragged.toml",
            G21.replace("[[12.8, -18.9], [6.6, -19.4]]", "[[12.8, -18.9], [6.6]]"),
            vec!["ragged.toml", "model.gain", "row 2"],
        ),
        (
            "dims.toml",
            G21.replace(
                "outputs = [\"y1\", \"y2\"]",
                "outputs = [\"y1\", \"y2\", \"y3\"]",
            ),
            vec!["dims.toml", "model.outputs"],
        ),
    ];
    for (name, text, needles) in cases {
        let file = write(dir.path(), name, &text);
        let out = mpm(&["run", path(&file)]);
        assert_bad_input(&out, &needles);
        assert!(stdout(&out).is_empty(), "no partial report on stdout");
    }
    let out = mpm(&["run", "no-such-scenario"]);
    assert_bad_input(&out, &["no-such-scenario", "wood-berry-healthy"]);
    let out = mpm(&["run", "/nonexistent/dir/x.toml"]);
    assert_bad_input(&out, &["/nonexistent/dir/x.toml", "cannot read"]);
}

/// A small valid data file and the model for it.
fn data_fixture(dir: &Path) -> (PathBuf, String) {
    let model = write(dir, "model.toml", G21);
    let data = dir.join("data.csv");
    let out = mpm(&[
        "simulate",
        "wood-berry-g21-gain",
        "--samples",
        "600",
        "--out",
        path(&data),
    ]);
    assert!(out.status.success());
    (model, fs::read_to_string(&data).unwrap())
}

fn diagnose_text(dir: &Path, model: &Path, name: &str, text: &str) -> std::process::Output {
    let data = write(dir, name, text);
    mpm(&["diagnose", "--model", path(model), "--data", path(&data)])
}

#[test]
fn bad_data_files_name_line_column_and_signal() {
    let dir = tempfile::tempdir().unwrap();
    let (model, good) = data_fixture(dir.path());
    let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();

    // Missing column: rename u2.
    let renamed = good.replacen(",u2,", ",u_two,", 1);
    let out = diagnose_text(dir.path(), &model, "missing.csv", &renamed);
    assert_bad_input(&out, &["missing.csv", "no column `u2`", "input 2"]);

    // A non-numeric cell at data line 10 (file line 11), column of u1 (4th): the
    // row is left out (the data split there) and the report says where.
    let mut cells: Vec<String> = lines[10].split(',').map(str::to_owned).collect();
    cells[3] = "abc".into();
    lines[10] = cells.join(",");
    let out = diagnose_text(dir.path(), &model, "text.csv", &(lines.join("\n") + "\n"));
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for needle in [
        "text.csv",
        "line 11",
        "column 4",
        "`u1`",
        "`abc`",
        "1 with a missing value",
    ] {
        assert!(text.contains(needle), "`{needle}` missing from:\n{text}");
    }

    // A decimal comma in a comma-separated file (quoted) is refused with a
    // hint, naming the cell; a `;` file reads it (tests/it/exports.rs).
    let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
    let mut cells: Vec<String> = lines[20].split(',').map(str::to_owned).collect();
    cells[6] = "\"0,25\"".into();
    lines[20] = cells.join(",");
    let out = diagnose_text(
        dir.path(),
        &model,
        "comma.csv",
        &(lines[..21].join("\n") + "\n"),
    );
    assert_bad_input(&out, &["comma.csv", "line 21", "`y2`", "decimal comma"]);

    // Too few rows for order-20 regressions.
    let short: String = good.lines().take(40).collect::<Vec<_>>().join("\n") + "\n";
    let out = diagnose_text(dir.path(), &model, "short.csv", &short);
    assert_bad_input(&out, &["short.csv"]);

    // A ragged row.
    let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
    lines[5].push_str(",1.0");
    let out = diagnose_text(dir.path(), &model, "ragged.csv", &(lines.join("\n") + "\n"));
    assert_bad_input(&out, &["ragged.csv", "line 6"]);

    // A column name twice.
    let twice = good.replacen("u1,u2,", "u1,u1,", 1);
    let out = diagnose_text(dir.path(), &model, "twice.csv", &twice);
    assert_bad_input(&out, &["twice.csv", "line 1", "`u1` appears twice"]);

    // Header only.
    let header = good.lines().next().unwrap().to_owned() + "\n";
    let out = diagnose_text(dir.path(), &model, "empty.csv", &header);
    assert_bad_input(&out, &["empty.csv", "no data rows"]);

    // --skip past the end.
    let data = write(dir.path(), "ok.csv", &good);
    let out = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data),
        "--skip",
        "5000",
    ]);
    assert_bad_input(&out, &["--skip 5000"]);
}

#[test]
fn unwritable_out_is_bad_input_and_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let blocked = dir.path().join("not-a-dir");
    fs::write(&blocked, "a file where a directory should be").unwrap();
    let target = blocked.join("data.csv");
    let out = mpm(&[
        "simulate",
        "wood-berry-healthy",
        "--samples",
        "500",
        "--out",
        path(&target),
    ]);
    assert_bad_input(&out, &["not-a-dir"]);
    let out = mpm(&[
        "run",
        "wood-berry-healthy",
        "--samples",
        "500",
        "--out",
        path(&blocked),
    ]);
    assert_bad_input(&out, &["not-a-dir"]);
    // Only the file we made is there: no partial output, no temporary file.
    let entries: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(entries.len(), 1);
}

#[test]
fn bad_usage_is_exit_code_two() {
    let out = mpm(&["run", "--samples", "many"]);
    assert_eq!(out.status.code(), Some(2));
    let out = mpm(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
    let out = mpm(&["run", "--samples", "0"]);
    assert_bad_input(&out, &["--samples"]);
    let out = mpm(&["scenarios", "--show", "nope"]);
    assert_bad_input(&out, &["nope"]);
}

#[test]
fn values_that_do_not_fit_in_memory_or_mean_nothing_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "huge-samples.toml",
            G21.replace("samples = 5000", "samples = 100000000000"),
            "simulation.samples",
        ),
        (
            "huge-burn-in.toml",
            G21.replace("burn_in = 500", "burn_in = 100000000000"),
            "simulation.samples",
        ),
        (
            "few-samples.toml",
            G21.replace("samples = 5000", "samples = 1"),
            "simulation.samples",
        ),
        (
            "huge-horizon.toml",
            G21.replace(
                "prediction_horizon = 100",
                "prediction_horizon = 10000000000000",
            ),
            "mpc.prediction_horizon",
        ),
        (
            "huge-delay.toml",
            G21.replace("gain = 1.5", "delay = 1e15"),
            "mismatch[1].delay",
        ),
        (
            "nan-bound.toml",
            G21.replace(
                "setpoint = [0.0, 0.0]",
                "setpoint = [0.0, 0.0]\nu_min = [nan, nan]",
            ),
            "mpc.u_min",
        ),
        (
            "tiny-ts.toml",
            G21.replace("sample_time = 1.0", "sample_time = 1e-300"),
            "model.tau",
        ),
        (
            "escape.toml",
            G21.replace("name = \"wood-berry-g21-gain\"", "name = \"../escaped\""),
            "name",
        ),
    ];
    for (name, text, key) in cases {
        let file = write(dir.path(), name, &text);
        let out = mpm(&["run", path(&file)]);
        assert_bad_input(&out, &[name, key]);
    }
}

#[test]
fn a_file_named_like_a_builtin_does_not_borrow_the_papers_outcome() {
    let dir = tempfile::tempdir().unwrap();
    let edited = G21.replace("output = 2\ninput = 1", "output = 1\ninput = 2");
    let file = write(dir.path(), "edited.toml", &edited);
    let out = mpm(&["run", path(&file), "--samples", "1000"]);
    assert!(out.status.success());
    let text = stdout(&out);
    assert!(!text.contains("Paper §"), "{text}");
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("wood-berry-g21-gain "))
        .unwrap();
    assert!(
        row.trim_end().ends_with("-  -") || row.contains("  -  "),
        "{row}"
    );
}

#[test]
fn a_single_loop_without_excitation_is_explained() {
    let dir = tempfile::tempdir().unwrap();
    let one = "name = \"one\"\nsample_time = 1.0\n[model]\ninputs = [\"u\"]\noutputs = [\"y\"]\n\
               gain = [[2.0]]\ntau = [[5.0]]\ndelay = [[2.5]]\n[[mismatch]]\noutput = 1\ninput = 1\n\
               gain = 1.5\n[noise]\nar = [[0.5]]\nvariance = [1.0]\n";
    let file = write(dir.path(), "one.toml", one);
    let out = mpm(&["run", path(&file), "--samples", "2000"]);
    // The regressor is named by its tag, never `u_1`.
    assert_bad_input(&out, &["rank-deficient", "u(t−", "hint:", "excitation"]);
    assert!(!stderr(&out).contains("u_1"), "{}", stderr(&out));
}
