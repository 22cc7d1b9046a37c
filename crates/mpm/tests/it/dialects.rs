//! Historian exports as they come (issue 22), the dialects: thousands
//! separators in quoted fields, UTF-16 and byte-order marks, extra header rows
//! (units, descriptions), and `--out` into a folder used before. The files are
//! generated here from the plant-shaped rows of `historian.rs`; each is compared
//! with the plain UTF-8 CSV of the same numbers.

use std::fs;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::historian::{csv, model_toml, rows};
use crate::{assert_bad_input, mpm, path, stderr, stdout};

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    fs::write(&p, bytes).unwrap();
    p
}

fn diagnose(model: &Path, data: &Path, extra: &[&str]) -> std::process::Output {
    crate::diagnose_files(model, data, extra)
}

/// The JSON report of a successful run, with the data file's name replaced by
/// `FILE` wherever it appears (notes, `files`).
fn report(model: &Path, data: &Path, extra: &[&str]) -> Value {
    let out = diagnose(model, data, extra);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out).replace(path(data), "FILE");
    let mut value: Value = serde_json::from_str(&text).unwrap();
    value["version"] = Value::Null;
    value
}

/// Data with values over a thousand (two inputs and an output shifted), so
/// that thousands separators can be written: `[t, u…, y…]` per row.
fn large_rows(seed: u64, count: usize) -> Vec<[f64; 6]> {
    let mut data = rows(seed, count, 1.6);
    for row in &mut data {
        row[1] += 3000.0;
        row[2] += 1_234_000.0;
        row[4] += 1000.0;
    }
    data
}

/// `number` (as Rust writes it: no exponent) with `separator` between groups of
/// three digits of its whole part and `decimal` as its decimal mark.
fn grouped(number: &str, separator: &str, decimal: &str) -> String {
    let (sign, body) = match number.strip_prefix('-') {
        Some(rest) => ("-", rest),
        None => ("", number),
    };
    let (whole, fraction) = body
        .split_once('.')
        .map_or((body, None), |(w, f)| (w, Some(f)));
    let mut groups = Vec::new();
    let mut end = whole.len();
    while end > 3 {
        groups.push(&whole[end - 3..end]);
        end -= 3;
    }
    groups.push(&whole[..end]);
    groups.reverse();
    let mut text = format!("{sign}{}", groups.join(separator));
    if let Some(fraction) = fraction {
        text.push_str(decimal);
        text.push_str(fraction);
    }
    text
}

/// The CSV of `data` with every value quoted and grouped, `delimiter` between
/// fields.
fn grouped_csv(data: &[[f64; 6]], delimiter: &str, separator: &str, decimal: &str) -> String {
    let plain = csv(data, ',');
    let mut lines = plain.lines();
    let header = lines.next().unwrap().replace(',', delimiter);
    let mut text = header + "\n";
    for line in lines {
        // The time column stays as it is: a stamp is no model value.
        let (time, values) = line.split_once(',').unwrap();
        let cells: Vec<String> = std::iter::once(time.to_owned())
            .chain(
                values
                    .split(',')
                    .map(|cell| format!("\"{}\"", grouped(cell, separator, decimal))),
            )
            .collect();
        text.push_str(&cells.join(delimiter));
        text.push('\n');
    }
    text
}

/// Everything of a report but its notes.
fn without_notes(report: &Value) -> Value {
    let mut value = report.clone();
    value["notes"] = Value::Null;
    value
}

