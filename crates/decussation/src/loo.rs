//! The leave-one-out MQI rule (Li, Song, Zhang, Ye & Yang, Ind. Eng. Chem. Res.
//! 2017, in our reading) and the verdicts of both decussation rules.
//!
//! For channel `(i, j)` the model's contribution `ĝ_ij u_j` moves into the
//! disturbance, `ds_i^{(−ij)} = ds_i + ĝ_ij u_j = y_i − Σ_{l≠j} ĝ_il u_l`; the
//! disturbance model is refitted to it (AR of order `baseline_ar_order`, least
//! squares on the series itself), and `MQI_i^{(−ij)} = σ²_ref,i / var(ê^{(−ij)})`,
//! `ê^{(−ij)}` the series whitened by its own fit (first `skip` samples dropped).
//! The same refit on `ds_i` itself gives `MQI_i^{refit}`, the value each removal is
//! compared with. In an abnormal row (`MQI_i < mqi_threshold`, the crossing's
//! rows) the channel whose removal gives the largest `MQI_i^{(−ij)}` is the
//! deficient one.

use causality::{OutputVerdict, Verdict};
use serde::Serialize;
use signal::{Arma, Channel, Panel};

use crate::error::DecussationError;
use crate::indices::{residual_variance, whitened_residual};
use crate::result::DecussationResult;
use crate::settings::DecussationSettings;

/// The leave-one-out MQI of every channel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LeaveOneOut {
    /// `MQI_i^{refit}`: `ds_i` whitened by its own AR fit, one per output.
    pub mqi_refit: Vec<f64>,
    /// `MQI_i^{(−ij)}`, `[output][input]`.
    pub mqi: Vec<Vec<f64>>,
    /// Per abnormal row, the channel with the largest `MQI_i^{(−ij)}`, 0-based
    /// (serialized `[[o, i], …]` 1-based), sorted.
    pub located: Vec<Channel>,
    /// One verdict per output: **ambiguous** when `MQI_i` is within `mqi_band` of
    /// the threshold, or (abnormal row) when the two largest `MQI_i^{(−ij)}` are
    /// within `loo_band`; **none** for a normal row; else **located**. Margin:
    /// the gap between the two largest `MQI_i^{(−ij)}` in an abnormal row,
    /// `MQI_i − mqi_threshold` in a normal one.
    pub verdicts: Vec<OutputVerdict>,
}

/// `σ²_ref / var(ê)` with `ê` the series whitened by its own AR fit.
fn refit_mqi(
    series: &[f64],
    name: &str,
    reference_variance: f64,
    settings: &DecussationSettings,
) -> Result<f64, DecussationError> {
    let order = settings.baseline_ar_order;
    let spec = causality::ArSpec {
        order,
        largest_lag: order,
    };
    let fit = causality::fit_ar(series, &spec).map_err(|source| DecussationError::RefitFailed {
        series: name.to_owned(),
        source,
    })?;
    let filter = Arma::autoregressive(fit.coefficients)?;
    let residual = whitened_residual(series, &filter, settings.skip)?;
    Ok(reference_variance / residual_variance(&residual, name)?)
}

