//! Historian exports as they come (issue 22): the time column by any name,
//! interval changes and gaps in date-time stamps, repeated rows and stamps, line
//! numbers on LF, CRLF and CR files, and typed values that once panicked. The
//! files are generated here from the plant-shaped rows of `historian.rs`.

use std::fs;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::historian::{INPUTS, OUTPUTS, model_toml, rows};
use crate::{assert_bad_input, mpm, path, stderr, stdout};

/// `YYYY-MM-DD HH:MM:SS` of `minutes` after 2026-03-01 00:00 (UTC, no zone).
fn stamp(minutes: u64) -> String {
    let days = minutes / 1440;
    // March has 31 days; the files here stay within March–May.
    let (month, day) = match days {
        0..=30 => (3, days + 1),
        31..=60 => (4, days - 30),
        _ => (5, days - 60),
    };
    format!(
        "2026-{month:02}-{day:02} {:02}:{:02}:00",
        (minutes / 60) % 24,
        minutes % 60
    )
}

/// CSV text with header `<time>,<inputs>,<outputs>`, a stamp per row from
/// `minutes`, the values of `rows` (their own `t` left out).
fn stamped_csv(time: &str, minutes: &[u64], rows: &[[f64; 6]]) -> String {
    let mut text = std::iter::once(time)
        .chain(INPUTS)
        .chain(OUTPUTS)
        .collect::<Vec<_>>()
        .join(",");
    text.push('\n');
    for (m, row) in minutes.iter().zip(rows) {
        text.push_str(&stamp(*m));
        for v in &row[1..] {
            text.push_str(&format!(",{v}"));
        }
        text.push('\n');
    }
    text
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p
}

fn minute_model(dir: &Path) -> PathBuf {
    write(
        dir,
        "model.toml",
        &model_toml("[analysis]\ntime_unit = \"min\"\n"),
    )
}

fn diagnose(model: &Path, data: &Path, extra: &[&str]) -> std::process::Output {
    crate::diagnose_files(model, data, extra)
}

fn json(out: &std::process::Output) -> Value {
    assert!(out.status.success(), "{}", stderr(out));
    serde_json::from_str(&stdout(out)).unwrap()
}

#[test]
fn the_time_column_is_found_by_any_usual_name_or_by_its_content() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(11, 1500, 1.0);
    let minutes: Vec<u64> = (0..1500).collect();
    let reference = json(&diagnose(
        &model,
        &write(dir.path(), "t.csv", &stamped_csv("t", &minutes, &data)),
        &[],
    ));
    for name in [
        "Timestamp",
        "TIME",
        "Date",
        "datetime",
        "Time Stamp",
        " time ",
    ] {
        let file = write(dir.path(), "named.csv", &stamped_csv(name, &minutes, &data));
        let report = json(&diagnose(&model, &file, &[]));
        assert_eq!(report["granger"], reference["granger"], "{name}");
        assert_eq!(report["segments"], reference["segments"], "{name}");
    }
    // No usual name: the first column that is no tag and holds date-times, noted.
    let file = write(
        dir.path(),
        "zeit.csv",
        &stamped_csv("Zeit", &minutes, &data),
    );
    let report = json(&diagnose(&model, &file, &[]));
    assert_eq!(report["granger"], reference["granger"]);
    let notes = report["notes"].to_string();
    assert!(
        notes.contains("column 1 (`Zeit`) is read as the time column"),
        "{notes}"
    );
    // --time-column folds case and spaces.
    let report = json(&diagnose(&model, &file, &["--time-column", " zeit"]));
    assert_eq!(report["granger"], reference["granger"]);
}

#[test]
fn two_time_columns_are_an_error_listing_both_and_an_unread_one_is_noted() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(12, 1500, 1.0);
    let minutes: Vec<u64> = (0..1500).collect();
    let with_extra = |header: &str| {
        let text = stamped_csv("Timestamp", &minutes, &data);
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        lines[0] = format!("{},{header}", lines[0]);
        for (k, line) in lines.iter_mut().enumerate().skip(1) {
            line.push_str(&format!(",{}", stamp(k as u64 + 7)));
        }
        lines.join("\n") + "\n"
    };
    let file = write(dir.path(), "two.csv", &with_extra("Date"));
    let out = diagnose(&model, &file, &[]);
    assert_bad_input(
        &out,
        &[
            "two.csv",
            "`Timestamp` (column 1)",
            "`Date` (column 7)",
            "--time-column",
        ],
    );
    // A column of date-times under another name is read past, with a note.
    let file = write(dir.path(), "extra.csv", &with_extra("Exported"));
    let report = json(&diagnose(&model, &file, &[]));
    let notes = report["notes"].to_string();
    assert!(
        notes.contains("`Exported` (column 7) looks like time but is not read"),
        "{notes}"
    );
    // Named, the other one is read: its stamps are 7 minutes later, same steps.
    let report = json(&diagnose(&model, &file, &["--time-column", "Exported"]));
    assert!(
        report["notes"]
            .to_string()
            .contains("`Timestamp` (column 1)")
    );
}

