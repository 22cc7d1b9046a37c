//! `diagnose`: whitening, MQI, CAID and the crossing on one window (SPEC §5).

use crate::cross::{Abnormal, cross};
use crate::error::DecussationError;
use crate::indices::{
    abnormal_columns, abnormal_rows, caid_matrix, column_shifts, residual_variance,
    whitened_residual,
};
use crate::result::DecussationResult;
use crate::settings::DecussationSettings;
use causality::ArSpec;
use signal::{Arma, Data, Problem, SignalError};

/// Where the whitening filter `Ĥ_i⁻¹` and the reference variance `σ²_ref,i` of
/// each output come from. Borrowed: the caller keeps its noise model.
#[derive(Clone, Copy, Debug)]
pub enum Whitening<'a> {
    /// The configured noise model: `filters[i]` is `Ĥ_i` (monic ARMA, regression
    /// signs), `variances[i]` its innovation variance `σ²_i`, one per output.
    Configured {
        /// Noise filter `Ĥ_i` of each output.
        filters: &'a [Arma],
        /// Innovation variance `σ²_i` of each output.
        variances: &'a [f64],
    },
    /// No noise model: `Ĥ_i⁻¹ = 1 − Σ α_k q^{-k}` from the AR fit (order
    /// [`DecussationSettings::baseline_ar_order`], estimation sample
    /// `t = order … N_b−1`) of the baseline `ds_i`, and `σ²_ref,i` = the variance of
    /// the baseline's own whitened residual, computed like the data's, so the
    /// baseline's MQI is 1. The fit needs `N_b ≥ 11 × order` baseline samples.
    Baseline,
}

/// The decussation baseline of SPEC §5 on `problem`'s longest segment
/// ([`Problem::longest_segment`]: the whitening filter is recursive and cannot
/// cross a gap) against `baseline`, the same series of the healthy baseline window
/// (same counts, all of one length, which may differ from the data's). Every
/// window needs at least `skip + 2` samples; no series may be non-finite or
/// constant (a constant series has no correlation). The problem's lags are not
/// read; its names name the data's series and the baseline's (`baseline <name>`)
/// in errors.
pub fn diagnose(
    problem: &Problem<'_>,
    baseline: &Data<'_>,
    whitening: &Whitening<'_>,
    settings: &DecussationSettings,
) -> Result<DecussationResult, DecussationError> {
    settings.validate()?;
    let continuous = problem.longest_segment();
    let ds = continuous.data().disturbance.series();
    let inputs = continuous.data().inputs.series();
    let baseline_ds = baseline.disturbance.series();
    let baseline_inputs = baseline.inputs.series();
    check_count("baseline ds", ds.len(), baseline_ds.len())?;
    check_count("baseline inputs", inputs.len(), baseline_inputs.len())?;
    let names = problem.names();
    check_window("", ds, inputs, names, settings.skip)?;
    check_window(
        "baseline",
        baseline_ds,
        baseline_inputs,
        names,
        settings.skip,
    )?;

    let (filters, reference_variance) = match *whitening {
        Whitening::Configured { filters, variances } => configured(ds.len(), filters, variances)?,
        Whitening::Baseline => baseline_whitening(baseline_ds, settings)?,
    };

    let mut residual_variances = Vec::with_capacity(ds.len());
    for (i, (disturbance, filter)) in ds.iter().zip(&filters).enumerate() {
        let residual = whitened_residual(disturbance, filter, settings.skip)?;
        residual_variances.push(residual_variance(&residual, &names.ds[i])?);
    }
    let mqi: Vec<f64> = reference_variance
        .iter()
        .zip(&residual_variances)
        .map(|(reference, residual)| reference / residual)
        .collect();

    let caid = caid_matrix(ds, inputs, "data")?;
    let caid_baseline = caid_matrix(baseline_ds, baseline_inputs, "baseline")?;
    let column_shift = column_shifts(&caid, &caid_baseline);
    let rows = abnormal_rows(&mqi, settings.mqi_threshold);
    let columns = abnormal_columns(&column_shift, settings.caid_threshold);
    let located = cross(&Abnormal {
        rows: &rows,
        columns: &columns,
    });
    Ok(DecussationResult {
        mqi,
        caid,
        caid_baseline,
        abnormal_rows: rows,
        abnormal_columns: columns,
        located,
        column_shift,
        reference_variance,
        residual_variance: residual_variances,
    })
}

