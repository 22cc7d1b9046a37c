//! A streamed closed loop (`simulate_each`) keeps nothing per sample: the
//! allocations of a run do not grow with its length. `allocation_counter`
//! replaces the global allocator of this test binary and counts per thread.

use allocation_counter::measure;
use scenarios::{Scenario, ScenarioError, builtin};

/// Allocations of a streamed run of `samples` analysed samples, and its counters.
fn streamed(mut scenario: Scenario, samples: usize) -> (u64, scenarios::ControllerReport) {
    scenario.simulation.samples = samples;
    let mut report = None;
    let info = measure(|| {
        report = Some(
            scenario
                .simulate_data_each(|sample| -> Result<(), ScenarioError> {
                    std::hint::black_box(sample.disturbance);
                    Ok(())
                })
                .unwrap(),
        );
    });
    (info.count_total, report.unwrap())
}

#[test]
fn a_longer_streamed_run_allocates_no_more() {
    // Wood-Berry on the MPC's fast path; the PRBS-dithered SISO loop (known
    // signals drawn sample by sample); the mid-run fault (switching plant).
    for name in ["wood-berry-g21-gain", "siso-dither", "wood-berry-g21-onset"] {
        let scenario = builtin(name).unwrap();
        // Once first: one-time initialisations (thread-locals, lazy statics) are
        // not the run's.
        streamed(scenario.clone(), 500);
        let (short, short_report) = streamed(scenario.clone(), 5000);
        let (long, long_report) = streamed(scenario, 20_000);
        assert_eq!(
            short_report.qp_solves + long_report.qp_solves,
            0,
            "{name}: fast path"
        );
        assert!(short > 0, "{name}: the counter sees the set-up");
        assert_eq!(short, long, "{name}: allocations grow with the run");
    }
}

#[test]
fn the_in_memory_run_is_seen_to_grow() {
    // The counter tells the two apart: keeping every sample reallocates.
    let count = |samples: usize| {
        let mut scenario = builtin("siso-dither").unwrap();
        scenario.simulation.samples = samples;
        measure(|| {
            std::hint::black_box(scenario.simulate_data().unwrap());
        })
        .bytes_total
    };
    assert!(count(20_000) > count(5000) + 8 * 15_000);
}
