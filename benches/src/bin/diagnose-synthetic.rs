//! One Granger diagnosis of the seeded synthetic 2 × 2 data (`benches::synthetic_2x2`)
//! for memory and profiling runs, e.g.
//! `/usr/bin/time -v target/release/diagnose-synthetic 100000 gram`.
//! Arguments: samples N (default 100 000), solver `gram` or `qr` (default `gram`),
//! repetitions (default 1). Prints the located channels and the wall time.

use std::time::Instant;

use benches::synthetic_2x2;
use causality::{GrangerSettings, Solver, diagnose};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(Ok(100_000), |a| a.parse())?;
    let solver = match args.next().as_deref() {
        None | Some("gram") => Solver::Gram,
        Some("qr") => Solver::Qr,
        Some(other) => return Err(format!("`{other}`: expected gram or qr").into()),
    };
    let repetitions: usize = args.next().map_or(Ok(1), |a| a.parse())?;
    let data = synthetic_2x2(n);
    let settings = GrangerSettings {
        solver,
        ..GrangerSettings::default()
    };
    let start = Instant::now();
    let mut located = Vec::new();
    for _ in 0..repetitions {
        let diagnosis = diagnose(&data.problem(), &data.reference, &settings)?;
        located = diagnosis.located.granger_wald;
    }
    let elapsed = start.elapsed() / repetitions as u32;
    println!(
        "N = {n}, solver {}: {:.2} ms per diagnosis, located (Wald, 0-based) {located:?}",
        solver.name(),
        elapsed.as_secs_f64() * 1e3
    );
    Ok(())
}
