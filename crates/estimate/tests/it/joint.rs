//! The joint fit of every located channel of one output: two wrong channels of
//! one output with correlated inputs, in open loop with AR(1) noise.

use estimate::{EstimateSettings, IllPosed, Outcome, estimate, estimate_joint};
use plant::{Channel, ChannelModel, Fopdt, Sopdt, TransferMatrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use signal::{Data, Problem};

const MODEL: [Fopdt; 2] = [
    Fopdt {
        gain: 2.0,
        time_constant: 8.0,
        dead_time: 3.0,
    },
    Fopdt {
        gain: -1.5,
        time_constant: 5.0,
        dead_time: 1.0,
    },
];

/// The plant: G11 gain 3 (model 2), G12 τ 10 (model 5), dead time 2 (model 1).
const REAL: [Fopdt; 2] = [
    Fopdt {
        gain: 3.0,
        time_constant: 8.0,
        dead_time: 3.0,
    },
    Fopdt {
        gain: -1.5,
        time_constant: 10.0,
        dead_time: 2.0,
    },
];

/// `u2` switches with `u1` half the time (correlated inputs, as a controller
/// makes them), `v = 0.8 v₋₁ + e`, σ = 0.5.
fn data(samples: usize, seed: u64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut a, mut b) = (1.0, 1.0);
    let mut u = vec![Vec::with_capacity(samples), Vec::with_capacity(samples)];
    for _ in 0..samples {
        if rng.random::<f64>() < 0.04 {
            a = -a;
            if rng.random::<f64>() < 0.5 {
                b = a;
            }
        }
        if rng.random::<f64>() < 0.02 {
            b = -b;
        }
        u[0].push(a);
        u[1].push(b);
    }
    let real = TransferMatrix::new(vec![REAL.to_vec()], 1.0).unwrap();
    let mut y = plant::simulate(&real.discretize(), &u).unwrap();
    let mut v = 0.0;
    for y in &mut y[0] {
        let e: f64 = StandardNormal.sample(&mut rng);
        v = 0.8 * v + 0.5 * e;
        *y += v;
    }
    let model = TransferMatrix::new(vec![MODEL.to_vec()], 1.0).unwrap();
    let ds = plant::estimated_disturbance(&model.discretize(), &u, &y).unwrap();
    (ds, u)
}

fn model() -> TransferMatrix {
    TransferMatrix::new(vec![MODEL.to_vec()], 1.0).unwrap()
}

/// Over 20 seeds at N = 6000 every 95 % interval of the joint fit covers the
/// plant at least 15 times (P(≤ 14 | p = 0.95) ≈ 0.003; over 100 seeds the
/// four coverages are 96, 93, 92 and 97 %) and the dead times are the plant's;
/// fitted one at a time, G11 carries G12's error through the correlated inputs
/// and its gain interval covers in at most 12 (measured: 9; joint 17, 15 for
/// G11's K, τ and 20, 19 for G12's, with the split-half correction).
#[test]
fn two_wrong_channels_of_one_output_are_recovered_together() {
    let model = model();
    let settings = EstimateSettings::default();
    let mut covered = [0; 4];
    let mut alone_covered = 0;
    for seed in 0..20 {
        let (ds, u) = data(6000, 100 + seed);
        let problem = Problem::new(Data::new(&ds, &u), model.discretize().nominal_lags()).unwrap();
        let joint = estimate_joint(&problem, &model, 0, &[0, 1], &[0.8], &settings).unwrap();
        assert_eq!(joint.len(), 2);
        for (m, ((channel, outcome), real)) in joint.iter().zip(REAL).enumerate() {
            let Outcome::Estimated(e) = outcome else {
                panic!("seed {seed} {channel}: {outcome:?}")
            };
            assert_eq!(e.channel, *channel);
            covered[2 * m] += usize::from(e.gain.contains(real.gain));
            covered[2 * m + 1] += usize::from(e.time_constant.contains(real.time_constant));
            approx::assert_abs_diff_eq!(e.dead_time, real.dead_time, epsilon = 1e-12);
        }
        let Outcome::Estimated(alone) =
            estimate(&problem, &model, Channel::new(0, 0), &[0.8], &settings).unwrap()
        else {
            panic!("seed {seed}: G11 alone is ill-posed")
        };
        alone_covered += usize::from(alone.gain.contains(REAL[0].gain));
    }
    assert!(
        covered.iter().all(|&c| c >= 15),
        "joint coverage {covered:?}"
    );
    assert!(
        alone_covered <= 12,
        "G11 alone covered {alone_covered} of 20"
    );
}

/// With one channel the joint fit is the one-channel grid search.
#[test]
fn one_channel_jointly_is_the_one_channel_fit() {
    let (ds, u) = data(4000, 22);
    let model = model();
    let problem = Problem::new(Data::new(&ds, &u), model.discretize().nominal_lags()).unwrap();
    let settings = EstimateSettings::default();
    for input in [0, 1] {
        let c = Channel::new(0, input);
        let single = estimate(&problem, &model, c, &[0.8], &settings).unwrap();
        let joint = estimate_joint(&problem, &model, 0, &[input], &[0.8], &settings).unwrap();
        let (Outcome::Estimated(a), Outcome::Estimated(b)) = (&single, &joint[0].1) else {
            panic!("{single:?} {joint:?}")
        };
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-6 * x.abs().max(y.abs());
        assert!(
            close(a.gain.value, b.gain.value) && close(a.gain.low, b.gain.low),
            "{a:?}\n{b:?}"
        );
        assert!(
            close(a.time_constant.value, b.time_constant.value),
            "{a:?}\n{b:?}"
        );
        assert!(
            close(a.time_constant.high, b.time_constant.high),
            "{a:?}\n{b:?}"
        );
        assert!(
            close(a.dead_time_profile.at, b.dead_time_profile.at),
            "{a:?}\n{b:?}"
        );
        approx::assert_abs_diff_eq!(a.dead_time, b.dead_time, epsilon = 0.0);
    }
}

/// A channel that cannot be fitted has its reason; the rest are fitted without it.
#[test]
fn an_unsupported_channel_is_left_out_with_its_reason() {
    let (ds, u) = data(4000, 23);
    let rows = vec![vec![
        ChannelModel::from(MODEL[0]),
        ChannelModel::from(Sopdt::from_lags(-1.5, [5.0, 1.0], 0.0, 1.0)),
    ]];
    let model = TransferMatrix::new(rows, 1.0).unwrap();
    let problem = Problem::new(Data::new(&ds, &u), model.discretize().nominal_lags()).unwrap();
    let joint = estimate_joint(
        &problem,
        &model,
        0,
        &[0, 1],
        &[0.8],
        &EstimateSettings::default(),
    )
    .unwrap();
    assert!(matches!(joint[0].1, Outcome::Estimated(_)), "{joint:?}");
    assert_eq!(
        joint[1].1,
        Outcome::IllPosed(IllPosed::UnsupportedChannel {
            model_kind: "sopdt"
        })
    );
}
