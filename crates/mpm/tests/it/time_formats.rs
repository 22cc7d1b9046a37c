//! Time columns as historians write them (`[data] time_format`, `time_zone`,
//! the detected forms), on files made by the committed
//! `examples/historian/make-data.py`: every form reads to the report of the
//! same data with ISO stamps.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use crate::{assert_bad_input, mpm, path};

const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/historian/");

/// `make-data.py ROWS OUT --g11 1.6 ARGS…` into `dir/name`.
fn make_data(dir: &Path, name: &str, rows: usize, args: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let status = Command::new("python3")
        .arg(format!("{EXAMPLE}make-data.py"))
        .arg(rows.to_string())
        .arg(&out)
        .args(["--g11", "1.6"])
        .args(args)
        .status()
        .expect("python3 runs");
    assert!(status.success(), "make-data.py {args:?}");
    out
}

/// The example's model with the generator's noise (per sample, so the
/// assistant rules run); `scale` multiplies every time (sample_time, τ, θ),
/// so the discrete model is the example's at `scale` minutes a sample; `data`
/// is added to its `[data]` table.
fn model(dir: &Path, name: &str, scale: f64, data: &str) -> PathBuf {
    let text = fs::read_to_string(format!("{EXAMPLE}model.toml")).unwrap();
    let times = |row: &[f64]| {
        row.iter()
            .map(|v| format!("{:?}", v * scale))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let text = text
        .replace(
            "[analysis]",
            "[noise]\nar = [[0.8], [0.6]]\nvariance = [0.01, 0.0004]\n\n[analysis]",
        )
        .replace("sample_time = 1.0", &format!("sample_time = {scale:?}"))
        .replace(
            "tau = [[6.0, 9.0, 4.0], [8.0, 5.0, 7.0]]",
            &format!(
                "tau = [[{}], [{}]]",
                times(&[6.0, 9.0, 4.0]),
                times(&[8.0, 5.0, 7.0])
            ),
        )
        .replace(
            "delay = [[2.0, 1.0, 3.0], [4.0, 2.0, 1.0]]",
            &format!(
                "delay = [[{}], [{}]]",
                times(&[2.0, 1.0, 3.0]),
                times(&[4.0, 2.0, 1.0])
            ),
        );
    let p = dir.join(name);
    fs::write(&p, format!("{text}{data}")).unwrap();
    p
}

/// The report without what names the file: its notes, its files, and the
/// segments' stamps as the file writes them (the same instants in other forms).
fn report(model: &Path, data: &Path, extra: &[&str]) -> Value {
    let mut v = crate::diagnose_report(model, data, extra);
    v["notes"] = Value::Null;
    v["files"] = Value::Null;
    for set in ["data", "baseline"] {
        for status in ["used", "dropped"] {
            if let Some(segments) = v["segments"][set][status].as_array_mut() {
                for segment in segments {
                    if let Some(segment) = segment.as_object_mut() {
                        segment.remove("first_stamp");
                        segment.remove("last_stamp");
                    }
                }
            }
        }
    }
    v
}

#[test]
fn local_time_across_both_dst_changes_of_2026_reads_like_utc() {
    let dir = tempfile::tempdir().unwrap();
    // Half-hour samples from 2026-03-28 12:00 UTC to past 2026-10-25: the
    // spring change (29 March, 02:00 → 03:00 local) and the autumn one
    // (25 October, 03:00 → 02:00) are both in the file.
    let rows = 212 * 48;
    let stamps = ["--start", "2026-03-28T12:00", "--step-minutes", "30"];
    let utc = make_data(dir.path(), "utc.csv", rows, &stamps);
    let local_args = [&stamps[..], &["--time-zone", "Europe/Berlin", "--local"]].concat();
    let local = make_data(dir.path(), "local.csv", rows, &local_args);
    let text = fs::read_to_string(&local).unwrap();
    // The file is what a historian on local time writes: 02:xx is skipped in
    // spring and written twice in autumn.
    assert!(text.contains("2026-03-29T01:30:00,") && !text.contains("2026-03-29T02:00:00,"));
    assert_eq!(text.matches("2026-10-25T02:30:00,").count(), 2);
    let plain = model(dir.path(), "m.toml", 30.0, "");
    let berlin = model(
        dir.path(),
        "berlin.toml",
        30.0,
        "time_zone = \"Europe/Berlin\"\n",
    );
    let reference = report(&plain, &utc, &[]);
    let data = &reference["segments"]["data"];
    assert_eq!(data["lost"]["gap_samples"], 0);
    assert_eq!(data["used"].as_array().unwrap().len(), 1);
    assert_eq!(reference["located"]["granger"], serde_json::json!([[1, 1]]));
    // No false gap in spring, no "before" in autumn, the same report.
    assert_eq!(report(&berlin, &local, &[]), reference);
    assert_eq!(
        report(&plain, &local, &["--time-zone", "Europe/Berlin"]),
        reference
    );
    // Read as UTC, the repeated autumn hour gives stamps twice with other
    // values: an error quoting both lines and saying to set the zone.
    let out = mpm(&["diagnose", "--model", path(&plain), "--data", path(&local)]);
    let line = text
        .lines()
        .position(|l| l.starts_with("2026-10-25T02:00:00,"))
        .unwrap();
    let second = text
        .lines()
        .skip(line + 1)
        .position(|l| l.starts_with("2026-10-25T02:00:00,"))
        .unwrap()
        + line
        + 2;
    assert_bad_input(
        &out,
        &[
            "local.csv",
            &format!(
                "lines {} and {second} have the same time stamp (`2026-10-25T02:00:00`",
                line + 1
            ),
            "set time_zone",
        ],
    );
}

#[test]
fn an_unknown_time_zone_names_the_key_and_the_value() {
    let dir = tempfile::tempdir().unwrap();
    let data = make_data(dir.path(), "d.csv", 200, &[]);
    let bad = model(
        dir.path(),
        "m.toml",
        1.0,
        "time_zone = \"Europe/Berlinn\"\n",
    );
    let out = mpm(&["diagnose", "--model", path(&bad), "--data", path(&data)]);
    assert_bad_input(&out, &["data.time_zone", "`Europe/Berlinn`"]);
    let plain = model(dir.path(), "p.toml", 1.0, "");
    let out = mpm(&[
        "diagnose",
        "--model",
        path(&plain),
        "--data",
        path(&data),
        "--time-zone",
        "Mars/Olympus",
    ]);
    assert_bad_input(&out, &["--time-zone", "`Mars/Olympus`"]);
    let out = mpm(&[
        "diagnose",
        "--model",
        path(&plain),
        "--data",
        path(&data),
        "--time-format",
        "%H:%M",
    ]);
    assert_bad_input(&out, &["--time-format", "no full date"]);
}

#[test]
fn every_historian_form_reads_to_the_report_of_iso_stamps() {
    let dir = tempfile::tempdir().unwrap();
    // From 12 March noon, so the second day is the 13th: `a/b/year` stamps
    // tell month from day.
    let start = ["--start", "2026-03-12T12:00"];
    let iso = make_data(dir.path(), "iso.csv", 1500, &start);
    let plain = model(dir.path(), "m.toml", 1.0, "");
    let reference = report(&plain, &iso, &[]);
    assert_eq!(reference["located"]["granger"], serde_json::json!([[1, 1]]));
    for (k, form) in [
        "%d-%b-%Y %H:%M:%S",
        "%Y/%m/%d %H:%M",
        "%d.%m.%Y %H:%M",
        "%m/%d/%Y %H:%M:%S",
        "%d/%m/%Y %H:%M",
        "%m/%d/%Y %I:%M:%S %p",
    ]
    .into_iter()
    .enumerate()
    {
        let file = make_data(
            dir.path(),
            &format!("form{k}.csv"),
            1500,
            &[&start[..], &["--time-format", form]].concat(),
        );
        // Detected, and named.
        assert_eq!(report(&plain, &file, &[]), reference, "{form}");
        assert_eq!(
            report(&plain, &file, &["--time-format", form]),
            reference,
            "{form}"
        );
    }
    // German and French month names read as the English ones.
    let english = make_data(
        dir.path(),
        "months.csv",
        1500,
        &[&start[..], &["--time-format", "%d-%b-%Y %H:%M:%S"]].concat(),
    );
    let text = fs::read_to_string(&english).unwrap();
    assert!(text.contains("-Mar-2026 "));
    for (k, month) in ["Mär", "mars", "MRZ"].into_iter().enumerate() {
        let local = dir.path().join(format!("months-{k}.csv"));
        fs::write(
            &local,
            text.replace("-Mar-2026 ", &format!("-{month}-2026 ")),
        )
        .unwrap();
        assert_eq!(report(&plain, &local, &[]), reference, "{month}");
    }
    let excel = make_data(
        dir.path(),
        "excel.csv",
        1500,
        &[&start[..], &["--time-format", "excel"]].concat(),
    );
    let excel_model = model(dir.path(), "excel.toml", 1.0, "time_format = \"excel\"\n");
    assert!(fs::read_to_string(&excel).unwrap().contains("\n46093.5,"));
    assert_eq!(report(&excel_model, &excel, &[]), reference);
    // Without the key the serial days are numbers in model time units: the
    // step is 1/1440 of the sample time, and the message says so.
    let out = mpm(&["diagnose", "--model", path(&plain), "--data", path(&excel)]);
    assert_bad_input(&out, &["1/1440 of sample_time"]);
    let unix = make_data(
        dir.path(),
        "unix.csv",
        1500,
        &[&start[..], &["--time-format", "unix"]].concat(),
    );
    assert_eq!(report(&plain, &unix, &["--time-format", "unix"]), reference);
}

#[test]
fn an_ambiguous_day_order_asks_for_time_format_quoting_a_stamp() {
    let dir = tempfile::tempdir().unwrap();
    // 1 and 2 March: every stamp reads as month/day and as day/month.
    let file = make_data(
        dir.path(),
        "us.csv",
        1500,
        &[
            "--start",
            "2026-03-01T00:00",
            "--time-format",
            "%m/%d/%Y %H:%M:%S",
        ],
    );
    let plain = model(dir.path(), "m.toml", 1.0, "");
    let out = mpm(&["diagnose", "--model", path(&plain), "--data", path(&file)]);
    assert_bad_input(
        &out,
        &[
            "us.csv",
            "column 1 (`t`)",
            "`03/01/2026 00:00:00` (line 2)",
            "time_format",
        ],
    );
    // Naming the order reads it.
    let named = report(&plain, &file, &["--time-format", "%m/%d/%Y %H:%M:%S"]);
    assert_eq!(named["segments"]["data"]["lost"]["gap_samples"], 0);
}

#[test]
fn the_baselines_format_and_zone_are_its_own_flags() {
    let dir = tempfile::tempdir().unwrap();
    let data = make_data(dir.path(), "d.csv", 1500, &[]);
    let healthy = |name: &str, args: &[&str]| {
        let out = dir.path().join(name);
        let status = Command::new("python3")
            .arg(format!("{EXAMPLE}make-data.py"))
            .arg("1500")
            .arg(&out)
            .args(args)
            .status()
            .unwrap();
        assert!(status.success());
        out
    };
    let iso = healthy("b.csv", &[]);
    let excel = healthy("b-excel.csv", &["--time-format", "excel"]);
    let plain = model(dir.path(), "m.toml", 1.0, "");
    let reference = report(&plain, &data, &["--baseline", path(&iso)]);
    // The baseline is read: decussation, which needs it, ran.
    assert!(
        reference["located"]["decussation"].is_array(),
        "{reference}"
    );
    // --time-format is the data file's only: the baseline keeps its own.
    let out = mpm(&[
        "diagnose",
        "--model",
        path(&plain),
        "--data",
        path(&data),
        "--baseline",
        path(&excel),
    ]);
    assert_bad_input(&out, &["b-excel.csv", "1/1440 of sample_time"]);
    assert_eq!(
        report(
            &plain,
            &data,
            &[
                "--baseline",
                path(&excel),
                "--baseline-time-format",
                "excel"
            ]
        ),
        reference
    );
    let out = mpm(&[
        "diagnose",
        "--model",
        path(&plain),
        "--data",
        path(&data),
        "--baseline-time-zone",
        "Europe/Berlin",
    ]);
    assert_bad_input(&out, &["--baseline-time-zone", "need", "--baseline FILE"]);
}
