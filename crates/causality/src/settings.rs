//! Settings of the Granger diagnosis and the assistant noise model's reference.

use serde::Serialize;

use crate::error::CausalityError;
use crate::sample::MeanHandling;
use signal::Panel;
use signal::Segments;

/// The largest `max_order` (and so test order) [`GrangerSettings::validate`] accepts.
/// Callers size buffers by the order (e.g. `signal::Arma::ar_expansion(test_order)`,
/// the `2P`-column design of the full ARX model) before any sample count is checked,
/// so an absurd order must be refused first. 500 is 25 times the paper's 20; the full
/// model would have 1000 regressors and need at least 10 000 samples.
pub const MAX_ORDER: usize = 500;

/// Orders, significance and thresholds of the diagnosis (SPEC §4). `Default` is the
/// paper's setup.
#[derive(Clone, Debug, PartialEq)]
pub struct GrangerSettings {
    /// Largest AR/ARX order `P` of the sweep (`n = 1 … P`), `1 ≤ P ≤` [`MAX_ORDER`].
    /// Default 20.
    pub max_order: usize,
    /// Test order `n_t` of the decisions, `1 ≤ n_t ≤ P`. Default 20.
    pub test_order: usize,
    /// Family-wise significance `α`, split over the `n_y n_u` pairs (Bonferroni).
    /// Default 0.01.
    pub alpha: f64,
    /// Width `z` of the paper's limit band `b (1 ± z √(2/N_eff))`. Default 3.
    pub band_z: f64,
    /// Orders `1 … min(band_orders, max_order)` whose `σ²_R` are averaged into the
    /// benchmark `b` ([`GrangerSettings::band_orders_used`]): a sweep shorter than 5
    /// averages all its orders, so the defaults validate with any `max_order`.
    /// Default 5, at least 1.
    pub band_orders: usize,
    /// Paper rule: a coefficient is "over the limit" when `|α̂_k − α^ref_k|` exceeds
    /// this. Default 0.05.
    pub coefficient_tolerance: f64,
    /// Paper rule: a causal pair is located when at most this many coefficients are
    /// over the limit. Default 2.
    pub max_over_limit: usize,
    /// How series means enter the regressions: demeaned per segment, or also an
    /// intercept per segment in every regression. Default
    /// [`MeanHandling::Intercept`].
    pub mean: MeanHandling,
    /// How the nested regressions are factorized. Default [`Solver::Gram`].
    pub solver: Solver,
    /// Keep every order's coefficients of every model family
    /// ([`crate::OrderSweep::ar_coefficients`], [`crate::WindowSweep`]'s
    /// `ar_coefficients` and `input_coefficients`) in the diagnosis and its report.
    /// Default `false`: they are emptied once the decisions are made, and a pair
    /// keeps the AR part of ARX(n_t, full) only
    /// ([`crate::GrangerPair::test_ar_coefficients`]), so a report is a few kB per
    /// pair instead of `O(P²)` numbers per window.
    pub coefficients: bool,
    /// Run the (output, input) pairs of a diagnosis on the current rayon pool.
    /// Default `true`. Has no effect without the crate's `parallel` feature (on by
    /// default). Each pair is computed alone, so the result is the same bit for bit
    /// either way.
    pub parallel: bool,
}

/// How the nested least-squares families of the diagnosis are factorized (the
/// `solver` setting). Both give the `R` factor of `[X | x]` from which every order's
/// residual sum, coefficients and covariance follow.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// The Cholesky factor of the Gram matrix, assembled from `O(N·L)` lagged
    /// cross-products; a family whose pivot ratios fall below
    /// [`crate::GRAM_PIVOT_TOLERANCE`] is factorized by [`Solver::Qr`] instead (for
    /// a pair: all its ARX families). The default.
    #[default]
    Gram,
    /// Householder QR of the design, `O(N·p²)`: the reference implementation.
    Qr,
}

impl Solver {
    /// The setting's name as written in model files: `gram` or `qr`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Gram => "gram",
            Self::Qr => "qr",
        }
    }
}

impl Default for GrangerSettings {
    fn default() -> Self {
        Self {
            max_order: 20,
            test_order: 20,
            alpha: 0.01,
            band_z: 3.0,
            band_orders: 5,
            coefficient_tolerance: 0.05,
            max_over_limit: 2,
            mean: MeanHandling::Intercept,
            coefficients: false,
            solver: Solver::Gram,
            parallel: true,
        }
    }
}

impl GrangerSettings {
    /// The orders averaged into the band's benchmark: `min(band_orders, max_order)`.
    pub fn band_orders_used(&self) -> usize {
        self.band_orders.min(self.max_order)
    }

    /// `Ok` when every field is in range; otherwise the error names the field.
    pub fn validate(&self) -> Result<(), CausalityError> {
        let invalid = |field, value: String, expected| {
            Err(CausalityError::InvalidSetting {
                field,
                value,
                expected,
            })
        };
        if self.max_order == 0 || self.max_order > MAX_ORDER {
            return invalid(
                "max_order",
                self.max_order.to_string(),
                "between 1 and MAX_ORDER = 500",
            );
        }
        if self.test_order == 0 || self.test_order > self.max_order {
            return invalid(
                "test_order",
                self.test_order.to_string(),
                "between 1 and max_order",
            );
        }
        if !(self.alpha > 0.0 && self.alpha < 1.0) {
            return invalid("alpha", self.alpha.to_string(), "strictly between 0 and 1");
        }
        if !(self.band_z.is_finite() && self.band_z >= 0.0) {
            return invalid("band_z", self.band_z.to_string(), "finite and ≥ 0");
        }
        if self.band_orders == 0 {
            return invalid("band_orders", self.band_orders.to_string(), "at least 1");
        }
        if !(self.coefficient_tolerance.is_finite() && self.coefficient_tolerance >= 0.0) {
            return invalid(
                "coefficient_tolerance",
                self.coefficient_tolerance.to_string(),
                "finite and ≥ 0",
            );
        }
        Ok(())
    }
}

/// The reference `α^ref` of the assistant noise model, one entry per output.
#[derive(Clone, Debug, PartialEq)]
pub enum NoiseReference<'a> {
    /// AR-form coefficients of the configured noise model (any length; zero-padded
    /// or truncated to the test order), e.g. `signal::Arma::ar_expansion(n_t)`.
    Configured(Vec<Vec<f64>>),
    /// The baseline data's estimated disturbance `ds_i` (raw; demeaned here). Its
    /// AR(n_t) fit is the reference, and that fit's covariance enters the Wald `C`.
    Baseline(Panel<'a>),
    /// [`NoiseReference::Baseline`] for baseline data in segments: the AR(n_t) fit
    /// uses the estimation rows of `segments` only.
    BaselineSegments {
        /// `ds_i` of the baseline, whole series (samples outside the segments are
        /// never read).
        ds: Panel<'a>,
        /// The baseline's segments.
        segments: Segments,
    },
    /// No reference: the assistant rules do not run.
    None,
}