#[test]
fn quoted_thousands_separators_read_the_same_as_plain_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", model_toml(""));
    let data = large_rows(31, 1500);
    let reference = report(
        &model,
        &write(dir.path(), "plain.csv", csv(&data, ',')),
        &[],
    );
    assert!(
        reference["granger"]
            .as_array()
            .is_some_and(|g| !g.is_empty())
    );
    for (name, text, extra) in [
        ("comma.csv", grouped_csv(&data, ",", ",", "."), &[][..]),
        ("semicolon.csv", grouped_csv(&data, ";", ".", ","), &[]),
        ("space.csv", grouped_csv(&data, ",", " ", "."), &[]),
        ("nnbsp.csv", grouped_csv(&data, ",", "\u{202f}", "."), &[]),
        (
            "tab.csv",
            grouped_csv(&data, "\t", "\u{a0}", ","),
            &["--decimal-comma"],
        ),
    ] {
        assert!(
            text.contains("1,234,") || !name.starts_with("comma"),
            "{text:.300}"
        );
        let read = report(&model, &write(dir.path(), name, &text), extra);
        assert_eq!(without_notes(&read), without_notes(&reference), "{name}");
        let notes = read["notes"].to_string();
        // FIC-101, TIC-202 and TI-1 in every row: 3 × 1500 cells.
        assert!(
            notes.contains("4500 quoted cells read with thousands separators (the first: line 2, column 2 (`FIC-101`)"),
            "{name}: {notes}"
        );
    }
}

/// `line` with its field `column` (0-based) replaced by `cell`; the fields of
/// `line` are separated by `,` outside quotes.
fn with_cell(line: &str, column: usize, cell: &str) -> String {
    let mut fields: Vec<String> = Vec::new();
    let mut quoted = false;
    let mut field = String::new();
    for c in line.chars() {
        if c == '"' {
            quoted = !quoted;
        }
        if c == ',' && !quoted {
            fields.push(std::mem::take(&mut field));
        } else {
            field.push(c);
        }
    }
    fields.push(field);
    fields[column] = cell.to_owned();
    fields.join(",")
}

#[test]
fn a_malformed_or_ambiguous_grouping_is_named_by_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", model_toml(""));
    let data = large_rows(32, 1500);
    let text = grouped_csv(&data, ",", ",", ".");
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    // File line 701, column 5 (TI-1): a group of two digits; a text cell.
    lines[700] = with_cell(&lines[700], 4, "\"1,00,1.5\"");
    let file = write(dir.path(), "malformed.csv", lines.join("\n") + "\n");
    let read = report(&model, &file, &[]);
    let notes = read["notes"].to_string();
    assert!(
        notes.contains("1 cells are text")
            && notes.contains("line 701, column 5 (`TI-1`): `1,00,1.5`"),
        "{notes}"
    );
    assert_eq!(read["quality"][0]["first_line"], 701, "{}", read["quality"]);
    // Unquoted, `1 234.5` is text: the grouping is read in quoted fields only.
    let mut lines: Vec<String> = csv(&data, ',').lines().map(str::to_owned).collect();
    lines[10] = lines[10].replacen(",3", ",3 ", 1);
    let unquoted = write(dir.path(), "unquoted.csv", lines.join("\n") + "\n");
    let notes = report(&model, &unquoted, &[])["notes"].to_string();
    assert!(
        notes.contains("line 11, column 2 (`FIC-101`): `3 0"),
        "{notes}"
    );
    // `"3,498"` beside decimal points: 3498 or 3.498? An error naming the cell.
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[99] = with_cell(&lines[99], 1, "\"3,498\"");
    let ambiguous = write(dir.path(), "ambiguous.csv", lines.join("\n") + "\n");
    assert_bad_input(
        &diagnose(&model, &ambiguous, &[]),
        &[
            "ambiguous.csv",
            "line 100, column 2 (`FIC-101`)",
            "`3,498`",
            "thousands separator",
        ],
    );
}

/// `text` as UTF-16 with its byte-order mark.
fn utf16(text: &str, big_endian: bool) -> Vec<u8> {
    let mark: &[u8] = if big_endian {
        &[0xFE, 0xFF]
    } else {
        &[0xFF, 0xFE]
    };
    let mut bytes = mark.to_vec();
    for unit in text.encode_utf16() {
        bytes.extend(if big_endian {
            unit.to_be_bytes()
        } else {
            unit.to_le_bytes()
        });
    }
    bytes
}

