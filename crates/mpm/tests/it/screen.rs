//! Issue 21, "Must show": a 3 × 3 unit in engineering units, 10 000 one-minute
//! samples, generated here (seeded), with each fault a historian export holds.
//! On a healthy plant no Granger rule may locate anything; with one wrong channel
//! the Wald rule must still locate exactly it; the JSON `quality` rows name every
//! fault by column, kind and line, on LF and CRLF files.

use std::fs;
use std::path::{Path, PathBuf};

use plant::{DiscretePlant, Fopdt, NoiseGenerator, NoiseModel, TransferMatrix};
use serde_json::Value;
use signal::Arma;

use crate::{mpm, path, stderr, stdout};

const INPUTS: [&str; 3] = ["FIC-101", "TIC-202", "PIC-303"];
const OUTPUTS: [&str; 3] = ["TI-101", "AI-201", "PI-301"];
const U0: [f64; 3] = [45.0, 85.0, 3.2];
const Y0: [f64; 3] = [151.0, 7.5, 42.0];
const GAIN: [[f64; 3]; 3] = [[0.8, -0.5, 1.5], [0.3, 0.9, -1.1], [-0.6, 0.4, 2.0]];
const TAU: [[f64; 3]; 3] = [[6.0, 9.0, 4.0], [8.0, 5.0, 7.0], [5.0, 10.0, 6.0]];
const DELAY: [[f64; 3]; 3] = [[2.0, 1.0, 3.0], [4.0, 2.0, 1.0], [1.0, 3.0, 2.0]];
const NOISE_AR: [f64; 3] = [0.8, 0.6, 0.7];
const NOISE_VAR: [f64; 3] = [0.01, 0.0004, 0.0025];
const ROWS: usize = 10_000;
const DAY: usize = 1440;

pub(crate) fn model_toml() -> String {
    let m = |a: [[f64; 3]; 3]| format!("{a:?}");
    format!(
        "name = \"unit-9\"\nsample_time = 1.0\n[model]\n\
         inputs = {:?}\noutputs = {:?}\ngain = {}\ntau = {}\ndelay = {}\n\
         [noise]\nar = [[{}], [{}], [{}]]\nvariance = {:?}\n",
        INPUTS,
        OUTPUTS,
        m(GAIN),
        m(TAU),
        m(DELAY),
        NOISE_AR[0],
        NOISE_AR[1],
        NOISE_AR[2],
        NOISE_VAR
    )
}

/// Open-loop rows `[u…, y…]` in engineering units: AR(1) inputs about the
/// operating point, the plant settled there before the first row, AR(1) noise on
/// the outputs. `wrong` multiplies one channel's gain in the plant.
pub(crate) fn rows(seed: u64, wrong: Option<(usize, usize, f64)>) -> Vec<[f64; 6]> {
    let mut gain = GAIN;
    if let Some((i, j, factor)) = wrong {
        gain[i][j] *= factor;
    }
    let matrix = TransferMatrix::new(
        (0..3)
            .map(|i| {
                (0..3)
                    .map(|j| Fopdt {
                        gain: gain[i][j],
                        time_constant: TAU[i][j],
                        dead_time: DELAY[i][j],
                    })
                    .collect()
            })
            .collect(),
        1.0,
    )
    .unwrap();
    let noise = NoiseModel::new(
        NOISE_AR
            .iter()
            .map(|&a| Arma::autoregressive(vec![a]).unwrap())
            .collect(),
        NOISE_VAR.to_vec(),
    )
    .unwrap();
    let excitation = NoiseModel::new(
        vec![Arma::autoregressive(vec![0.7]).unwrap(); 3],
        vec![1.0, 0.5, 0.02],
    )
    .unwrap();
    let mut v = NoiseGenerator::new(&noise, seed);
    let mut w = NoiseGenerator::new(&excitation, seed.wrapping_add(1000));
    let mut plant = DiscretePlant::new(matrix.discretize());
    plant.set_steady_state(&U0).unwrap();
    let offset: Vec<f64> = (0..3)
        .map(|i| (0..3).map(|j| gain[i][j] * U0[j]).sum())
        .collect();
    let (mut y, mut vn, mut wn) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    (0..ROWS)
        .map(|_| {
            plant.output(&mut y).unwrap();
            v.next_sample(&mut vn);
            w.next_sample(&mut wn);
            let u: Vec<f64> = (0..3).map(|j| U0[j] + wn[j]).collect();
            let row = [
                u[0],
                u[1],
                u[2],
                y[0] - offset[0] + Y0[0] + vn[0],
                y[1] - offset[1] + Y0[1] + vn[1],
                y[2] - offset[2] + Y0[2] + vn[2],
            ];
            plant.advance(&u);
            row
        })
        .collect()
}

