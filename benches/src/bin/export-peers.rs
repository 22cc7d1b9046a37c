//! Writes what `benches/peers/run.py` times the Python peers on: the Wood-Berry
//! reference data's path and the `wood-berry-constrained` QP family with Rust
//! Clarabel's solutions, as one JSON file (the argument, default
//! `target/peers/inputs.json`).

use std::fmt::Write as _;

use benches::{WOOD_BERRY_DATA, wood_berry_qp};

/// QPs in the family.
const PROBLEMS: usize = 50;

fn list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|v| format!("{v:e}")).collect();
    format!("[{}]", items.join(", "))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "target/peers/inputs.json".to_owned());
    let qp = wood_berry_qp(PROBLEMS);
    let n = qp.size;
    let mut json = String::from("{\n");
    writeln!(
        json,
        "  \"granger_data\": {:?},",
        std::fs::canonicalize(WOOD_BERRY_DATA)?
            .display()
            .to_string()
    )?;
    writeln!(json, "  \"nominal_lags\": [[2, 4], [8, 4]],")?;
    writeln!(json, "  \"size\": {n},")?;
    let rows: Vec<String> = (0..n)
        .map(|r| list(&qp.hessian[r * n..(r + 1) * n]))
        .collect();
    writeln!(json, "  \"hessian\": [{}],", rows.join(",\n    "))?;
    let gradients: Vec<String> = qp.gradients.iter().map(|g| list(g)).collect();
    writeln!(json, "  \"gradients\": [{}],", gradients.join(",\n    "))?;
    writeln!(json, "  \"lower\": {},", list(&qp.lower))?;
    writeln!(json, "  \"upper\": {},", list(&qp.upper))?;
    let solutions: Vec<String> = (0..PROBLEMS).map(|k| list(&qp.solve_clarabel(k))).collect();
    writeln!(
        json,
        "  \"rust_solutions\": [{}]",
        solutions.join(",\n    ")
    )?;
    json.push_str("}\n");
    if let Some(dir) = std::path::Path::new(&path).parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&path, json)?;
    println!("{path}: {PROBLEMS} QPs of size {n}");
    Ok(())
}
