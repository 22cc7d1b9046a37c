//! `docs/evaluation.md`: the built-in sweep families of `mpm sweep` at 100 runs,
//! their plots and a reading, generated from `scenarios::sweep` so the document
//! never drifts from the code.

use std::fmt::Write;
use std::sync::atomic::AtomicBool;

use anyhow::{Result, anyhow};
use figures::Chart;
use scenarios::sweep::{self, FAMILIES, METHODS, Method, Plan, RATES, Rate, RateRow};

use crate::markdown::{Align, table};

/// Runs per cell of the full evaluation.
pub const RUNS: usize = 100;
/// Lengths of the full evaluation.
pub const SAMPLES: [usize; 4] = [1000, 2000, 5000, 20000];
/// Runs per cell with `--quick`.
pub const QUICK_RUNS: usize = 2;
/// Lengths with `--quick`.
pub const QUICK_SAMPLES: [usize; 1] = [1000];
/// The seed of every family.
pub const SEED: u64 = 1;
/// The length of the headline numbers.
const HEADLINE_SAMPLES: usize = 5000;
/// Where the document lives, relative to the workspace root.
pub const EVALUATION_DOC: &str = "docs/evaluation.md";

/// The sweeps of every family.
pub struct Evaluation {
    /// Every row, family by family.
    pub rows: Vec<RateRow>,
    /// Runs per cell.
    pub runs: usize,
    /// Lengths.
    pub samples: Vec<usize>,
    /// `mpm run wood-berry-g11-tau` (seed 1): each assistant pair of y1 as
    /// (channel, `over_limit`, `W`), for the reading.
    pub g11_example: Vec<(String, usize, f64)>,
}

/// Runs every built-in family (on the global rayon pool).
pub fn evaluate(quick: bool) -> Result<Evaluation> {
    let (runs, samples): (usize, &[usize]) = if quick {
        (QUICK_RUNS, &QUICK_SAMPLES)
    } else {
        (RUNS, &SAMPLES)
    };
    let magnitudes: &[f64] = if quick {
        &[1.0, 1.5]
    } else {
        &sweep::DEFAULT_MAGNITUDES
    };
    let cancel = AtomicBool::new(false);
    let mut rows = Vec::new();
    for family in FAMILIES {
        let scenario = scenarios::builtin(family.scenario)?;
        let plan = Plan::new(vec![scenario], magnitudes, samples, runs, SEED)?;
        let tally = sweep::sweep(
            &plan,
            0..runs,
            &sweep::Control {
                cancel: &cancel,
                progress: &|| {},
            },
        )?;
        rows.extend(sweep::rows(&tally.cells));
    }
    let example = scenarios::builtin(FAMILIES[3].scenario)?.run()?.report;
    let g11_example = example
        .assistant
        .iter()
        .filter(|a| a.output == 0)
        .map(|a| {
            (
                plant::Channel::new(a.output, a.input).to_string(),
                a.over_limit,
                a.wald,
            )
        })
        .collect();
    Ok(Evaluation {
        rows,
        runs,
        samples: samples.to_vec(),
        g11_example,
    })
}

/// Every chart: `sweep-<scenario>-<rate>`.
pub fn charts(evaluation: &Evaluation) -> Result<Vec<(String, Chart)>> {
    let mut out = Vec::new();
    for family in FAMILIES {
        let rows: Vec<&RateRow> = evaluation
            .rows
            .iter()
            .filter(|r| r.scenario == family.scenario)
            .collect();
        let methods: Vec<figures::RateMethod> = METHODS
            .iter()
            .map(|m| figures::RateMethod {
                key: m.key(),
                label: m.label(),
            })
            .collect();
        for rate in RATES {
            let points: Vec<figures::RatePoint> = rows
                .iter()
                .map(|r| figures::RatePoint {
                    method: &r.method,
                    magnitude: r.magnitude,
                    samples: r.samples,
                    runs: r.runs,
                    rate: rate.of(r),
                })
                .collect();
            let name = figures::RateName {
                key: rate.key(),
                label: rate.label(),
            };
            out.push((
                stem(family.scenario, rate),
                figures::sweep_rates(family.scenario, &methods, &points, name)?,
            ));
        }
    }
    Ok(out)
}

fn stem(scenario: &str, rate: Rate) -> String {
    format!("sweep-{scenario}-{}", rate.key().replace('_', "-"))
}

fn find<'a>(
    evaluation: &'a Evaluation,
    scenario: &str,
    method: Method,
    magnitude: f64,
    samples: usize,
) -> Option<&'a RateRow> {
    evaluation.rows.iter().find(|r| {
        r.scenario == scenario
            && r.method == method.key()
            && r.samples == samples
            && (r.magnitude - magnitude).abs() < 1e-9
    })
}

