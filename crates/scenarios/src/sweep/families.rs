//! The built-in sweep families of `mpm sweep --scenario`.

/// A built-in sweep family: a built-in scenario and its magnitudes.
#[derive(Debug, Clone, Copy)]
pub struct Family {
    /// The family's name, as `mpm sweep --scenario` takes it.
    pub name: &'static str,
    /// The built-in scenario swept.
    pub scenario: &'static str,
    /// What the family shows.
    pub description: &'static str,
}

/// The built-in families: the ones `cargo xtask reproduce-figures` writes into
/// `docs/evaluation.md`.
pub const FAMILIES: [Family; 6] = [
    Family {
        name: "g21-gain",
        scenario: "wood-berry-g21-gain",
        description: "Wood-Berry, G21 gain × magnitude (the paper's §4.1.2 case)",
    },
    Family {
        name: "two-mismatch",
        scenario: "wood-berry-g12-gain-g21-tau",
        description: "Wood-Berry, G12 gain × magnitude and G21 τ × magnitude (§4.1.3)",
    },
    Family {
        name: "noise-change",
        scenario: "wood-berry-noise-change",
        description: "Wood-Berry, model right, y2's disturbance changed: false alarms only",
    },
    Family {
        name: "g11-tau",
        scenario: "wood-berry-g11-tau",
        description: "Wood-Berry, G11 τ × magnitude: the paper's band misses it, its \
                      coefficient rule blames G12, the Wald rule locates it",
    },
    Family {
        name: "level-slope",
        scenario: "column-level-g22-slope",
        description: "A 2 × 2 with an integrating reboiler level (y2), G22 slope × magnitude: \
                      the differenced analysis of an integrating output",
    },
    Family {
        name: "random-8x8",
        scenario: "random-8x8-g34-gain",
        description: "A seeded random stable 8 × 8 FOPDT plant under the paper's MPC, G34 \
                      gain × magnitude: 64 channels, 8 candidates per output",
    },
];

/// The family named `name` (family name or its scenario's name).
pub fn family(name: &str) -> Option<&'static Family> {
    FAMILIES
        .iter()
        .find(|f| f.name == name || f.scenario == name)
}
