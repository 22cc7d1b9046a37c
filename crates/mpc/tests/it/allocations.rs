//! No allocation in the per-sample loops: the plant step, the MPC fast
//! path and a warm-start hit. `allocation_counter` replaces the global allocator of
//! this test binary and counts per thread.

use allocation_counter::measure;
use mpc::{Mpc, MpcSettings, SolvePath};
use plant::{DiscretePlant, Fopdt, TransferMatrix};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

#[test]
fn the_counter_sees_an_allocation() {
    let info = measure(|| {
        std::hint::black_box(vec![0u8; 16]);
    });
    assert_eq!(info.count_total, 1);
}

#[test]
fn advancing_the_plant_allocates_nothing() {
    // Wood-Berry and a 10 × 10 plant with fractional dead times.
    let channel = |i: usize, j: usize| Fopdt {
        gain: 1.0 + (i * 10 + j) as f64 / 50.0,
        time_constant: 5.0 + (i + 2 * j) as f64,
        dead_time: ((i + j) % 7) as f64 + 0.5,
    };
    let large = (0..10)
        .map(|i| (0..10).map(|j| channel(i, j)).collect())
        .collect();
    for model in [
        TransferMatrix::wood_berry(),
        TransferMatrix::new(large, 1.0).expect("valid channels"),
    ] {
        let (outputs, inputs) = (model.outputs(), model.inputs());
        let mut plant = DiscretePlant::new(model.discretize());
        let u: Vec<f64> = (0..inputs).map(|j| 0.1 * j as f64 - 0.3).collect();
        let mut y = vec![0.0; outputs];
        let info = measure(|| {
            for _ in 0..200 {
                plant.advance(&u);
                plant.output(&mut y).expect("sized outputs");
            }
        });
        assert_eq!(info.count_total, 0, "{outputs} × {inputs}");
        assert!(y.iter().any(|v| v.abs() > 1e-3), "the plant moved");
    }
}

#[test]
fn the_fast_path_allocates_nothing() {
    let model = TransferMatrix::wood_berry().discretize();
    let mut mpc = Mpc::new(
        &model,
        MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        }),
    )
    .expect("valid settings");
    let mut count = 0;
    let mut on_fast_path = 0;
    for k in 0..200 {
        let y = [(k as f64 * 0.1).sin(), (k as f64 * 0.07).cos()];
        let info = measure(|| {
            let outcome = mpc.step(&y).expect("finite");
            if outcome.path == SolvePath::FastPath {
                on_fast_path += 1;
            }
        });
        count += info.count_total;
    }
    assert_eq!(on_fast_path, 200);
    assert_eq!(count, 0);
}

#[test]
fn a_warm_start_hit_allocates_nothing() {
    // The `wood-berry-constrained` loop: du_max = 0.6 binds in about half the steps.
    let model = TransferMatrix::wood_berry().discretize();
    let settings = MpcSettings {
        du_max: vec![Some(0.6), Some(0.6)],
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    let mut mpc = Mpc::new(&model, settings).expect("valid settings");
    let mut plant = DiscretePlant::new(model);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let (mut v, mut y) = ([0.0; 2], [0.0; 2]);
    let (mut hits, mut hit_allocations) = (0, 0);
    for _ in 0..300 {
        for (vi, phi) in v.iter_mut().zip([0.8, 0.9]) {
            let e: f64 = StandardNormal.sample(&mut rng);
            *vi = phi * *vi + e;
        }
        plant.output(&mut y).expect("two outputs");
        let measured = [y[0] + v[0], y[1] + v[1]];
        let mut path = SolvePath::FastPath;
        let info = measure(|| path = mpc.step(&measured).expect("finite").path);
        if path == SolvePath::WarmStart {
            hits += 1;
            hit_allocations += info.count_total;
        }
        let u = mpc.input().to_vec();
        plant.advance(&u);
    }
    assert!(hits > 50, "{hits} warm-start hits");
    assert_eq!(hit_allocations, 0);
}