/// `0.93 [0.86, 0.97]` or `not computed`.
fn cell(row: Option<&RateRow>, rate: Rate) -> String {
    match row.map(|r| rate.of(r)) {
        Some([Some(v), Some(lo), Some(hi)]) => format!("{v:.2} [{lo:.2}, {hi:.2}]"),
        _ => "not computed".to_owned(),
    }
}

fn value(row: Option<&RateRow>, rate: Rate) -> Option<f64> {
    row.and_then(|r| rate.of(r)[0])
}

/// The CSV of every row (`docs/evaluation-rates.csv`).
pub fn rates_csv(evaluation: &Evaluation) -> String {
    let mut out = String::from("method,scenario,magnitude,samples,runs");
    for rate in RATES {
        let key = rate.key();
        let _ = write!(out, ",{key},{key}_lo,{key}_hi");
    }
    out.push('\n');
    let f = |x: Option<f64>| x.map_or_else(String::new, |v| format!("{v}"));
    for r in &evaluation.rows {
        let _ = write!(
            out,
            "{},{},{},{},{}",
            r.method, r.scenario, r.magnitude, r.samples, r.runs
        );
        for rate in RATES {
            for v in rate.of(r) {
                let _ = write!(out, ",{}", f(v));
            }
        }
        out.push('\n');
    }
    out
}

/// The magnitudes of a family in the rows, ascending.
fn magnitudes(evaluation: &Evaluation, scenario: &str) -> Vec<f64> {
    let mut m: Vec<f64> = evaluation
        .rows
        .iter()
        .filter(|r| r.scenario == scenario)
        .map(|r| r.magnitude)
        .collect();
    m.sort_by(f64::total_cmp);
    m.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    m
}

/// The headline length, or the longest swept when it was not swept (`--quick`).
fn headline_samples(evaluation: &Evaluation) -> usize {
    if evaluation.samples.contains(&HEADLINE_SAMPLES) {
        HEADLINE_SAMPLES
    } else {
        evaluation.samples.iter().copied().max().unwrap_or(0)
    }
}

/// The smallest swept length at which `method`'s exact rate reaches 0.9.
fn data_needed(evaluation: &Evaluation, scenario: &str, method: Method, m: f64) -> Option<usize> {
    evaluation.samples.iter().copied().find(|&n| {
        value(find(evaluation, scenario, method, m, n), Rate::Exact).is_some_and(|v| v >= 0.9)
    })
}

fn rate_table(out: &mut String, evaluation: &Evaluation, scenario: &str, rate: Rate, n: usize) {
    let ms = magnitudes(evaluation, scenario);
    let rows: Vec<Vec<String>> = METHODS
        .iter()
        .map(|&method| {
            let mut row = vec![method.label().to_owned()];
            row.extend(
                ms.iter()
                    .map(|&m| cell(find(evaluation, scenario, method, m, n), rate)),
            );
            row
        })
        .collect();
    table(
        out,
        &magnitude_header(&ms),
        &aligned(ms.len(), Align::Left),
        &rows,
    );
}

/// The largest confidently-false rate of `method` over the family's magnitudes at
/// `n`, as its row (the cell to print), or `None` when no row has the rate.
fn worst_confident<'a>(
    evaluation: &'a Evaluation,
    scenario: &str,
    method: Method,
    n: usize,
) -> Option<&'a RateRow> {
    magnitudes(evaluation, scenario)
        .into_iter()
        .filter_map(|m| find(evaluation, scenario, method, m, n))
        .filter(|r| Rate::ConfidentFalse.of(r)[0].is_some())
        .max_by(|a, b| {
            let v = |r: &RateRow| Rate::ConfidentFalse.of(r)[0].unwrap_or(0.0);
            v(a).total_cmp(&v(b))
        })
}

/// Per method and swept length, the worst confidently-false rate over the
/// magnitudes (with the magnitude where it happens): how often a verdict says
/// `located` and names a healthy channel.
fn confident_table(out: &mut String, evaluation: &Evaluation, scenario: &str) {
    let _ = writeln!(
        out,
        "Confidently false (a healthy channel in the located set of an output whose verdict \
         is `located`), the worst magnitude at each N:\n"
    );
    let mut header = vec!["method".to_owned()];
    header.extend(evaluation.samples.iter().map(|n| format!("N = {n}")));
    let rows: Vec<Vec<String>> = METHODS
        .iter()
        .map(|&method| {
            let mut row = vec![method.label().to_owned()];
            row.extend(evaluation.samples.iter().map(|&n| {
                worst_confident(evaluation, scenario, method, n).map_or_else(
                    || "not computed".to_owned(),
                    |r| {
                        format!(
                            "{} (m = {})",
                            cell(Some(r), Rate::ConfidentFalse),
                            r.magnitude
                        )
                    },
                )
            }));
            row
        })
        .collect();
    table(
        out,
        &header,
        &aligned(evaluation.samples.len(), Align::Left),
        &rows,
    );
}

