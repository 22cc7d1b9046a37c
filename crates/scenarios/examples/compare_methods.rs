//! Compare the location methods on one data set (`mpm-scenarios`): simulate a
//! built-in scenario (default: two mismatches, G12 gain and G21 time constant)
//! with its healthy baseline, diagnose it by every method and print what each
//! locates beside the truth.
//!
//! `cargo run -p mpm-scenarios --example compare_methods [-- SCENARIO]`

use scenarios::Channel;

fn shown(channels: Option<&Vec<Channel>>) -> String {
    match channels {
        None => "not computed".to_owned(),
        Some(c) if c.is_empty() => "none".to_owned(),
        Some(c) => c
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", "),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "wood-berry-g12-gain-g21-tau".to_owned());
    let mut scenario = scenarios::builtin(&name)?;
    scenario.simulation.samples = 3000;
    let report = scenario.run()?.report;
    let truth = scenario.truth();
    println!("{name}: truth {}", shown(Some(&truth)));
    let l = &report.located;
    for (method, located) in [
        ("Granger + paper rule", &l.granger),
        ("Granger + Wald rule", &l.granger_wald),
        ("Granger joint rule", &l.granger_joint),
        ("partial correlation", &l.partial_correlation),
        ("decussation", &l.decussation),
        ("decussation leave-one-out", &l.decussation_loo),
    ] {
        let mark = match located {
            Some(c) if *c == truth => "exact",
            Some(_) => "differs",
            None => "",
        };
        println!("  {method:<26} {:<16} {mark}", shown(located.as_ref()));
    }
    if l.granger_wald.as_ref() != Some(&truth) {
        return Err("the Wald rule should locate the truth on this scenario".into());
    }
    Ok(())
}
