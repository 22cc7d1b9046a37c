//! The reading of `docs/evaluation.md`, its numbers taken from the rows.

use std::fmt::Write;

use scenarios::sweep::{FAMILIES, Method, Rate};

use super::*;

fn pct(v: Option<f64>) -> String {
    v.map_or_else(
        || "not computed".to_owned(),
        |v| format!("{:.0} %", 100.0 * v),
    )
}

/// The reading, with its numbers taken from the rows.
pub(super) fn reading(evaluation: &Evaluation) -> String {
    let n = headline_samples(evaluation);
    let g21 = FAMILIES[0].scenario;
    let two = FAMILIES[1].scenario;
    let noise = FAMILIES[2].scenario;
    let tau = FAMILIES[3].scenario;
    let get =
        |s: &str, m: Method, mag: f64, n: usize, r: Rate| value(find(evaluation, s, m, mag, n), r);
    let exact = |s: &str, m: Method, mag: f64, n: usize| pct(get(s, m, mag, n, Rate::Exact));
    let false_ch =
        |s: &str, m: Method, mag: f64, n: usize| pct(get(s, m, mag, n, Rate::FalseChannel));
    let shortest = evaluation.samples.first().copied().unwrap_or(0);
    let longest = evaluation.samples.last().copied().unwrap_or(0);
    let granger_rules = [Method::FTest, Method::Granger, Method::GrangerWald];
    let worst = |s: &str, methods: &[Method]| {
        pct(methods
            .iter()
            .filter_map(|&m| get(s, m, 1.0, n, Rate::FalseChannel))
            .reduce(f64::max))
    };
    let example = evaluation
        .g11_example
        .iter()
        .map(|(c, over, w)| format!("{c} `over_limit` {over} of 20, W = {w:.1}"))
        .collect::<Vec<_>>()
        .join("; ");
    let rate_at =
        |s: &str, m: Method, mag: f64, n: usize, r: Rate| get(s, m, mag, n, r).unwrap_or(0.0);
    let paper_needs = if rate_at(g21, Method::Granger, 1.5, shortest, Rate::Exact) + 0.1
        < rate_at(g21, Method::GrangerWald, 1.5, shortest, Rate::Exact)
    {
        "needs more data for the same case"
    } else {
        "does about as well there"
    };
    let paper_best = evaluation
        .samples
        .iter()
        .filter_map(|&n| get(tau, Method::Granger, 1.5, n, Rate::Exact))
        .reduce(f64::max);
    let worst_value = [g21, noise]
        .iter()
        .flat_map(|s| granger_rules.map(|m| rate_at(s, m, 1.0, n, Rate::FalseChannel)))
        .fold(0.0, f64::max);
    let granger_alarms = if worst_value <= 0.05 {
        "the Bonferroni F-test does not mistake a changed disturbance for a mismatch, since \
         the inputs still do not explain `ds`"
    } else {
        "check the disturbance before blaming the model"
    };
    let short_exact = rate_at(g21, Method::GrangerWald, 1.5, shortest, Rate::Exact);
    let short_false = rate_at(g21, Method::GrangerWald, 1.5, shortest, Rate::FalseChannel);
    let short_fail = if short_false <= (1.0 - short_exact) / 2.0 {
        "Short data fail mostly by missing rather than by blaming"
    } else {
        "Short data fail by blaming as often as by missing"
    };
    let wald_confident = FAMILIES
        .iter()
        .filter(|f| f.name != "noise-change")
        .flat_map(|f| {
            evaluation.samples.iter().filter_map(move |&n| {
                worst_confident(evaluation, f.scenario, Method::GrangerWald, n)
                    .map(|r| (f.name, n, r))
            })
        })
        .max_by(|a, b| {
            let v = |r: &RateRow| Rate::ConfidentFalse.of(r)[0].unwrap_or(0.0);
            v(a.2).total_cmp(&v(b.2))
        });
    let within = if wald_confident
        .and_then(|(_, _, r)| Rate::ConfidentFalse.of(r)[0])
        .is_some_and(|v| v <= 0.02)
    {
        "within 2 %: when it names a channel with the verdict `located`, the channel is \
         rarely healthy"
    } else {
        "above 2 %: a `located` verdict of this rule can name a healthy channel, check the \
         family and length before acting on one"
    };
    let confidence = wald_confident.map_or_else(
        || "not computed".to_owned(),
        |(name, n, r)| {
            format!(
                "{} (the `{name}` family, m = {}, N = {n})",
                cell(Some(r), Rate::ConfidentFalse),
                r.magnitude
            )
        },
    );
    let mut out = String::from("## Reading\n\n");
    let _ = writeln!(
        out,
        "- **To locate, use the Wald rule.** On G21 × 1.5 it is exact in {} of runs at \
         N = {shortest} and {} at N = {n}; the paper's coefficient rule {} ({} at N = {shortest}, \
         {} at N = {n}). On a diagonal channel the paper rule is exact in at most {} of runs \
         at any swept length: on G11 τ × 1.5 at N = {n} the Wald rule is exact in {}, the \
         paper rule in {}, blaming a healthy channel in {} (a fixed \
         0.05 tolerance on the AR coefficients ignores their standard errors, which the Wald \
         statistic weighs; `mpm run wood-berry-g11-tau`, y1's causal pairs: {}). Partial correlation is the runner-up: {} on \
         G21 × 1.5 at N = {shortest}, {} at N = {n}.",
        exact(g21, Method::GrangerWald, 1.5, shortest),
        exact(g21, Method::GrangerWald, 1.5, n),
        paper_needs,
        exact(g21, Method::Granger, 1.5, shortest),
        exact(g21, Method::Granger, 1.5, n),
        pct(paper_best),
        exact(tau, Method::GrangerWald, 1.5, n),
        exact(tau, Method::Granger, 1.5, n),
        false_ch(tau, Method::Granger, 1.5, n),
        example,
        exact(g21, Method::PartialCorrelation, 1.5, shortest),
        exact(g21, Method::PartialCorrelation, 1.5, n),
    );
    let _ = writeln!(
        out,
        "- **How often a location is confidently wrong.** The Wald rule's worst \
         confidently-false rate over every family, magnitude and swept N is {confidence}, \
         {within}; where the data cannot separate the candidates the verdict says \
         `ambiguous` instead (each family's last table)."
    );
    let _ = writeln!(
        out,
        "- **To detect, the F-test; it does not locate.** It flags the mismatched output \
         (detected {} on G21 × 1.5, N = {n}), but in closed loop the other input of that \
         output is causal too, so its own located set is exact in {} and holds a healthy \
         channel in {}. The paper's limit band misses time-constant errors: detected {} on \
         G11 τ × 1.5 at N = {n}, against {} for the F-test.",
        pct(get(g21, Method::FTest, 1.5, n, Rate::Detected)),
        exact(g21, Method::FTest, 1.5, n),
        false_ch(g21, Method::FTest, 1.5, n),
        pct(get(tau, Method::Band, 1.5, n, Rate::Detected)),
        pct(get(tau, Method::FTest, 1.5, n, Rate::Detected)),
    );
    let _ = writeln!(
        out,
        "- **Decussation misleads.** Its crossing of abnormal rows and columns is exact in {} \
         on G21 × 1.5 and {} on the two-mismatch family × 1.5 at N = {n}; the leave-one-out \
         MQI in {} and {}. And it raises false alarms where the model is right: under the \
         noise change the crossing blames a channel in {} of runs and the leave-one-out \
         rule in {}, because the MQI falls whenever the disturbance changes.",
        exact(g21, Method::Decussation, 1.5, n),
        exact(two, Method::Decussation, 1.5, n),
        exact(g21, Method::DecussationLoo, 1.5, n),
        exact(two, Method::DecussationLoo, 1.5, n),
        false_ch(noise, Method::Decussation, 1.0, n),
        false_ch(noise, Method::DecussationLoo, 1.0, n),
    );
    let _ = writeln!(
        out,
        "- **False alarms of the Granger rules.** The worst of the F-test, paper and Wald \
         rules blames a channel in {} of healthy runs and in {} of noise-change runs at \
         N = {n}: {granger_alarms}.",
        worst(g21, &granger_rules),
        worst(noise, &granger_rules),
    );
    let _ = writeln!(
        out,
        "- **The joint rule does not run on these loops**: without external excitation the \
         controller makes each input an exact function of past signals, so one model on \
         every input's block is rank deficient (its rows say `not computed`)."
    );
    let needed = |s: &str, m: f64| {
        data_needed(evaluation, s, Method::GrangerWald, m).map_or_else(
            || format!("more than N = {longest}"),
            |n| format!("N = {n}"),
        )
    };
    let _ = writeln!(
        out,
        "- **How much data.** For the Wald rule to be exact in 90 % of runs: G21 gain × 1.2 \
         needs {}, × 1.3 {}, × 1.5 {}, × 2 {}; G11 τ × 1.2 needs {}, × 1.5 {}; the \
         two-mismatch family × 1.5 {}. A 10 % gain error needs {} (exact {} at \
         N = {longest}). {short_fail}: on G21 × \
         1.5 at N = {shortest} the Wald rule is exact in {} and blames a healthy channel in \
         {}.\n",
        needed(g21, 1.2),
        needed(g21, 1.3),
        needed(g21, 1.5),
        needed(g21, 2.0),
        needed(tau, 1.2),
        needed(tau, 1.5),
        needed(two, 1.5),
        needed(g21, 1.1),
        exact(g21, Method::GrangerWald, 1.1, longest),
        exact(g21, Method::GrangerWald, 1.5, shortest),
        false_ch(g21, Method::GrangerWald, 1.5, shortest),
    );
    out
}
