//! AR/ARX least squares, Granger-causality tests and the assistant noise model
//! (SPEC §4).
//!
//! For output `i` (target `x = ds_i`, the estimated disturbance) and input `j`
//! (`z = u_j`), all series demeaned, every model on the common estimation sample
//! `t = L … N−1`, `N_eff = N − L`, for `n = 1 … P` (`P` = `max_order`):
//!
//! - AR(n): `x(t) = Σ_{k=1}^{n} α_k x(t−k) + ε(t)`, `σ²_R(n) = RSS_R/N_eff`;
//! - ARX(n): AR(n) plus `z(t−s) … z(t−s−m+1)`, `σ²_F(n) = RSS_F/N_eff`, in the lag
//!   windows `full` (`s = 1`, `m = n`), `paper-1` (`s = d_ij + 1`, `m = 1`) and
//!   `paper-2` (`m = 2`);
//! - Granger index `g(n) = ln(σ²_R(n)/σ²_F(n))`;
//! - `F = ((RSS_R − RSS_F)/m) / (RSS_F/(N_eff − c − n − m))` with p-value from
//!   `F(m, N_eff − c − n − m)`, `c` the intercepts of the design: one per segment
//!   with [`MeanHandling::Intercept`] (the default), none with
//!   [`MeanHandling::Demean`];
//! - limit band `b_i (1 ± z √(2/N_eff))`, `b_i` the mean of `σ²_R(1 … 5)`.
//!
//! Decisions at the test order `n_t`: a pair is **causal** when its `full` p-value is
//! below `α/(n_y n_u)`; an output is mismatched when one of its pairs is causal. The
//! **assistant noise model** compares the AR part `α̂` of ARX(n_t, full) with a
//! reference `α^ref`: the paper rule counts `over_limit = #{k : |α̂_k − α^ref_k| > 0.05}`
//! (located when `≤ 2`); the Wald rule computes `W = δᵀ C⁻¹ δ`, `δ = α̂ − α^ref`,
//! `C` the AR block of `σ̂²(XᵀX)⁻¹` (`σ̂² = RSS/(N_eff − 2n_t)`, plus the reference's
//! covariance when it was fitted to baseline data), `p = P(χ²_{n_t} > W)`, and locates
//! per mismatched output the causal input with the smallest `W`.
//!
//! Every model family of a pair (AR; ARX `full`, `paper-1`, `paper-2`) is one
//! factor `R` of a design whose column prefixes are the models of each order: by
//! default the Cholesky factor of its Gram matrix, assembled from lagged
//! cross-products ([`Solver::Gram`], with a fallback to QR on ill-conditioned
//! designs), or a Householder QR ([`Solver::Qr`], the reference).
//!
//! ```
//! use causality::{diagnose, Channel, Data, GrangerSettings, LagMatrix, NoiseReference, Problem};
//! use rand::SeedableRng;
//! use rand_chacha::ChaCha8Rng;
//! use rand_distr::{Distribution, StandardNormal};
//!
//! // u white; ds(t) = 0.5 ds(t−1) + 0.8 u(t−2) + e(t): u drives ds.
//! let mut rng = ChaCha8Rng::seed_from_u64(7);
//! let n = 1500;
//! let u: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
//! let mut ds = vec![0.0; n];
//! for t in 2..n {
//!     let e: f64 = StandardNormal.sample(&mut rng);
//!     ds[t] = 0.5 * ds[t - 1] + 0.8 * u[t - 2] + e;
//! }
//! let settings = GrangerSettings { max_order: 6, test_order: 6, ..GrangerSettings::default() };
//! let reference = NoiseReference::Configured(vec![vec![0.5]]);
//! // Borrowed, series-major: one slice per output's ds and per input; the nominal
//! // lag s = d + 1 = 2 of the one channel. Checked once, here.
//! let (ds, u) = (vec![ds], vec![u]);
//! let problem = Problem::new(Data::new(&ds, &u), LagMatrix::new(vec![vec![2]])?)?;
//! let diagnosis = diagnose(&problem, &reference, &settings)?;
//! let pair = &diagnosis.granger[0];
//! assert!(pair.causal && pair.p_value() < 1e-10);
//! assert_eq!(diagnosis.located.granger_wald, vec![Channel::new(0, 0)]);
//! assert!(pair.residual_variance() < pair.sweep.ar_variance[5]);
//! # Ok::<(), causality::CausalityError>(())
//! ```
//!
//! Every entry point that locates channels is named `diagnose` (here
//! [`diagnose`] and [`diagnose_joint`]; `partial_correlation::diagnose`,
//! `decussation::diagnose`) and takes a [`Problem`]; `fit_*` and [`order_sweep`]
//! estimate models and decide nothing; [`granger_test`] is the plain two-series
//! test of R's `lmtest::grangertest` and statsmodels' `grangercausalitytests`.
//!
//! Features: `parallel` (default) runs the pairs of a diagnosis on the current
//! rayon pool ([`GrangerSettings::parallel`]); without it `rayon` is not a
//! dependency and the pairs run one after the other, with the same result.
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod assistant;
mod bonferroni;
mod diagnosis;
mod distributions;
mod error;
mod gram;
mod granger_test;
mod joint;
mod least_squares;
mod pair;
mod sample;
mod settings;
mod sweep;
mod verdict;

pub use assistant::AssistantPair;
pub use bonferroni::pair_alpha;
pub use diagnosis::{Diagnosis, Located, NotLocated, ReferenceKind, diagnose, largest_lag};
pub use distributions::{chi_square_survival, f_survival};
pub use error::CausalityError;
pub use gram::GRAM_PIVOT_TOLERANCE;
pub use granger_test::{GrangerTest, GrangerTestSettings, granger_test};
pub use joint::{JointBlock, JointDiagnosis, JointOutput, diagnose_joint};
pub use least_squares::{
    ArFit, ArSpec, ArxFit, ArxSpec, CovarianceEntry, InputLags, MEMORY_LIMIT_BYTES, RANK_TOLERANCE,
    SAMPLES_PER_REGRESSOR, fit_ar, fit_arx,
};
pub use pair::GrangerPair;
pub use sample::{MeanHandling, Segments};
pub use settings::{GrangerSettings, MAX_ORDER, NoiseReference, Solver};
pub use signal::{
    Channel, Data, LagMatrix, Panel, Problem, ProblemBuilder, SeriesNames, one_based,
};
pub use sweep::{LagWindow, NominalLag, OrderSweep, SweepSpec, WindowSweep, order_sweep};
pub use verdict::{
    GrangerVerdicts, OutputVerdict, Verdict, VerdictSettings, decades, granger_verdicts,
    near_threshold, p_value_verdict, wald_verdict,
};

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