fn check_count(what: &'static str, expected: usize, found: usize) -> Result<(), DecussationError> {
    if expected == found {
        Ok(())
    } else {
        Err(DecussationError::SeriesCount {
            what,
            expected,
            found,
        })
    }
}

/// One window: every series as long as the first output's, long enough for the
/// skipped start, finite, and not constant ([`signal::check_varying`]); series
/// named `<window> <name>` (the data's by their names alone).
fn check_window(
    window: &str,
    ds: &[&[f64]],
    inputs: &[&[f64]],
    names: &signal::SeriesNames,
    skip: usize,
) -> Result<(), DecussationError> {
    let label = |name: &str| {
        if window.is_empty() {
            name.to_owned()
        } else {
            format!("{window} {name}")
        }
    };
    let first_name = label(&names.ds[0]);
    let first = &ds[0];
    let named = ds
        .iter()
        .zip(&names.ds)
        .chain(inputs.iter().zip(&names.inputs))
        .map(|(s, name)| (label(name), s));
    for (name, series) in named {
        signal::check_same_length(first, &first_name, series, &name)?;
        let needed = skip.saturating_add(2);
        if series.len() < needed {
            return Err(DecussationError::TooShort {
                series: name,
                samples: series.len(),
                needed,
                skip,
            });
        }
        // The rule every crate shares, so a series `causality` calls constant is
        // constant here too.
        signal::check_varying(series, &name).map_err(|error| match error {
            SignalError::Constant { what } => DecussationError::ConstantSeries { series: what },
            other => DecussationError::Signal(other),
        })?;
    }
    Ok(())
}

/// The configured filters and variances, one per output, each usable.
fn configured(
    outputs: usize,
    filters: &[Arma],
    variances: &[f64],
) -> Result<(Vec<Arma>, Vec<f64>), DecussationError> {
    check_count("noise filters", outputs, filters.len())?;
    check_count("noise variances", outputs, variances.len())?;
    for (i, filter) in filters.iter().enumerate() {
        filter
            .check_invertible()
            .map_err(|source| DecussationError::NoiseModel {
                output: i + 1,
                source,
            })?;
    }
    if let Some((i, &value)) = variances
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.is_finite() && **v > 0.0))
    {
        return Err(DecussationError::InvalidNoiseVariance {
            output: i + 1,
            value,
        });
    }
    Ok((filters.to_vec(), variances.to_vec()))
}

/// `Ĥ_i⁻¹` from the AR fit of each baseline `ds_i`, and `σ²_ref,i` = the variance
/// of the baseline's own whitened residual.
fn baseline_whitening(
    baseline_ds: &[&[f64]],
    settings: &DecussationSettings,
) -> Result<(Vec<Arma>, Vec<f64>), DecussationError> {
    let order = settings.baseline_ar_order;
    let mut filters = Vec::with_capacity(baseline_ds.len());
    let mut variances = Vec::with_capacity(baseline_ds.len());
    for (i, disturbance) in baseline_ds.iter().enumerate() {
        let series = format!("baseline ds_{}", i + 1);
        let spec = ArSpec {
            order,
            largest_lag: order,
        };
        let fit = causality::fit_ar(disturbance, &spec).map_err(|source| {
            DecussationError::BaselineFit {
                series: series.clone(),
                source,
            }
        })?;
        let filter = Arma::autoregressive(fit.coefficients)?;
        let residual = whitened_residual(disturbance, &filter, settings.skip)?;
        variances.push(residual_variance(&residual, &series)?);
        filters.push(filter);
    }
    Ok((filters, variances))
}
