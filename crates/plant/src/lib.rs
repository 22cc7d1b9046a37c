//! MIMO plants for mpm: validated transfer matrices, exact zero-order-hold
//! discretization (fractional dead times included), delay lines, output noise,
//! model-plant mismatch and the estimated disturbance.
//!
//! A channel is one of the [`ChannelModel`] kinds: FOPDT (the default), SOPDT
//! (two lags or τ and ζ, optional lead), integrating (optional lag), a
//! step-response curve as a DMC controller stores it, or blank. An FOPDT
//! channel is `G_ij(s) = K e^{−θ s} / (τ s + 1)`. With `θ = (d + f) Ts`,
//! `a = e^{−Ts/τ}`, `c = e^{−(1−f) Ts/τ}` (SPEC §2.2):
//!
//! `x_ij(k+1) = a x_ij(k) + K(1 − c) u_j(k − d) + K(c − a) u_j(k − d − 1)`,
//!
//! `y_i(k) = Σ_j x_ij(k) + v_i(k)`, `v_i = H_i(q) e_i` (SPEC §2.3–2.4). The
//! estimated disturbance is `ds = y − Ĝ u` (SPEC §2.6).
//!
//! ```
//! use plant::{Channel, DiscretePlant, TransferMatrix};
//! let model = TransferMatrix::wood_berry().discretize();
//! let g21 = model.channel(Channel::new(1, 0));
//! assert_eq!(g21.delay, 7);
//! assert!((g21.first_order().unwrap().a - 0.912339).abs() < 1e-6);
//! // A unit step on u1: y2 stays zero through the dead time, then rises.
//! let mut plant = DiscretePlant::new(model);
//! let mut y = [0.0; 2];
//! for k in 0..8 {
//!     plant.step(&[1.0, 0.0], &mut y)?;
//!     assert_eq!(y[1] == 0.0, k < 7);
//! }
//! # Ok::<(), plant::PlantError>(())
//! ```
#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod discrete;
mod error;
mod expm;
mod kinds;
mod model;
mod noise;

pub use discrete::{
    DiscreteChannel, DiscreteModel, DiscretePlant, Dynamics, FirstOrder, InitialCondition,
    SecondOrder, StepCurve, estimated_disturbance, estimated_disturbance_from, simulate,
    simulate_from,
};
pub use error::PlantError;
pub use kinds::{ChannelModel, Integrating, MAX_STEP_RESPONSE_SAMPLES, Sopdt, StepResponse};
pub use model::{Fopdt, MAX_DELAY_SAMPLES, MAX_TIME_CONSTANT_SAMPLES, Mismatch, TransferMatrix};
pub use noise::{NoiseGenerator, NoiseModel};
/// The noise filters and series errors of this crate's API, so that a user needs
/// no direct dependency on `signal` to build a [`NoiseModel`].
pub use signal::{Arma, Channel, LagMatrix, SignalError};

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