#[test]
fn a_timestamp_file_whose_interval_changes_from_one_to_five_minutes_locates_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    // A healthy plant sampled every minute for 2 000 rows, then every 5 minutes
    // for 400 rows (the historian's compression setting changed).
    let data = rows(13, 2400, 1.0);
    let minutes: Vec<u64> = (0..2400u64)
        .map(|k| if k < 2000 { k } else { 2000 + 5 * (k - 2000) })
        .collect();
    let file = write(
        dir.path(),
        "five.csv",
        &stamped_csv("Timestamp", &minutes, &data),
    );
    let report = json(&diagnose(&model, &file, &[]));
    assert_eq!(report["located"]["granger"], Value::Array(vec![]));
    assert_eq!(report["located"]["granger_wald"], Value::Array(vec![]));
    let segments = &report["segments"]["data"];
    // Each 5-minute step is a gap of 4 samples: the 5-minute part is in no
    // analysed segment.
    assert_eq!(segments["lost"]["gap_samples"], 399 * 4);
    assert_eq!(segments["used"].as_array().unwrap().len(), 1);
    assert_eq!(segments["used"][0]["last_line"], 2002);
}

#[test]
fn a_three_hour_gap_in_a_timestamp_file_gives_two_segments() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(14, 2400, 1.0);
    let minutes: Vec<u64> = (0..2400u64)
        .map(|k| if k < 1200 { k } else { k + 180 })
        .collect();
    let file = write(
        dir.path(),
        "gap.csv",
        &stamped_csv("Timestamp", &minutes, &data),
    );
    let report = json(&diagnose(&model, &file, &[]));
    let segments = &report["segments"]["data"];
    assert_eq!(segments["used"].as_array().unwrap().len(), 2, "{segments}");
    assert_eq!(segments["used"][0]["last_line"], 1201);
    assert_eq!(segments["used"][1]["first_line"], 1202);
    assert_eq!(segments["lost"]["gap_samples"], 180);
    assert_eq!(report["located"]["granger_wald"], Value::Array(vec![]));
}

#[test]
fn a_repeated_row_is_dropped_and_a_repeated_stamp_with_other_values_names_both_lines() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(15, 1500, 1.0);
    let minutes: Vec<u64> = (0..1500).collect();
    let text = stamped_csv("Timestamp", &minutes, &data);
    let clean = json(&diagnose(&model, &write(dir.path(), "c.csv", &text), &[]));
    let mut lines: Vec<&str> = text.lines().collect();
    // File line 701 (data row 700) written twice by the logger.
    lines.insert(701, lines[700]);
    let repeated = write(dir.path(), "r.csv", &(lines.join("\n") + "\n"));
    let report = json(&diagnose(&model, &repeated, &[]));
    assert!(
        report["notes"]
            .to_string()
            .contains("1 rows repeat a row of the same stamp")
    );
    assert_eq!(report["granger"], clean["granger"]);
    // The same stamp with another value: both lines named.
    let changed = lines[701].replacen(",4", ",5", 1);
    assert_ne!(changed, lines[701]);
    lines[701] = &changed;
    let conflict = write(dir.path(), "x.csv", &(lines.join("\n") + "\n"));
    assert_bad_input(
        &diagnose(&model, &conflict, &[]),
        &["x.csv", "lines 701 and 702", "same time stamp", &stamp(699)],
    );
    // An overlapping re-export: `[data] duplicates` keeps the first or the last.
    for (which, kept) in [
        ("first", "1 rows share a stamp"),
        ("last", "the last in the file"),
    ] {
        let keeping = write(
            dir.path(),
            &format!("m-{which}.toml"),
            &model_toml(&format!(
                "[analysis]\ntime_unit = \"min\"\n[data]\nduplicates = \"{which}\"\n"
            )),
        );
        let report = json(&diagnose(&keeping, &conflict, &[]));
        assert!(
            report["notes"].to_string().contains(kept),
            "{}",
            report["notes"]
        );
        assert_eq!(report["segments"]["data"]["rows"], 1500);
    }
    // A stamp before the one above it: the rows are sorted, with a note
    // quoting both stamps as written; the report is the clean file's.
    let mut lines: Vec<&str> = text.lines().collect();
    lines.swap(300, 301);
    let swapped = write(dir.path(), "s.csv", &(lines.join("\n") + "\n"));
    let sorted = json(&diagnose(&model, &swapped, &[]));
    let note = format!(
        "1 rows have a stamp before the row above them (first: line 302, `{}`, is before `{}` \
         on line 301); the rows were sorted by time",
        stamp(299),
        stamp(300)
    );
    assert!(
        sorted["notes"].to_string().contains(&note),
        "{}",
        sorted["notes"]
    );
    assert_eq!(sorted["granger"], clean["granger"]);
    // Newest first: read oldest first.
    let (header, rows) = text.split_once('\n').unwrap();
    let reversed: Vec<&str> = rows.lines().rev().collect();
    let newest = write(
        dir.path(),
        "n.csv",
        &format!("{header}\n{}\n", reversed.join("\n")),
    );
    let read = json(&diagnose(&model, &newest, &[]));
    assert!(
        read["notes"]
            .to_string()
            .contains("the rows are newest first")
    );
    assert_eq!(read["granger"], clean["granger"]);
}

