//! Workbooks read as the CSV (issue 22): the historian example written here
//! as an `.xlsx` (`rust_xlsxwriter`) and an `.ods` (by hand through `zip`), and
//! committed as an `.xls` (`tests/data/make-xls.py`) — its stamps as date cells,
//! its sentinel as a number, its status strings as text, its empty cells empty
//! — gives the CSV's report; a sheet is chosen by `--sheet`; errors name the
//! sheet's rows as lines, and a broken workbook the file.

use std::fs;
use std::path::{Path, PathBuf};

use rust_xlsxwriter::{ExcelDateTime, Format, Workbook};
use serde_json::Value;

use crate::{assert_bad_input, diagnose_files, path, stderr, stdout};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/historian")
        .join(name)
}

/// An ISO 8601 UTC stamp of the example (`2024-01-01T00:01:00Z`) as an Excel
/// date-time.
fn excel_stamp(text: &str) -> ExcelDateTime {
    let field = |range: std::ops::Range<usize>| text[range].parse::<u16>().unwrap();
    ExcelDateTime::from_ymd(field(0..4), field(5..7) as u8, field(8..10) as u8)
        .unwrap()
        .and_hms(field(11..13), field(14..16) as u8, field(17..19))
        .unwrap()
}

/// The sheets of `csv_files` (name, CSV text) as one workbook at `target`: a
/// cell that parses as a number is a number cell, the time column a date
/// cell, anything else text; an empty cell is not written.
fn workbook(target: &Path, sheets: &[(&str, &str)]) {
    let mut book = Workbook::new();
    let date = Format::new().set_num_format("yyyy-mm-dd hh:mm:ss");
    for (name, csv) in sheets {
        let sheet = book.add_worksheet();
        sheet.set_name(*name).unwrap();
        for (row, line) in (0u32..).zip(csv.lines()) {
            for (column, cell) in (0u16..).zip(line.split(',')) {
                if cell.is_empty() {
                } else if row > 0 && column == 0 {
                    sheet
                        .write_datetime_with_format(row, column, excel_stamp(cell), &date)
                        .unwrap();
                } else if let Ok(number) = cell.parse::<f64>() {
                    sheet.write_number(row, column, number).unwrap();
                } else {
                    sheet.write_string(row, column, cell).unwrap();
                }
            }
        }
    }
    book.save(target).unwrap();
}

/// `csv_text` as a one-sheet OpenDocument spreadsheet at `target`, written by
/// hand (the zip of `mimetype`, the manifest and `content.xml`, as LibreOffice
/// writes them): the time column as date cells, numbers as float cells,
/// anything else as text, empty cells empty.
fn ods(target: &Path, sheet: &str, csv_text: &str) {
    use std::io::Write;
    let escape = |t: &str| {
        t.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut rows = String::new();
    for (row, line) in csv_text.lines().enumerate() {
        rows.push_str("<table:table-row>");
        for (column, cell) in line.split(',').enumerate() {
            if cell.is_empty() {
                rows.push_str("<table:table-cell/>");
            } else if row > 0 && column == 0 {
                let stamp = cell.trim_end_matches('Z');
                rows.push_str(&format!(
                    "<table:table-cell office:value-type=\"date\" office:date-value=\"{stamp}\">\
                     <text:p>{stamp}</text:p></table:table-cell>"
                ));
            } else if let Ok(number) = cell.parse::<f64>() {
                rows.push_str(&format!(
                    "<table:table-cell office:value-type=\"float\" office:value=\"{number:?}\">\
                     <text:p>{cell}</text:p></table:table-cell>"
                ));
            } else {
                rows.push_str(&format!(
                    "<table:table-cell office:value-type=\"string\"><text:p>{}</text:p>\
                     </table:table-cell>",
                    escape(cell)
                ));
            }
        }
        rows.push_str("</table:table-row>");
    }
    let content = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\
         <office:document-content \
         xmlns:office=\"urn:oasis:names:tc:opendocument:xmlns:office:1.0\" \
         xmlns:table=\"urn:oasis:names:tc:opendocument:xmlns:table:1.0\" \
         xmlns:text=\"urn:oasis:names:tc:opendocument:xmlns:text:1.0\" office:version=\"1.2\">\
         <office:body><office:spreadsheet><table:table table:name=\"{sheet}\">{rows}\
         </table:table></office:spreadsheet></office:body></office:document-content>"
    );
    let manifest = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\
         <manifest:manifest xmlns:manifest=\"urn:oasis:names:tc:opendocument:xmlns:manifest:1.0\" \
         manifest:version=\"1.2\">\
         <manifest:file-entry manifest:full-path=\"/\" \
         manifest:media-type=\"application/vnd.oasis.opendocument.spreadsheet\"/>\
         <manifest:file-entry manifest:full-path=\"content.xml\" manifest:media-type=\"text/xml\"/>\
         </manifest:manifest>";
    let mut zip = zip::ZipWriter::new(fs::File::create(target).unwrap());
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("mimetype", stored).unwrap();
    zip.write_all(b"application/vnd.oasis.opendocument.spreadsheet")
        .unwrap();
    zip.start_file("META-INF/manifest.xml", deflated).unwrap();
    zip.write_all(manifest.as_bytes()).unwrap();
    zip.start_file("content.xml", deflated).unwrap();
    zip.write_all(content.as_bytes()).unwrap();
    zip.finish().unwrap();
}

