//! A bounded property test of the data reader: any text, any header, any
//! `--time-column`/`--from`/`--to`/`--header-rows` is read or refused, never a
//! panic; what is read keeps its invariants (one value per row and column,
//! increasing file lines, increasing stamps). Quoted cells with thousands
//! separators and units rows are among the cells and rows; any bytes, with or
//! without a byte-order mark, are decoded or refused, and any text comes back
//! from UTF-16 as it went in.

use proptest::prelude::*;
use scenarios::ModelSpec;

use crate::decode::decode;
use crate::read::{ReadOptions, parse_recorded};

fn model() -> ModelSpec {
    ModelSpec::from_toml(
        "sample_time = 1.0\n[model]\ninputs = [\"u\"]\noutputs = [\"y\"]\n\
         gain = [[1.0]]\ntau = [[2.0]]\ndelay = [[1.0]]\n\
         [analysis]\ntime_unit = \"min\"\n",
        "m",
    )
    .unwrap()
}

/// Cells that are numbers, stamps, status text, broken stamps and multibyte text.
fn cell() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e3f64..1e3).prop_map(|v| v.to_string()),
        (0u32..3000).prop_map(|m| format!(
            "2026-03-{:02} {:02}:{:02}:00",
            1 + m / 1440,
            (m / 60) % 24,
            m % 60
        )),
        // Berlin's repeated autumn hour, and the historian forms.
        (0u32..240).prop_map(|m| format!("2026-10-25 {:02}:{:02}:00", m / 60, m % 60)),
        (0u32..3000).prop_map(|m| format!(
            "{:02}.03.2026 {:02}:{:02}",
            1 + m / 1440,
            (m / 60) % 24,
            m % 60
        )),
        (0u32..40).prop_map(|d| format!("03/{d:02}/2026 1:0{} PM", d % 10)),
        Just(String::new()),
        Just("Bad Input".to_owned()),
        Just("1e19".to_owned()),
        Just("12,5".to_owned()),
        Just("\"3,498.89\"".to_owned()),
        Just("\"3.498,89\"".to_owned()),
        Just("\"1 234\"".to_owned()),
        Just("\"3,49,8.89\"".to_owned()),
        Just("t/h".to_owned()),
        "[0-9:+\\-.TZ €é\"]{0,14}",
    ]
}

/// A file: a header from the usual names and noise, rows of cells, any line end.
fn file() -> impl Strategy<Value = String> {
    let name = prop_oneof![
        Just("t".to_owned()),
        Just("Timestamp".to_owned()),
        Just("u".to_owned()),
        Just("y".to_owned()),
        Just("Date".to_owned()),
        "[a-zA-Z €]{0,6}",
    ];
    let eol = prop_oneof![Just("\n"), Just("\r\n"), Just("\r")];
    let units = proptest::option::of(prop_oneof![
        Just("s,t/h,degC".to_owned()),
        Just("Time,Feed flow,Top temperature,x".to_owned()),
    ]);
    (
        proptest::collection::vec(name, 1..5),
        units,
        proptest::collection::vec(proptest::collection::vec(cell(), 0..5), 0..12),
        eol,
        proptest::bool::ANY,
    )
        .prop_map(|(header, units, rows, eol, last_eol)| {
            let mut text = header.join(",");
            if let Some(units) = units {
                text.push_str(eol);
                text.push_str(&units);
            }
            for row in rows {
                text.push_str(eol);
                text.push_str(&row.join(","));
            }
            if last_eol {
                text.push_str(eol);
            }
            text
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn any_file_is_read_or_refused(
        text in prop_oneof![file(), "\\PC{0,120}"],
        time_column in proptest::option::of(prop_oneof![Just("t".to_owned()), "[a-z €]{0,4}"]),
        from in proptest::option::of(cell()),
        to in proptest::option::of(cell()),
        decimal_comma in proptest::bool::ANY,
        header_rows in proptest::option::of(0usize..3),
        berlin in proptest::bool::ANY,
        time_format in proptest::option::of(prop_oneof![
            Just("excel"), Just("unix"), Just("%d.%m.%Y %H:%M"), Just("%Y-%m-%d %H:%M:%S"),
        ]),
    ) {
        let options = ReadOptions {
            time_column, delimiter: None, from, to, baseline: false, decimal_comma, header_rows,
            time_format: time_format.map(|f| scenarios::TimeFormat::parse(f).unwrap()),
            time_zone: berlin.then(|| scenarios::time_zone("Europe/Berlin").unwrap()),
        };
        if let Ok(read) = parse_recorded(&text, "f", &model(), &options) {
            let rows = read.data.lines.len();
            prop_assert!(rows > 0);
            prop_assert!(read.data.inputs.iter().chain(&read.data.outputs).all(|c| c.len() == rows));
            prop_assert!(read.data.lines.windows(2).all(|w| w[0] < w[1]));
            prop_assert!(read.data.lines[0] >= 2);
            if let Some(time) = &read.data.time {
                prop_assert_eq!(time.len(), rows);
                prop_assert!(time.windows(2).all(|w| w[0] < w[1]), "{:?}", time);
            }
        }
    }
}

/// A byte-order mark or none, then bytes that are mostly ASCII.
fn bytes() -> impl Strategy<Value = Vec<u8>> {
    let mark = prop_oneof![
        Just(Vec::new()),
        Just(vec![0xEF, 0xBB, 0xBF]),
        Just(vec![0xFF, 0xFE]),
        Just(vec![0xFE, 0xFF]),
    ];
    let byte = prop_oneof![4 => 0x20u8..0x7F, 1 => proptest::num::u8::ANY];
    (mark, proptest::collection::vec(byte, 0..80)).prop_map(|(m, b)| [m, b].concat())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn any_bytes_are_decoded_or_refused(bytes in bytes()) {
        if let Ok(text) = decode(bytes.clone(), "f") {
            // What is read without a mark is the bytes themselves.
            if !matches!(bytes.first(), Some(0xEF | 0xFF | 0xFE)) {
                prop_assert_eq!(text.as_bytes(), &bytes[..]);
            }
        }
    }

    #[test]
    fn utf16_text_comes_back_as_it_went_in(text in "\\PC{0,60}", big_endian in proptest::bool::ANY) {
        let mut bytes = if big_endian { vec![0xFE, 0xFF] } else { vec![0xFF, 0xFE] };
        for unit in text.encode_utf16() {
            bytes.extend(if big_endian { unit.to_be_bytes() } else { unit.to_le_bytes() });
        }
        prop_assert_eq!(decode(bytes, "f").unwrap(), text);
    }
}
