//! The charts drawn from real diagnoses of small synthetic data sets.

use causality::{Diagnosis, GrangerSettings, NoiseReference};
use figures::{
    CoefficientCheck, ConvergencePanel, FigureError, Names, RateMethod, RateName, RatePoint,
    chi_square_critical, coefficient_convergence, coefficients_vs_reference, variance_orders,
    wald_statistics,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Two inputs, one output; u1 drives ds, u2 does not.
fn diagnosis() -> Diagnosis {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let n = 1200;
    let mut draw = || -> f64 { StandardNormal.sample(&mut rng) };
    let u1: Vec<f64> = (0..n).map(|_| draw()).collect();
    let u2: Vec<f64> = (0..n).map(|_| draw()).collect();
    let mut ds = vec![0.0; n];
    for t in 2..n {
        ds[t] = 0.5 * ds[t - 1] + 0.8 * u1[t - 2] + draw();
    }
    let settings = GrangerSettings {
        max_order: 6,
        test_order: 6,
        coefficients: true,
        ..GrangerSettings::default()
    };
    let lags = causality::LagMatrix::new(vec![vec![2, 2]]).expect("valid lags");
    let (ds, inputs) = ([ds], [u1, u2]);
    let problem = causality::Problem::new(causality::Data::new(&ds, &inputs), lags)
        .expect("data of one length");
    causality::diagnose(
        &problem,
        &NoiseReference::Configured(vec![vec![0.5]]),
        &settings,
    )
    .expect("the synthetic data are well posed")
}

fn tags() -> (Vec<String>, Vec<String>) {
    (
        vec!["reflux".to_owned(), "steam".to_owned()],
        vec!["bottom".to_owned()],
    )
}

fn is_png(bytes: &[u8]) -> bool {
    bytes.starts_with(&[0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a])
}

#[test]
fn chi_square_critical_values_match_tables() {
    // Standard tables: χ²_1(0.95) = 3.8415, χ²_10(0.95) = 18.3070, χ²_20(0.99) = 37.5662.
    for (dof, alpha, expected) in [(1, 0.05, 3.8415), (10, 0.05, 18.3070), (20, 0.01, 37.5662)] {
        let got = chi_square_critical(dof, alpha);
        assert!(
            (got - expected).abs() < 1e-3,
            "χ²_{dof}: {got} vs {expected}"
        );
    }
}

#[test]
fn variance_chart_names_the_case_the_pairs_and_the_axes() {
    let d = diagnosis();
    let (inputs, outputs) = tags();
    let names = Names {
        inputs: &inputs,
        outputs: &outputs,
    };
    let pairs: Vec<_> = d.granger.iter().collect();
    let chart = variance_orders("my column", names, &pairs).unwrap();
    assert!(chart.svg.starts_with("<svg"));
    for needle in [
        "my column",
        "ds_bottom ~ reflux",
        "ds_bottom ~ steam",
        "G11 (reflux → bottom)",
        "model order n (lags, samples)",
        "residual variance σ² (ds units²)",
        "limit band",
    ] {
        assert!(chart.svg.contains(needle), "missing `{needle}`");
    }
    // The decision of each pair is in its caption.
    assert!(chart.svg.contains("reflux → bottom): causal"));
    assert!(chart.svg.contains("steam → bottom): not causal"));
    assert!(is_png(&chart.png));
}

#[test]
fn the_same_data_give_the_same_bytes() {
    let d = diagnosis();
    let (inputs, outputs) = tags();
    let names = Names {
        inputs: &inputs,
        outputs: &outputs,
    };
    let pairs: Vec<_> = d.granger.iter().collect();
    let a = variance_orders("case", names, &pairs).unwrap();
    let b = variance_orders("case", names, &pairs).unwrap();
    assert_eq!(a, b);
}

/// Circles filled with the over-limit colour (vermilion `#D55E00`), legend dot
/// included.
fn vermilion_dots(svg: &str) -> usize {
    svg.lines()
        .filter(|l| l.contains("<circle") && l.contains("#D55E00"))
        .count()
}

fn check<'a>(estimate: &'a [f64], reference: &'a [f64]) -> CoefficientCheck<'a> {
    CoefficientCheck {
        output: 0,
        input: 0,
        estimate,
        reference: Some(reference),
        standard_errors: None,
        tolerance: 0.05,
        over_limit: None,
        wald: None,
    }
}

#[test]
fn coefficients_over_the_limit_are_marked() {
    let (inputs, outputs) = tags();
    let names = Names {
        inputs: &inputs,
        outputs: &outputs,
    };
    let reference = [0.5, 0.0, 0.0, 0.0];
    let inside = [0.52, 0.01, -0.03, 0.0];
    let three_out = [0.60, 0.2, -0.3, 0.0];
    let calm = coefficients_vs_reference("t", names, check(&inside, &reference)).unwrap();
    let wild = coefficients_vs_reference("t", names, check(&three_out, &reference)).unwrap();
    assert_eq!(vermilion_dots(&calm.svg), 1, "only the legend dot");
    assert_eq!(vermilion_dots(&wild.svg), 1 + 3);
    assert!(wild.svg.contains("reference ± 0.05"));
}

#[test]
fn assistant_pairs_draw_their_counts_and_wald_statistics() {
    let d = diagnosis();
    let (inputs, outputs) = tags();
    let names = Names {
        inputs: &inputs,
        outputs: &outputs,
    };
    assert!(!d.assistant.is_empty(), "u1 → ds is causal");
    let a = &d.assistant[0];
    let chart =
        coefficients_vs_reference("t", names, CoefficientCheck::from_assistant(a, 0.05)).unwrap();
    assert!(
        chart
            .svg
            .contains(&format!("{} of 6 over ±0.05", a.over_limit))
    );
    assert!(chart.svg.contains("±2 standard errors"));

    let wald = wald_statistics("t", names, &d.assistant, 0.01).unwrap();
    assert!(wald.svg.contains(&format!("W = {:.1}", a.wald)));
    assert!(wald.svg.contains(&format!(
        "critical value {:.2}",
        chi_square_critical(6, 0.01)
    )));
    assert!(matches!(
        wald_statistics("t", names, &d.assistant, 1.5),
        Err(FigureError::Data { .. })
    ));
}

/// Polylines drawn in `color` with `width`.
fn polylines(svg: &str, color: &str, width: u32) -> usize {
    let stroke = format!("stroke=\"{color}\" stroke-width=\"{width}\"");
    svg.lines()
        .filter(|l| l.contains("<polyline") && l.contains(&stroke))
        .count()
}

#[test]
fn convergence_draws_one_line_per_coefficient() {
    let d = diagnosis();
    let (inputs, outputs) = tags();
    let names = Names {
        inputs: &inputs,
        outputs: &outputs,
    };
    let reference = [0.5, 0.0, 0.0, 0.0, 0.0, 0.0];
    let panel = ConvergencePanel {
        pair: &d.granger[0],
        reference: Some(&reference),
    };
    let chart = coefficient_convergence("t", names, &[panel]).unwrap();
    // α_1 thick vermilion, α_2 thick blue, α_3 … α_6 thin grey; each legend
    // sample adds one.
    assert_eq!(polylines(&chart.svg, "#D55E00", 3), 1 + 1);
    assert_eq!(polylines(&chart.svg, "#0072B2", 3), 1 + 1);
    assert_eq!(polylines(&chart.svg, "#969696", 1), 4 + 1);
    assert!(chart.svg.contains("AR coefficient α_k (dimensionless)"));
}

#[test]
fn inconsistent_data_are_errors_not_panics() {
    let (inputs, outputs) = tags();
    let names = Names {
        inputs: &inputs,
        outputs: &outputs,
    };
    let bad = CoefficientCheck {
        output: 0,
        input: 0,
        estimate: &[0.1, 0.2],
        reference: Some(&[0.1]),
        standard_errors: None,
        tolerance: 0.05,
        over_limit: None,
        wald: None,
    };
    assert!(matches!(
        coefficients_vs_reference("t", names, bad),
        Err(FigureError::Data { .. })
    ));
    assert!(matches!(
        variance_orders("t", names, &[]),
        Err(FigureError::Data { .. })
    ));
}

#[test]
fn convergence_without_kept_coefficients_is_an_error_not_a_panic() {
    let mut d = diagnosis();
    d.granger[0].sweep.drop_coefficients();
    let (inputs, outputs) = tags();
    let names = Names {
        inputs: &inputs,
        outputs: &outputs,
    };
    let panel = ConvergencePanel {
        pair: &d.granger[0],
        reference: None,
    };
    let err = coefficient_convergence("t", names, &[panel]).unwrap_err();
    assert!(
        err.to_string().contains("GrangerSettings::coefficients"),
        "{err}"
    );
}

/// The methods of the hand-made sweep; only `wald` has runs.
const METHODS: [RateMethod<'static>; 3] = [
    RateMethod {
        key: "f_test",
        label: "F-test",
    },
    RateMethod {
        key: "granger",
        label: "Granger+paper",
    },
    RateMethod {
        key: "granger_wald",
        label: "Granger+Wald",
    },
];

const EXACT: RateName<'static> = RateName {
    key: "exact",
    label: "exact (located set = truth)",
};