/// Everything with a line number in it, for one file: the JSON report's
/// notes, segments and quality rows, ds.csv, and the error of a broken copy.
fn line_numbers(dir: &Path, model: &Path, name: &str, text: &str) -> (Value, String, String) {
    let sub = dir.join(name);
    fs::create_dir_all(&sub).unwrap();
    let file = write(&sub, "d.csv", text);
    let out = sub.join("out");
    let report = json(&diagnose(model, &file, &["--out", path(&out)]));
    let shown = path(&file).to_owned();
    let notes = report["notes"].to_string().replace(&shown, "FILE");
    let picked = serde_json::json!({
        "notes": notes,
        "segments": report["segments"],
        "quality": report["quality"],
    });
    let ds = fs::read_to_string(out.join("ds.csv")).unwrap();
    // A row with a field too many on file line 1 003.
    let eol = if text.contains("\r\n") {
        "\r\n"
    } else if text.contains('\r') {
        "\r"
    } else {
        "\n"
    };
    let mut lines: Vec<String> = text.split(eol).map(str::to_owned).collect();
    lines[1002].push_str(",1");
    let broken = write(&sub, "b.csv", &lines.join(eol));
    let error = stderr(&diagnose(model, &broken, &[])).replace(path(&broken), "FILE");
    (picked, ds, error)
}

#[test]
fn lf_crlf_and_cr_files_give_the_same_line_numbers_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(16, 2000, 1.0);
    let minutes: Vec<u64> = (0..2000).collect();
    let text = stamped_csv("Timestamp", &minutes, &data);
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    // A text cell on file line 1 002 (a note, a segment break, a quality row)
    // and an empty cell on line 1 501.
    lines[1001] = lines[1001].replacen(',', ",x1x,", 1);
    let cells: Vec<&str> = lines[1001].split(',').collect();
    lines[1001] = [&cells[..2], &cells[3..]].concat().join(",");
    let cells: Vec<&str> = lines[1500].split(',').collect();
    lines[1500] = [&cells[..5], &[""], &cells[6..]].concat().join(",");
    let lf = lines.join("\n") + "\n";
    let (report, ds, error) = line_numbers(dir.path(), &model, "lf", &lf);
    assert!(
        report["notes"]
            .as_str()
            .unwrap()
            .contains("line 1002, column 2"),
        "{report}"
    );
    assert_eq!(report["segments"]["data"]["used"][1]["first_line"], 1003);
    assert_eq!(report["segments"]["data"]["used"][2]["first_line"], 1502);
    // ds.csv: segment 2 from its line 1003 + 60 settling samples.
    assert!(
        ds.contains("\n1063,") && !ds.contains("\n1062,"),
        "ds.csv has file lines"
    );
    assert!(error.contains("line 1003"), "{error}");
    for (name, eol) in [("crlf", "\r\n"), ("cr", "\r")] {
        let other = lines.join(eol) + eol;
        let (r, d, e) = line_numbers(dir.path(), &model, name, &other);
        assert_eq!(r, report, "{name}");
        assert_eq!(d, ds, "{name}");
        assert_eq!(e, error, "{name}");
    }
}

