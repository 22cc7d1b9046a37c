//! The closed-loop simulation of a scenario: the known signals as series
//! (`series.rs`) and plant + noise + MPC sample by sample (`closed_loop.rs`).

mod closed_loop;
mod series;

pub use closed_loop::{ClosedLoopData, ControllerReport, simulate};
pub(crate) use closed_loop::{simulate_healthy, simulate_scenario_plant};
