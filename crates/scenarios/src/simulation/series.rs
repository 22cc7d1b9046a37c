//! The known signals of a scenario (set-points, dither, loads), sample by sample.
//!
//! Every signal is a function of the scenario and the seed only. Random signals
//! draw from their own ChaCha8 streams of the scenario seed (`set_stream`), so
//! adding one never changes the noise bits (stream 0) nor another table's draws.
//! Within a stream the tables draw one after the other, each for the whole run
//! (`total` samples, active or not): table 2 starts where table 1's last draw
//! ended. [`KnownSignals`] gives the values of sample k at sample k, with no
//! allocation per sample; each table's generator starts at its place in the
//! stream, found by running the tables before it over the run once.

use plant::{DiscretePlant, PlantError, TransferMatrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::format::{DitherSignal, Excitation, LoadShape, Prbs, sample_at};

/// ChaCha8 stream of the set-point PRBS (the noise uses stream 0).
const SETPOINT_STREAM: u64 = 1;
/// ChaCha8 stream of the dither signals.
const DITHER_STREAM: u64 = 2;

/// A random signal drawn sample by sample from its own copy of a stream.
#[derive(Debug, Clone)]
enum Draws {
    /// Blocks of `hold` samples at `±amplitude`, the sign drawn at each block's
    /// first sample.
    Prbs {
        prbs: Prbs,
        level: f64,
        left: usize,
        rng: ChaCha8Rng,
    },
    /// `std_dev · N(0, 1)` every sample.
    Gaussian { std_dev: f64, rng: ChaCha8Rng },
}

impl Draws {
    fn new(signal: DitherSignal, rng: ChaCha8Rng) -> Self {
        match signal {
            DitherSignal::Prbs(prbs) => Draws::Prbs {
                prbs,
                level: 0.0,
                left: 0,
                rng,
            },
            DitherSignal::Gaussian { std_dev } => Draws::Gaussian { std_dev, rng },
        }
    }

    fn next(&mut self) -> f64 {
        match self {
            Draws::Prbs {
                prbs,
                level,
                left,
                rng,
            } => {
                if *left == 0 {
                    *level = if rng.random_bool(0.5) {
                        prbs.amplitude
                    } else {
                        -prbs.amplitude
                    };
                    *left = prbs.hold;
                }
                *left -= 1;
                *level
            }
            Draws::Gaussian { std_dev, rng } => {
                let draw: f64 = StandardNormal.sample(rng);
                *std_dev * draw
            }
        }
    }

    /// The stream where the next table starts: after this one drew `total` samples.
    fn stream_after(&self, total: usize) -> ChaCha8Rng {
        let mut ahead = self.clone();
        for _ in 0..total {
            ahead.next();
        }
        match ahead {
            Draws::Prbs { rng, .. } | Draws::Gaussian { rng, .. } => rng,
        }
    }
}

/// One generator per table of a stream, in table order, each at its start.
fn generators<T>(
    seed: u64,
    stream: u64,
    total: usize,
    tables: &[T],
    signal: impl Fn(&T) -> DitherSignal,
) -> Vec<Draws> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    let mut all = Vec::with_capacity(tables.len());
    for (index, table) in tables.iter().enumerate() {
        let draws = Draws::new(signal(table), rng.clone());
        if index + 1 < tables.len() {
            rng = draws.stream_after(total);
        }
        all.push(draws);
    }
    all
}

/// A `[[load]]` table: its onset, shape and the channel it passes through.
#[derive(Debug, Clone)]
struct LoadCourse {
    output: usize,
    from: usize,
    shape: LoadShape,
    size: f64,
    channel: Option<DiscretePlant>,
    course: [f64; 1],
    effect: [f64; 1],
}

/// Sample by sample, the values of every known signal of a run of `total`
/// samples. `next` fills sample k's set-points, dither and loads.
#[derive(Debug, Clone)]
pub(crate) struct KnownSignals {
    initial: Vec<f64>,
    /// `(output, first sample, value)` of every `[[setpoint]]` step.
    steps: Vec<(usize, usize, f64)>,
    /// `(output, PRBS)` of every `[[setpoint_prbs]]`.
    setpoint_prbs: Vec<(usize, Draws)>,
    /// `(input, active samples, signal)` of every `[[dither]]`.
    dither: Vec<(usize, std::ops::Range<usize>, Draws)>,
    loads: Vec<LoadCourse>,
    inputs: usize,
    sample_time: f64,
    total: usize,
    k: usize,
}