#[test]
fn typed_values_that_once_panicked_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(17, 1500, 1.0);
    let minutes: Vec<u64> = (0..1500).collect();
    let text = stamped_csv("Timestamp", &minutes, &data);
    let file = write(dir.path(), "d.csv", &text);
    // A zone with a multibyte character, in --from and in a cell.
    assert_bad_input(
        &diagnose(&model, &file, &["--from", "2024-01-01T00:02:00+0€"]),
        &["--from", "+0€", "not an ISO 8601 date-time"],
    );
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[10] = lines[10].replacen(',', "+0€,", 1);
    let zoned = write(dir.path(), "z.csv", &(lines.join("\n") + "\n"));
    assert_bad_input(&diagnose(&model, &zoned, &[]), &["z.csv", "line 11", "+0€"]);
    // A settling time of 1e30 time units.
    let huge = write(
        dir.path(),
        "settle.toml",
        &model_toml("[analysis]\ntime_unit = \"min\"\nsettling_time = 1e30\n"),
    );
    assert_bad_input(
        &diagnose(&huge, &file, &[]),
        &["no usable segment", "settling"],
    );
    // Numeric stamps near 1e19: 500 gaps of 1e19 samples each are counted
    // (saturating), not overflowed.
    let plain = write(dir.path(), "plain.toml", &model_toml(""));
    let mut numbers = String::from("t,FIC-101,TIC-202,PIC-303,TI-1,AI-2\n");
    for (k, row) in data.iter().enumerate() {
        let t = if k < 1000 {
            k as f64
        } else {
            1e19 * (k - 999) as f64
        };
        numbers.push_str(&format!(
            "{t},{},{},{},{},{}\n",
            row[1], row[2], row[3], row[4], row[5]
        ));
    }
    let far = write(dir.path(), "far.csv", &numbers);
    let report = json(&diagnose(&plain, &far, &[]));
    let segments = &report["segments"]["data"];
    assert_eq!(segments["lost"]["gap_samples"], u64::MAX, "{segments}");
    assert_eq!(segments["used"].as_array().unwrap().len(), 1);
}

