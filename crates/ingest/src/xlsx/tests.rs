//! The sheet as CSV text: cells, rows as lines, sheets, broken files. The
//! workbooks are written here with `rust_xlsxwriter`.

use rust_xlsxwriter::{ExcelDateTime, Format, Formula, Workbook, Worksheet};
use scenarios::ModelSpec;

use super::*;
use crate::read::{ReadOptions, parse_recorded};

/// A workbook of one sheet, `fill` writing its cells.
fn book(fill: impl FnOnce(&mut Worksheet)) -> Vec<u8> {
    let mut workbook = Workbook::new();
    fill(workbook.add_worksheet());
    workbook.save_to_buffer().unwrap()
}

fn date_format() -> Format {
    Format::new().set_num_format("yyyy-mm-dd hh:mm:ss")
}

#[test]
fn numbers_are_written_so_that_they_read_back_to_the_same_bits() {
    let values: [f64; 7] = [
        44.7739,
        0.1 + 0.2,
        -9999.0,
        1e-7,
        123_456_789.123_456_78,
        -0.0,
        5e300,
    ];
    let bytes = book(|sheet| {
        sheet.write_string(0, 0, "u").unwrap();
        for (row, value) in (1u32..).zip(values) {
            sheet.write_number(row, 0, value).unwrap();
        }
    });
    let text = workbook_text(&bytes, "n.xlsx", None).unwrap();
    let read: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|line| line.parse().unwrap())
        .collect();
    assert_eq!(read.len(), values.len());
    for (got, want) in read.iter().zip(values) {
        assert_eq!(got.to_bits(), want.to_bits(), "{text}");
    }
}

#[test]
fn text_booleans_and_error_cells_are_written_as_a_csv_export_writes_them() {
    let bytes = book(|sheet| {
        sheet.write_string(0, 0, "plain").unwrap();
        sheet.write_string(0, 1, "a,b").unwrap();
        sheet.write_string(0, 2, "say \"hi\"").unwrap();
        sheet.write_string(0, 3, "Feed flow\n[t/h]").unwrap();
        sheet.write_boolean(0, 4, true).unwrap();
        sheet
            .write_formula(0, 5, Formula::new("=NA()").set_result("#N/A"))
            .unwrap();
        sheet
            .write_formula(0, 6, Formula::new("=1/0").set_result("#DIV/0!"))
            .unwrap();
    });
    let text = workbook_text(&bytes, "t.xlsx", None).unwrap();
    assert_eq!(
        text,
        "plain,\"a,b\",\"say \"\"hi\"\"\",Feed flow [t/h],TRUE,#N/A,#DIV/0!\n"
    );
}

#[test]
fn line_n_is_row_n_blank_rows_kept_and_short_rows_padded() {
    // The header on row 3, a blank row 5, the last column's cell missing on
    // row 6, column A never used.
    let bytes = book(|sheet| {
        for (column, name) in (1u16..).zip(["t", "u", "y"]) {
            sheet.write_string(2, column, name).unwrap();
        }
        for (row, t) in [(3u32, 0.0), (5, 1.0)] {
            sheet.write_number(row, 1, t).unwrap();
            sheet.write_number(row, 2, 2.5).unwrap();
        }
        sheet.write_number(3, 3, 7.0).unwrap();
    });
    let text = workbook_text(&bytes, "r.xlsx", None).unwrap();
    assert_eq!(text, "\n\n,t,u,y\n,0,2.5,7\n\n,1,2.5,\n");
}