/// A fault of the export, planted in one column (0–2 inputs, 3–5 outputs).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Fault {
    /// One `-9999` among a few PI status strings and a 30-row `Shutdown` block.
    Sentinel,
    /// The analyzer reads 0 for 10 minutes each day (its calibration).
    CalibrationZeros,
    /// Stuck at its last value for one day.
    FrozenDay,
    /// Updates every 10 samples (a chromatograph).
    Staircase,
    /// One value over the whole file (a stale tag; the plant still moved).
    Constant,
}

const FAULTS: [Fault; 5] = [
    Fault::Sentinel,
    Fault::CalibrationZeros,
    Fault::FrozenDay,
    Fault::Staircase,
    Fault::Constant,
];

/// The CSV cells (six significant digits, as a historian exports) with `fault`
/// planted in `column`.
fn cells(rows: &[[f64; 6]], faults: &[(Fault, usize)]) -> Vec<Vec<String>> {
    let mut cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| r.iter().map(|v| format!("{v:.6}")).collect())
        .collect();
    for &(fault, c) in faults {
        match fault {
            Fault::Sentinel => {
                cells[1000][c] = "Bad Input".to_owned();
                cells[2500][c] = "I/O Timeout".to_owned();
                cells[4000][c] = "-9999".to_owned();
                for row in &mut cells[6000..6030] {
                    row[c] = "Shutdown".to_owned();
                }
            }
            Fault::CalibrationZeros => {
                for day in 0..ROWS / DAY {
                    for row in &mut cells[day * DAY + 300..day * DAY + 310] {
                        row[c] = "0".to_owned();
                    }
                }
            }
            Fault::FrozenDay => {
                let stuck = cells[3000][c].clone();
                for row in &mut cells[3000..3000 + DAY] {
                    row[c] = stuck.clone();
                }
            }
            Fault::Staircase => {
                let mut held = String::new();
                for (r, row) in cells.iter_mut().enumerate() {
                    if r % 10 == 3 || r == 0 {
                        held = row[c].clone();
                    }
                    row[c] = held.clone();
                }
            }
            Fault::Constant => {
                let stale = cells[0][c].clone();
                for row in &mut cells {
                    row[c] = stale.clone();
                }
            }
        }
    }
    cells
}

fn csv(cells: &[Vec<String>], newline: &str) -> String {
    let mut text = String::from("t");
    for name in INPUTS.iter().chain(OUTPUTS.iter()) {
        text.push(',');
        text.push_str(name);
    }
    text.push_str(newline);
    for (k, row) in cells.iter().enumerate() {
        text.push_str(&k.to_string());
        for cell in row {
            text.push(',');
            text.push_str(cell);
        }
        text.push_str(newline);
    }
    text
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p
}

pub(crate) fn diagnose(dir: &Path, name: &str, text: &str, extra: &[&str]) -> Value {
    let model = dir.join("model.toml");
    if !model.exists() {
        // Written beside and renamed into place: the other thread of `run_all`
        // may read it at any moment, and must never see it half written.
        let partial = dir.join(format!("model-{name}.toml.tmp"));
        fs::write(&partial, model_toml()).unwrap();
        fs::rename(&partial, &model).unwrap();
    }
    let data = write(dir, name, text);
    let out = mpm(&[
        &[
            "diagnose",
            "--model",
            path(&model),
            "--data",
            path(&data),
            "--json",
        ],
        extra,
    ]
    .concat());
    assert!(out.status.success(), "{name}: {}", stderr(&out));
    serde_json::from_str(&stdout(&out)).unwrap()
}

