//! The checks every fit runs before it factorizes: the start of the estimation
//! sample, the sample-count rule of SPEC §4, and a series fit to regress on.

use crate::error::CausalityError;
use crate::sample::{Design, Segments};

/// The SPEC §4 rule for a long enough window: `N_eff ≥ 10 ×` regressors.
pub const SAMPLES_PER_REGRESSOR: usize = 10;

/// The most one structure of a regression may hold, in bytes: a table of lagged
/// sums, a Gram matrix or a factor, a block of design rows. 1 GiB, so the largest
/// structures a diagnosis builds (the joint rule's design on every input at once)
/// fit on an ordinary machine, and a setting that would need more (a joint model of
/// hundreds of inputs at a high order) is refused by name before anything is
/// allocated, not ended by the operating system. The Gram path's lagged sums over
/// the limit fall back to the QR path, whose memory does not grow with the lags.
pub const MEMORY_LIMIT_BYTES: usize = 1 << 30;

/// Whether `elements` `f64`s (`None`: more than `usize` counts) fit in
/// [`MEMORY_LIMIT_BYTES`]: the one test of every size checked against it.
pub(crate) fn within_memory_limit(elements: Option<usize>) -> bool {
    elements
        .and_then(|e| e.checked_mul(std::mem::size_of::<f64>()))
        .is_some_and(|bytes| bytes <= MEMORY_LIMIT_BYTES)
}

/// Refuses `model` when its `structure` of `elements` `f64`s (`None`: more than
/// `usize` counts) would be over [`MEMORY_LIMIT_BYTES`].
pub(crate) fn check_memory(
    model: &str,
    structure: &dyn Fn() -> String,
    elements: Option<usize>,
) -> Result<(), CausalityError> {
    if within_memory_limit(elements) {
        return Ok(());
    }
    let bytes = elements.and_then(|e| e.checked_mul(std::mem::size_of::<f64>()));
    Err(CausalityError::MemoryLimit {
        model: model.to_owned(),
        structure: structure(),
        bytes: bytes.map_or_else(|| "more than usize::MAX".to_owned(), |b| b.to_string()),
        limit: MEMORY_LIMIT_BYTES,
    })
}

/// `L ≥` the longest lag of the model.
pub(crate) fn check_start(start: usize, max_lag: usize) -> Result<(), CausalityError> {
    if start < max_lag {
        Err(CausalityError::StartBeforeLag { start, max_lag })
    } else {
        Ok(())
    }
}

/// SPEC §4: `N_eff = N − L ≥ 10 × regressors` (`start` = `L`).
pub(crate) fn check_samples(
    model: &str,
    regressors: usize,
    samples: usize,
    start: usize,
) -> Result<(), CausalityError> {
    let needed_effective = SAMPLES_PER_REGRESSOR.saturating_mul(regressors);
    let needed_samples = start.saturating_add(needed_effective);
    if samples < needed_samples {
        Err(CausalityError::TooFewSamples {
            model: model.to_owned(),
            regressors,
            samples,
            start,
            needed_effective,
            needed_samples,
        })
    } else {
        Ok(())
    }
}

/// The sample-count rule on the estimation rows of `design`: `N_eff ≥ 10 ×` the
/// lag regressors (intercepts not counted), and at least one residual degree of
/// freedom beyond the regressors and intercepts. One whole segment reports
/// [`CausalityError::TooFewSamples`] (in samples), several
/// [`CausalityError::TooFewRows`] (in estimation rows).
pub(crate) fn check_design(
    model: &str,
    regressors: usize,
    segments: &Segments,
    start: usize,
    design: &Design,
) -> Result<(), CausalityError> {
    let whole = segments.ranges().len() == 1 && segments.ranges()[0] == (0..segments.series_len());
    if whole {
        check_samples(model, regressors, segments.series_len(), start)?;
    }
    let needed = SAMPLES_PER_REGRESSOR.saturating_mul(regressors).max(
        regressors
            .saturating_add(design.intercepts)
            .saturating_add(1),
    );
    if design.effective_samples < needed {
        return Err(CausalityError::TooFewRows {
            model: model.to_owned(),
            regressors,
            rows: design.effective_samples,
            needed,
            segments: design.rows.len(),
            largest_lag: start,
        });
    }
    Ok(())
}

/// Checks that `series` is finite and not constant ([`signal::check_varying`], the
/// rule every crate shares), and demeans it.
pub(crate) fn prepared(series: &[f64], name: &str) -> Result<Vec<f64>, CausalityError> {
    signal::check_varying(series, name).map_err(|error| match error {
        signal::SignalError::Constant { what } => CausalityError::ConstantSeries { series: what },
        other => CausalityError::Signal(other),
    })?;
    let x = signal::demeaned(series)?;
    // Regressions square the data; an overflow there would surface as a misleading
    // rank deficiency or a NaN statistic, so refuse it by name here.
    if !x.iter().map(|v| v * v).sum::<f64>().is_finite() {
        return Err(CausalityError::Overflow {
            series: name.to_owned(),
            largest: series.iter().fold(0.0, |m: f64, v| m.max(v.abs())),
        });
    }
    Ok(x)
}
