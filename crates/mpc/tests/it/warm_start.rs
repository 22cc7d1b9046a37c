//! The warm start (issue 15): the previous sample's active set, accepted only when its
//! KKT conditions hold, gives the trajectory of the Clarabel path to round-off.

use mpc::{Counters, Mpc, MpcSettings, SolvePath};
use plant::{Channel, DiscretePlant, Mismatch, TransferMatrix};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// The `wood-berry-constrained` built-in's loop: plant with G21's gain × 1.5,
/// AR(1) output noise (φ = 0.8, 0.9, unit innovations), `du_max = 0.6`; the
/// controller's inputs and the measured outputs of `samples` steps.
pub(crate) fn constrained_run(
    warm_start: bool,
    samples: usize,
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<SolvePath>, Counters) {
    let nominal = TransferMatrix::wood_berry();
    let plant_model = nominal
        .with_mismatch(&[Mismatch {
            gain: 1.5,
            ..Mismatch::none(Channel::new(1, 0))
        }])
        .expect("valid mismatch")
        .discretize();
    let settings = MpcSettings {
        du_max: vec![Some(0.6), Some(0.6)],
        ..MpcSettings::paper(2, 2)
    };
    let mut mpc = Mpc::new(&nominal.discretize(), settings).expect("valid settings");
    mpc.set_warm_start(warm_start);
    let mut plant = DiscretePlant::new(plant_model);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let (mut v, mut y) = ([0.0; 2], [0.0; 2]);
    let (mut inputs, mut outputs, mut paths) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..samples {
        for (vi, phi) in v.iter_mut().zip([0.8, 0.9]) {
            let e: f64 = StandardNormal.sample(&mut rng);
            *vi = phi * *vi + e;
        }
        plant.output(&mut y).expect("two outputs");
        let measured = [y[0] + v[0], y[1] + v[1]];
        let outcome = mpc.step(&measured).expect("finite");
        assert!(outcome.status.is_solved(), "{:?}", outcome.status);
        let u = [outcome.input[0], outcome.input[1]];
        paths.push(outcome.path);
        plant.advance(&u);
        inputs.push(u);
        outputs.push(measured);
    }
    (inputs, outputs, paths, mpc.counters())
}

#[test]
fn the_warm_start_gives_the_clarabel_trajectory_to_round_off() {
    let samples = 800;
    let (u_warm, y_warm, paths, warm) = constrained_run(true, samples);
    let (u_clarabel, y_clarabel, _, clarabel) = constrained_run(false, samples);
    let mut worst = 0.0f64;
    for (a, b) in u_warm.iter().zip(&u_clarabel).chain(y_warm.iter().zip(&y_clarabel)) {
        for i in 0..2 {
            worst = worst.max((a[i] - b[i]).abs() / b[i].abs().max(1.0));
        }
    }
    assert!(worst <= 1e-9, "largest relative difference {worst:e}");

    // Both paths were exercised: hits, and misses that went on to Clarabel.
    assert_eq!(clarabel.warm_starts, 0);
    assert_eq!(
        (warm.fast_path, warm.qp_solves),
        (clarabel.fast_path, clarabel.qp_solves)
    );
    assert!(
        warm.qp_solves > samples as u64 / 5,
        "constraints active in {} steps",
        warm.qp_solves
    );
    assert!(
        warm.warm_starts * 2 > warm.qp_solves,
        "hits {} of {} constrained steps",
        warm.warm_starts,
        warm.qp_solves
    );
    assert!(warm.warm_starts < warm.qp_solves, "no miss: {warm:?}");
    let hits = paths.iter().filter(|&&p| p == SolvePath::WarmStart).count();
    assert_eq!(hits as u64, warm.warm_starts);
    assert_eq!(warm.fast_path + warm.qp_solves, samples as u64);
    assert_eq!((warm.polish_fallbacks, clarabel.polish_fallbacks), (0, 0));
    assert_eq!((warm.failed_steps, clarabel.failed_steps), (0, 0));
}