/// The leave-one-out rule on the data of [`crate::diagnose`]: `ds[i]` as given to
/// it, `contributions[i][j]` the nominal model's contribution `ĝ_ij u_j` over the
/// same window (zero for an absent channel), and `result` the crossing's result
/// (its abnormal rows and reference variances).
pub fn leave_one_out(
    disturbance: &Panel<'_>,
    contributions: &[Vec<Vec<f64>>],
    result: &DecussationResult,
    settings: &DecussationSettings,
) -> Result<LeaveOneOut, DecussationError> {
    settings.validate()?;
    let ds = disturbance.series();
    let n_y = ds.len();
    if contributions.len() != n_y || result.mqi.len() != n_y {
        return Err(DecussationError::SeriesCount {
            what: "channel contributions (outputs)",
            expected: n_y,
            found: contributions.len(),
        });
    }
    // Every refit of output i: `MQI_i` refitted, then with each channel moved.
    let refit_output = |i: usize| -> Result<(f64, Vec<f64>), DecussationError> {
        let disturbance = ds[i];
        let reference = result.reference_variance[i];
        let refit = refit_mqi(
            disturbance,
            &format!("data ds_{}", i + 1),
            reference,
            settings,
        )?;
        let without = |(j, contribution): (usize, &Vec<f64>)| {
            let name = format!("ds_{} without {}", i + 1, Channel::new(i, j));
            signal::check_same_length(disturbance, "data ds", contribution, &name)?;
            let moved: Vec<f64> = disturbance
                .iter()
                .zip(contribution)
                .map(|(d, c)| d + c)
                .collect();
            refit_mqi(&moved, &name, reference, settings)
        };
        // The refits are independent: on the rayon pool with the feature
        // `parallel` (a 1 × 1000 row is 1000 of them), the same numbers either
        // way; the first error in channel order.
        #[cfg(feature = "parallel")]
        let row: Vec<Result<f64, DecussationError>> = {
            use rayon::prelude::*;
            contributions[i]
                .par_iter()
                .enumerate()
                .map(without)
                .collect()
        };
        #[cfg(not(feature = "parallel"))]
        let row: Vec<Result<f64, DecussationError>> =
            contributions[i].iter().enumerate().map(without).collect();
        Ok((refit, row.into_iter().collect::<Result<Vec<f64>, _>>()?))
    };
    // The outputs likewise; the first error in output order.
    #[cfg(feature = "parallel")]
    let refits: Vec<Result<(f64, Vec<f64>), DecussationError>> = {
        use rayon::prelude::*;
        (0..n_y).into_par_iter().map(refit_output).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let refits: Vec<Result<(f64, Vec<f64>), DecussationError>> =
        (0..n_y).map(refit_output).collect();
    let mut mqi_refit = Vec::with_capacity(n_y);
    let mut mqi = Vec::with_capacity(n_y);
    let mut located = Vec::new();
    let mut verdicts = Vec::with_capacity(n_y);
    for (i, refits) in refits.into_iter().enumerate() {
        let (refit, row) = refits?;
        mqi_refit.push(refit);
        let abnormal = result.abnormal_rows.contains(&i);
        let near_row = (result.mqi[i] - settings.mqi_threshold).abs() < settings.mqi_band;
        let mut order: Vec<usize> = (0..row.len()).collect();
        order.sort_by(|&a, &b| row[b].total_cmp(&row[a]).then(a.cmp(&b)));
        let verdict = if abnormal {
            let best = order[0];
            located.push(Channel::new(i, best));
            let gap = order.get(1).map(|&second| row[best] - row[second]);
            let tied: Vec<usize> = {
                let mut t: Vec<usize> = order
                    .iter()
                    .copied()
                    .filter(|&j| row[best] - row[j] < settings.loo_band)
                    .collect();
                t.sort_unstable();
                t
            };
            let ambiguous = near_row || tied.len() > 1;
            OutputVerdict {
                output: i,
                verdict: if ambiguous {
                    Verdict::Ambiguous
                } else {
                    Verdict::Located
                },
                inputs: if ambiguous { tied } else { vec![best] },
                margin: gap,
            }
        } else {
            OutputVerdict {
                output: i,
                verdict: if near_row {
                    Verdict::Ambiguous
                } else {
                    Verdict::None
                },
                inputs: Vec::new(),
                margin: Some(result.mqi[i] - settings.mqi_threshold),
            }
        };
        verdicts.push(verdict);
        mqi.push(row);
    }
    located.sort_unstable();
    Ok(LeaveOneOut {
        mqi_refit,
        mqi,
        located,
        verdicts,
    })
}

/// The crossing's verdict per output: the row's located channels; **ambiguous**
/// when `MQI_i` is within `mqi_band` of the threshold or, in an abnormal row, a
/// column shift is within `caid_band` of `caid_threshold`; **none** without a
/// located channel; else **located**. Margin: the smallest of `|MQI_i − mqi_threshold|`
/// and (abnormal row) `|shift_j − caid_threshold|` over the columns.
pub fn crossing_verdicts(
    result: &DecussationResult,
    settings: &DecussationSettings,
) -> Vec<OutputVerdict> {
    (0..result.mqi.len())
        .map(|i| {
            let inputs: Vec<usize> = result
                .located
                .iter()
                .filter(|c| c.output == i)
                .map(|c| c.input)
                .collect();
            let row_margin = (result.mqi[i] - settings.mqi_threshold).abs();
            let abnormal = result.abnormal_rows.contains(&i);
            let column_margin = result
                .column_shift
                .iter()
                .map(|s| (s - settings.caid_threshold).abs())
                .fold(f64::INFINITY, f64::min);
            let near =
                row_margin < settings.mqi_band || (abnormal && column_margin < settings.caid_band);
            let margin = if abnormal {
                row_margin.min(column_margin)
            } else {
                row_margin
            };
            OutputVerdict {
                output: i,
                verdict: if near {
                    Verdict::Ambiguous
                } else if inputs.is_empty() {
                    Verdict::None
                } else {
                    Verdict::Located
                },
                inputs,
                margin: Some(margin),
            }
        })
        .collect()
}
