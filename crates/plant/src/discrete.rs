//! Discretized channels, step responses and the simulation state of a plant.
//! Files, arrows one way: `recorded.rs` (the model on recorded inputs, `ds`) →
//! `plant.rs` (`DiscretePlant`) → `model.rs` (`DiscreteModel`) → `channel.rs`
//! (`DiscreteChannel`, its sections and recurrence).

mod channel;
mod model;
mod plant;
mod recorded;

pub use channel::{DiscreteChannel, Dynamics, FirstOrder, SecondOrder, StepCurve};
pub use model::DiscreteModel;
pub use plant::DiscretePlant;
pub use recorded::{
    InitialCondition, estimated_disturbance, estimated_disturbance_from, simulate, simulate_from,
};