/// Located channels of a rule as `G<output><input>` names.
pub(crate) fn located(report: &Value, rule: &str) -> Vec<String> {
    report["located"][rule]
        .as_array()
        .map(|list| {
            list.iter()
                .map(|c| {
                    let index = |k: usize| c[k].as_u64().expect("1-based index") as usize - 1;
                    plant::Channel::new(index(0), index(1)).to_string()
                })
                .collect()
        })
        .unwrap_or_default()
}

fn kinds_of(report: &Value, column: &str) -> Vec<String> {
    report["quality"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["column"] == column)
        .map(|r| r["kind"].as_str().unwrap().to_owned())
        .collect()
}

/// The kind of row each fault must leave in the report.
fn expected_kind(fault: Fault) -> &'static str {
    match fault {
        Fault::Sentinel => "spike",
        Fault::CalibrationZeros => "spike",
        Fault::FrozenDay => "flatline",
        Fault::Staircase => "hold",
        Fault::Constant => "constant",
    }
}

/// Runs `cases` (name, CSV text) on both cores; the reports in order.
fn run_all(dir: &Path, cases: Vec<(String, String)>) -> Vec<Value> {
    let half = cases.len().div_ceil(2);
    let (a, b) = cases.split_at(half);
    std::thread::scope(|s| {
        let left = s.spawn(|| {
            a.iter()
                .map(|(n, t)| diagnose(dir, n, t, &[]))
                .collect::<Vec<_>>()
        });
        let right: Vec<Value> = b.iter().map(|(n, t)| diagnose(dir, n, t, &[])).collect();
        let mut all = left.join().unwrap();
        all.extend(right);
        all
    })
}

const SEEDS: u64 = 10;

