//! Per-sample costs on Wood-Berry (P = 100, M = 10): `Mpc::step` on the fast path (no
//! bounds), through Clarabel (tight `du_max`, active in every sample, warm start
//! off), on a warm-start hit, and over the whole `wood-berry-constrained` loop; and
//! `DiscretePlant` steps for 2 × 2 and 10 × 10 plants.
//!
//! Each MPC benchmark replays measurements recorded from a closed loop with the same
//! controller, so only `step` is timed and the controller sees the states it sees in
//! a real run. Replays that time a subset of the steps (the warm-start hits) or that
//! must restart at rest use `iter_custom` with one clock reading per step.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, criterion_group};
use mpc::{Mpc, MpcSettings, SolvePath};
use plant::{
    Channel, ChannelModel, DiscreteModel, DiscretePlant, Fopdt, Mismatch, StepResponse,
    TransferMatrix,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

const SAMPLES: usize = 2_000;

fn nominal() -> DiscreteModel {
    TransferMatrix::wood_berry().discretize()
}

/// Measurements `y(k)` of a closed loop run by a controller with `settings`.
fn record(settings: &MpcSettings) -> Vec<[f64; 2]> {
    let mismatched = TransferMatrix::wood_berry()
        .with_mismatch(&[Mismatch {
            gain: 1.5,
            ..Mismatch::none(Channel::new(1, 0))
        }])
        .expect("valid mismatch")
        .discretize();
    let mut plant = DiscretePlant::new(mismatched);
    let mut mpc = Mpc::new(&nominal(), settings.clone()).expect("valid settings");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut v = [0.0; 2];
    let mut y = [0.0; 2];
    (0..SAMPLES)
        .map(|_| {
            for (vi, phi) in v.iter_mut().zip([0.8, 0.9]) {
                let e: f64 = StandardNormal.sample(&mut rng);
                *vi = phi * *vi + e;
            }
            plant.output(&mut y).expect("two outputs");
            let measured = [y[0] + v[0], y[1] + v[1]];
            let u = mpc.step(&measured).expect("finite").input.to_vec();
            plant.advance(&u);
            measured
        })
        .collect()
}

/// Times `step` on the replayed measurements, cycling through them; checks first that
/// the replay takes `expected` in (nearly) every sample.
fn bench_path(
    c: &mut Criterion,
    name: &str,
    settings: MpcSettings,
    expected: SolvePath,
    warm_start: bool,
) {
    let measurements = record(&settings);
    let mut mpc = Mpc::new(&nominal(), settings).expect("valid settings");
    mpc.set_warm_start(warm_start);
    let on_path = measurements
        .iter()
        .filter(|y| mpc.step(y.as_slice()).expect("finite").path == expected)
        .count();
    assert!(
        on_path * 100 >= SAMPLES * 95,
        "{name}: only {on_path} of {SAMPLES} samples took {expected:?}"
    );
    assert_eq!(mpc.counters().failed_steps, 0);

    let mut group = c.benchmark_group("mpc_step");
    let mut k = 0;
    group.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) % SAMPLES;
            let outcome = mpc.step(black_box(&measurements[k])).expect("finite");
            black_box(outcome.input[0])
        })
    });
    group.finish();
}

/// The `wood-berry-constrained` built-in's measured outputs, burn-in included.
fn constrained_scenario() -> (scenarios::Scenario, Vec<[f64; 2]>) {
    let scenario = scenarios::builtin("wood-berry-constrained").expect("a built-in");
    let data = scenario.simulate_data().expect("a stable loop");
    let y = (0..data.len())
        .map(|k| [data.outputs[0][k], data.outputs[1][k]])
        .collect();
    (scenario, y)
}

/// A replay of `measurements` from rest, restarted (untimed) at the end: steps whose
/// path `timed` accepts are timed one by one.
struct Replay<'a> {
    build: Box<dyn Fn() -> Mpc + 'a>,
    mpc: Mpc,
    measurements: &'a [[f64; 2]],
    next: usize,
}

impl<'a> Replay<'a> {
    fn new(build: impl Fn() -> Mpc + 'a, measurements: &'a [[f64; 2]]) -> Self {
        let mpc = build();
        Self {
            build: Box::new(build),
            mpc,
            measurements,
            next: 0,
        }
    }

