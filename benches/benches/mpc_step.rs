//! `Mpc::step` on Wood-Berry (P = 100, M = 10): the fast path (no bounds) and the
//! Clarabel path (tight `du_max`, active in every sample).
//!
//! Each benchmark replays measurements recorded from a closed loop with the same
//! controller (plant with G21 gain × 1.5, AR(1) output noise as SPEC §2.3), so only
//! `step` is timed and the controller sees the states it sees in a real run.

use std::hint::black_box;

use criterion::{Criterion, criterion_group};
use mpc::{Mpc, MpcSettings, SolvePath};
use plant::{Channel, DiscreteModel, DiscretePlant, Mismatch, TransferMatrix};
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
fn bench_path(c: &mut Criterion, name: &str, settings: MpcSettings, expected: SolvePath) {
    let measurements = record(&settings);
    let mut mpc = Mpc::new(&nominal(), settings).expect("valid settings");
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

fn mpc_step(c: &mut Criterion) {
    bench_path(
        c,
        "fast_path",
        MpcSettings::paper(2, 2),
        SolvePath::FastPath,
    );
    let constrained = MpcSettings {
        du_max: vec![Some(0.05), Some(0.05)],
        ..MpcSettings::paper(2, 2)
    };
    bench_path(c, "clarabel", constrained, SolvePath::Clarabel);
}

criterion_group!(benches, mpc_step);
/// `criterion_main!` with one step first: the workspace turns on plotters' `ab_glyph`
/// text (for `figures`), and then criterion's plots find no font unless one is
/// registered.
fn main() {
    figures::register_font().expect("the embedded font loads");
    benches();
    Criterion::default().configure_from_args().final_summary();
}