/// The healthy plant, each fault on one column, 10 seeds: no Granger rule locates
/// anything, and the report names the fault.
#[test]
fn healthy_plant_with_each_fault_locates_nothing() {
    let dir = tempfile::tempdir().unwrap();
    // The output AI-201 (column 4) takes the output faults, PIC-303 (column 2) the
    // stale input tag; the sentinel goes on TI-101 and on the input FIC-101 too
    // (a sentinel in an input is an impulse in every ŷ it drives).
    let placements: Vec<(Fault, usize)> = FAULTS
        .iter()
        .map(|&f| (f, 4))
        .chain([
            (Fault::Constant, 2),
            (Fault::Sentinel, 3),
            (Fault::Sentinel, 0),
        ])
        .collect();
    let mut cases = Vec::new();
    let mut meta = Vec::new();
    for seed in 0..SEEDS {
        let data = rows(100 + seed, None);
        for &(fault, column) in &placements {
            cases.push((
                format!("healthy-{seed}-{fault:?}-{column}.csv"),
                csv(&cells(&data, &[(fault, column)]), "\n"),
            ));
            meta.push((seed, fault, column));
        }
    }
    let reports = run_all(dir.path(), cases);
    let tag_of = |column: usize| INPUTS.iter().chain(&OUTPUTS).nth(column).unwrap();
    // Every wrong location first, so a failure shows them all.
    let mut wrong = Vec::new();
    for ((seed, fault, column), report) in meta.iter().zip(&reports) {
        for rule in ["granger", "granger_wald", "granger_joint"] {
            if !located(report, rule).is_empty() {
                wrong.push(format!(
                    "seed {seed}, {fault:?} on {}: {rule} located {:?}",
                    tag_of(*column),
                    located(report, rule)
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    for ((seed, fault, column), report) in meta.into_iter().zip(&reports) {
        let tag = tag_of(column);
        let kinds = kinds_of(report, tag);
        assert!(
            kinds.iter().any(|k| k == expected_kind(fault)),
            "seed {seed}, {fault:?} on {tag}: quality rows {kinds:?}"
        );
        if fault == Fault::Sentinel {
            assert!(kinds.iter().any(|k| k == "status"), "{kinds:?}");
        }
        // An output made untestable is `not tested` in the Granger verdicts.
        if column >= 3 && matches!(fault, Fault::Staircase | Fault::Constant) {
            let output = (column - 2) as u64;
            let verdict = report["verdicts"]["granger_wald"]
                .as_array()
                .unwrap()
                .iter()
                .find(|v| v["output"] == output)
                .map(|v| v["verdict"].clone());
            assert_eq!(
                verdict,
                Some(Value::from("not tested")),
                "seed {seed}, {fault:?}"
            );
        }
    }
}

/// One wrong channel (G13 gain × 2) and the faults on other columns: the Wald
/// rule locates exactly G13 in at least 9 of 10 seeds per fault.
#[test]
fn one_wrong_channel_is_still_located_through_each_fault() {
    let dir = tempfile::tempdir().unwrap();
    // Faults on PI-301 (column 5) and the stale input on TIC-202 (column 1); the
    // sentinel also on AI-201 and FIC-101.
    let placements: Vec<(Fault, usize)> = FAULTS
        .iter()
        .map(|&f| (f, 5))
        .chain([
            (Fault::Constant, 1),
            (Fault::Sentinel, 4),
            (Fault::Sentinel, 0),
        ])
        .collect();
    let mut cases = Vec::new();
    let mut meta = Vec::new();
    for seed in 0..SEEDS {
        let data = rows(200 + seed, Some((0, 2, 2.0)));
        for &(fault, column) in &placements {
            cases.push((
                format!("wrong-{seed}-{fault:?}-{column}.csv"),
                csv(&cells(&data, &[(fault, column)]), "\n"),
            ));
            meta.push((fault, column));
        }
    }
    let reports = run_all(dir.path(), cases);
    for &(fault, column) in &placements {
        let hits: Vec<Vec<String>> = meta
            .iter()
            .zip(&reports)
            .filter(|((f, c), _)| *f == fault && *c == column)
            .map(|(_, r)| located(r, "granger_wald"))
            .collect();
        let exact = hits.iter().filter(|l| l.as_slice() == ["G13"]).count();
        assert!(
            exact >= 9,
            "{fault:?} on column {column}: Wald located exactly G13 in {exact} of 10: {hits:?}"
        );
    }
}

/// Every fault in one file: the `quality` rows, line for line, LF and CRLF.
#[test]
fn the_quality_rows_name_every_fault_by_column_kind_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let data = rows(7, None);
    let all = cells(
        &data,
        &[
            (Fault::Sentinel, 3),
            (Fault::CalibrationZeros, 4),
            (Fault::FrozenDay, 5),
            (Fault::Constant, 2),
        ],
    );
    let row = |column: &str, kind: &str, first: usize, last: usize, count: usize| {
        serde_json::json!({
            "column": column, "kind": kind,
            "first_line": first, "last_line": last, "count": count
        })
    };
    // Data row r is on file line r + 2.
    let mut expected = vec![row("PIC-303", "constant", 2, ROWS + 1, ROWS)];
    expected.extend([
        row("TI-101", "status", 1002, 1002, 1),
        row("TI-101", "status", 2502, 2502, 1),
        row("TI-101", "spike", 4002, 4002, 1),
        row("TI-101", "status", 6002, 6031, 30),
    ]);
    expected
        .extend((0..ROWS / DAY).map(|d| row("AI-201", "spike", d * DAY + 302, d * DAY + 311, 10)));
    expected.push(row("PI-301", "flatline", 3002, 3002 + DAY - 1, DAY));
    for newline in ["\n", "\r\n"] {
        let report = diagnose(dir.path(), "all.csv", &csv(&all, newline), &[]);
        assert_eq!(
            report["quality"],
            Value::from(expected.clone()),
            "newline {newline:?}"
        );
    }
    // A staircase: one `hold` row over the column, and the period in the notes.
    let held = cells(&data, &[(Fault::Staircase, 4)]);
    let report = diagnose(dir.path(), "held.csv", &csv(&held, "\n"), &[]);
    assert_eq!(
        report["quality"],
        Value::from(vec![row("AI-201", "hold", 2, ROWS + 1, ROWS)])
    );
    let notes = report["notes"].to_string();
    assert!(notes.contains("changes only every 10 samples"), "{notes}");
    assert!(
        notes.contains("first update on line 5, then every 10 rows"),
        "{notes}"
    );
    // Declared not held: the staircase is analysed (and flatlines are what is left).
    let model = dir.path().join("declared.toml");
    fs::write(
        &model,
        model_toml() + "[data]\nflatline_time = 0\n[data.hold]\n\"AI-201\" = 1.0\n",
    )
    .unwrap();
    let data_path = dir.path().join("held.csv");
    let out = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data_path),
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report: Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(report["quality"], Value::from(Vec::<Value>::new()));
}

/// `--bad-value` and `[data] bad_values` declare a sentinel: `bad_value` rows,
/// even with the spike test off.
#[test]
fn declared_bad_values_are_missing() {
    let dir = tempfile::tempdir().unwrap();
    let data = rows(8, None);
    let mut all = cells(&data, &[]);
    all[500][3] = "-9999".to_owned();
    all[0][3] = "-9999".to_owned();
    let text = csv(&all, "\n");
    let report = diagnose(dir.path(), "s.csv", &text, &["--bad-value", "-9999"]);
    let kinds: Vec<(String, u64)> = report["quality"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["kind"].as_str().unwrap().to_owned(),
                r["first_line"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        kinds,
        vec![("bad_value".to_owned(), 2), ("bad_value".to_owned(), 502)]
    );
    // Undeclared: the spike test finds the inner one; the first cell has no
    // neighbour before it and stays.
    let report = diagnose(dir.path(), "s.csv", &text, &[]);
    assert_eq!(report["quality"][0]["kind"], "spike");
    assert_eq!(report["quality"].as_array().unwrap().len(), 1);
}

/// Output numbers after an untested output are mapped back: with AI-201 (output
/// 2) held and the plant's G32 wrong, the Wald rule locates G32, not G22.
#[test]
fn channels_after_an_untested_output_keep_their_names() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<(String, String)> = (0..4)
        .map(|seed| {
            let data = rows(300 + seed, Some((2, 1, 2.0)));
            (
                format!("g32-{seed}.csv"),
                csv(&cells(&data, &[(Fault::Staircase, 4)]), "\n"),
            )
        })
        .collect();
    for report in run_all(dir.path(), cases) {
        assert_eq!(located(&report, "granger_wald"), ["G32"]);
        assert_eq!(report["channels"].as_array().unwrap().len(), 9);
        let outputs: Vec<u64> = report["granger"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["output"].as_u64().unwrap())
            .collect();
        assert!(outputs.iter().all(|&o| o == 1 || o == 3), "{outputs:?}");
    }
}

/// An output the screen weakened (a frozen stretch of 30 % of its samples) gives
/// no confident location: the wrong G13 is `ambiguous`, not located, and a note
/// says how much was removed. Below the share it is located.
#[test]
fn a_weakened_output_gives_no_confident_location() {
    let dir = tempfile::tempdir().unwrap();
    let data = rows(400, Some((0, 2, 2.0)));
    let mut frozen = cells(&data, &[]);
    let stuck = frozen[2000][3].clone();
    for row in &mut frozen[2000..5000] {
        row[3] = stuck.clone();
    }
    let report = diagnose(dir.path(), "weak.csv", &csv(&frozen, "\n"), &[]);
    assert!(located(&report, "granger_wald").is_empty(), "{report:#}");
    let wald = &report["verdicts"]["granger_wald"][0];
    assert_eq!(
        (wald["output"].as_u64(), wald["verdict"].as_str()),
        (Some(1), Some("ambiguous"))
    );
    assert!(
        report["notes"]
            .to_string()
            .contains("removed 30.0 % of TI-101's cells"),
        "{}",
        report["notes"]
    );
    // The same stretch allowed by max_screened_share: located.
    let model = dir.path().join("lenient.toml");
    fs::write(&model, model_toml() + "[data]\nmax_screened_share = 0.5\n").unwrap();
    let data_path = dir.path().join("weak.csv");
    let out = mpm(&[
        "diagnose",
        "--model",
        path(&model),
        "--data",
        path(&data_path),
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report: Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(located(&report, "granger_wald"), ["G13"]);
}
