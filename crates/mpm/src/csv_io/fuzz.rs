//! A bounded property test of the data reader: any text, any header, any
//! `--time-column`/`--from`/`--to` is read or refused, never a panic; what is
//! read keeps its invariants (one value per row and column, increasing file
//! lines, increasing stamps).

use proptest::prelude::*;
use scenarios::ModelSpec;

use super::read::{ReadOptions, parse_recorded};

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
    (
        proptest::collection::vec(name, 1..5),
        proptest::collection::vec(proptest::collection::vec(cell(), 0..5), 0..12),
        eol,
        proptest::bool::ANY,
    )
        .prop_map(|(header, rows, eol, last_eol)| {
            let mut text = header.join(",");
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
        berlin in proptest::bool::ANY,
        time_format in proptest::option::of(prop_oneof![
            Just("excel"), Just("unix"), Just("%d.%m.%Y %H:%M"), Just("%Y-%m-%d %H:%M:%S"),
        ]),
    ) {
        let options = ReadOptions {
            time_column, delimiter: None, from, to, baseline: false, decimal_comma,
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
