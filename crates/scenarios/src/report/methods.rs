//! The auxiliary methods of a report — the joint Granger rule, partial
//! correlation, decussation and its leave-one-out rule — and the one rule for
//! all of them: a method that cannot run on the data is [`MethodRun::Skipped`]
//! with the method and the reason, which becomes a note; it never aborts the
//! report (the pairwise Granger diagnosis is the report's core, and it has
//! already accepted the data).

use causality::{CausalityError, JointDiagnosis, NoiseReference, Problem};
use decussation::{DecussationResult, LeaveOneOut, Whitening};
use partial_correlation::{
    PartialCorrelationError, PartialCorrelationResult, PartialCorrelationSettings,
};
use signal::Panel;

use super::contributions::channel_contributions;
use super::inputs::{InputMap, RemapInputs};
use crate::format::ModelSpec;
use crate::window::Window;

/// What an auxiliary method gave: its result, or why it did not run.
#[derive(Debug, Clone, PartialEq)]
pub enum MethodRun<T> {
    /// The method ran on the data.
    Ran(T),
    /// The method did not run; the reason names the method and says why.
    Skipped(String),
}

impl<T> MethodRun<T> {
    /// `Ran` for a result, `Skipped` with `method` and the error for a failure.
    fn from_result<E: std::fmt::Display>(method: &str, result: Result<T, E>) -> Self {
        match result {
            Ok(value) => Self::Ran(value),
            Err(err) => Self::Skipped(format!("{method} was not computed: {err}")),
        }
    }

    /// The result, if the method ran.
    pub fn ran(&self) -> Option<&T> {
        match self {
            Self::Ran(value) => Some(value),
            Self::Skipped(_) => None,
        }
    }

    /// The result, the skip reason pushed to `notes`.
    pub(crate) fn into_result(self, notes: &mut Vec<String>) -> Option<T> {
        match self {
            Self::Ran(value) => Some(value),
            Self::Skipped(reason) => {
                notes.push(reason);
                None
            }
        }
    }
}

/// What every auxiliary method reads: the model, the tested inputs, the problem
/// of the tested inputs (data, segments, names, nominal lags; the methods that
/// need one continuous window read its longest segment), and the noise reference.
pub(crate) struct Context<'a> {
    pub model: &'a ModelSpec,
    pub map: &'a InputMap,
    pub problem: &'a Problem<'a>,
    pub reference: &'a NoiseReference<'a>,
}

/// The joint Granger rule on the problem's longest segment, inputs remapped to
/// the model.
pub(crate) fn joint(context: &Context<'_>) -> MethodRun<JointDiagnosis> {
    let settings = &context.model.analysis;
    let result = causality::diagnose_joint(
        context.problem,
        context.reference,
        &settings.granger,
        &settings.verdicts,
    );
    let mut run = match result {
        Err(CausalityError::TooFewSamples {
            needed_samples,
            samples,
            ..
        }) => MethodRun::Skipped(format!(
            "the joint Granger rule needs {needed_samples} samples for its model on every \
             input's block; the window has {samples}, so it was not computed"
        )),
        Err(CausalityError::RankDeficient { column, .. }) => MethodRun::Skipped(format!(
            "the joint Granger rule's design is rank deficient at {column}: in closed loop \
             without external excitation a linear controller makes each input an exact \
             linear function of the disturbances and the other inputs' past, so one model \
             on every input's block cannot separate them; it was not computed"
        )),
        // e.g. a Wald covariance that is not positive definite on nearly noise-free
        // data: specific to the joint model.
        other => MethodRun::from_result("the joint Granger rule", other),
    };
    if let MethodRun::Ran(joint) = &mut run {
        joint.remap_inputs(context.map);
    }
    run
}

/// Partial correlation on the problem's longest segment, inputs remapped to the
/// model.
pub(crate) fn partial_correlation(context: &Context<'_>) -> MethodRun<PartialCorrelationResult> {
    let settings = &context.model.analysis;
    let partial_settings = PartialCorrelationSettings {
        whitening_order: settings.granger.test_order,
        ..settings.partial_correlation.clone()
    };
    let result = partial_correlation::diagnose(context.problem, &partial_settings);
    let mut run = match result {
        Err(PartialCorrelationError::TooFewSamples { what, .. }) => MethodRun::Skipped(format!(
            "partial correlation: the window is too short for {what}, so it was not computed"
        )),
        other => MethodRun::from_result("partial correlation", other),
    };
    if let MethodRun::Ran(partial) = &mut run {
        partial.remap_inputs(context.map);
    }
    run
}

/// Decussation (MQI × CAID) on the problem's longest segment against the
/// baseline (its longest segment), widened to the model's inputs.
pub(crate) fn decussation(
    context: &Context<'_>,
    baseline: Option<&Window>,
) -> MethodRun<DecussationResult> {
    let Some(base) = baseline else {
        return MethodRun::Skipped(
            "no baseline data: decussation (MQI and CAID) compares against a healthy \
             baseline, so it was not computed"
                .to_owned(),
        );
    };
    let whitening = match &context.model.noise {
        Some(noise) => Whitening::Configured {
            filters: noise.filters(),
            variances: noise.variances(),
        },
        None => Whitening::Baseline,
    };
    let result = decussation::diagnose(
        context.problem,
        &base.data(),
        &whitening,
        &context.model.analysis.decussation,
    );
    let mut run = MethodRun::from_result("decussation (MQI and CAID)", result);
    if let MethodRun::Ran(result) = &mut run {
        result.remap_inputs(context.map);
    }
    run
}

/// The leave-one-out MQI rule on decussation's result.
pub(crate) fn leave_one_out(
    context: &Context<'_>,
    data: &Window,
    decussation: Option<&DecussationResult>,
) -> Option<MethodRun<LeaveOneOut>> {
    let result = decussation?;
    if !context.map.is_all() {
        return Some(MethodRun::Skipped(
            "leave-one-out MQI: an untestable input was dropped, so the channel \
             contributions of the model do not apply; not computed"
                .to_owned(),
        ));
    }
    let run = channel_contributions(&context.model.matrix.discretize(), &data.inputs)
        .map_err(|err| err.to_string())
        .and_then(|contributions| {
            decussation::leave_one_out(
                &Panel::new(&data.disturbance),
                &contributions,
                result,
                &context.model.analysis.decussation,
            )
            .map_err(|err| err.to_string())
        });
    Some(MethodRun::from_result("leave-one-out MQI", run))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_skipped_method_becomes_a_note_naming_it() {
        let run: MethodRun<u8> = MethodRun::from_result("decussation", Err("too short"));
        assert_eq!(run.ran(), None);
        let mut notes = Vec::new();
        assert_eq!(run.into_result(&mut notes), None);
        assert_eq!(notes, ["decussation was not computed: too short"]);
        let ran: MethodRun<u8> = MethodRun::from_result("x", Ok::<u8, String>(3));
        assert_eq!(ran.ran(), Some(&3));
        assert_eq!(ran.into_result(&mut notes), Some(3));
        assert_eq!(notes.len(), 1);
    }
}
