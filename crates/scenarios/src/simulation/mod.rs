//! The closed-loop simulation of a scenario: the known signals sample by sample
//! (`series.rs`), the plant (`process.rs`), the divergence rule
//! (`divergence.rs`) and plant + noise + MPC, streamed or kept (`closed_loop.rs`).

mod closed_loop;
mod divergence;
mod process;
mod series;

pub use closed_loop::{ClosedLoopData, ControllerReport, Sample, simulate, simulate_each};
pub(crate) use closed_loop::{healthy, scenario_plant};
