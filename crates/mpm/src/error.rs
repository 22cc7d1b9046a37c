//! How failures become exit codes: bad usage or input → 2, anything else → 1.

use std::fmt;

/// An error caused by what the user typed or loaded (exit code 2).
#[derive(Debug)]
pub struct BadInput(String);

impl BadInput {
    pub fn new(message: impl Into<String>) -> Self {
        Self(message.into())
    }
}

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Exit code for an error: 2 for bad input anywhere in the chain (including the
/// library's input errors), 1 otherwise.
pub fn exit_code(err: &anyhow::Error) -> i32 {
    for cause in err.chain() {
        if cause.is::<BadInput>() || cause.is::<ingest::IngestError>() {
            return 2;
        }
        if let Some(scenario) = cause.downcast_ref::<scenarios::ScenarioError>() {
            return match scenario {
                scenarios::ScenarioError::Diverged { .. } => 1,
                _ => 2,
            };
        }
    }
    1
}

/// Advice for errors whose cause is not the file itself but the experiment.
pub fn hint(err: &anyhow::Error) -> Option<&'static str> {
    let rank_deficient_input = |e: &causality::CausalityError| matches!(e, causality::CausalityError::RankDeficient { column, .. } if !column.starts_with("ds_") && !column.starts_with("the intercept"));
    // `ScenarioError` wraps the causality error transparently, so look inside it too.
    let found = err.chain().any(|cause| {
        cause
            .downcast_ref::<causality::CausalityError>()
            .is_some_and(rank_deficient_input)
            || matches!(
                cause.downcast_ref::<scenarios::ScenarioError>(),
                Some(scenarios::ScenarioError::Causality(e)) if rank_deficient_input(e)
            )
    });
    found.then_some(
        "an input is an exact linear function of past signals. That is what a linear \
         controller does in closed loop without external excitation (typically a \
         single-input loop): no regression can tell its channel from the controller. \
         Use data with set-point changes or a dither signal on the inputs.",
    )
}
