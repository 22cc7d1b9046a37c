//! Granger diagnosis: all four Wood-Berry pairs, orders 1..20, all three lag
//! windows and both assistant rules.

use std::hint::black_box;

use causality::{Data, GrangerSettings, NoiseReference, diagnose};
use criterion::{BenchmarkId, Criterion, criterion_group};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

const DATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../test_data/diagnosis-wood-berry-g21/data.csv"
);

/// Wood-Berry nominal lags `s = d + 1`.
fn nominal_lags() -> Vec<Vec<usize>> {
    vec![vec![2, 4], vec![8, 4]]
}

fn reference() -> NoiseReference<'static> {
    NoiseReference::Configured(vec![vec![0.8], vec![0.9]])
}

/// `(ds, inputs)` from the closed-loop reference data (5 000 samples).
fn wood_berry_data() -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(DATA).expect("test_data/diagnosis-wood-berry-g21/data.csv");
    let mut columns = vec![Vec::new(); 4];
    for line in text.lines().skip(1).filter(|l| !l.is_empty()) {
        for (c, field) in line.split(',').enumerate() {
            columns[c].push(field.parse::<f64>().expect("a number"));
        }
    }
    let ds = vec![columns[2].clone(), columns[3].clone()];
    let inputs = vec![columns[0].clone(), columns[1].clone()];
    (ds, inputs)
}

/// A synthetic 2×2 data set of `n` samples: AR(1) inputs and AR(1) disturbances,
/// output 2 driven by input 1 with dead time 7.
fn synthetic_data(n: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut draw = move || -> f64 { StandardNormal.sample(&mut rng) };
    let mut u = vec![vec![0.0; n]; 2];
    let mut ds = vec![vec![0.0; n]; 2];
    for t in 1..n {
        u[0][t] = 0.6 * u[0][t - 1] + draw();
        u[1][t] = 0.5 * u[1][t - 1] + 0.3 * u[0][t] + draw();
        ds[0][t] = 0.8 * ds[0][t - 1] + draw();
        let drive = if t >= 8 { 0.2 * u[0][t - 8] } else { 0.0 };
        ds[1][t] = 0.9 * ds[1][t - 1] + drive + draw();
    }
    (ds, u)
}

fn granger(c: &mut Criterion) {
    let settings = GrangerSettings::default();
    let lags = nominal_lags();
    let reference = reference();

    let (ds, inputs) = wood_berry_data();
    c.bench_function("granger/wood_berry_2x2", |b| {
        b.iter(|| {
            diagnose(
                black_box(&Data::new(&ds, &inputs)),
                &lags,
                &reference,
                &settings,
            )
            .expect("diagnosis")
        })
    });

    let mut group = c.benchmark_group("granger/samples");
    group.sample_size(10);
    for n in [1_000, 10_000, 100_000] {
        let (ds, inputs) = synthetic_data(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                diagnose(
                    black_box(&Data::new(&ds, &inputs)),
                    &lags,
                    &reference,
                    &settings,
                )
                .expect("diagnosis")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, granger);
/// `criterion_main!` with one step first: the workspace turns on plotters' `ab_glyph`
/// text (for `figures`), and then criterion's plots find no font unless one is
/// registered.
fn main() {
    figures::register_font().expect("the embedded font loads");
    benches();
    Criterion::default().configure_from_args().final_summary();
}
