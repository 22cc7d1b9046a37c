//! The sample-by-sample series of a scenario's known signals (set-points, dither,
//! loads), computed before the closed loop runs.
//!
//! Every series is a function of the scenario and the seed only. Random signals
//! draw from their own ChaCha8 streams of the scenario seed (`set_stream`), so
//! adding one never changes the noise bits (stream 0) nor another table's draws.

use plant::{PlantError, TransferMatrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::format::{DitherSignal, Excitation, LoadShape, Prbs, sample_at};

/// ChaCha8 stream of the set-point PRBS (the noise uses stream 0).
const SETPOINT_STREAM: u64 = 1;
/// ChaCha8 stream of the dither signals.
const DITHER_STREAM: u64 = 2;

/// Every known signal over `total` samples, `[signal][k]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Series {
    /// `r_i(k)`.
    pub setpoints: Vec<Vec<f64>>,
    /// `dither_j(k)`.
    pub dither: Vec<Vec<f64>>,
    /// `load_i(k)`: what the loads add to `y_i(k)`.
    pub load: Vec<Vec<f64>>,
}

/// The series of `excitation` for `total` samples: set-points start at `initial`.
pub(crate) fn series(
    excitation: &Excitation,
    initial: &[f64],
    inputs: usize,
    sample_time: f64,
    seed: u64,
    total: usize,
) -> Result<Series, PlantError> {
    let mut setpoints: Vec<Vec<f64>> = initial.iter().map(|&r| vec![r; total]).collect();
    for step in &excitation.setpoint_steps {
        let from = sample_at(step.at, sample_time).min(total);
        setpoints[step.output][from..].fill(step.value);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(SETPOINT_STREAM);
    for entry in &excitation.setpoint_prbs {
        let prbs = prbs(entry.prbs, total, &mut rng);
        for (r, p) in setpoints[entry.output].iter_mut().zip(prbs) {
            *r += p;
        }
    }

    let mut dither = vec![vec![0.0; total]; inputs];
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(DITHER_STREAM);
    for entry in &excitation.dither {
        let signal = match entry.signal {
            DitherSignal::Prbs(p) => prbs(p, total, &mut rng),
            DitherSignal::Gaussian { std_dev } => (0..total)
                .map(|_| {
                    let draw: f64 = StandardNormal.sample(&mut rng);
                    std_dev * draw
                })
                .collect(),
        };
        let from = sample_at(entry.at, sample_time).min(total);
        let until = entry
            .until
            .map_or(total, |t| sample_at(t, sample_time).min(total));
        let active = from..until.max(from);
        dither[entry.input][active.clone()].copy_from_slice(&signal[active]);
    }

    let mut load = vec![vec![0.0; total]; initial.len()];
    for entry in &excitation.loads {
        let from = sample_at(entry.at, sample_time).min(total);
        let course: Vec<f64> = (0..total)
            .map(|k| match (k >= from, entry.shape) {
                (false, _) => 0.0,
                (true, LoadShape::Step) => entry.size,
                (true, LoadShape::Ramp) => entry.size * ((k - from) as f64 * sample_time),
            })
            .collect();
        let effect = match entry.channel {
            None => course,
            Some(channel) => {
                let model = TransferMatrix::new(vec![vec![channel]], sample_time)?.discretize();
                plant::simulate(&model, &[course])?.swap_remove(0)
            }
        };
        for (l, e) in load[entry.output].iter_mut().zip(effect) {
            *l += e;
        }
    }
    Ok(Series {
        setpoints,
        dither,
        load,
    })
}

/// `total` samples of `prbs`, the signs drawn from `rng` block by block.
fn prbs(prbs: Prbs, total: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut out = Vec::with_capacity(total);
    while out.len() < total {
        let level = if rng.random_bool(0.5) {
            prbs.amplitude
        } else {
            -prbs.amplitude
        };
        let block = prbs.hold.min(total - out.len());
        out.extend(std::iter::repeat_n(level, block));
    }
    out
}
