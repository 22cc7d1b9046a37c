//! How wrong is a located channel, and what should the controller's model say
//! instead: the closed-loop prediction-error estimate of one FOPDT channel
//! `G_ij(s) = K e^{−θ s}/(τ s + 1)` from the same routine data that located it.
//!
//! With the model's other channels of output `i` right, the estimated
//! disturbance is `ds_i = (G_ij − Ĝ_ij)(q) u_j + H_i(q) e_i` (SPEC §2.6), and
//!
//! `(K̂, τ̂, θ̂) = argmin Σ_t [H_i⁻¹(q)(ds_i(t) − (G(K, τ, θ) − Ĝ_ij)(q) u_j(t))]²`
//!
//! is the direct prediction-error method of closed-loop identification: with the
//! right noise model `H_i` the residual is the white innovation at the truth,
//! whatever the feedback does to `u_j`, so the estimate is consistent. `θ` runs
//! over a grid of samples around the model's (its fraction kept), `K` and `τ` by
//! Levenberg–Marquardt from the model's values at each grid point, `G(K, τ, θ)`
//! through `plant::Fopdt::discretize` (the plant's exact ZOH). The intervals of
//! `K` and `τ` are `± t_{N_r−3, 0.975} √diag(σ̂² (JᵀJ)⁻¹)`, `σ̂² = S/(N_r − 3)`,
//! `J` the Jacobian of the whitened residuals at the optimum; the dead time gets
//! the objective one sample either side. An ill-posed fit (constant input, an
//! interval wider than half its value, a flat objective, `τ` on its bound, `θ` on
//! the grid's edge) is an [`IllPosed`] reason, never numbers. Several wrong
//! channels of one output are fitted together by [`estimate_joint`] (one
//! objective over every `(K_j, τ_j)`, the dead times by coordinate search).
//!
//! ```
//! use estimate::{EstimateSettings, Outcome, estimate};
//! use plant::{Channel, Fopdt, TransferMatrix};
//! use rand::SeedableRng;
//! use rand_distr::{Distribution, StandardNormal};
//! use signal::{Data, Problem};
//!
//! // The model says K = 2, the plant has 3 (same τ = 5, θ = 3); open loop, a
//! // square-wave input, white measurement noise.
//! let fopdt = |gain| Fopdt { gain, time_constant: 5.0, dead_time: 3.0 };
//! let model = TransferMatrix::new(vec![vec![fopdt(2.0)]], 1.0)?;
//! let real = TransferMatrix::new(vec![vec![fopdt(3.0)]], 1.0)?;
//! let n = 2000;
//! let u = vec![(0..n).map(|t| if (t / 23 + t / 61) % 2 == 0 { 1.0 } else { -1.0 }).collect::<Vec<f64>>()];
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
//! let mut y = plant::simulate(&real.discretize(), &u)?;
//! y[0].iter_mut().for_each(|v| {
//!     let e: f64 = StandardNormal.sample(&mut rng);
//!     *v += 0.1 * e
//! });
//! let ds = plant::estimated_disturbance(&model.discretize(), &u, &y)?;
//!
//! let problem = Problem::new(Data::new(&ds, &u), model.discretize().nominal_lags())?;
//! let white_noise: [f64; 0] = [];
//! let outcome = estimate(&problem, &model, Channel::new(0, 0), &white_noise, &EstimateSettings::default())?;
//! let Outcome::Estimated(fit) = outcome else { panic!("ill-posed: {outcome:?}") };
//! assert!(fit.gain.contains(3.0), "{:?}", fit.gain);
//! assert!((fit.time_constant.value - 5.0).abs() < 0.2);
//! assert_eq!(fit.dead_time, 3.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod error;
mod fit;
mod joint;
mod response;
mod result;
mod settings;
#[cfg(test)]
#[path = "../tests/it/support.rs"]
mod support;

pub use error::EstimateError;
pub use fit::estimate;
pub use joint::{MAX_SWEEPS, estimate_joint};
pub use result::{
    BiasCorrection, ChannelEstimate, DeadTimeProfile, GainAndTau, IllPosed, Interval, Outcome,
};
pub use settings::EstimateSettings;

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
