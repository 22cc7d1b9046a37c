//! Diagnose a CSV of estimated disturbances and inputs (`mpm-causality`, with
//! `mpm-plant` for the model's nominal lags): columns `u1, u2, ds_y1, ds_y2` of
//! the Wood-Berry column, default the reference data set of the repository.
//! Prints each pair's test-order F and p-value, the per-output verdicts and the
//! located channels of both assistant rules.
//!
//! `cargo run -p mpm-causality --example diagnose_csv [-- FILE.csv]`

use std::error::Error;

use causality::{Data, GrangerSettings, NoiseReference, Problem, VerdictSettings, diagnose};
use plant::TransferMatrix;

/// The named columns of a comma-separated file with a header line.
fn read_columns(path: &str, names: &[&str]) -> Result<Vec<Vec<f64>>, Box<dyn Error>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut lines = text.lines().enumerate();
    let (_, header) = lines.next().ok_or(format!("{path}: empty file"))?;
    let header: Vec<&str> = header.split(',').map(str::trim).collect();
    let index: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .ok_or(format!("{path}: no column `{n}` in the header"))
        })
        .collect::<Result<_, _>>()?;
    let mut columns = vec![Vec::new(); names.len()];
    for (line, row) in lines.filter(|(_, r)| !r.trim().is_empty()) {
        let cells: Vec<&str> = row.split(',').collect();
        for (column, &k) in columns.iter_mut().zip(&index) {
            let cell = cells.get(k).map_or("", |c| c.trim());
            let value = cell.parse::<f64>().map_err(|_| {
                format!(
                    "{path}:{}: column `{}`: `{cell}` is not a number",
                    line + 1,
                    header[k]
                )
            })?;
            column.push(value);
        }
    }
    Ok(columns)
}

fn main() -> Result<(), Box<dyn Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../test_data/diagnosis-wood-berry-g21/data.csv"
        )
        .to_owned()
    });
    let mut columns = read_columns(&path, &["ds_y1", "ds_y2", "u1", "u2"])?;
    let inputs = columns.split_off(2);
    let ds = columns;

    let model = TransferMatrix::wood_berry().discretize();
    let settings = GrangerSettings::default();
    // The Wood-Berry noise model: AR(1) with φ = 0.8 on y1 and 0.9 on y2.
    let reference = NoiseReference::Configured(vec![vec![0.8], vec![0.9]]);
    let problem = Problem::new(Data::new(&ds, &inputs), model.nominal_lags())?;
    let diagnosis = diagnose(&problem, &reference, &settings)?;

    println!("{path}: {} samples", diagnosis.samples);
    for pair in &diagnosis.granger {
        println!(
            "  {}  F({}) = {:7.2}  p = {:.2e}  {}",
            pair.channel(),
            pair.test_order,
            pair.f_stat(),
            pair.p_value(),
            if pair.causal { "causal" } else { "" }
        );
    }
    let verdicts = diagnosis.verdicts(&VerdictSettings::default());
    for v in &verdicts.wald {
        println!(
            "  y{}: Wald rule {} (margin {:?})",
            v.output + 1,
            v.verdict.name(),
            v.margin
        );
    }
    let list = |c: &[causality::Channel]| {
        c.iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!(
        "  located, paper rule: {}",
        list(&diagnosis.located.granger)
    );
    println!(
        "  located, Wald rule:  {}",
        list(&diagnosis.located.granger_wald)
    );
    Ok(())
}