#[test]
fn date_cells_are_iso_stamps_with_milliseconds_when_there_are_any() {
    let bytes = book(|sheet| {
        let stamps = [
            ExcelDateTime::from_ymd(2024, 1, 1)
                .unwrap()
                .and_hms(0, 1, 0)
                .unwrap(),
            ExcelDateTime::from_ymd(2026, 10, 25)
                .unwrap()
                .and_hms_milli(2, 59, 59, 250)
                .unwrap(),
            ExcelDateTime::from_ymd(1900, 3, 1).unwrap(),
        ];
        for (row, stamp) in (0u32..).zip(&stamps) {
            sheet
                .write_datetime_with_format(row, 0, stamp, &date_format())
                .unwrap();
        }
        // A time of day alone is no date: its number of days.
        let noon = ExcelDateTime::from_hms(12, 0, 0).unwrap();
        sheet
            .write_datetime_with_format(3, 0, &noon, &Format::new().set_num_format("hh:mm"))
            .unwrap();
    });
    let text = workbook_text(&bytes, "d.xlsx", None).unwrap();
    assert_eq!(
        text,
        "2024-01-01T00:01:00\n2026-10-25T02:59:59.250\n1900-03-01T00:00:00\n0.5\n"
    );
}

#[test]
fn the_1904_date_system_is_four_years_and_a_day_later_in_serial_days() {
    let mut in_1900 = String::new();
    write_date(&mut in_1900, 45_352.5, false).unwrap();
    let mut in_1904 = String::new();
    write_date(&mut in_1904, 45_352.5 - DAYS_1900_TO_1904, true).unwrap();
    assert_eq!(in_1900, "2024-03-01T12:00:00");
    assert_eq!(in_1904, in_1900);
}

fn two_sheets() -> Vec<u8> {
    let mut workbook = Workbook::new();
    let first = workbook.add_worksheet();
    first.set_name("Notes").unwrap();
    first.write_string(0, 0, "exported by PI DataLink").unwrap();
    let second = workbook.add_worksheet();
    second.set_name("Data 1").unwrap();
    second.write_string(0, 0, "t").unwrap();
    workbook.save_to_buffer().unwrap()
}

#[test]
fn the_first_worksheet_is_read_unless_one_is_named() {
    let bytes = two_sheets();
    assert_eq!(
        workbook_text(&bytes, "s.xlsx", None).unwrap(),
        "exported by PI DataLink\n"
    );
    assert_eq!(
        workbook_text(&bytes, "s.xlsx", Some("Data 1")).unwrap(),
        "t\n"
    );
    assert_eq!(
        workbook_text(&bytes, "s.xlsx", Some(" data 1")).unwrap(),
        "t\n"
    );
    let err = workbook_text(&bytes, "s.xlsx", Some("Data")).unwrap_err();
    assert_eq!(
        err.message(),
        "s.xlsx: no worksheet `Data`; the workbook has `Notes`, `Data 1`"
    );
}

#[test]
fn broken_files_are_errors_naming_the_file() {
    let bytes = two_sheets();
    let truncated = workbook_text(&bytes[..bytes.len() / 2], "cut.xlsx", None).unwrap_err();
    assert!(
        truncated
            .message()
            .starts_with("cut.xlsx: cannot read the workbook: "),
        "{truncated}"
    );
    let text = workbook_text(b"t,u\n0,1\n", "csv.xlsx", None).unwrap_err();
    assert!(
        text.message().starts_with("csv.xlsx: not a workbook: "),
        "{text}"
    );
    let empty = workbook_text(b"", "e.xls", None).unwrap_err();
    assert_eq!(empty.message(), "e.xls: not a workbook: the file is empty");
}

#[test]
fn files_are_workbooks_by_their_name_and_a_sheet_needs_one() {
    for name in [
        "a.xlsx",
        "A.XLSX",
        "dir.v2/b.Xlsm",
        "c.xls",
        "d.ods",
        "e.xlsb",
    ] {
        assert!(is_workbook(name), "{name}");
    }
    for name in ["a.csv", "xlsx", "a.xlsx.csv", "standard input"] {
        assert!(!is_workbook(name), "{name}");
    }
    assert_eq!(
        data_text(b"t\n1\n".to_vec(), "a.csv", None).unwrap(),
        "t\n1\n"
    );
    let err = data_text(b"t\n1\n".to_vec(), "a.csv", Some("Data")).unwrap_err();
    assert!(
        err.message().starts_with("a.csv: sheet `Data` asked for"),
        "{err}"
    );
}