#[test]
fn utf16_and_a_utf8_byte_order_mark_read_to_the_same_report() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", model_toml(""));
    // A unit suffix with a non-ASCII character, CRLF line ends, a text cell on
    // file line 301: the notes name the same line in every encoding.
    let text = csv(&rows(33, 1500, 1.6), ',').replacen("TI-1", "TI-1 [°C]", 1);
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[300] = lines[300].replacen(',', ",Störung,", 1);
    let cells: Vec<&str> = lines[300].split(',').collect();
    lines[300] = [&cells[..2], &cells[3..]].concat().join(",");
    let text = lines.join("\r\n") + "\r\n";
    let reference = report(&model, &write(dir.path(), "utf8.csv", &text), &[]);
    let notes = reference["notes"].to_string();
    assert!(
        notes.contains("line 301, column 2 (`FIC-101`): `Störung`"),
        "{notes}"
    );
    assert!(notes.contains("`TI-1 [°C]` → TI-1"), "{notes}");
    for (name, bytes) in [
        ("le.csv", utf16(&text, false)),
        ("be.csv", utf16(&text, true)),
        ("bom.csv", [&[0xEF, 0xBB, 0xBF], text.as_bytes()].concat()),
    ] {
        assert_eq!(
            report(&model, &write(dir.path(), name, bytes), &[]),
            reference,
            "{name}"
        );
    }
}

#[test]
fn bytes_that_are_not_utf8_are_refused_naming_offset_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", model_toml(""));
    let text = csv(&rows(34, 1500, 1.6), ',');
    // Windows-1252 `°` in a header (line 1), and `ö` in a cell on line 701.
    let header = text.replacen("TI-1", "TI-1 [\u{0}C]", 1).into_bytes();
    let at = header.iter().position(|&b| b == 0).unwrap();
    let mut latin = header.clone();
    latin[at] = 0xB0;
    let file = write(dir.path(), "latin.csv", &latin);
    assert_bad_input(
        &diagnose(&model, &file, &[]),
        &[
            "latin.csv",
            &format!("byte {at} (line 1) is 0xB0"),
            "not UTF-8",
            "export the file as UTF-8",
        ],
    );
    let offset: usize = text.lines().take(700).map(|l| l.len() + 1).sum::<usize>() + 2;
    let mut cell = text.into_bytes();
    cell[offset] = 0xF6;
    let file = write(dir.path(), "cell.csv", &cell);
    assert_bad_input(
        &diagnose(&model, &file, &[]),
        &["cell.csv", &format!("byte {offset} (line 701) is 0xF6")],
    );
    // UTF-16 without its byte-order mark: refused, not read as NUL-laden text.
    let bare = utf16("t,FIC-101\n1,2\n", false)[2..].to_vec();
    assert_bad_input(
        &diagnose(&model, &write(dir.path(), "bare.csv", bare), &[]),
        &["bare.csv", "NUL byte", "byte-order mark"],
    );
}

/// `text` with `rows` inserted after its header line.
fn with_rows_under_header(text: &str, rows: &[&str]) -> String {
    let (header, rest) = text.split_once('\n').unwrap();
    format!("{header}\n{}\n{rest}", rows.join("\n"))
}

/// `report` with every `first_line`/`last_line` of its segments and quality
/// rows moved by `shift`.
fn lines_moved(report: &Value, shift: i64) -> Value {
    fn walk(value: &mut Value, shift: i64) {
        match value {
            Value::Object(map) => {
                for (key, v) in map.iter_mut() {
                    if key.ends_with("_line") {
                        if let Some(line) = v.as_i64() {
                            *v = Value::from(line + shift);
                        }
                    } else {
                        walk(v, shift);
                    }
                }
            }
            Value::Array(items) => items.iter_mut().for_each(|v| walk(v, shift)),
            _ => {}
        }
    }
    let mut value = report.clone();
    walk(&mut value, shift);
    value
}

