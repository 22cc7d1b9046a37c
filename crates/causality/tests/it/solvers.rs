//! The `gram` solver against the `qr` reference: every statistic of every pair
//! and window equal to 1e-8 relative, the same decisions and located sets; and the
//! fallback to QR on ill-conditioned designs.

use crate::common::{diagnose_in, diagnose_lags, joint_lags};
use causality::{
    Channel, Data, Diagnosis, GrangerSettings, MeanHandling, NoiseReference, Panel, Segments,
    SeriesNames, Solver, VerdictSettings,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::common::{column, read_csv, simulate_arx, white};
use test_support::relative;

const DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/diagnosis-wood-berry-g21/"
);

/// The agreement the `gram` solver promises (docs/method.md).
const TOLERANCE: f64 = 1e-8;

fn worst(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| relative(*x, *y))
        .fold(0.0, f64::max)
}

fn worst_nested(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| worst(x, y))
        .fold(0.0, f64::max)
}

/// Asserts that `gram` equals `qr` (statistics to [`TOLERANCE`], coefficients to
/// 1e-7 relative, decisions exactly).
fn assert_agree(gram: &Diagnosis, qr: &Diagnosis, what: &str) {
    assert_eq!(gram.granger.len(), qr.granger.len());
    for (g, q) in gram.granger.iter().zip(&qr.granger) {
        let pair = format!("{what}: pair ({}, {})", g.output + 1, g.input + 1);
        assert_eq!(q.sweep.solver, Solver::Qr, "{pair}");
        let (gs, qs) = (&g.sweep, &q.sweep);
        let variances = worst(&gs.ar_variance, &qs.ar_variance);
        assert!(variances < TOLERANCE, "{pair}: AR variance {variances:e}");
        for (gw, qw) in [
            (&gs.full, &qs.full),
            (&gs.paper1, &qs.paper1),
            (&gs.paper2, &qs.paper2),
        ] {
            let name = gw.window.name();
            for (label, a, b) in [
                ("variance", &gw.residual_variance, &qw.residual_variance),
                ("p", &gw.p_value, &qw.p_value),
            ] {
                let d = worst(a, b);
                assert!(d < TOLERANCE, "{pair} {name}: {label} differs by {d:e}");
            }
            // F near 0 is a difference of two nearly equal residual sums, so its
            // relative error grows without bound there; its p-value (near 1) does
            // not. F is compared relative to max(F, 1).
            for (x, y) in gw.f_stat.iter().zip(&qw.f_stat) {
                let d = (x - y).abs() / x.abs().max(y.abs()).max(1.0);
                assert!(d < TOLERANCE, "{pair} {name}: F {x} against {y}");
            }
            // Coefficients are estimates, not tail probabilities: a coefficient near
            // zero has a large relative difference for a tiny absolute one.
            for (a, b) in [
                (&gw.ar_coefficients, &qw.ar_coefficients),
                (&gw.input_coefficients, &qw.input_coefficients),
            ] {
                for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
                    assert!(
                        (x - y).abs() <= 1e-7 * x.abs().max(y.abs()).max(1e-2),
                        "{pair} {name}: coefficient {x} against {y}"
                    );
                }
            }
        }
        let coefficients = worst_nested(&gs.ar_coefficients, &qs.ar_coefficients);
        assert!(
            coefficients < 1e-6,
            "{pair}: AR coefficients {coefficients:e}"
        );
        assert_eq!(g.causal, q.causal, "{pair}");
        assert_eq!(g.band_causal, q.band_causal, "{pair}");
    }
    assert_eq!(gram.assistant.len(), qr.assistant.len(), "{what}");
    for (g, q) in gram.assistant.iter().zip(&qr.assistant) {
        assert_eq!((g.output, g.input), (q.output, q.input));
        assert_eq!(g.over_limit, q.over_limit, "{what}");
        let d = relative(g.wald, q.wald).max(relative(g.wald_p, q.wald_p));
        assert!(d < TOLERANCE, "{what}: Wald differs by {d:e}");
        assert_eq!(
            (g.located_paper, g.located_wald),
            (q.located_paper, q.located_wald)
        );
    }
    assert_eq!(gram.mismatched_outputs, qr.mismatched_outputs, "{what}");
    assert_eq!(gram.located, qr.located, "{what}");
    assert_eq!(gram.not_located, qr.not_located, "{what}");
}

/// Every order's coefficients kept, so that they are compared too.
fn with(solver: Solver, mean: MeanHandling) -> GrangerSettings {
    GrangerSettings {
        solver,
        mean,
        coefficients: true,
        ..GrangerSettings::default()
    }
}

fn wood_berry() -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let table = read_csv(&format!("{DIR}data.csv"));
    (
        vec![column(&table, "ds_y1"), column(&table, "ds_y2")],
        vec![column(&table, "u1"), column(&table, "u2")],
    )
}

fn wood_berry_lags() -> Vec<Vec<usize>> {
    vec![vec![2, 4], vec![8, 4]]
}

