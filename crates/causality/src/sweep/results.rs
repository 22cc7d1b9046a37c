//! What a sweep returns: the lag windows of the ARX models (and the nominal lag
//! that places the paper windows), and every order's curves of each window.

use serde::Serialize;

use crate::least_squares::InputLags;
use crate::settings::Solver;

/// Which lags of the input enter the ARX model of order `n` (SPEC §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LagWindow {
    /// `z(t−1) … z(t−n)`: as many input lags as AR lags. The window decisions use.
    Full,
    /// `z(t−s)` only, `s = d + 1` the nominal total lag (the paper's "one step" curve).
    Paper1,
    /// `z(t−s), z(t−s−1)` (the paper's "two step" curve).
    Paper2,
}

impl LagWindow {
    /// The window's report name: `full`, `paper-1`, `paper-2`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Full => "full",
            Self::Paper1 => "paper-1",
            Self::Paper2 => "paper-2",
        }
    }

    /// The input lags of ARX(`order`) in this window, for the channel's nominal lag
    /// `s = d + 1`.
    pub fn input_lags(self, order: usize, nominal_lag: NominalLag) -> InputLags {
        let s = nominal_lag.0;
        match self {
            Self::Full => InputLags {
                first: 1,
                count: order,
            },
            Self::Paper1 => InputLags { first: s, count: 1 },
            Self::Paper2 => InputLags { first: s, count: 2 },
        }
    }
}

/// The ARX curves of one lag window, indexed by order `n − 1`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WindowSweep {
    /// The lag window.
    pub window: LagWindow,
    /// `σ²_F(n) = RSS_F/N_eff`.
    pub residual_variance: Vec<f64>,
    /// Granger index `g(n) = ln(σ²_R(n)/σ²_F(n))`.
    pub index: Vec<f64>,
    /// `F = ((RSS_R − RSS_F)/m) / (RSS_F/(N_eff − c − n − m))`, `m` the input lags
    /// of the window, `c` the intercepts of the design (one per segment with
    /// [`crate::MeanHandling::Intercept`], the default; none with [`crate::MeanHandling::Demean`]).
    pub f_stat: Vec<f64>,
    /// Survival of `F(m, N_eff − c − n − m)` at `f_stat`.
    pub p_value: Vec<f64>,
    /// The F test's numerator degrees of freedom `m` (the window's input lags).
    pub df_num: Vec<usize>,
    /// Its denominator degrees of freedom `N_eff − c − n − m`.
    pub df_denom: Vec<usize>,
    /// `α̂_1 … α̂_n` of ARX(n).
    pub ar_coefficients: Vec<Vec<f64>>,
    /// Input coefficients of ARX(n), in the order of their lags.
    pub input_coefficients: Vec<Vec<f64>>,
}

/// Every order of one (output, input) pair on one estimation sample.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OrderSweep {
    /// `1 … max_order`.
    pub orders: Vec<usize>,
    /// `N_eff = N − L`.
    pub effective_samples: usize,
    /// `s = d + 1`, first input lag of the paper windows.
    pub nominal_lag: usize,
    /// `σ²_R(n) = RSS_R/N_eff` of AR(n).
    pub ar_variance: Vec<f64>,
    /// `α̂_1 … α̂_n` of AR(n).
    pub ar_coefficients: Vec<Vec<f64>>,
    /// Window `full`.
    pub full: WindowSweep,
    /// Window `paper-1`.
    pub paper1: WindowSweep,
    /// Window `paper-2`.
    pub paper2: WindowSweep,
    /// How this pair's families were factorized: [`Solver::Gram`] when the AR
    /// family and all three ARX families came from the Gram path, [`Solver::Qr`]
    /// when QR was asked for or any of them fell back to it. Not serialized.
    #[serde(skip)]
    pub solver: Solver,
}

impl OrderSweep {
    /// Empties every coefficient list (the curves stay), see
    /// [`crate::GrangerSettings::coefficients`].
    pub fn drop_coefficients(&mut self) {
        self.ar_coefficients = Vec::new();
        for w in [&mut self.full, &mut self.paper1, &mut self.paper2] {
            w.ar_coefficients = Vec::new();
            w.input_coefficients = Vec::new();
        }
    }

    /// The curves of `window`.
    pub fn window(&self, window: LagWindow) -> &WindowSweep {
        match window {
            LagWindow::Full => &self.full,
            LagWindow::Paper1 => &self.paper1,
            LagWindow::Paper2 => &self.paper2,
        }
    }
}

/// The channel's nominal lag `s = d + 1`, the first input lag of the `paper-1` and
/// `paper-2` windows (a newtype, so it is not taken for an order).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NominalLag(pub usize);