#[test]
fn a_units_row_and_a_description_row_are_skipped_and_lines_stay_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", model_toml(""));
    let text = csv(&rows(35, 1500, 1.6), ',');
    // A text cell in data row 600 (file line 601 here, 603 below the two rows).
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[600] = with_cell(&lines[600], 3, "Störung");
    let text = lines.join("\n") + "\n";
    let reference = report(&model, &write(dir.path(), "plain.csv", &text), &[]);
    assert_eq!(reference["quality"][0]["first_line"], 601);
    let extra = [
        "Time,Feed flow,Top temperature,Pressure,Tray 1 temperature,Analyzer 2",
        "s,t/h,degC,bar,degC,%",
    ];
    let units = with_rows_under_header(&text, &extra);
    let file = write(dir.path(), "units.csv", &units);
    let read = report(&model, &file, &[]);
    let mut expected = lines_moved(&without_notes(&reference), 2);
    expected["notes"] = Value::Null;
    assert_eq!(without_notes(&read), expected);
    let notes = read["notes"].to_string();
    assert!(
        notes.contains("lines 2–3 are extra header rows, skipped (no number in any model column")
            && notes.contains("line 3: `s,t/h,degC,bar,degC,%`")
            && notes.contains("line 603, column 4 (`PIC-303`): `Störung`"),
        "{notes}"
    );
    // --header-rows 2 says so; --header-rows 1 reads the units row as data.
    let counted = report(&model, &file, &["--header-rows", "2"]);
    assert_eq!(without_notes(&counted), expected);
    assert!(
        counted["notes"]
            .to_string()
            .contains("skipped (--header-rows 2)")
    );
    assert_bad_input(
        &diagnose(&model, &file, &["--header-rows", "1"]),
        &["units.csv", "line 3"],
    );
    // A short units row (fewer fields than the header): an error that points
    // to --header-rows, which skips it.
    let short = with_rows_under_header(&text, &[",t/h,degC"]);
    let file = write(dir.path(), "short.csv", &short);
    assert_bad_input(
        &diagnose(&model, &file, &[]),
        &["short.csv", "line 2: 3 fields", "--header-rows N"],
    );
    let read = report(&model, &file, &["--header-rows", "1"]);
    assert_eq!(
        without_notes(&read),
        lines_moved(&without_notes(&reference), 1)
    );
    // An error after them names the file's line: a row with a field too many.
    let mut lines: Vec<String> = units.lines().map(str::to_owned).collect();
    lines[899].push_str(",1");
    let broken = write(dir.path(), "broken.csv", lines.join("\n") + "\n");
    assert_bad_input(
        &diagnose(&model, &broken, &[]),
        &["broken.csv", "line 900", "7 fields"],
    );
    // Past the first data row, a short or long row is no header row.
    let error = stderr(&diagnose(&model, &broken, &[]));
    assert!(!error.contains("--header-rows"), "{error}");
    // A first row with a stamp is data, whatever its cells: not skipped.
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[1] = "0,x,y,z,w,v".to_owned();
    let read = report(
        &model,
        &write(dir.path(), "data.csv", lines.join("\n") + "\n"),
        &[],
    );
    assert!(!read["notes"].to_string().contains("header row"));
    assert_eq!(read["quality"][0]["first_line"], 2);
}