#[test]
fn merge_refuses_counts_that_no_shard_wrote_without_allocating_them() {
    let shard = tempfile::tempdir().unwrap();
    let run = mpm(&[
        "sweep",
        "--scenario",
        "g21-gain",
        "--magnitudes",
        "1.0",
        "--samples",
        "1000",
        "--runs",
        "2",
        "--out",
        path(shard.path()),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let counts = fs::read_to_string(shard.path().join("counts.json")).unwrap();
    let mut value: Value = serde_json::from_str(&counts).unwrap();
    value["runs"] = serde_json::json!(1_000_000_000_000_000u64);
    value["run_range"] = serde_json::json!([0, 1_000_000_000_000_000u64]);
    let forged = tempfile::tempdir().unwrap();
    fs::write(
        forged.path().join("counts.json"),
        serde_json::to_string(&value).unwrap(),
    )
    .unwrap();
    let out = mpm(&["sweep", "--merge", path(forged.path())]);
    assert_bad_input(
        &out,
        &[
            "counts.json",
            "2 runs finished",
            "not the counts of a whole shard",
        ],
    );
    // A float where a count goes is a parse error, not a number.
    let text = counts.replace("\"runs\": 2", "\"runs\": 1e15");
    assert_ne!(text, counts);
    fs::write(forged.path().join("counts.json"), text).unwrap();
    let out = mpm(&["sweep", "--merge", path(forged.path())]);
    assert_bad_input(&out, &["counts.json", "not a sweep counts file"]);
}

/// `text` with its header line replaced.
fn with_header(text: &str, header: &str) -> String {
    let (_, rest) = text.split_once('\n').unwrap();
    format!("{header}\n{rest}")
}

#[test]
fn tags_match_through_pi_paths_units_and_case_or_through_the_tags_table() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(18, 1500, 1.0);
    let minutes: Vec<u64> = (0..1500).collect();
    let text = stamped_csv("Timestamp", &minutes, &data);
    let reference = json(&diagnose(&model, &write(dir.path(), "r.csv", &text), &[]));
    let exported = with_header(
        &text,
        "Timestamp,\\\\PISRV01\\FIC-101,tic-202 [degC], PIC-303 ,TI-1,AI-2 (ppm)",
    );
    let report = json(&diagnose(
        &model,
        &write(dir.path(), "pi.csv", &exported),
        &[],
    ));
    assert_eq!(report["granger"], reference["granger"]);
    let notes = report["notes"].to_string();
    assert!(
        notes.contains("`\\\\\\\\PISRV01\\\\FIC-101` → FIC-101")
            && notes.contains("`tic-202 [degC]` → TIC-202")
            && notes.contains("`AI-2 (ppm)` → AI-2"),
        "{notes}"
    );
    // Two headers that fold to one name: an error listing both.
    let two = with_header(
        &text,
        "Timestamp,FIC-101 [t/h],TIC-202,PIC-303,TI-1,AI-2,fic-101 (kg/h)",
    );
    assert_bad_input(
        &diagnose(&model, &write(dir.path(), "two.csv", &two), &[]),
        &[
            "`FIC-101 [t/h]` (column 2)",
            "`fic-101 (kg/h)` (column 7)",
            "[tags]",
        ],
    );
    // [tags] names a column the name does not match; a wrong key is refused.
    let tagged = write(
        dir.path(),
        "tagged.toml",
        &(model_toml("[analysis]\ntime_unit = \"min\"\n")
            + "[tags]\n\"FIC-101\" = \"Feed flow\"\n\"AI-2\" = '\\\\PISRV01\\AI-2.PV'\n"),
    );
    let named = with_header(
        &text,
        "Timestamp,Feed flow,TIC-202,PIC-303,TI-1,\\\\PISRV01\\AI-2.PV",
    );
    let report = json(&diagnose(&tagged, &write(dir.path(), "n.csv", &named), &[]));
    assert_eq!(report["granger"], reference["granger"]);
    assert_bad_input(
        &diagnose(&tagged, &write(dir.path(), "r2.csv", &text), &[]),
        &["no column `Feed flow`", "[tags] FIC-101"],
    );
    let wrong = write(
        dir.path(),
        "wrong.toml",
        &(model_toml("") + "[tags]\n\"FIC-102\" = \"x\"\n"),
    );
    assert_bad_input(
        &diagnose(&wrong, &write(dir.path(), "w.csv", &text), &[]),
        &["tags.FIC-102", "not a name of the model"],
    );
}

#[test]
fn a_baseline_from_another_month_is_read_with_its_own_window_and_format() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let march: Vec<u64> = (0..2000).collect();
    let data = write(
        dir.path(),
        "march.csv",
        &stamped_csv("Timestamp", &march, &rows(19, 2000, 1.0)),
    );
    // The baseline: May, `;`-separated, its time column named `Date`.
    let may: Vec<u64> = (0..1800).map(|k| 61 * 1440 + k).collect();
    let baseline = write(
        dir.path(),
        "may.csv",
        &stamped_csv("Date", &may, &rows(20, 1800, 1.0)).replace(',', ";"),
    );
    let window = [
        "--from",
        "2026-03-01 02:00:00",
        "--to",
        "2026-03-02 06:00:00",
        "--time-column",
        "Timestamp",
        "--delimiter",
        ",",
    ];
    let out = diagnose(
        &model,
        &data,
        &[&window[..], &["--baseline", path(&baseline)]].concat(),
    );
    let report = json(&out);
    assert_eq!(report["segments"]["data"]["rows"], 28 * 60 + 1);
    assert_eq!(report["segments"]["baseline"]["rows"], 1800);
    // The baseline's own window.
    let out = diagnose(
        &model,
        &data,
        &[
            &window[..],
            &[
                "--baseline",
                path(&baseline),
                "--baseline-from",
                "2026-05-01 05:00:00",
            ],
        ]
        .concat(),
    );
    let report = json(&out);
    assert_eq!(report["segments"]["baseline"]["rows"], 1800 - 300);
    // Outside the baseline: its own flag is named.
    let out = diagnose(
        &model,
        &data,
        &[
            "--baseline",
            path(&baseline),
            "--baseline-to",
            "2026-04-01 00:00:00",
        ],
    );
    assert_bad_input(
        &out,
        &[
            "may.csv",
            "no data rows in the --baseline-from/--baseline-to window",
        ],
    );
    assert_bad_input(
        &diagnose(&model, &data, &["--baseline-from", "2026-05-01 05:00:00"]),
        &["need --baseline"],
    );
}

