//! One Granger diagnosis of the plant-size data (`benches::plant_size`) for
//! peak-memory runs at a chosen largest order, e.g. 200 pairs at P = 100:
//! `/usr/bin/time -v target/release/diagnose-pairs 10 20 5000 100`.
//! Arguments: outputs, inputs, samples N, largest order P (the test order is
//! `min(20, P)`), and `coefficients` to keep every order's coefficients.
//! Prints the located channels and the wall time.

use std::time::Instant;

use benches::plant_size::granger_data;
use causality::{GrangerSettings, diagnose};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |k: usize, default: usize| -> Result<usize, Box<dyn std::error::Error>> {
        Ok(args.get(k).map_or(Ok(default), |a| a.parse())?)
    };
    let (outputs, inputs) = (number(0, 10)?, number(1, 20)?);
    let (samples, max_order) = (number(2, 5_000)?, number(3, 20)?);
    let coefficients = args.get(4).is_some_and(|a| a == "coefficients");
    let data = granger_data(outputs, inputs, samples);
    let settings = GrangerSettings {
        max_order,
        test_order: max_order.min(20),
        coefficients,
        ..GrangerSettings::default()
    };
    let start = Instant::now();
    let diagnosis = diagnose(&data.problem(), &data.reference, &settings)?;
    println!(
        "{outputs} × {inputs}, N = {samples}, P = {max_order}: {:.0} ms, located (Wald, 0-based) {:?}",
        start.elapsed().as_secs_f64() * 1e3,
        diagnosis.located.granger_wald
    );
    Ok(())
}