/// Hand-made sweep rates of one scenario: the Wald rule 8/10, 9/10, 10/10 exact at
/// magnitudes 1.0, 1.5, 2.0 and two lengths (with made-up intervals); the other
/// methods did not run.
fn sweep_points(magnitudes: &[f64]) -> Vec<RatePoint<'static>> {
    let mut points = Vec::new();
    for &samples in &[1000, 5000] {
        for (k, &magnitude) in magnitudes.iter().enumerate() {
            for method in METHODS {
                let exact = (8 + k) as f64 / 10.0;
                let ran = method.key == "granger_wald";
                points.push(RatePoint {
                    method: method.key,
                    magnitude,
                    samples,
                    runs: if ran { 10 } else { 0 },
                    rate: if ran {
                        [Some(exact), Some(exact - 0.2), Some((exact + 0.1).min(1.0))]
                    } else {
                        [None; 3]
                    },
                });
            }
        }
    }
    points
}

#[test]
fn sweep_rates_draw_a_panel_per_length_and_a_line_per_method_that_ran() {
    let points = sweep_points(&[1.0, 1.5, 2.0]);
    let chart = figures::sweep_rates("s", &METHODS, &points, EXACT).unwrap();
    for needle in [
        "s: exact (located set = truth)",
        "(a) N = 1000 samples, 10 runs",
        "(b) N = 5000 samples, 10 runs",
        "mismatch magnitude (1 = healthy plant)",
        "exact rate",
        "Granger+Wald",
        "Wilson 95 % intervals",
    ] {
        assert!(chart.svg.contains(needle), "lacks `{needle}`");
    }
    // The interval is a band: one polygon per panel for the one method that ran.
    assert_eq!(chart.svg.matches("<polygon").count(), 2);
    // One magnitude: the methods side by side, the interval as a bar.
    let one = sweep_points(&[1.0]);
    let false_channel = RateName {
        key: "false_channel",
        label: "false channel",
    };
    let chart = figures::sweep_rates("s", &METHODS, &one, false_channel).unwrap();
    assert!(chart.svg.contains("methods side by side at magnitude 1"));
    assert!(chart.svg.contains("false channel rate"));
    assert_eq!(chart.svg.matches("<polygon").count(), 0);
    assert!(matches!(
        figures::sweep_rates("s", &METHODS, &[], EXACT),
        Err(FigureError::Data { .. })
    ));
}