/// `method`, then `m = …` per magnitude.
fn magnitude_header(ms: &[f64]) -> Vec<String> {
    let mut header = vec!["method".to_owned()];
    header.extend(ms.iter().map(|m| format!("m = {m}")));
    header
}

/// The method column, then `columns` aligned as `rest`.
fn aligned(columns: usize, rest: Align) -> Vec<Align> {
    let mut align = vec![Align::Left];
    align.extend(std::iter::repeat_n(rest, columns));
    align
}

fn plots(out: &mut String, scenario: &str, prefix: &str) {
    let _ = writeln!(
        out,
        "![exact rate, {scenario}]({prefix}{}.svg)\n",
        stem(scenario, Rate::Exact)
    );
    let links: Vec<String> = RATES
        .iter()
        .map(|&r| format!("[{}]({prefix}{}.svg)", r.key(), stem(scenario, r)))
        .collect();
    let _ = writeln!(out, "Plots of every rate: {}.\n", links.join(", "));
}

fn family_section(out: &mut String, evaluation: &Evaluation, family: &sweep::Family, prefix: &str) {
    let scenario = family.scenario;
    let _ = writeln!(
        out,
        "### `{}` — {}\n\n`mpm sweep --scenario {} --samples {} --runs {} --seed {SEED}`\n",
        family.name,
        family.description,
        family.name,
        evaluation
            .samples
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(","),
        evaluation.runs
    );
    plots(out, scenario, prefix);
    let many = magnitudes(evaluation, scenario).len() > 1;
    if many {
        for &n in &evaluation.samples {
            let _ = writeln!(
                out,
                "Exact-location rate, N = {n} (m = 1: nothing located on the healthy plant):\n"
            );
            rate_table(out, evaluation, scenario, Rate::Exact, n);
        }
        let n = headline_samples(evaluation);
        let _ = writeln!(out, "False-channel rate, N = {n}:\n");
        rate_table(out, evaluation, scenario, Rate::FalseChannel, n);
        confident_table(out, evaluation, scenario);
        let ms: Vec<f64> = magnitudes(evaluation, scenario)
            .into_iter()
            .filter(|&m| (m - 1.0).abs() > 1e-9)
            .collect();
        let _ = writeln!(
            out,
            "Data needed: the shortest swept N at which the exact rate reaches 0.90 (`—`: none \
             of {}):\n",
            evaluation
                .samples
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        );
        let rows: Vec<Vec<String>> = METHODS
            .iter()
            .map(|&method| {
                let mut row = vec![method.label().to_owned()];
                row.extend(ms.iter().map(|&m| {
                    data_needed(evaluation, scenario, method, m)
                        .map_or("—".to_owned(), |n| n.to_string())
                }));
                row
            })
            .collect();
        table(
            out,
            &magnitude_header(&ms),
            &aligned(ms.len(), Align::Right),
            &rows,
        );
    } else {
        let _ = writeln!(
            out,
            "No mismatch to scale: every located channel is a false alarm.\n"
        );
        let header = ["method", "N", "false channel", "ambiguous"].map(str::to_owned);
        let mut rows = Vec::new();
        for method in METHODS {
            for &n in &evaluation.samples {
                let row = find(evaluation, scenario, method, 1.0, n);
                rows.push(vec![
                    method.label().to_owned(),
                    n.to_string(),
                    cell(row, Rate::FalseChannel),
                    cell(row, Rate::Ambiguous),
                ]);
            }
        }
        let align = [Align::Left, Align::Right, Align::Left, Align::Left];
        table(out, &header, &align, &rows);
    }
}

