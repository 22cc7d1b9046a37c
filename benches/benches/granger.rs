//! Granger diagnosis (orders 1..20, all three lag windows, both assistant rules)
//! by both solvers: the Wood-Berry reference data (5 000 samples); seeded
//! synthetic 2 × 2 data over N = 1 000 … 100 000; seeded square systems of 2, 5 and
//! 10 channels per side at N = 5 000; one pair with a nominal lag of 4 000. Data
//! are built outside the timed part.

use std::hint::black_box;

use benches::{SquareSystem, WOOD_BERRY_DATA, square_system, synthetic_2x2, wood_berry_from_csv};
use causality::{GrangerSettings, Solver, diagnose};
use criterion::{BenchmarkId, Criterion, criterion_group};

fn settings(solver: Solver) -> GrangerSettings {
    GrangerSettings {
        solver,
        ..GrangerSettings::default()
    }
}

const SOLVERS: [Solver; 2] = [Solver::Gram, Solver::Qr];

fn wood_berry(c: &mut Criterion) {
    let text = std::fs::read_to_string(WOOD_BERRY_DATA).expect("the reference data");
    let data = wood_berry_from_csv(&text);
    let mut group = c.benchmark_group("granger/wood_berry_2x2");
    for solver in SOLVERS {
        let settings = settings(solver);
        group.bench_function(solver.name(), |b| {
            let problem = data.problem();
            b.iter(|| diagnose(black_box(&problem), &data.reference, &settings).expect("diagnosis"))
        });
    }
    group.finish();
}

fn samples(c: &mut Criterion) {
    let mut group = c.benchmark_group("granger/samples_2x2");
    group.sample_size(10);
    for n in [1_000, 3_000, 10_000, 30_000, 100_000] {
        let data = synthetic_2x2(n);
        for solver in SOLVERS {
            let settings = settings(solver);
            group.bench_with_input(BenchmarkId::new(solver.name(), n), &n, |b, _| {
                let problem = data.problem();
                b.iter(|| {
                    diagnose(black_box(&problem), &data.reference, &settings).expect("diagnosis")
                })
            });
        }
    }
    group.finish();
}

fn channels(c: &mut Criterion) {
    let mut group = c.benchmark_group("granger/channels");
    group.sample_size(10);
    for size in [2, 5, 10] {
        let data = square_system(SquareSystem {
            size,
            samples: 5_000,
        });
        for solver in SOLVERS {
            let settings = settings(solver);
            group.bench_with_input(BenchmarkId::new(solver.name(), size), &size, |b, _| {
                let problem = data.problem();
                b.iter(|| {
                    diagnose(black_box(&problem), &data.reference, &settings).expect("diagnosis")
                })
            });
        }
    }
    group.finish();
}

/// One pair whose input enters after 4 000 samples (N = 12 000, both solvers): the
/// Gram path sums only the lags its designs use.
fn long_dead_time(c: &mut Criterion) {
    let n = 12_000;
    let lag = 4_000;
    let z: Vec<f64> = (0..n)
        .map(|t| ((t * t) as f64 * 0.618_034).fract() - 0.5)
        .collect();
    let mut x = vec![0.0; n];
    for t in 1..n {
        let input = if t >= lag { 0.4 * z[t - lag] } else { 0.0 };
        x[t] = 0.7 * x[t - 1] + input + ((t as f64 * 0.754_877_7).fract() - 0.5);
    }
    let lags = causality::LagMatrix::new(vec![vec![lag]]).expect("one lag");
    let problem = causality::Problem::new(
        causality::Data::new(std::slice::from_ref(&x), std::slice::from_ref(&z)),
        lags,
    )
    .expect("a problem");
    let mut group = c.benchmark_group("granger/nominal_lag_4000");
    for solver in SOLVERS {
        let settings = settings(solver);
        group.bench_function(solver.name(), |b| {
            b.iter(|| {
                diagnose(
                    black_box(&problem),
                    &causality::NoiseReference::None,
                    &settings,
                )
                .expect("diagnosis")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, wood_berry, samples, channels, long_dead_time);
/// `criterion_main!` with one step first: the workspace turns on plotters' `ab_glyph`
/// text (for `figures`), and then criterion's plots find no font unless one is
/// registered.
fn main() {
    figures::register_font().expect("the embedded font loads");
    benches();
    Criterion::default().configure_from_args().final_summary();
}
