//! The estimate of one located channel (issue 24's target: ≤ 50 ms at N = 5 000):
//! `estimate::estimate` of G21 on a `wood-berry-g21-gain` window (5 000 analysed
//! samples, the configured noise model's AR(20) form, the default 21-point
//! dead-time grid), and `scenarios::estimate_located` on its whole report; and
//! `estimate_located` on the report of the 30 × 50 plant-size data
//! (`benches::plant_size`, with its baseline: issue 24's "all located channels
//! of a 30 × 50 controller's report ≤ 1 s"). The simulation and the diagnoses
//! are setup, not timed.

use std::hint::black_box;

use criterion::{Criterion, criterion_group};
use estimate::{EstimateSettings, estimate};
use scenarios::{Channel, EstimateOptions, builtin, diagnose, estimate_located};
use signal::Problem;

fn one_channel(c: &mut Criterion) {
    let scenario = builtin("wood-berry-g21-gain").expect("a built-in");
    let window = scenario.window(&scenario.simulate_data().expect("a stable loop"));
    let model = &scenario.model;
    let problem = Problem::builder(window.data(), model.matrix.discretize().nominal_lags())
        .segments(window.segments.clone())
        .build()
        .expect("a valid problem");
    let g21 = Channel::new(1, 0);
    let noise = model.noise.as_ref().expect("a noise model").filters()[1].ar_expansion(20);
    let settings = EstimateSettings::default();
    let report = diagnose(model, &window, None).expect("a report");
    let mut group = c.benchmark_group("estimate");
    group.sample_size(20);
    group.bench_function("one_channel_g21_n5000", |b| {
        b.iter(|| black_box(estimate(&problem, &model.matrix, g21, &noise, &settings)))
    });
    group.bench_function("estimate_located_g21_gain_report", |b| {
        b.iter(|| {
            black_box(estimate_located(
                model,
                &window,
                &report,
                &EstimateOptions::default(),
            ))
        })
    });
    group.finish();
}

fn plant_size_report(c: &mut Criterion) {
    let (model, window, baseline) = benches::plant_size::diagnosis_input(30, 50, 5_000);
    let report = diagnose(&model, &window, Some(&baseline)).expect("a report");
    let options = EstimateOptions::default();
    let estimates =
        estimate_located(&model, &window, &report, &options).expect("the Wald rule ran");
    // What is timed: printed once so the benchmark's log says how many channels.
    eprintln!(
        "30 × 50: {} estimated ({}), {} not estimated",
        estimates.rows.len(),
        estimates
            .rows
            .iter()
            .map(|r| r.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        estimates.not_estimated.len()
    );
    let mut group = c.benchmark_group("estimate");
    group.sample_size(10);
    group.bench_function("estimate_located_30x50_report", |b| {
        b.iter(|| black_box(estimate_located(&model, &window, &report, &options)))
    });
    group.finish();
}

criterion_group!(benches, one_channel, plant_size_report);

/// `criterion_main!` with the font registered first (see `pipeline.rs`).
fn main() {
    figures::register_font().expect("the embedded font loads");
    benches();
    Criterion::default().configure_from_args().final_summary();
}
