//! The warm start: the previous sample's active set, accepted only when its
//! KKT conditions hold, gives the trajectory of the Clarabel path to round-off.

use mpc::{Counters, Mpc, MpcSettings, SolvePath};
use plant::{Channel, DiscretePlant, Mismatch, TransferMatrix};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Inputs, measured outputs, paths and counters of a run.
type Run = (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<SolvePath>, Counters);

/// The `wood-berry-constrained` built-in's loop: plant with G21's gain × 1.5,
/// AR(1) output noise (φ = 0.8, 0.9, unit innovations), `du_max = 0.6`; the
/// controller's inputs and the measured outputs of `samples` steps.
pub(crate) fn constrained_run(warm_start: Option<usize>, samples: usize) -> Run {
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
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    let mut mpc = Mpc::new(&nominal.discretize(), settings).expect("valid settings");
    mpc.set_warm_start(warm_start.is_some());
    if let Some(rounds) = warm_start {
        mpc.set_warm_start_rounds(rounds);
    }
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

fn largest_relative_difference(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let mut worst = 0.0f64;
    for (a, b) in a.iter().zip(b) {
        for i in 0..2 {
            worst = worst.max((a[i] - b[i]).abs() / b[i].abs().max(1.0));
        }
    }
    worst
}

/// Default warm start, warm start without corrections (so that misses go on to
/// Clarabel), and Clarabel alone (the controller before the warm start): one
/// trajectory, to 1e-9 relative.
#[test]
fn the_warm_start_gives_the_clarabel_trajectory_to_round_off() {
    let samples = 800;
    let (u_clarabel, y_clarabel, _, clarabel) = constrained_run(None, samples);
    assert_eq!(clarabel.warm_starts, 0);
    assert!(
        clarabel.qp_solves > samples as u64 / 5,
        "constraints active in {} steps",
        clarabel.qp_solves
    );
    for rounds in [12, 0] {
        let (u, y, paths, warm) = constrained_run(Some(rounds), samples);
        let worst = largest_relative_difference(&u, &u_clarabel)
            .max(largest_relative_difference(&y, &y_clarabel));
        assert!(
            worst <= 1e-9,
            "{rounds} rounds: relative difference {worst:e}"
        );
        assert_eq!(
            (warm.fast_path, warm.qp_solves),
            (clarabel.fast_path, clarabel.qp_solves)
        );
        let hits = paths.iter().filter(|&&p| p == SolvePath::WarmStart).count();
        assert_eq!(hits as u64, warm.warm_starts);
        assert_eq!(warm.fast_path + warm.qp_solves, samples as u64);
        assert_eq!((warm.polish_fallbacks, warm.failed_steps), (0, 0));
        if rounds == 0 {
            // The previous set as it is: some hits, many misses on to Clarabel.
            assert!(warm.warm_starts > 10, "{warm:?}");
            assert!(warm.warm_starts * 2 < warm.qp_solves, "{warm:?}");
        } else {
            // With corrections nearly every constrained step is a warm start.
            assert!(warm.warm_starts * 10 >= warm.qp_solves * 9, "{warm:?}");
        }
    }
    assert_eq!((clarabel.polish_fallbacks, clarabel.failed_steps), (0, 0));
}