    /// The time of the next `count` steps that `timed` accepts.
    fn time(&mut self, count: u64, timed: impl Fn(SolvePath) -> bool) -> Duration {
        let (mut total, mut done) = (Duration::ZERO, 0);
        while done < count {
            if self.next == self.measurements.len() {
                self.mpc = (self.build)();
                self.next = 0;
            }
            let y = &self.measurements[self.next];
            self.next += 1;
            let start = Instant::now();
            let outcome = self.mpc.step(black_box(y)).expect("finite");
            let path = outcome.path;
            black_box(outcome.input[0]);
            let elapsed = start.elapsed();
            if timed(path) {
                total += elapsed;
                done += 1;
            }
        }
        total
    }
}

fn wood_berry_constrained(c: &mut Criterion) {
    let (scenario, measurements) = constrained_scenario();
    let model = scenario.model.matrix.discretize();
    let build = |warm_start: bool| {
        let (model, settings) = (&model, &scenario.mpc);
        move || {
            let mut mpc = Mpc::new(model, settings.clone()).expect("valid settings");
            mpc.set_warm_start(warm_start);
            mpc
        }
    };
    let mut group = c.benchmark_group("mpc_step");
    let mut hits = Replay::new(build(true), &measurements);
    group.bench_function("warm_start_hit", |b| {
        b.iter_custom(|iters| hits.time(iters, |path| path == SolvePath::WarmStart))
    });
    let mut constrained = Replay::new(build(true), &measurements);
    group.bench_function("wood_berry_constrained_qp", |b| {
        b.iter_custom(|iters| constrained.time(iters, |path| path != SolvePath::FastPath))
    });
    let mut all = Replay::new(build(true), &measurements);
    group.bench_function("wood_berry_constrained_all", |b| {
        b.iter_custom(|iters| all.time(iters, |_| true))
    });
    let mut clarabel = Replay::new(build(false), &measurements);
    group.bench_function("wood_berry_constrained_qp_clarabel_only", |b| {
        b.iter_custom(|iters| clarabel.time(iters, |path| path != SolvePath::FastPath))
    });
    group.finish();
}

fn mpc_step(c: &mut Criterion) {
    bench_path(
        c,
        "fast_path",
        MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        }),
        SolvePath::FastPath,
        true,
    );
    let constrained = MpcSettings {
        du_max: vec![Some(0.05), Some(0.05)],
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    bench_path(c, "clarabel", constrained, SolvePath::Clarabel, false);
}

/// Wood-Berry with every channel as its first `n` step-response coefficients, as a
/// DMC controller stores it.
fn wood_berry_curves(n: usize) -> DiscreteModel {
    let fopdt = nominal();
    let response = fopdt.step_response(n);
    let rows = (0..2)
        .map(|i| {
            (0..2)
                .map(|j| {
                    ChannelModel::from(StepResponse {
                        coefficients: (0..n).map(|l| response[l * 4 + i * 2 + j]).collect(),
                        ramps: false,
                    })
                })
                .collect()
        })
        .collect();
    TransferMatrix::new(rows, 1.0)
        .expect("valid curves")
        .discretize()
}

/// The fast-path step (P = 100, M = 10) of the FOPDT Wood-Berry controller and of
/// the same controller with its channels as 120-coefficient step responses
/// (issue 26: at most 2 × the FOPDT time), on the same replayed measurements.
fn kinds(c: &mut Criterion) {
    let settings = MpcSettings::paper(mpc::Size {
        outputs: 2,
        inputs: 2,
    });
    let measurements = record(&settings);
    let mut group = c.benchmark_group("mpc_step/kinds");
    for (name, model) in [
        ("fopdt", nominal()),
        ("step_response_120", wood_berry_curves(120)),
    ] {
        let mut mpc = Mpc::new(&model, settings.clone()).expect("valid settings");
        let fast = measurements
            .iter()
            .filter(|y| mpc.step(y.as_slice()).expect("finite").path == SolvePath::FastPath)
            .count();
        assert_eq!(fast, SAMPLES, "{name}: every step on the fast path");
        let mut k = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % SAMPLES;
                let outcome = mpc.step(black_box(&measurements[k])).expect("finite");
                black_box(outcome.input[0])
            })
        });
    }
    group.finish();
}

