//! Monte-Carlo sweeps: how often each method finds a mismatch, locates
//! it exactly, blames a healthy channel or says "ambiguous", as the mismatch grows
//! and the data shorten — with Wilson 95 % intervals.
//!
//! A sweep runs one scenario `runs` times per cell `(magnitude, samples)`:
//! - **Magnitude** `m` replaces the multiplier of every mismatch of the scenario:
//!   a gain or time-constant multiplier other than 1 becomes `m`, an added dead
//!   time becomes `(m − 1) θ̂` (the plant's dead time is `m θ̂`). `m = 1` is the
//!   healthy plant (the false-alarm case) and its truth is empty. A scenario with
//!   no mismatch (a changed disturbance) has nothing to scale and runs at `m = 1`
//!   only.
//! - **Runs** are independent: run `r` simulates the data with seed
//!   `seed + 2r` and, as every run does, its baseline with `seed + 2r + 1`, so
//!   `mpm run --seed <seed + 2r> --samples N` on the scenario at that magnitude
//!   reproduces the run. The same noise is used for every magnitude and length
//!   (common random numbers: the differences between cells are the mismatch and
//!   the length, not the draw), and a length `N` diagnoses the first `N` analysed
//!   samples of the longest simulation, which are bit for bit the samples of a
//!   simulation of length `N` (the loop is causal; tested).
//! - **Counting** ([`compare`]): per method and run, *detected* (an output the
//!   method flags has a mismatched channel), *exact* (the located set equals the
//!   truth), *false channel* (some located channel is not in the truth) and
//!   *ambiguous* (some output's verdict is `ambiguous`) and *confidently false*
//!   (a located channel is not in the truth and its output's verdict is
//!   `located`: the wrong answer a reader would act on; a method without
//!   verdicts, the band rule, is confident in every location). A method that could not
//!   run on a window (too short for the joint model, …) is left out of that
//!   cell's denominator; a run whose closed loop diverges is counted apart.
//! - **Rates** are fractions `k/n` with the Wilson score interval ([`wilson`]).
//!
//! Counts are integers added up, so the result does not depend on the thread
//! count, the order the runs finish in or how the runs are split into shards.

mod compare;
mod counts;
mod families;
mod magnitude;
mod plan;
mod rates;
mod run;
mod wilson;

pub use compare::{Answer, METHODS, Method, Outcome, compare, outcomes};
pub use counts::RunResult;
pub use counts::{CellCounts, Counts, Tally};
pub use families::{FAMILIES, Family, family};
pub use magnitude::{at_magnitude, effective_truth, has_mismatch};
pub use plan::{
    Cell, DEFAULT_MAGNITUDES, DEFAULT_RUNS, DEFAULT_SAMPLES, DEFAULT_SEED, Plan, Shard, ShardOf,
    run_seed,
};
pub use rates::{RATES, Rate, RateRow, rows};
pub use run::{Control, RunOf, simulate_run, sweep};
pub use wilson::{Z_95, rate, wilson};

#[cfg(test)]
mod tests;
