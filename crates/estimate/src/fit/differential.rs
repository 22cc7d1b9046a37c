//! The prewhitened path (`G` run on `H⁻¹ u`, filtered once) against the
//! straightforward one (`H⁻¹` applied to `G u` at every evaluation): the same
//! outcome on closed-loop, open-loop, segmented, fractional-delay, white-noise
//! and ill-posed problems. The two differ only in rounding (about 1e-13 of a
//! residual); Levenberg–Marquardt, stopping at 30 ε, then lands within about
//! √ε of the same optimum, so values agree to 1e-6 relative and the dead time,
//! the grid point, exactly.

use plant::{Channel, Fopdt, Mismatch, TransferMatrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use signal::{Data, Problem, Segments};

use super::{Path, estimate_by};
use crate::result::{ChannelEstimate, Interval, Outcome};
use crate::settings::EstimateSettings;
use crate::support::{wood_berry, wood_berry_noise};

const TOLERANCE: f64 = 1e-6;

fn both(
    problem: &Problem<'_>,
    model: &TransferMatrix,
    channel: Channel,
    noise: &[f64],
) -> (Outcome, Outcome) {
    let settings = EstimateSettings::default();
    let run = |path| estimate_by(problem, model, channel, noise, &settings, path).unwrap();
    (run(Path::Prewhitened), run(Path::Direct))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOLERANCE * a.abs().max(b.abs())
}

fn same_interval(a: &Interval, b: &Interval) -> bool {
    close(a.value, b.value) && close(a.low, b.low) && close(a.high, b.high)
}

fn same_option(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => close(a, b),
        (None, None) => true,
        _ => false,
    }
}

fn same_estimate(a: &ChannelEstimate, b: &ChannelEstimate) -> bool {
    #[allow(clippy::float_cmp)]
    let same_dead_time = a.dead_time == b.dead_time;
    same_dead_time
        && a.channel == b.channel
        && a.residual_rows == b.residual_rows
        && same_interval(&a.gain, &b.gain)
        && same_interval(&a.time_constant, &b.time_constant)
        && close(a.residual_variance, b.residual_variance)
        && close(a.dead_time_profile.at, b.dead_time_profile.at)
        && same_option(a.dead_time_profile.below, b.dead_time_profile.below)
        && same_option(a.dead_time_profile.above, b.dead_time_profile.above)
}

/// Returns the fast path's outcome after checking it against the direct one.
fn assert_same(
    problem: &Problem<'_>,
    model: &TransferMatrix,
    channel: Channel,
    noise: &[f64],
) -> Outcome {
    let (fast, direct) = both(problem, model, channel, noise);
    match (&fast, &direct) {
        (Outcome::Estimated(a), Outcome::Estimated(b)) => {
            assert!(same_estimate(a, b), "prewhitened {a:?}\ndirect {b:?}");
        }
        // A reason carries numbers (a width, a bound) that rounding may move in
        // their last digits; the reason itself must be the same.
        (Outcome::IllPosed(a), Outcome::IllPosed(b)) => {
            assert_eq!(a.kind(), b.kind(), "prewhitened {a:?}\ndirect {b:?}");
        }
        _ => panic!("prewhitened {fast:?}\ndirect {direct:?}"),
    }
    fast
}

const G21: Channel = Channel {
    output: 1,
    input: 0,
};
const G12: Channel = Channel {
    output: 0,
    input: 1,
};

#[test]
fn closed_loop_wood_berry_channels_agree() {
    let model = TransferMatrix::wood_berry();
    let cases = [
        (
            vec![Mismatch {
                gain: 1.5,
                ..Mismatch::none(G21)
            }],
            3,
        ),
        (
            vec![
                Mismatch {
                    gain: 1.5,
                    ..Mismatch::none(G12)
                },
                Mismatch {
                    time_constant: 2.0,
                    ..Mismatch::none(G21)
                },
            ],
            4,
        ),
    ];
    for (mismatch, seed) in cases {
        let record = wood_berry(&mismatch, 5000, seed);
        let problem = Problem::new(
            Data::new(&record.ds, &record.u),
            model.discretize().nominal_lags(),
        )
        .unwrap();
        for m in &mismatch {
            let noise = wood_berry_noise(m.channel.output);
            let outcome = assert_same(&problem, &model, m.channel, &noise);
            assert!(matches!(outcome, Outcome::Estimated(_)), "{outcome:?}");
        }
        // A healthy channel of the same data, and no noise filter at all.
        assert_same(&problem, &model, Channel::new(0, 0), &wood_berry_noise(0));
        assert_same(&problem, &model, G21, &[]);
    }
}

/// `ds = (G − Ĝ) u + v`, `v` AR(1) 0.9, a slowly switching ±1 input.
fn open_loop(
    model: Fopdt,
    real: Fopdt,
    samples: usize,
    seed: u64,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut level = 1.0;
    let u: Vec<f64> = (0..samples)
        .map(|_| {
            if rng.random::<f64>() < 0.03 {
                level = -level;
            }
            level
        })
        .collect();
    let mut noise = 0.0;
    let v: Vec<f64> = (0..samples)
        .map(|_| {
            let e: f64 = StandardNormal.sample(&mut rng);
            noise = 0.9 * noise + 0.5 * e;
            noise
        })
        .collect();
    let u = vec![u];
    let plant = TransferMatrix::new(vec![vec![real]], 1.0).unwrap();
    let mut y = plant::simulate(&plant.discretize(), &u).unwrap();
    y[0].iter_mut().zip(&v).for_each(|(y, v)| *y += v);
    let nominal = TransferMatrix::new(vec![vec![model]], 1.0).unwrap();
    let ds = plant::estimated_disturbance(&nominal.discretize(), &u, &y).unwrap();
    (ds, u)
}

#[test]
fn open_loop_segments_fractions_and_ill_posed_fits_agree() {
    let model = Fopdt {
        gain: 2.0,
        time_constant: 8.0,
        dead_time: 2.5,
    };
    let real = Fopdt {
        gain: 2.6,
        time_constant: 12.0,
        dead_time: 4.5,
    };
    let matrix = TransferMatrix::new(vec![vec![model]], 1.0).unwrap();
    let (ds, u) = open_loop(model, real, 4000, 12);
    let lags = matrix.discretize().nominal_lags();
    let segmented = Segments::new(vec![0..1500, 1600..1700, 1750..4000], 4000).unwrap();
    for segments in [Segments::whole(4000), segmented] {
        let problem = Problem::builder(Data::new(&ds, &u), lags.clone())
            .segments(segments)
            .build()
            .unwrap();
        for noise in [vec![0.9], vec![1.2, -0.35, 0.05]] {
            let outcome = assert_same(&problem, &matrix, Channel::new(0, 0), &noise);
            let Outcome::Estimated(e) = outcome else {
                panic!("{outcome:?}")
            };
            approx::assert_abs_diff_eq!(e.dead_time, 4.5, epsilon = 1e-12);
        }
    }
    // An input that barely moves: ill-posed on both paths, for the same reason.
    let tiny: Vec<Vec<f64>> = vec![u[0].iter().map(|v| 1e-5 * v).collect()];
    let problem = Problem::new(Data::new(&ds, &tiny), lags).unwrap();
    let outcome = assert_same(&problem, &matrix, Channel::new(0, 0), &[0.9]);
    assert!(matches!(outcome, Outcome::IllPosed(_)), "{outcome:?}");
}