#[test]
fn a_second_run_into_one_out_folder_removes_only_the_first_runs_files_it_does_not_write() {
    let dir = tempfile::tempdir().unwrap();
    let model = write(dir.path(), "model.toml", model_toml(""));
    let data = write(dir.path(), "data.csv", csv(&rows(36, 1500, 1.6), ','));
    let healthy = write(dir.path(), "healthy.csv", csv(&rows(37, 1500, 1.0), ','));
    let out = dir.path().join("out");
    let first = report(
        &model,
        &data,
        &["--baseline", path(&healthy), "--out", path(&out)],
    );
    let written = &first["files"]["written"];
    assert_eq!(written["removed"], serde_json::json!([]));
    let names: Vec<&str> = written["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    // Six pairs × two charts × SVG and PNG, the Wald chart, ds, baseline ds, reports.
    for name in [
        "G13-TI-1-PIC-303-variance.svg",
        "G23-AI-2-PIC-303-coefficients.png",
        "wald.svg",
        "ds.csv",
        "baseline-ds.csv",
        "report.json",
        "report.txt",
    ] {
        assert!(names.contains(&name), "{name}: {names:?}");
    }
    let mut on_disk: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n != "mpm-manifest.txt")
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = names.iter().map(|n| (*n).to_owned()).collect();
    listed.sort();
    assert_eq!(on_disk, listed, "the report lists every file written");
    let saved = fs::read_to_string(out.join("report.json")).unwrap();
    assert_eq!(
        serde_json::from_str::<Value>(&saved).unwrap()["files"]["written"]["files"],
        written["files"]
    );
    // A user's own file, and one named like a chart mpm never wrote.
    fs::write(out.join("my-notes.txt"), "mine").unwrap();
    fs::write(out.join("G99-x-y-variance.svg"), "mine").unwrap();
    // Second run: PIC-303 constant (its pairs untested, their charts not
    // written), no baseline.
    let mut stuck = rows(36, 1500, 1.6);
    stuck.iter_mut().for_each(|r| r[3] = 3.5);
    let data = write(dir.path(), "stuck.csv", csv(&stuck, ','));
    let second = report(&model, &data, &["--out", path(&out)]);
    let removed = second["files"]["written"]["removed"]
        .as_array()
        .unwrap()
        .clone();
    let removed: Vec<&str> = removed.iter().map(|f| f.as_str().unwrap()).collect();
    assert!(removed.contains(&"baseline-ds.csv"), "{removed:?}");
    assert!(
        removed.contains(&"G13-TI-1-PIC-303-variance.svg"),
        "{removed:?}"
    );
    // Exactly the first run's files that the second did not write.
    let again = second["files"]["written"]["files"].as_array().unwrap();
    let expected: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| !again.iter().any(|a| a == n))
        .collect();
    assert_eq!(removed, expected);
    // Two pairs × two charts × SVG and PNG.
    let pic_charts = removed.iter().filter(|n| n.contains("PIC-303")).count();
    assert_eq!(pic_charts, 2 * 2 * 2, "{removed:?}");
    for name in &removed {
        assert!(!out.join(name).exists(), "{name}");
    }
    assert!(!out.join("baseline-ds.csv").exists());
    assert!(!out.join("G23-AI-2-PIC-303-coefficients.png").exists());
    assert!(out.join("G11-TI-1-FIC-101-variance.svg").exists());
    assert_eq!(
        fs::read_to_string(out.join("my-notes.txt")).unwrap(),
        "mine"
    );
    assert_eq!(
        fs::read_to_string(out.join("G99-x-y-variance.svg")).unwrap(),
        "mine"
    );
    // The text report says what was written and removed.
    let text = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data),
        "--out",
        path(&out),
    ]);
    let shown = stdout(&text);
    assert!(
        shown.contains(&format!("written to {}: ", path(&out))),
        "{shown}"
    );
    assert!(
        !shown.contains("removed from"),
        "nothing left to remove: {shown}"
    );
    // Without --out, the report has no `written` key.
    assert!(report(&model, &data, &[])["files"].get("written").is_none());
}

#[test]
fn a_second_run_of_other_scenarios_into_one_folder_removes_the_first_ones_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let run = |scenario: &str| {
        let done = mpm(&["run", scenario, "--samples", "1500", "--out", path(&out)]);
        assert!(done.status.success(), "{}", stderr(&done));
    };
    run("siso-dither");
    assert!(out.join("siso-dither.csv").is_file());
    fs::write(out.join("siso-dither-notes.txt"), "mine").unwrap();
    run("wood-berry-g21-gain");
    let left: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with("siso-dither"))
        .collect();
    assert_eq!(left, ["siso-dither-notes.txt"]);
    assert!(out.join("wood-berry-g21-gain.json").is_file());
    let manifest = fs::read_to_string(out.join("mpm-manifest.txt")).unwrap();
    assert!(
        manifest
            .lines()
            .any(|l| l == "wood-berry-g21-gain-wald.svg"),
        "{manifest}"
    );
    assert!(!manifest.contains("siso-dither"), "{manifest}");
}