#[test]
fn a_semicolon_file_with_decimal_commas_reads_the_same_as_the_comma_file() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(21, 1500, 1.0);
    let minutes: Vec<u64> = (0..1500).collect();
    let text = stamped_csv("Timestamp", &minutes, &data);
    let reference = json(&diagnose(&model, &write(dir.path(), "c.csv", &text), &[]));
    let european = text.replace(',', ";").replace('.', ",");
    let report = json(&diagnose(
        &model,
        &write(dir.path(), "e.csv", &european),
        &[],
    ));
    assert_eq!(report["granger"], reference["granger"]);
    assert_eq!(report["segments"], reference["segments"]);
    assert!(
        report["notes"]
            .to_string()
            .contains("read with a decimal comma")
    );
    // Tab-separated with decimal commas: --decimal-comma.
    let tabbed = text.replace(',', "\t").replace('.', ",");
    let file = write(dir.path(), "t.csv", &tabbed);
    assert_bad_input(
        &diagnose(&model, &file, &[]),
        &["t.csv", "line 2", "--decimal-comma"],
    );
    let report = json(&diagnose(&model, &file, &["--decimal-comma"]));
    assert_eq!(report["granger"], reference["granger"]);
}

/// With a decimal comma a point is a thousands separator or a mixed export:
/// `3.045` in a `;` file of `12,5` cells is refused naming both cells, and so
/// is a point under --decimal-comma; a `;` file whose numbers all have points
/// reads them as the comma file does.
#[test]
fn a_point_in_a_decimal_comma_file_is_refused_naming_the_cell() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(23, 1500, 1.0);
    let minutes: Vec<u64> = (0..1500).collect();
    let text = stamped_csv("Timestamp", &minutes, &data);
    let reference = json(&diagnose(&model, &write(dir.path(), "c.csv", &text), &[]));
    let with_point = |lines: String, delimiter: char| -> String {
        let mut lines: Vec<String> = lines.lines().map(str::to_owned).collect();
        let mut fields: Vec<String> = lines[4].split(delimiter).map(str::to_owned).collect();
        fields[2] = "3.045".to_owned();
        lines[4] = fields.join(&delimiter.to_string());
        lines.join("\n") + "\n"
    };
    let european = text.replace(',', ";").replace('.', ",");
    let mixed = write(dir.path(), "mixed.csv", &with_point(european, ';'));
    assert_bad_input(
        &diagnose(&model, &mixed, &[]),
        &[
            "mixed.csv",
            "line 5, column 3",
            "`3.045`",
            "line 2, column 2",
            "decimal comma",
        ],
    );
    let tabbed = text.replace(',', "\t").replace('.', ",");
    let flagged = write(dir.path(), "tab.csv", &with_point(tabbed, '\t'));
    assert_bad_input(
        &diagnose(&model, &flagged, &["--decimal-comma"]),
        &[
            "tab.csv",
            "line 5, column 3",
            "`3.045`",
            "--decimal-comma was given",
        ],
    );
    let points = write(dir.path(), "points.csv", &text.replace(',', ";"));
    let report = json(&diagnose(&model, &points, &[]));
    assert_eq!(report["granger"], reference["granger"]);
}

#[test]
fn a_truncated_last_line_or_a_footer_is_left_out_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let model = minute_model(dir.path());
    let data = rows(22, 1500, 1.0);
    let minutes: Vec<u64> = (0..1500).collect();
    let text = stamped_csv("Timestamp", &minutes, &data);
    let reference = json(&diagnose(&model, &write(dir.path(), "c.csv", &text), &[]));
    let footer = format!("{text}End of export\r\n");
    let report = json(&diagnose(&model, &write(dir.path(), "f.csv", &footer), &[]));
    assert_eq!(report["granger"], reference["granger"]);
    let notes = report["notes"].to_string();
    assert!(
        notes.contains("line 1502, the last line (`End of export`)") && notes.contains("footer"),
        "{notes}"
    );
    // Cut after the third field of the last row (no line end): left out.
    let start = text[..text.len() - 1].rfind('\n').unwrap() + 1;
    let kept: Vec<&str> = text[start..].split(',').take(3).collect();
    let cut = format!("{}{}", &text[..start], kept.join(","));
    let report = json(&diagnose(&model, &write(dir.path(), "t.csv", &cut), &[]));
    assert_eq!(report["segments"]["data"]["rows"], 1499);
    assert!(
        report["notes"]
            .to_string()
            .contains("line 1501, the last line")
    );
    // The same fault before the last line is still an error naming it.
    let mut lines: Vec<&str> = text.lines().collect();
    lines.insert(700, "End of export");
    let inside = write(dir.path(), "i.csv", &(lines.join("\n") + "\n"));
    assert_bad_input(
        &diagnose(&model, &inside, &[]),
        &["i.csv", "line 701", "1 fields"],
    );
}
