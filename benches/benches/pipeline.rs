//! Whole-pipeline costs: the closed loop of `wood-berry-healthy` (5 500 samples);
//! the decussation indices (MQI, CAID) of a `wood-berry-g21-gain` window; a whole
//! `Scenario::run` of `wood-berry-g21-gain` (data and baseline loops, every
//! diagnosis method); and the 10 × 10 target: a seeded FOPDT plant with P = 50,
//! M = 5, 5 000 samples simulated and all 100 pairs diagnosed, with its two phases
//! also timed alone.

use std::hint::black_box;

use benches::{FopdtScenario, fopdt_scenario};
use causality::{GrangerSettings, NoiseReference, Problem, diagnose};
use criterion::{Criterion, criterion_group};
use decussation::{DecussationSettings, Whitening};
use scenarios::{Scenario, builtin};

fn closed_loop(c: &mut Criterion) {
    let scenario = builtin("wood-berry-healthy").expect("a built-in");
    let mut group = c.benchmark_group("pipeline");
    group.sample_size(10);
    group.bench_function("closed_loop_wood_berry_healthy", |b| {
        b.iter(|| black_box(scenario.simulate_data().expect("a stable loop")))
    });
    let g21 = builtin("wood-berry-g21-gain").expect("a built-in");
    group.bench_function("scenario_run_wood_berry_g21_gain", |b| {
        b.iter(|| black_box(g21.run().expect("a report")))
    });
    group.finish();
}

fn decussation_indices(c: &mut Criterion) {
    let scenario = builtin("wood-berry-g21-gain").expect("a built-in");
    let data = scenario.window(&scenario.simulate_data().expect("a stable loop"));
    let baseline = scenario.window(&scenario.simulate_baseline().expect("a stable loop"));
    let noise = scenario.model.noise.clone().expect("a noise model");
    let filters = noise.filters();
    let variances = noise.variances().to_vec();
    let whitening = Whitening::Configured {
        filters,
        variances: &variances,
    };
    let settings = DecussationSettings::default();
    let lags = scenario.model.matrix.discretize().nominal_lags();
    let problem = Problem::new(data.data(), lags).expect("simulated data");
    c.bench_function("pipeline/decussation_indices_wood_berry", |b| {
        b.iter(|| {
            decussation::diagnose(black_box(&problem), &baseline.data(), &whitening, &settings)
                .expect("indices")
        })
    });
}

/// The 10 × 10 target scenario: 500 burn-in + 4 500 analysed = 5 000 simulated.
fn fopdt_10x10() -> Scenario {
    Scenario::from_toml(
        &fopdt_scenario(&FopdtScenario {
            size: 10,
            prediction_horizon: 50,
            control_horizon: 5,
            samples: 4_500,
            burn_in: 500,
        }),
        "fopdt-10x10",
    )
    .expect("a valid scenario")
}

/// Simulates the loop and diagnoses every pair with the configured noise reference.
fn simulate_and_diagnose(scenario: &Scenario, settings: &GrangerSettings) -> usize {
    let data = scenario.simulate_data().expect("a stable loop");
    diagnose_window(scenario, &data, settings)
}

fn diagnose_window(
    scenario: &Scenario,
    data: &scenarios::ClosedLoopData,
    settings: &GrangerSettings,
) -> usize {
    diagnosis_of(scenario, data, settings).granger.len()
}

/// Pairs whose sweep the Gram path handed to QR.
fn fallback_pairs(
    scenario: &Scenario,
    data: &scenarios::ClosedLoopData,
    settings: &GrangerSettings,
) -> usize {
    diagnosis_of(scenario, data, settings)
        .granger
        .iter()
        .filter(|p| p.sweep.solver == causality::Solver::Qr)
        .count()
}

fn diagnosis_of(
    scenario: &Scenario,
    data: &scenarios::ClosedLoopData,
    settings: &GrangerSettings,
) -> causality::Diagnosis {
    let window = scenario.window(data);
    let lags = scenario.model.matrix.discretize().nominal_lags();
    let noise = scenario.model.noise.as_ref().expect("a noise model");
    let reference = NoiseReference::Configured(
        noise
            .filters()
            .iter()
            .map(|h| h.ar_expansion(settings.test_order))
            .collect(),
    );
    let problem = Problem::new(window.data(), lags).expect("simulated data");
    diagnose(&problem, &reference, settings).expect("diagnosis")
}

fn target_10x10(c: &mut Criterion) {
    let scenario = fopdt_10x10();
    let settings = scenario.model.analysis.granger.clone();
    let mut group = c.benchmark_group("target_10x10");
    group.sample_size(10);
    group.bench_function("simulate_and_diagnose", |b| {
        b.iter(|| {
            let pairs = simulate_and_diagnose(&scenario, &settings);
            assert_eq!(pairs, 100);
        })
    });
    group.bench_function("simulate", |b| {
        b.iter(|| black_box(scenario.simulate_data().expect("a stable loop")))
    });
    let data = scenario.simulate_data().expect("a stable loop");
    let fallbacks = fallback_pairs(&scenario, &data, &settings);
    eprintln!("target_10x10: {fallbacks} of 100 pairs fell back to QR");
    group.bench_function("diagnose", |b| {
        b.iter(|| black_box(diagnose_window(&scenario, &data, &settings)))
    });
    group.finish();
}

criterion_group!(benches, closed_loop, decussation_indices, target_10x10);
/// `criterion_main!` with one step first: the workspace turns on plotters' `ab_glyph`
/// text (for `figures`), and then criterion's plots find no font unless one is
/// registered.
fn main() {
    figures::register_font().expect("the embedded font loads");
    benches();
    Criterion::default().configure_from_args().final_summary();
}