#[test]
fn gram_equals_qr_on_the_reference_data_with_both_mean_handlings() {
    let (ds, inputs) = wood_berry();
    let reference = NoiseReference::Configured(vec![vec![0.8], vec![0.9]]);
    for mean in [MeanHandling::Intercept, MeanHandling::Demean] {
        let run = |solver| {
            diagnose_lags(
                &Data::new(&ds, &inputs),
                &wood_berry_lags(),
                &reference,
                &with(solver, mean),
            )
            .expect("diagnosis")
        };
        let gram = run(Solver::Gram);
        let qr = run(Solver::Qr);
        // These closed-loop data are well inside the Gram path's range: no pair
        // falls back (so the comparison is of the two factorizations).
        assert!(gram.granger.iter().all(|p| p.sweep.solver == Solver::Gram));
        assert_agree(&gram, &qr, &format!("reference data, {}", mean.name()));
        assert!(!gram.located.granger_wald.is_empty());
    }
}

/// The baseline reference and data in segments (a gap, each segment with its own
/// intercept): the lagged sums stop at every border.
#[test]
fn gram_equals_qr_on_segments_with_a_baseline_reference() {
    let (ds, inputs) = wood_berry();
    let baseline_table = read_csv(&format!("{DIR}baseline.csv"));
    let baseline = vec![
        column(&baseline_table, "ds_y1"),
        column(&baseline_table, "ds_y2"),
    ];
    let len = ds[0].len();
    let segments = Segments::new(vec![0..1800, 1850..3100, 3105..len], len).unwrap();
    let reference = NoiseReference::Baseline(Panel::new(&baseline));
    let run = |solver| {
        diagnose_in(
            &Data::new(&ds, &inputs),
            &segments,
            &SeriesNames::numbered(&Data::new(&[[0.0], [0.0]], &[[0.0], [0.0]])),
            &wood_berry_lags(),
            &reference,
            &with(solver, MeanHandling::Intercept),
        )
        .expect("diagnosis")
    };
    let gram = run(Solver::Gram);
    assert!(gram.granger.iter().all(|p| p.sweep.solver == Solver::Gram));
    assert_agree(&gram, &run(Solver::Qr), "segments");
}

/// Open-loop data (in the closed loop the controller makes the inputs' lags
/// nearly dependent at order 20): output 1 driven by input 1, output 2 by none.
#[test]
fn joint_rule_is_the_same_with_both_solvers() {
    let n = 4000;
    let (x1, z1) = simulate_arx(21, n, &[0.6], &[0.4], 2, 0.5);
    let (x2, z2) = simulate_arx(22, n, &[0.8], &[0.0], 1, 0.3);
    let (ds, inputs) = (vec![x1, x2], vec![z1, z2]);
    let reference = NoiseReference::Configured(vec![vec![0.6], vec![0.8]]);
    let run = |solver| {
        joint_lags(
            &Data::new(&ds, &inputs),
            &[vec![3, 3], vec![2, 2]],
            &reference,
            &with(solver, MeanHandling::Intercept),
            &VerdictSettings::default(),
        )
        .expect("joint diagnosis")
    };
    let (gram, qr) = (run(Solver::Gram), run(Solver::Qr));
    assert_eq!(gram.located, qr.located);
    assert_eq!(gram.located, vec![Channel::new(0, 0)]);
    for (g, q) in gram.outputs.iter().zip(&qr.outputs) {
        assert!(relative(g.residual_variance, q.residual_variance) < TOLERANCE);
        let w = relative(g.wald.unwrap(), q.wald.unwrap());
        assert!(w < TOLERANCE, "joint Wald differs by {w:e}");
        for (a, b) in g.blocks.iter().zip(&q.blocks) {
            let f = (a.f_stat - b.f_stat).abs() / a.f_stat.max(b.f_stat).max(1.0);
            let d = relative(a.p_value, b.p_value).max(f);
            assert!(d < TOLERANCE, "joint block p or F differs by {d:e}");
            assert_eq!(a.causal, b.causal);
        }
    }
    for (g, q) in gram.verdicts.iter().zip(&qr.verdicts) {
        assert_eq!((g.verdict, &g.inputs), (q.verdict, &q.inputs));
        let margin = relative(g.margin.unwrap(), q.margin.unwrap());
        assert!(margin < TOLERANCE, "verdict margin differs by {margin:e}");
    }
}

