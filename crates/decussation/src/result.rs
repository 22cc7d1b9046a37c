//! The decussation result and its 1-based report form (SPEC §6).

use serde::Serialize;
use signal::{Channel, one_based};

/// MQI, CAID and the channels the cross rule locates, for one analysis window.
///
/// Fields are 0-based; serialization is 1-based and gives the `decussation`
/// object of the SPEC §6 report:
/// `{"mqi":[…],"caid":[[…]],"caid_baseline":[[…]],"abnormal_rows":[…],
/// "abnormal_columns":[…],"located":[[o,i],…],…}`, with `located` sorted.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct DecussationResult {
    /// `MQI_i = σ²_ref,i / var(ê_i)`, one per output.
    pub mqi: Vec<f64>,
    /// `CAID_ij = corr(u_j, ds_i)` on the data, `[output][input]`.
    pub caid: Vec<Vec<f64>>,
    /// The same on the baseline, `[output][input]`.
    pub caid_baseline: Vec<Vec<f64>>,
    /// Outputs `i` with `MQI_i < mqi_threshold`, ascending.
    #[serde(serialize_with = "one_based::list")]
    pub abnormal_rows: Vec<usize>,
    /// Inputs `j` with `max_i |CAID_ij − CAID^base_ij| > caid_threshold`, ascending.
    #[serde(serialize_with = "one_based::list")]
    pub abnormal_columns: Vec<usize>,
    /// The channels of `abnormal_rows × abnormal_columns`, sorted.
    pub located: Vec<Channel>,
    /// Per input `j`: `max_i |CAID_ij − CAID^base_ij|`, the value compared with
    /// `caid_threshold`.
    pub column_shift: Vec<f64>,
    /// `σ²_ref,i`, the numerator of each MQI: the configured innovation variance,
    /// or the variance of the baseline's own whitened residual.
    pub reference_variance: Vec<f64>,
    /// `var(ê_i)` on the data, the denominator of each MQI.
    pub residual_variance: Vec<f64>,
}