/// The JSON report with the file names (`files`, and `DATA`, `BASELINE` in
/// the notes), the version and the stamps' `Z` (date cells carry no offset;
/// UTC either way) taken out.
fn report(model: &Path, data: &Path, baseline: Option<&Path>, extra: &[&str]) -> Value {
    let mut args = extra.to_vec();
    if let Some(baseline) = baseline {
        args.extend(["--baseline", path(baseline)]);
    }
    let out = diagnose_files(model, data, &args);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut text = stdout(&out).replace(path(data), "DATA");
    if let Some(baseline) = baseline {
        text = text.replace(path(baseline), "BASELINE");
    }
    let text = text.replace(":00Z\"", ":00\"");
    let mut value: Value = serde_json::from_str(&text).unwrap();
    value["version"] = Value::Null;
    value["files"] = Value::Null;
    value
}

/// `from_sheet` is `from_csv` (the first differing line shown), and not
/// because both are empty: the example's answer, its bad cells by their rows.
fn assert_same_report(from_sheet: &Value, from_csv: &Value) {
    let pretty = |value: &Value| serde_json::to_string_pretty(value).unwrap();
    let (csv_text, sheet_text) = (pretty(from_csv), pretty(from_sheet));
    let first_difference = csv_text
        .lines()
        .zip(sheet_text.lines())
        .enumerate()
        .find(|(_, (a, b))| a != b);
    assert_eq!(first_difference, None);
    assert_eq!(from_sheet, from_csv);
    assert_eq!(
        from_sheet["located"]["granger"],
        serde_json::json!([[1, 1]])
    );
    assert_eq!(from_sheet["quality"].as_array().unwrap().len(), 6);
}

#[test]
fn the_historian_example_as_xlsx_gives_the_csvs_report() {
    let dir = tempfile::tempdir().unwrap();
    let data_csv = fs::read_to_string(example("unit-7.csv")).unwrap();
    let baseline_csv = fs::read_to_string(example("unit-7-healthy.csv")).unwrap();
    let data = dir.path().join("unit-7.xlsx");
    workbook(&data, &[("unit-7", &data_csv)]);
    let baseline = dir.path().join("Unit-7-Healthy.XLSX");
    workbook(
        &baseline,
        &[("Notes", "exported by hand"), ("Data", &baseline_csv)],
    );
    let model = example("model.toml");

    let from_csv = report(
        &model,
        &example("unit-7.csv"),
        Some(&example("unit-7-healthy.csv")),
        &[],
    );
    let from_xlsx = report(
        &model,
        &data,
        Some(&baseline),
        &["--baseline-sheet", "Data"],
    );
    assert_same_report(&from_xlsx, &from_csv);
    assert_eq!(
        from_xlsx["segments"]["data"]["used"][0]["first_stamp"],
        "2024-01-01T00:00:00"
    );
}

