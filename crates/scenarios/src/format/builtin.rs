//! The built-in scenarios, embedded in the binary, and what the paper reports.

use super::Scenario;
use crate::error::ScenarioError;

/// A built-in scenario: its name and TOML text.
#[derive(Debug, Clone, Copy)]
pub struct Builtin {
    /// Name, as `mpm run NAME` takes it.
    pub name: &'static str,
    /// The scenario file, as `mpm scenarios --show NAME` prints it.
    pub text: &'static str,
    /// What the paper reports for this case, when it is one of the paper's.
    pub paper: Option<PaperOutcome>,
}

/// What the paper (Processes 2021, 9, 1976, §4.1) reports for a case.
#[derive(Debug, Clone, Copy)]
pub struct PaperOutcome {
    /// Section of the paper.
    pub section: &'static str,
    /// Outcome of Granger causality with the assistant noise model.
    pub granger: &'static str,
    /// Outcome of the decussation method (MQI × CAID).
    pub decussation: &'static str,
}

/// Every built-in scenario, in listing order.
pub const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "wood-berry-healthy",
        text: include_str!("../../scenarios/wood-berry-healthy.toml"),
        paper: Some(PaperOutcome {
            section: "4.1.1",
            granger: "none (variances inside the limit band)",
            decussation: "not applied",
        }),
    },
    Builtin {
        name: "wood-berry-g21-gain",
        text: include_str!("../../scenarios/wood-berry-g21-gain.toml"),
        paper: Some(PaperOutcome {
            section: "4.1.2",
            granger: "G21",
            decussation: "none (MQI(2) = 0.97 looks normal)",
        }),
    },
    Builtin {
        name: "wood-berry-g12-gain-g21-tau",
        text: include_str!("../../scenarios/wood-berry-g12-gain-g21-tau.toml"),
        paper: Some(PaperOutcome {
            section: "4.1.3",
            granger: "G12, G21",
            decussation: "G11 (false), G12; G21 missed",
        }),
    },
    Builtin {
        name: "wood-berry-constrained",
        text: include_str!("../../scenarios/wood-berry-constrained.toml"),
        paper: None,
    },
    Builtin {
        name: "wood-berry-noise-change",
        text: include_str!("../../scenarios/wood-berry-noise-change.toml"),
        paper: None,
    },
    Builtin {
        name: "wood-berry-setpoint-steps",
        text: include_str!("../../scenarios/wood-berry-setpoint-steps.toml"),
        paper: None,
    },
    Builtin {
        name: "wood-berry-g21-onset",
        text: include_str!("../../scenarios/wood-berry-g21-onset.toml"),
        paper: None,
    },
    Builtin {
        name: "wood-berry-g11-tau",
        text: include_str!("../../scenarios/wood-berry-g11-tau.toml"),
        paper: None,
    },
    Builtin {
        name: "siso-dither",
        text: include_str!("../../scenarios/siso-dither.toml"),
        paper: None,
    },
    Builtin {
        name: "column-level-g22-slope",
        text: include_str!("../../scenarios/column-level-g22-slope.toml"),
        paper: None,
    },
    Builtin {
        name: "sopdt-3x3-g22-tau-g31-missing",
        text: include_str!("../../scenarios/sopdt-3x3-g22-tau-g31-missing.toml"),
        paper: None,
    },
    Builtin {
        name: "random-8x8-g34-gain",
        text: include_str!("../../scenarios/random-8x8-g34-gain.toml"),
        paper: None,
    },
];

/// The documentation of every scenario table, as TOML comments: `mpm scenarios
/// --show` prints it after the built-in's text, which stays a valid scenario.
pub const TABLES_HELP: &str = include_str!("../../scenarios/tables-help.toml");

/// The three cases of the paper, as `mpm run` without arguments runs them.
pub const PAPER_CASES: [&str; 3] = [
    "wood-berry-healthy",
    "wood-berry-g21-gain",
    "wood-berry-g12-gain-g21-tau",
];

/// The built-in named `name`.
pub fn find_builtin(name: &str) -> Result<&'static Builtin, ScenarioError> {
    BUILTINS
        .iter()
        .find(|b| b.name == name)
        .ok_or_else(|| ScenarioError::UnknownScenario {
            name: name.to_owned(),
            known: BUILTINS
                .iter()
                .map(|b| b.name)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Parses the built-in named `name`.
pub fn builtin(name: &str) -> Result<Scenario, ScenarioError> {
    let found = find_builtin(name)?;
    let mut scenario = Scenario::from_toml(found.text, found.name)?;
    scenario.paper = found.paper;
    Ok(scenario)
}
