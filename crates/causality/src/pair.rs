//! One (output, input) pair's Granger sweep and decisions, and how it serializes
//! to the report keys of SPEC §6 (0-based in Rust, 1-based in the report).

use serde::Serialize;
use serde::ser::Serializer;

use crate::sweep::{OrderSweep, WindowSweep};
use signal::Channel;

/// The Granger sweep and decisions of one (output, input) pair.
#[derive(Clone, Debug, PartialEq)]
pub struct GrangerPair {
    /// Output `i`, 0-based (serialized 1-based).
    pub output: usize,
    /// Input `j`, 0-based (serialized 1-based).
    pub input: usize,
    /// All orders, all windows, with coefficients.
    pub sweep: OrderSweep,
    /// The output's limit band `[b(1 − z√(2/N_eff)), b(1 + z√(2/N_eff))]`.
    pub band: [f64; 2],
    /// F-test (window `full`, order `n_t`) p-value below `α/(n_y n_u)`.
    pub causal: bool,
    /// The paper's band rule: `σ²_F(n_t)` (window `full`) below the band.
    pub band_causal: bool,
    /// The test order `n_t` of the decisions.
    pub test_order: usize,
    /// `α̂_1 … α̂_{n_t}`, the AR part of ARX(n_t, full): what the assistant noise
    /// model compares with its reference (kept when the sweep's every-order
    /// coefficients are not, see [`GrangerSettings::coefficients`](crate::GrangerSettings::coefficients)).
    pub test_ar_coefficients: Vec<f64>,
}

impl GrangerPair {
    /// The channel of the pair.
    pub fn channel(&self) -> Channel {
        Channel::new(self.output, self.input)
    }

    /// `F` of window `full` at the test order.
    pub fn f_stat(&self) -> f64 {
        self.sweep.full.f_stat[self.test_order - 1]
    }

    /// The p-value of window `full` at the test order, which decides `causal`.
    pub fn p_value(&self) -> f64 {
        self.sweep.full.p_value[self.test_order - 1]
    }

    /// `σ²_F(n_t)` of window `full`, which the band rule compares with the band.
    pub fn residual_variance(&self) -> f64 {
        self.sweep.full.residual_variance[self.test_order - 1]
    }
}

/// The serialized form: SPEC §6 keys first, then the paper windows and coefficients.
#[derive(Serialize)]
struct GrangerPairReport<'a> {
    output: usize,
    input: usize,
    orders: &'a [usize],
    var_ar: &'a [f64],
    var_arx: &'a [f64],
    index: &'a [f64],
    f_stat: &'a [f64],
    p_value: &'a [f64],
    df_num: &'a [usize],
    df_denom: &'a [usize],
    band: [f64; 2],
    causal: bool,
    band_causal: bool,
    nominal_lag: usize,
    var_arx_paper1: &'a [f64],
    index_paper1: &'a [f64],
    f_stat_paper1: &'a [f64],
    p_value_paper1: &'a [f64],
    df_num_paper1: &'a [usize],
    df_denom_paper1: &'a [usize],
    var_arx_paper2: &'a [f64],
    index_paper2: &'a [f64],
    f_stat_paper2: &'a [f64],
    p_value_paper2: &'a [f64],
    df_num_paper2: &'a [usize],
    df_denom_paper2: &'a [usize],
    ar_coefficients_test: &'a [f64],
    #[serde(skip_serializing_if = "Option::is_none")]
    coefficients: Option<CoefficientsReport<'a>>,
}

#[derive(Serialize)]
struct CoefficientsReport<'a> {
    ar: &'a [Vec<f64>],
    full: WindowCoefficients<'a>,
    paper1: WindowCoefficients<'a>,
    paper2: WindowCoefficients<'a>,
}

#[derive(Serialize)]
struct WindowCoefficients<'a> {
    ar: &'a [Vec<f64>],
    input: &'a [Vec<f64>],
}

fn window_coefficients(w: &WindowSweep) -> WindowCoefficients<'_> {
    WindowCoefficients {
        ar: &w.ar_coefficients,
        input: &w.input_coefficients,
    }
}

impl Serialize for GrangerPair {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let s = &self.sweep;
        GrangerPairReport {
            output: self.output + 1,
            input: self.input + 1,
            orders: &s.orders,
            var_ar: &s.ar_variance,
            var_arx: &s.full.residual_variance,
            index: &s.full.index,
            f_stat: &s.full.f_stat,
            p_value: &s.full.p_value,
            df_num: &s.full.df_num,
            df_denom: &s.full.df_denom,
            band: self.band,
            causal: self.causal,
            band_causal: self.band_causal,
            nominal_lag: s.nominal_lag,
            var_arx_paper1: &s.paper1.residual_variance,
            index_paper1: &s.paper1.index,
            f_stat_paper1: &s.paper1.f_stat,
            p_value_paper1: &s.paper1.p_value,
            df_num_paper1: &s.paper1.df_num,
            df_denom_paper1: &s.paper1.df_denom,
            var_arx_paper2: &s.paper2.residual_variance,
            index_paper2: &s.paper2.index,
            f_stat_paper2: &s.paper2.f_stat,
            p_value_paper2: &s.paper2.p_value,
            df_num_paper2: &s.paper2.df_num,
            df_denom_paper2: &s.paper2.df_denom,
            ar_coefficients_test: &self.test_ar_coefficients,
            coefficients: (!s.ar_coefficients.is_empty()).then(|| CoefficientsReport {
                ar: &s.ar_coefficients,
                full: window_coefficients(&s.full),
                paper1: window_coefficients(&s.paper1),
                paper2: window_coefficients(&s.paper2),
            }),
        }
        .serialize(serializer)
    }
}