#[test]
fn the_historian_example_as_ods_gives_the_csvs_report() {
    let dir = tempfile::tempdir().unwrap();
    let data_csv = fs::read_to_string(example("unit-7.csv")).unwrap();
    let baseline_csv = fs::read_to_string(example("unit-7-healthy.csv")).unwrap();
    let data = dir.path().join("unit-7.ods");
    ods(&data, "unit-7", &data_csv);
    let baseline = dir.path().join("unit-7-healthy.ods");
    ods(&baseline, "Data", &baseline_csv);
    let model = example("model.toml");
    let from_csv = report(
        &model,
        &example("unit-7.csv"),
        Some(&example("unit-7-healthy.csv")),
        &[],
    );
    let from_ods = report(&model, &data, Some(&baseline), &[]);
    assert_same_report(&from_ods, &from_csv);
}

#[test]
fn the_historian_example_as_xls_gives_the_csvs_report() {
    // A legacy (BIFF) workbook: committed, made by `tests/data/make-xls.py`.
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/unit-7.xls");
    let model = example("model.toml");
    let baseline = example("unit-7-healthy.csv");
    let from_csv = report(&model, &example("unit-7.csv"), Some(&baseline), &[]);
    let from_xls = report(&model, &data, Some(&baseline), &[]);
    assert_same_report(&from_xls, &from_csv);
}

#[test]
fn a_sheet_is_chosen_by_name_and_an_unknown_one_lists_them() {
    let dir = tempfile::tempdir().unwrap();
    let csv = fs::read_to_string(example("unit-7-healthy.csv")).unwrap();
    let data = dir.path().join("two.xlsx");
    workbook(&data, &[("Notes", "exported by hand"), ("Data", &csv)]);
    let model = example("model.toml");
    let first = diagnose_files(&model, &data, &[]);
    assert_bad_input(&first, &["two.xlsx", "no column"]);
    let chosen = report(&model, &data, None, &["--sheet", "data"]);
    assert_eq!(chosen["segments"]["data"]["rows"], 3000);
    let unknown = diagnose_files(&model, &data, &["--sheet", "Daten"]);
    assert_bad_input(
        &unknown,
        &["two.xlsx: no worksheet `Daten`", "`Notes`, `Data`"],
    );
    let csv_file = example("unit-7.csv");
    let on_csv = diagnose_files(&model, &csv_file, &["--sheet", "Data"]);
    assert_bad_input(&on_csv, &["unit-7.csv: sheet `Data` asked for"]);
}

#[test]
fn an_error_names_the_sheet_row_and_a_broken_workbook_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let csv = fs::read_to_string(example("unit-7-healthy.csv")).unwrap();
    // Row 41 of the sheet (line 41 of the CSV) gets row 40's stamp.
    let mut lines: Vec<String> = csv.lines().map(str::to_owned).collect();
    let stamp = lines[39].split(',').next().unwrap().to_owned();
    let rest = lines[40].split_once(',').unwrap().1.to_owned();
    lines[40] = format!("{stamp},{rest}");
    let data = dir.path().join("repeat.xlsx");
    workbook(&data, &[("Data", &lines.join("\n"))]);
    let model = example("model.toml");
    let out = diagnose_files(&model, &data, &[]);
    assert_bad_input(
        &out,
        &["repeat.xlsx: lines 40 and 41 have the same time stamp"],
    );

    let bytes = fs::read(&data).unwrap();
    let broken = dir.path().join("broken.xlsx");
    fs::write(&broken, &bytes[..bytes.len() / 3]).unwrap();
    let out = diagnose_files(&model, &broken, &[]);
    assert_bad_input(&out, &["broken.xlsx: cannot read the workbook"]);
}

/// A workbook's numeric cells are numbers: `--delimiter` does not apply (an
/// error naming the file), and under `--decimal-comma` their decimal points are
/// no decimal-mark question (the same report as without the flag).
#[test]
fn a_workbook_takes_no_delimiter_and_its_numbers_no_decimal_mark() {
    let dir = tempfile::tempdir().unwrap();
    let csv = fs::read_to_string(example("unit-7-healthy.csv")).unwrap();
    let data = dir.path().join("plant.xlsx");
    workbook(&data, &[("Data", &csv)]);
    let model = example("model.toml");
    assert_bad_input(
        &diagnose_files(&model, &data, &["--delimiter", ";"]),
        &["plant.xlsx", "delimiter `;` does not apply"],
    );
    let plain = report(&model, &data, None, &[]);
    let flagged = report(&model, &data, None, &["--decimal-comma"]);
    assert_eq!(flagged["granger"], plain["granger"]);
    assert_eq!(plain["segments"]["data"]["rows"], 3000);
}