#[test]
fn cells_out_of_row_order_are_refused_by_the_streaming_writer() {
    let mut text = SheetText::new(false);
    assert!(text.cell(1, 0, Value::Int(1), "o.xlsx").unwrap());
    assert!(text.cell(1, 2, Value::Int(2), "o.xlsx").unwrap());
    assert!(!text.cell(1, 1, Value::Int(3), "o.xlsx").unwrap());
    assert!(!text.cell(0, 5, Value::Int(4), "o.xlsx").unwrap());
    let err = text.cell(MAX_ROWS, 0, Value::Int(5), "o.xlsx").unwrap_err();
    assert!(err.message().contains("beyond Excel's"), "{err}");
    assert_eq!(text.finish(), "\n1,,2\n");
}

fn model() -> ModelSpec {
    ModelSpec::from_toml(
        "sample_time = 1.0\n[model]\ninputs = [\"u\"]\noutputs = [\"y\"]\n\
         gain = [[1.0]]\ntau = [[2.0]]\ndelay = [[1.0]]\n\
         [analysis]\ntime_unit = \"min\"\n",
        "m",
    )
    .unwrap()
}

#[test]
fn an_error_names_the_sheet_row_as_its_line() {
    // Two blank rows above the header, a blank row inside the data, then the
    // stamp of row 5 again with another value: rows 5 and 9 as Excel numbers
    // them (rows out of order are sorted; one stamp with two values is refused).
    let bytes = book(|sheet| {
        for (column, name) in (0u16..).zip(["Time", "u", "y"]) {
            sheet.write_string(2, column, name).unwrap();
        }
        for (row, minute, y) in [
            (3u32, 0u8, 0.0),
            (4, 1, 1.0),
            (6, 2, 2.0),
            (7, 3, 3.0),
            (8, 1, 9.0),
        ] {
            let stamp = ExcelDateTime::from_ymd(2024, 1, 1)
                .unwrap()
                .and_hms(0, minute, 0)
                .unwrap();
            sheet
                .write_datetime_with_format(row, 0, &stamp, &date_format())
                .unwrap();
            sheet.write_number(row, 1, 1.0).unwrap();
            sheet.write_number(row, 2, y).unwrap();
        }
    });
    let text = workbook_text(&bytes, "rows.xlsx", None).unwrap();
    let err = parse_recorded(&text, "rows.xlsx", &model(), &ReadOptions::default()).unwrap_err();
    let message = err.message();
    assert!(message.contains("lines 5 and 9"), "{message}");
    assert!(message.contains("2024-01-01T00:01:00"), "{message}");
}

/// Any truncation and any damaged byte of a workbook is read or refused,
/// never a panic: every 97th truncation and 2 000 seeded byte changes.
#[test]
fn damaged_workbooks_are_read_or_refused_never_a_panic() {
    let bytes = book(|sheet| {
        for (column, name) in (0u16..).zip(["t", "u", "y"]) {
            sheet.write_string(0, column, name).unwrap();
        }
        for row in 1u32..40 {
            sheet.write_number(row, 0, f64::from(row)).unwrap();
            sheet.write_string(row, 1, "Bad Input").unwrap();
            sheet
                .write_datetime_with_format(
                    row,
                    2,
                    ExcelDateTime::from_ymd(2024, 1, 1).unwrap(),
                    &date_format(),
                )
                .unwrap();
        }
    });
    for end in (0..bytes.len()).step_by(97) {
        let _ = workbook_text(&bytes[..end], "cut.xlsx", None);
    }
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for _ in 0..2_000 {
        let mut damaged = bytes.clone();
        let at = (next() % damaged.len() as u64) as usize;
        damaged[at] = next() as u8;
        let _ = workbook_text(&damaged, "damaged.xlsx", None);
    }
}
