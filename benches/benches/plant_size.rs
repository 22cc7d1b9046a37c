//! Plant-size diagnoses (issue 23): `scenarios::diagnose` with a baseline and
//! every method (Granger F-test and both assistant rules, joint rule, partial
//! correlation, decussation, leave-one-out MQI) on the seeded open-loop data of
//! `benches::plant_size` — a 30 × 50 model at N = 5 000 and 20 000, a 1 × 1000
//! model at N = 3 000 — and `mpm run`'s three paper cases (`Scenario::run` of
//! each: both closed loops and every method). The data are built before timing.

use std::hint::black_box;

use benches::plant_size::diagnosis_input;
use criterion::{BenchmarkId, Criterion, criterion_group};
use scenarios::{PAPER_CASES, builtin};

fn plant_size(c: &mut Criterion) {
    let mut group = c.benchmark_group("plant_size");
    group.sample_size(10);
    for (outputs, inputs, samples) in [(30, 50, 5_000), (30, 50, 20_000), (1, 1000, 3_000)] {
        let (model, data, baseline) = diagnosis_input(outputs, inputs, samples);
        group.bench_with_input(
            BenchmarkId::new(format!("diagnose_{outputs}x{inputs}"), samples),
            &(model, data, baseline),
            |b, (model, data, baseline)| {
                b.iter(|| {
                    black_box(scenarios::diagnose(model, data, Some(baseline)).expect("a report"))
                })
            },
        );
    }
    group.finish();
}

fn paper_cases(c: &mut Criterion) {
    let scenarios: Vec<_> = PAPER_CASES
        .iter()
        .map(|name| builtin(name).expect("a built-in"))
        .collect();
    let mut group = c.benchmark_group("plant_size");
    group.sample_size(10);
    group.bench_function("mpm_run_paper_cases", |b| {
        b.iter(|| {
            for scenario in &scenarios {
                black_box(scenario.run().expect("a report"));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, plant_size, paper_cases);
/// `criterion_main!` with one step first (see `pipeline.rs`): criterion's plots
/// need the embedded font registered.
fn main() {
    figures::register_font().expect("the embedded font loads");
    benches();
    Criterion::default().configure_from_args().final_summary();
}
