//! The `mpm` program tested as a user runs it: the binary is spawned.

mod auxiliary;
mod bad_input;
mod charts;
mod commands;
mod corrected;
mod dialects;
mod exports;
mod golden;
mod historian;
mod kinds;
mod names;
mod resample;
mod screen;
mod sweep;
mod time_formats;
mod workbooks;

use std::path::Path;
use std::process::{Command, Output};

/// Runs the binary with `args`.
pub fn mpm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mpm"))
        .args(args)
        .output()
        .expect("the mpm binary starts")
}

/// Standard output as text.
pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A path as a command-line argument.
pub fn path(p: &Path) -> &str {
    p.to_str().expect("temporary paths are UTF-8")
}

/// `mpm diagnose --model MODEL --data DATA --json EXTRA…`.
pub fn diagnose_files(model: &Path, data: &Path, extra: &[&str]) -> Output {
    mpm(&[
        &[
            "diagnose",
            "--model",
            path(model),
            "--data",
            path(data),
            "--json",
        ],
        extra,
    ]
    .concat())
}

/// The JSON report of [`diagnose_files`], which must succeed.
pub fn diagnose_report(model: &Path, data: &Path, extra: &[&str]) -> serde_json::Value {
    let out = diagnose_files(model, data, extra);
    assert!(out.status.success(), "{}", stderr(&out));
    serde_json::from_str(&stdout(&out)).expect("the report is JSON")
}

/// Asserts exit code 2, one message naming every `needles`, and no panic.
pub fn assert_bad_input(output: &Output, needles: &[&str]) {
    let err = stderr(output);
    assert_eq!(output.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for needle in needles {
        assert!(err.contains(needle), "expected `{needle}` in: {err}");
    }
}
