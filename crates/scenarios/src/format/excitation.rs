//! The scenario's known signals besides the noise, as the scenario file declares
//! them: set-point steps and PRBS, dither on the inputs, load disturbances on the
//! outputs. `simulation::series` turns them into sample-by-sample series.

use plant::Fopdt;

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