/// The whole of `docs/evaluation.md`; `prefix` is the path of the figure folder
/// relative to it (`figures/`, or empty when both are in one folder).
pub fn document(evaluation: &Evaluation, quick: bool, prefix: &str) -> Result<String> {
    let g21 = FAMILIES[0].scenario;
    let noise = FAMILIES
        .iter()
        .find(|f| f.name == "noise-change")
        .ok_or_else(|| anyhow!("no noise-change family"))?
        .scenario;
    let n = headline_samples(evaluation);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Evaluation: Monte-Carlo rates of every method\n\n\
         <!-- Generated by `cargo xtask reproduce-figures` from `scenarios::sweep`; edits are \
         overwritten. -->\n"
    );
    if quick {
        let _ = writeln!(
            out,
            "**Quick mode** ({} runs per cell, N = {}): for the tests only; the numbers say \
             nothing.\n",
            evaluation.runs,
            evaluation
                .samples
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        out,
        "The paper judges each method on one noise realization. These are rates over {runs} \
         independent runs per cell, with Wilson 95 % intervals, from `mpm sweep` (definitions in \
         `docs/method.md`, *Monte-Carlo sweeps*). Per method and cell (scenario, magnitude `m`, \
         analysed samples `N`):\n\n\
         - **detected**: an output the method flags has a mismatched channel (0 on the healthy \
         plant by definition);\n\
         - **exact**: the located set equals the truth (on the healthy plant: nothing located);\n\
         - **false channel**: some located channel is healthy — on the healthy plant and under \
         the noise change, the false-alarm rate;\n\
         - **ambiguous**: some output's verdict is `ambiguous`.\n\n\
         A magnitude replaces every mismatch factor of the scenario (`m = 1`: the healthy \
         plant). Run `r` uses data seed `{SEED} + 2r` and baseline seed `{SEED} + 2r + 1`, the \
         same for every magnitude and length, so `mpm run --seed <1 + 2r> --samples N` \
         reproduces any run. Methods: the Granger F-test (its causal pairs), the paper's limit \
         band (`band rule`), Granger + assistant noise model with the paper's coefficient rule \
         and with the Wald rule, the joint Granger rule, partial correlation, decussation \
         (MQI × CAID) and its leave-one-out variant. Every row is in \
         [`evaluation-rates.csv`](evaluation-rates.csv).\n",
        runs = evaluation.runs
    );

    let _ = writeln!(
        out,
        "## Headline numbers (N = {n}, {} runs)\n",
        evaluation.runs
    );
    let header = [
        "method",
        "false alarm, healthy plant",
        "false alarm, noise change",
        "exact on G21 × 1.5",
    ]
    .map(str::to_owned);
    let rows: Vec<Vec<String>> = METHODS
        .iter()
        .map(|&method| {
            vec![
                method.label().to_owned(),
                cell(find(evaluation, g21, method, 1.0, n), Rate::FalseChannel),
                cell(find(evaluation, noise, method, 1.0, n), Rate::FalseChannel),
                cell(find(evaluation, g21, method, 1.5, n), Rate::Exact),
            ]
        })
        .collect();
    table(&mut out, &header, &[Align::Left; 4], &rows);
    let _ = writeln!(
        out,
        "The F-test's false-alarm rate is `false channel` of the F-test: {} on the healthy \
         plant and {} under the noise change (a right model, y2's disturbance changed).\n",
        cell(
            find(evaluation, g21, Method::FTest, 1.0, n),
            Rate::FalseChannel
        ),
        cell(
            find(evaluation, noise, Method::FTest, 1.0, n),
            Rate::FalseChannel
        ),
    );

    out.push_str(&reading(evaluation));

    let _ = writeln!(out, "## The families\n");
    for family in &FAMILIES {
        family_section(&mut out, evaluation, family, prefix);
        if family.name == "g11-tau" {
            out.push_str(CHOICE);
        }
    }
    Ok(out)
}

/// How the fourth family was chosen (an experiment run once, by hand).
const CHOICE: &str = "How this family was chosen: single-channel mismatches of Wood-Berry — \
each channel's gain and time constant, and G21's dead time — were swept at m = 1.5 and 2, \
N = 5000, 30 runs (`mpm sweep --scenario FILE ... --magnitudes 1.5,2.0 --samples 5000 --runs \
30`, one scenario file per candidate). The paper's band rule and the Wald rule disagree on \
every time-constant error at m = 1.5 (the band flags nothing, the Wald rule locates the \
channel in 30 of 30 runs) and on every diagonal-channel error (the band flags both inputs of \
the output). G11's time constant is the candidate where, in addition, the paper's coefficient \
rule blames the wrong channel (G12 in 29 of 30 runs at m = 1.5), so all three Granger-based \
location rules give different answers on the same data.\n\n";

fn pct(v: Option<f64>) -> String {
    v.map_or_else(
        || "not computed".to_owned(),
        |v| format!("{:.0} %", 100.0 * v),
    )
}

/// The reading, with its numbers taken from the rows.
fn reading(evaluation: &Evaluation) -> String {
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
         {within}; where the data cannot separate the candidates the verdict says `ambiguous` instead \
         (each family's last table)."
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
