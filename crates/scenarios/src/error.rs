//! Errors of the `scenarios` crate.

use thiserror::Error;

/// Where in a text file something is: 1-based line and column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

/// What can go wrong reading, running or diagnosing a scenario.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The TOML text does not parse, or a key is unknown or of the wrong type.
    #[error("{source_name}: {}{message}", at(.location))]
    Toml {
        /// The file (or built-in) name the text came from.
        source_name: String,
        /// Where the problem is, when known.
        location: Option<Location>,
        /// What is wrong, from the TOML reader.
        message: String,
    },
    /// A value parses but is not valid: names the key.
    #[error("{source_name}: {}{key}: {message}", at(.location))]
    Invalid {
        /// The file (or built-in) name.
        source_name: String,
        /// Where the value is, when known.
        location: Option<Location>,
        /// The dotted key, e.g. `model.gain` or `mismatch[2].tau`.
        key: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// No built-in scenario has this name.
    #[error("no built-in scenario named `{name}` (the built-ins are: {known})")]
    UnknownScenario {
        /// The requested name.
        name: String,
        /// The built-in names, comma separated.
        known: String,
    },
    /// The closed loop became unstable: stops before any statistics are computed.
    #[error(
        "the closed loop diverged at sample {sample}: {signal} = {value:e} (limit {limit:e}, \
         10^6 × the scale of the scenario's own signals); {}, so no diagnosis is computed",
        diverged_cause(*.mismatched)
    )]
    Diverged {
        /// 0-based sample index.
        sample: usize,
        /// Which signal left the bounds (e.g. `u1`, `y2`).
        signal: String,
        /// Its value there.
        value: f64,
        /// The bound it passed.
        limit: f64,
        /// Whether the simulated plant differs from the model: only then is the
        /// mismatch blamed.
        mismatched: bool,
    },
    /// Recorded data do not fit the model (missing column, too short, non-finite).
    #[error("{0}")]
    Data(String),
    /// The plant layer refused the model or the data.
    #[error(transparent)]
    Plant(#[from] plant::PlantError),
    /// The controller refused its settings or a measurement.
    #[error(transparent)]
    Mpc(#[from] mpc::MpcError),
    /// The Granger analysis refused the data.
    #[error(transparent)]
    Causality(#[from] causality::CausalityError),
    /// The decussation analysis refused the data.
    #[error(transparent)]
    Decussation(#[from] decussation::DecussationError),
    /// The partial-correlation analysis refused the data.
    #[error(transparent)]
    PartialCorrelation(#[from] partial_correlation::PartialCorrelationError),
    /// A sweep setting is not valid: names the setting (`--magnitudes`, …).
    #[error("--{key} {message}")]
    Sweep {
        /// The setting, as the `mpm sweep` flag names it.
        key: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// One run of a sweep failed: says which, so `mpm run` can reproduce it.
    #[error(
        "sweep of {scenario}, run {run} (seed {seed}), magnitude {magnitude}{}: {source}",
        samples.map_or_else(String::new, |n| format!(", {n} samples"))
    )]
    SweepRun {
        /// Scenario name.
        scenario: String,
        /// 0-based run index.
        run: usize,
        /// The run's data seed.
        seed: u64,
        /// The magnitude.
        magnitude: f64,
        /// The length diagnosed, when the diagnosis failed.
        samples: Option<usize>,
        /// What went wrong.
        source: Box<ScenarioError>,
    },
}

fn diverged_cause(mismatched: bool) -> &'static str {
    if mismatched {
        "the mismatch makes this MPC loop unstable"
    } else {
        "the plant equals the model here, so no mismatch is to blame: the controller \
         tuning or the scenario's signals (set-points, loads, dither) drive it"
    }
}

fn at(location: &Option<Location>) -> String {
    location.map_or_else(String::new, |l| format!("{l}: "))
}