/// The fast-path step and a Clarabel step of Wood-Berry over prediction horizons
/// P = 25 … 200 (M = 10): how the per-sample cost grows with the horizon.
fn horizon(c: &mut Criterion) {
    let mut group = c.benchmark_group("mpc_step/horizon");
    for p in [25, 50, 100, 200] {
        let settings = MpcSettings {
            prediction_horizon: p,
            ..MpcSettings::paper(mpc::Size {
                outputs: 2,
                inputs: 2,
            })
        };
        let measurements = record(&settings);
        let mut mpc = Mpc::new(&nominal(), settings.clone()).expect("valid settings");
        let mut k = 0;
        group.bench_with_input(BenchmarkId::new("fast_path", p), &p, |b, _| {
            b.iter(|| {
                k = (k + 1) % SAMPLES;
                let outcome = mpc.step(black_box(&measurements[k])).expect("finite");
                black_box(outcome.input[0])
            })
        });
        let constrained = MpcSettings {
            du_max: vec![Some(0.05), Some(0.05)],
            ..settings
        };
        let measurements = record(&constrained);
        let mut mpc = Mpc::new(&nominal(), constrained).expect("valid settings");
        mpc.set_warm_start(false);
        let mut k = 0;
        group.bench_with_input(BenchmarkId::new("clarabel", p), &p, |b, _| {
            b.iter(|| {
                k = (k + 1) % SAMPLES;
                let outcome = mpc.step(black_box(&measurements[k])).expect("finite");
                black_box(outcome.input[0])
            })
        });
    }
    group.finish();
}

/// The exported `wood-berry-constrained` QP family (`export-peers`) by Rust
/// Clarabel with default settings and a new solver per problem, as
/// `benches/peers/run.py` times the Python interfaces: one QP per iteration,
/// cycling through the family.
fn qp_peer(c: &mut Criterion) {
    let qp = benches::wood_berry_qp(50);
    let mut k = 0;
    c.bench_function("qp_peer/clarabel_rust_cold", |b| {
        b.iter(|| {
            k = (k + 1) % qp.gradients.len();
            black_box(qp.solve_clarabel(k))
        })
    });
}

/// A square plant of `size` channels per side with seeded FOPDT parameters.
fn square_plant(size: usize) -> DiscreteModel {
    if size == 2 {
        return nominal();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(size as u64);
    let mut uniform = |low: f64, high: f64| {
        let z: f64 = StandardNormal.sample(&mut rng);
        low + (high - low) * (0.5 + 0.5 * z.tanh())
    };
    let rows = (0..size)
        .map(|_| {
            (0..size)
                .map(|_| Fopdt {
                    gain: uniform(-20.0, 20.0),
                    time_constant: uniform(5.0, 25.0),
                    dead_time: uniform(0.0, 8.0),
                })
                .collect()
        })
        .collect();
    TransferMatrix::new(rows, 1.0)
        .expect("valid channels")
        .discretize()
}

fn plant_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("plant_step");
    for size in [2, 10] {
        let mut plant = DiscretePlant::new(square_plant(size));
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let inputs: Vec<Vec<f64>> = (0..SAMPLES)
            .map(|_| (0..size).map(|_| StandardNormal.sample(&mut rng)).collect())
            .collect();
        let mut y = vec![0.0; size];
        let mut k = 0;
        group.bench_with_input(BenchmarkId::from_parameter(size), &size, |b, _| {
            b.iter(|| {
                k = (k + 1) % SAMPLES;
                plant.step(black_box(&inputs[k]), &mut y).expect("sized");
                black_box(y[0])
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    mpc_step,
    kinds,
    horizon,
    wood_berry_constrained,
    plant_step,
    qp_peer
);
/// `criterion_main!` with one step first: the workspace turns on plotters' `ab_glyph`
/// text (for `figures`), and then criterion's plots find no font unless one is
/// registered.
fn main() {
    figures::register_font().expect("the embedded font loads");
    benches();
    Criterion::default().configure_from_args().final_summary();
}
