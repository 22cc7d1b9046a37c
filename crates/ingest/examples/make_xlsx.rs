//! Writes a large historian-shaped `.xlsx` for the reading benchmark of
//! `docs/performance.md` (not committed: generated on demand).
//!
//! ```text
//! cargo run --release -p mpm-ingest --example make_xlsx -- OUT.xlsx ROWS EXTRA_TAGS
//! ```
//!
//! One-minute rows from 2024-01-01 00:00 (the time column as Excel date cells),
//! the five tags of `examples/historian/model.toml` and `EXTRA_TAGS` other tags
//! (`TAG-001`, …), every value a seeded random walk with four decimals, as a
//! historian exports them.

use rust_xlsxwriter::{ExcelDateTime, Format, Workbook, XlsxError};

fn main() -> Result<(), XlsxError> {
    let mut args = std::env::args().skip(1);
    let usage = "usage: make_xlsx OUT.xlsx ROWS EXTRA_TAGS";
    let target = args.next().expect(usage);
    let rows: u32 = args.next().expect(usage).parse().expect(usage);
    let extra: u16 = args.next().expect(usage).parse().expect(usage);

    let mut names: Vec<String> = ["Timestamp", "FIC-101", "TIC-202", "PIC-303", "TI-1", "AI-2"]
        .map(str::to_owned)
        .to_vec();
    names.extend((1..=extra).map(|k| format!("TAG-{k:03}")));
    let mut levels: Vec<f64> = (0..names.len() - 1)
        .map(|k| 10.0 + 7.0 * k as f64)
        .collect();

    let mut book = Workbook::new();
    let date = Format::new().set_num_format("yyyy-mm-dd hh:mm:ss");
    let sheet = book.add_worksheet();
    for (column, name) in (0u16..).zip(&names) {
        sheet.write_string(0, column, name)?;
    }
    let start = ExcelDateTime::from_ymd(2024, 1, 1)?.to_excel();
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    for row in 1..=rows {
        let stamp = ExcelDateTime::from_serial_datetime(start + f64::from(row - 1) / 1440.0)?;
        sheet.write_datetime_with_format(row, 0, &stamp, &date)?;
        for (column, level) in (1u16..).zip(levels.iter_mut()) {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let step = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            *level += 0.1 * step;
            sheet.write_number(row, column, (*level * 1e4).round() / 1e4)?;
        }
    }
    book.save(&target)?;
    Ok(())
}