/// An input that is the output itself plus a little noise: `z(t−k)` is within
/// about 1e-5 of `x(t−k)`, a pivot ratio far below the Gram tolerance but far
/// above QR's rank tolerance. Such a pair must fall back to QR, so its ARX
/// families are QR's bit for bit (its F and p also use the output's AR family,
/// which is well conditioned and stays on the Gram path); the well-conditioned
/// pair keeps the Gram path.
#[test]
fn ill_conditioned_pairs_fall_back_to_qr() {
    let n = 3000;
    let (x, z) = simulate_arx(11, n, &[0.7], &[0.5], 2, 0.6);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let nearly_x: Vec<f64> = x
        .iter()
        .zip(white(&mut rng, n, 1e-10))
        .map(|(a, b)| a + b)
        .collect();
    let ds = vec![x];
    let inputs = vec![z, nearly_x];
    let lags = vec![vec![3, 1]];
    let reference = NoiseReference::Configured(vec![vec![0.7]]);
    let settings = |solver| GrangerSettings {
        max_order: 6,
        test_order: 6,
        ..with(solver, MeanHandling::Intercept)
    };
    let run = |solver| {
        diagnose_lags(
            &Data::new(&ds, &inputs),
            &lags,
            &reference,
            &settings(solver),
        )
        .unwrap()
    };
    let (gram, qr) = (run(Solver::Gram), run(Solver::Qr));
    assert_eq!(gram.granger[0].sweep.solver, Solver::Gram);
    assert_eq!(gram.granger[1].sweep.solver, Solver::Qr);
    // The fallback pair's ARX families are QR's, bit for bit.
    let (g, q) = (&gram.granger[1].sweep, &qr.granger[1].sweep);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (a, b) in [
        (&g.full, &q.full),
        (&g.paper1, &q.paper1),
        (&g.paper2, &q.paper2),
    ] {
        assert_eq!(bits(&a.residual_variance), bits(&b.residual_variance));
        for (x, y) in a.ar_coefficients.iter().zip(&b.ar_coefficients) {
            assert_eq!(bits(x), bits(y));
        }
    }
    assert_agree(&gram, &qr, "ill-conditioned");
}

/// An exactly collinear input fails the Gram pivot test, and the QR it falls back
/// to reports the rank deficiency by name, as without the Gram path.
#[test]
fn an_exactly_collinear_input_is_still_refused_by_name() {
    let n = 2000;
    let (x, z) = simulate_arx(3, n, &[0.5], &[0.5], 1, 0.5);
    let copy = x.clone();
    let ds = vec![x];
    let inputs = vec![z, copy];
    let settings = GrangerSettings {
        max_order: 4,
        test_order: 4,
        ..GrangerSettings::default()
    };
    let error = diagnose_lags(
        &Data::new(&ds, &inputs),
        &[vec![2, 1]],
        &NoiseReference::None,
        &settings,
    )
    .unwrap_err();
    assert!(
        matches!(error, causality::CausalityError::RankDeficient { .. }),
        "{error:?}"
    );
}

/// `x(t) = φ x(t−1) + e(t)` and an independent white `z`, `n` samples each.
fn near_unit_root(phi: f64, n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let e = white(&mut rng, n, 1.0);
    let z = white(&mut rng, n, 1.0);
    let mut x = vec![0.0; n];
    for t in 1..n {
        x[t] = phi * x[t - 1] + e[t];
    }
    (x, z)
}

/// The F numerator is a difference of the restricted and full residual sums; from
/// two factors it cancels (a ~1e-12 error of each RSS grows by N_eff/m), from one
/// factor it is a sum of squares. On AR(1) data close to a unit root the Gram
/// and QR p-values then agree to 1e-8 at every order and window.
#[test]
fn gram_and_qr_p_values_agree_near_a_unit_root_at_large_n() {
    for (phi, n, seed) in [(0.9999, 200_000, 31), (0.999, 50_000, 32)] {
        let (x, z) = near_unit_root(phi, n, seed);
        let run = |solver| {
            diagnose_lags(
                &Data::new(std::slice::from_ref(&x), std::slice::from_ref(&z)),
                &[vec![1]],
                &NoiseReference::None,
                &with(solver, MeanHandling::Intercept),
            )
            .unwrap()
        };
        let (gram, qr) = (run(Solver::Gram), run(Solver::Qr));
        assert_eq!(
            gram.granger[0].sweep.solver,
            Solver::Gram,
            "φ = {phi}: no fallback"
        );
        let (g, q) = (&gram.granger[0].sweep, &qr.granger[0].sweep);
        for (a, b) in [
            (&g.full, &q.full),
            (&g.paper1, &q.paper1),
            (&g.paper2, &q.paper2),
        ] {
            let w = worst(&a.p_value, &b.p_value);
            assert!(
                w < TOLERANCE,
                "φ = {phi}, N = {n}, {:?}: p differs by {w:e}",
                a.window
            );
        }
    }
}

/// A dead time of thousands of samples: the `gram` solver sums only the lags its
/// designs use, and its statistics still equal QR's.
#[test]
fn gram_equals_qr_on_a_pair_with_a_long_dead_time() {
    let (x, z) = simulate_arx(41, 12_000, &[0.6], &[0.5], 4_000, 0.3);
    let data = Data::new(std::slice::from_ref(&x), std::slice::from_ref(&z));
    let run = |solver| {
        diagnose_lags(
            &data,
            &[vec![4_000]],
            &NoiseReference::None,
            &with(solver, MeanHandling::Intercept),
        )
        .unwrap()
    };
    let (gram, qr) = (run(Solver::Gram), run(Solver::Qr));
    assert_eq!(gram.granger[0].sweep.solver, Solver::Gram, "no fallback");
    assert_agree(&gram, &qr, "nominal lag 4 000");
    // The input at lag 4 000 is seen by the paper windows (z(t − s)).
    assert!(gram.granger[0].sweep.paper1.p_value[0] < 1e-10);
}
