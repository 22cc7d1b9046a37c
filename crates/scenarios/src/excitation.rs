//! The scenario's known signals besides the noise: set-point steps and PRBS,
//! dither on the inputs, load disturbances on the outputs (issue 13), and the
//! sample-by-sample series they make.
//!
//! Every series is a function of the scenario and the seed only, computed before
//! the closed loop runs. Random signals draw from their own ChaCha8 streams of the
//! scenario seed (`set_stream`), so adding one never changes the noise bits
//! (stream 0) nor another table's draws.

use plant::{Fopdt, PlantError, TransferMatrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// ChaCha8 stream of the set-point PRBS (the noise uses stream 0).
const SETPOINT_STREAM: u64 = 1;
/// ChaCha8 stream of the dither signals.
const DITHER_STREAM: u64 = 2;

/// From time `at` on, output `output`'s set-point is `value` (`[[setpoint]]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetpointStep {
    /// 0-based output.
    pub output: usize,
    /// Time of the step (model time units, `t = k Ts`, burn-in included).
    pub at: f64,
    /// The new set-point.
    pub value: f64,
}

/// A pseudo-random binary signal: `±amplitude`, the sign drawn afresh (fair coin)
/// every `hold` samples from sample 0, so each level lasts at least `hold` samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prbs {
    /// Level `a > 0`: the signal is `+a` or `−a`.
    pub amplitude: f64,
    /// Samples per block, `≥ 1` (the minimum hold time).
    pub hold: usize,
}

/// A PRBS added to one output's set-point (`[[setpoint_prbs]]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetpointPrbs {
    /// 0-based output.
    pub output: usize,
    /// The signal.
    pub prbs: Prbs,
}

/// What a dither adds to an input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DitherSignal {
    /// `±amplitude` in blocks of `hold` samples.
    Prbs(Prbs),
    /// White Gaussian, standard deviation `std_dev`.
    Gaussian {
        /// Standard deviation of each sample.
        std_dev: f64,
    },
}

/// An excitation added to the move the MPC applies on one input (`[[dither]]`):
/// the plant receives `u(k) = u_mpc(k) + dither(k)`. The controller is not told;
/// its model runs on `u_mpc`, as when a test signal is added downstream of the
/// MPC. The recorded input is the applied `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dither {
    /// 0-based input.
    pub input: usize,
    /// The signal.
    pub signal: DitherSignal,
    /// Active from this time on (default 0).
    pub at: f64,
    /// Active before this time (default: to the end).
    pub until: Option<f64>,
}

/// The time course of a load.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadShape {
    /// `size` from `at` on.
    Step,
    /// `size · (t − at)` from `at` on (size per time unit).
    Ramp,
}

/// An unmeasured load disturbance on one output (`[[load]]`): the step or ramp is
/// added to the output directly, or, with `channel`, through that FOPDT channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// 0-based output.
    pub output: usize,
    /// Start time.
    pub at: f64,
    /// Step or ramp.
    pub shape: LoadShape,
    /// Step height, or ramp slope per time unit.
    pub size: f64,
    /// The load's own channel `K e^{−θs}/(τs + 1)`, when it is filtered.
    pub channel: Option<Fopdt>,
}

/// The known signals of a scenario. Empty (the default) for a regulator at fixed
/// set-points with noise only.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Excitation {
    /// Set-point steps, in file order (a later step on the same output wins from its time on).
    pub setpoint_steps: Vec<SetpointStep>,
    /// Set-point PRBS signals, at most one per output.
    pub setpoint_prbs: Vec<SetpointPrbs>,
    /// Dither signals, at most one per input.
    pub dither: Vec<Dither>,
    /// Load disturbances.
    pub loads: Vec<Load>,
}

impl Excitation {
    /// Whether there is no table at all (the closed loop is then exactly the
    /// regulator of SPEC §3).
    pub fn is_empty(&self) -> bool {
        self.setpoint_steps.is_empty()
            && self.setpoint_prbs.is_empty()
            && self.dither.is_empty()
            && self.loads.is_empty()
    }
}

/// The first sample `k` with `k Ts ≥ t` (a time within `1e-9` samples of a sample
/// counts as that sample).
pub fn sample_at(time: f64, sample_time: f64) -> usize {
    let samples = time / sample_time - 1e-9;
    if samples <= 0.0 {
        0
    } else {
        samples.ceil() as usize
    }
}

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