impl KnownSignals {
    /// The signals of `excitation` for `total` samples of a plant with `inputs`
    /// inputs: set-points start at `initial`; the random ones from `seed`.
    pub(crate) fn new(
        excitation: &Excitation,
        initial: &[f64],
        inputs: usize,
        sample_time: f64,
        seed: u64,
        total: usize,
    ) -> Result<Self, PlantError> {
        let at = |t: f64| sample_at(t, sample_time).min(total);
        let steps = excitation
            .setpoint_steps
            .iter()
            .map(|step| (step.output, at(step.at), step.value))
            .collect();
        let prbs = generators(
            seed,
            SETPOINT_STREAM,
            total,
            &excitation.setpoint_prbs,
            |entry| DitherSignal::Prbs(entry.prbs),
        );
        let setpoint_prbs = excitation
            .setpoint_prbs
            .iter()
            .map(|entry| entry.output)
            .zip(prbs)
            .collect();
        let draws = generators(seed, DITHER_STREAM, total, &excitation.dither, |entry| {
            entry.signal
        });
        let dither = excitation
            .dither
            .iter()
            .zip(draws)
            .map(|(entry, draws)| {
                let from = at(entry.at);
                let until = entry.until.map_or(total, at);
                (entry.input, from..until.max(from), draws)
            })
            .collect();
        let loads = excitation
            .loads
            .iter()
            .map(|entry| {
                let channel = entry
                    .channel
                    .map(|channel| {
                        TransferMatrix::new(vec![vec![channel]], sample_time)
                            .map(|m| DiscretePlant::new(m.discretize()))
                    })
                    .transpose()?;
                Ok(LoadCourse {
                    output: entry.output,
                    from: at(entry.at),
                    shape: entry.shape,
                    size: entry.size,
                    channel,
                    course: [0.0],
                    effect: [0.0],
                })
            })
            .collect::<Result<_, PlantError>>()?;
        Ok(Self {
            initial: initial.to_vec(),
            steps,
            setpoint_prbs,
            dither,
            loads,
            inputs,
            sample_time,
            total,
            k: 0,
        })
    }

    /// Sample k's `r_i(k)`, `dither_j(k)` and `load_i(k)` (what the loads add to
    /// `y_i(k)`), k counting the calls from 0.
    pub(crate) fn next(
        &mut self,
        setpoints: &mut [f64],
        dither: &mut [f64],
        load: &mut [f64],
    ) -> Result<(), PlantError> {
        let k = self.k;
        self.k += 1;
        setpoints.copy_from_slice(&self.initial);
        for &(output, from, value) in &self.steps {
            if k >= from {
                setpoints[output] = value;
            }
        }
        for (output, draws) in &mut self.setpoint_prbs {
            setpoints[*output] += draws.next();
        }
        dither.fill(0.0);
        for (input, active, draws) in &mut self.dither {
            // Drawn every sample, active or not, so the tables after it keep
            // their places in the stream.
            let value = draws.next();
            if active.contains(&k) {
                dither[*input] = value;
            }
        }
        load.fill(0.0);
        for entry in &mut self.loads {
            entry.course[0] = match (k >= entry.from, entry.shape) {
                (false, _) => 0.0,
                (true, LoadShape::Step) => entry.size,
                (true, LoadShape::Ramp) => {
                    entry.size * ((k - entry.from) as f64 * self.sample_time)
                }
            };
            let effect = match &mut entry.channel {
                None => entry.course[0],
                Some(channel) => {
                    channel.output(&mut entry.effect)?;
                    channel.advance(&entry.course);
                    entry.effect[0]
                }
            };
            load[entry.output] += effect;
        }
        Ok(())
    }

    /// The largest `|r_i(k)|` and the largest `|load_i(k)|` over the run (a copy
    /// of the signals runs through every sample).
    pub(crate) fn peaks(&self) -> Result<(f64, f64), PlantError> {
        let mut signals = self.clone();
        signals.k = 0;
        let mut r = self.initial.clone();
        let mut d = vec![0.0; self.inputs];
        let mut l = vec![0.0; self.initial.len()];
        let peak = |m: f64, s: &[f64]| s.iter().fold(m, |m, x| m.max(x.abs()));
        let (mut setpoint, mut load) = (0.0_f64, 0.0_f64);
        for _ in 0..self.total {
            signals.next(&mut r, &mut d, &mut l)?;
            setpoint = peak(setpoint, &r);
            load = peak(load, &l);
        }
        Ok((setpoint, load))
    }
}
