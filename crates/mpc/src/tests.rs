//! Unit tests on the QP itself: fast path against Clarabel, and the KKT conditions of
//! Clarabel's constrained solutions.

use approx::assert_abs_diff_eq;
use plant::TransferMatrix;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::{Mpc, MpcSettings, SolvePath};

/// A controller driven through `steps` random measurements (scale `scale`) and
/// set-points from `seed`: a random state of the internal model and of `u(k−1)`.
fn driven(settings: MpcSettings, seed: u64, steps: usize, scale: f64) -> Mpc {
    let model = TransferMatrix::wood_berry().discretize();
    let mut mpc = Mpc::new(&model, settings).expect("valid settings");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for k in 0..steps {
        if k % 7 == 0 {
            let r = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
            mpc.set_setpoint(&r).expect("finite");
        }
        let y = [
            scale * rng.random_range(-1.0..1.0),
            scale * rng.random_range(-1.0..1.0),
        ];
        mpc.step(&y).expect("finite");
    }
    mpc
}

proptest! {
    #![proptest_config(Config {
        cases: 48,
        rng_seed: RngSeed::Fixed(20211976),
        failure_persistence: None,
        ..Config::default()
    })]

    /// With bounds present but inactive, Clarabel's optimum is the fast path's.
    #[test]
    fn clarabel_with_inactive_bounds_agrees_with_the_fast_path(
        seed in any::<u64>(),
        steps in 1usize..40,
        scale in 0.01f64..5.0,
    ) {
        let settings = MpcSettings {
            u_min: vec![Some(-1e3), Some(-1e3)],
            u_max: vec![Some(1e3), None],
            du_max: vec![Some(1e2), Some(1e2)],
            ..MpcSettings::paper(crate::Size { outputs: 2, inputs: 2 })
        };
        let mut mpc = driven(settings, seed, steps, scale);
        let y = [scale * 0.5, -scale * 0.25];
        let outcome = mpc.step(&y).expect("finite");
        prop_assert_eq!(outcome.path, SolvePath::FastPath);
        let fast = mpc.planned_moves().to_vec();
        // The precomputed map −H⁻¹GF z is −H⁻¹g by the Cholesky factor.
        let internals = mpc.internals();
        let solved = internals.qp.solve_unconstrained(internals.gradient);
        for (a, b) in fast.iter().zip(&solved) {
            prop_assert!((a - b).abs() <= 1e-10 * b.abs().max(1.0), "map {} vs solve {}", a, b);
        }
        let (status, clarabel) = mpc.resolve_with_clarabel();
        prop_assert!(status.is_solved(), "{:?}", status);
        for (a, b) in fast.iter().zip(&clarabel) {
            prop_assert!((a - b).abs() <= 1e-7, "fast {} vs Clarabel {}", a, b);
        }
    }
}

/// The KKT conditions of `min ½xᵀHx + gᵀx`, `Ax ≤ b` at `(x, z)`: the largest
/// stationarity residual `|Hx + g + Aᵀz|`, primal violation, negative multiplier and
/// complementarity `|z_r s_r|`.
fn kkt_residuals(mpc: &Mpc, x: &[f64], z: &[f64]) -> [f64; 4] {
    let internals = mpc.internals();
    let (h, g, constraints) = (
        internals.qp.hessian(),
        internals.gradient,
        internals.constraints,
    );
    let (n, rows) = (x.len(), constraints.len());
    let b = constraints.bound();
    let mut columns = vec![vec![0.0; rows]; n];
    let mut unit = vec![0.0; n];
    for (c, column) in columns.iter_mut().enumerate() {
        unit[c] = 1.0;
        constraints.times(&unit, column);
        unit[c] = 0.0;
    }
    let mut ax = vec![0.0; rows];
    constraints.times(x, &mut ax);
    let mut residuals = [0.0f64; 4];
    for (c, column) in columns.iter().enumerate() {
        let hx: f64 = (0..n).map(|r| h[(c, r)] * x[r]).sum();
        let atz: f64 = column.iter().zip(z).map(|(a, z)| a * z).sum();
        residuals[0] = residuals[0].max((hx + g[c] + atz).abs());
    }
    for r in 0..rows {
        let slack = b[r] - ax[r];
        residuals[1] = residuals[1].max(-slack);
        residuals[2] = residuals[2].max(-z[r]);
        residuals[3] = residuals[3].max((z[r] * slack).abs());
    }
    residuals
}

#[test]
fn constrained_solutions_meet_the_kkt_conditions_with_active_bounds() {
    let settings = MpcSettings {
        u_min: vec![Some(-0.3), Some(-0.2)],
        u_max: vec![Some(0.25), Some(0.3)],
        du_max: vec![Some(0.03), Some(0.05)],
        ..MpcSettings::paper(crate::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    let mut checked = 0;
    for seed in 0..12 {
        let mut mpc = driven(settings.clone(), seed, 15, 2.0);
        // Clarabel's raw answer is checked below: no warm start for this step.
        mpc.set_warm_start(false);
        let outcome = mpc.step(&[1.5, -1.0]).expect("finite");
        if outcome.path != SolvePath::Clarabel {
            continue;
        }
        assert!(outcome.status.is_solved(), "{:?}", outcome.status);
        checked += 1;
        let internals = mpc.internals();
        let scale = internals
            .gradient
            .iter()
            .fold(1.0f64, |m, g| m.max(g.abs()));

        // The applied plan (Clarabel's, polished): KKT to round-off, with the
        // polisher's multipliers, and some bound active.
        let z = internals.polisher.row_multipliers();
        let [stationarity, violation, negative, complementarity] =
            kkt_residuals(&mpc, mpc.planned_moves(), &z);
        assert!(stationarity <= 1e-6, "stationarity {stationarity}");
        assert!(violation <= 1e-9, "violation {violation}");
        assert!(negative <= 0.0, "negative multiplier {negative}");
        assert!(complementarity <= 1e-6, "complementarity {complementarity}");
        assert!(z.iter().any(|&z| z > 1e-3), "a bound is active");

        // Clarabel's raw interior-point answer, to its tolerances (relative to |g|).
        let (x, z) = (internals.solver.solution(), internals.solver.multipliers());
        let [stationarity, violation, negative, complementarity] = kkt_residuals(&mpc, x, z);
        assert!(
            stationarity <= 1e-6 * scale,
            "raw stationarity {stationarity}"
        );
        assert!(violation <= 1e-7, "raw violation {violation}");
        assert!(negative <= 0.0, "raw negative multiplier {negative}");
        assert!(
            complementarity <= 1e-6 * scale,
            "raw complementarity {complementarity}"
        );
        for (p, raw) in mpc.planned_moves().iter().zip(x) {
            assert_abs_diff_eq!(p, raw, epsilon = 1e-2);
        }
    }
    assert!(checked >= 8, "only {checked} states had active bounds");
}

/// The active-set repair reaches the optimum from any starting guess, however far
/// from the optimal active set (random subsets of the rows, all rows, none): it may
/// neither cycle nor stop early on a solvable QP.
#[test]
fn polishing_reaches_the_optimum_from_any_starting_guess() {
    let settings = MpcSettings {
        u_min: vec![Some(-0.3), Some(-0.2)],
        u_max: vec![Some(0.25), Some(0.3)],
        du_max: vec![Some(0.03), Some(0.05)],
        ..MpcSettings::paper(crate::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut checked = 0;
    for seed in 0..6 {
        let mut mpc = driven(settings.clone(), seed, 15, 2.0);
        mpc.set_warm_start(false);
        let outcome = mpc.step(&[1.5, -1.0]).expect("finite");
        if outcome.path == SolvePath::FastPath {
            continue;
        }
        let internals = mpc.internals();
        let rows = internals.constraints.len();
        let optimum = mpc.planned_moves().to_vec();
        for guess in 0..24 {
            let wanted: Vec<bool> = match guess {
                0 => vec![true; rows],
                1 => vec![false; rows],
                _ => (0..rows).map(|_| rng.random_bool(0.3)).collect(),
            };
            // The polisher reads its guess as the rows with z_r > s_r.
            let slacks = vec![0.5; rows];
            let multipliers: Vec<f64> = wanted.iter().map(|&w| if w { 1.0 } else { 0.0 }).collect();
            let mut polisher = internals.polisher.clone();
            let mut moves = internals.solver.solution().to_vec();
            let polished = polisher.polish(
                internals.constraints,
                internals.unconstrained,
                &slacks,
                &multipliers,
                &mut moves,
            );
            assert!(polished, "seed {seed}, guess {guess}: the repair gave up");
            for (a, b) in moves.iter().zip(&optimum) {
                assert_abs_diff_eq!(a, b, epsilon = 1e-9);
            }
            checked += 1;
        }
    }
    assert!(checked >= 72, "only {checked} guesses checked");
}

fn all_bounds(prediction_horizon: usize, control_horizon: usize) -> MpcSettings {
    MpcSettings {
        prediction_horizon,
        control_horizon,
        u_min: vec![Some(-0.3), Some(-0.2)],
        u_max: vec![Some(0.25), Some(0.3)],
        du_max: vec![Some(0.03), Some(0.05)],
        ..MpcSettings::paper(crate::Size {
            outputs: 2,
            inputs: 2,
        })
    }
}

/// The Gram entries read from the ±1 / prefix-sum tables equal `a_r H⁻¹ a_s` formed
/// from dense rows and `H⁻¹`, for every pair of row kinds.
#[test]
fn gram_entries_from_the_structured_tables_equal_the_dense_products() {
    let model = TransferMatrix::wood_berry().discretize();
    let mpc = Mpc::new(&model, all_bounds(30, 6)).expect("valid settings");
    let internals = mpc.internals();
    let (constraints, n) = (internals.constraints, internals.qp.size());
    let rows = constraints.len();
    assert_eq!(rows, 4 * n);
    let inverse = internals.qp.inverse_hessian();
    let mut dense = vec![vec![0.0; n]; rows];
    let mut unit = vec![0.0; n];
    let mut column = vec![0.0; rows];
    for c in 0..n {
        unit[c] = 1.0;
        constraints.times(&unit, &mut column);
        unit[c] = 0.0;
        for r in 0..rows {
            dense[r][c] = column[r];
        }
    }
    let mut largest = 0.0f64;
    for r in 0..rows {
        let h_a: Vec<f64> = (0..n)
            .map(|a| (0..n).map(|b| inverse[a * n + b] * dense[r][b]).sum())
            .collect();
        for (s, row) in dense.iter().enumerate() {
            let expected: f64 = row.iter().zip(&h_a).map(|(x, y)| x * y).sum();
            let got = internals.polisher.gram(s, r);
            largest = largest.max(expected.abs());
            assert!(
                (got - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                "rows {s}, {r}: {got} vs {expected}"
            );
        }
    }
    assert!(largest > 0.1, "the check saw real entries: {largest}");
}

/// The polisher once held a dense `rows × rows` Gram and two `rows × n` tables
/// (P = M = 1 000 with all bounds: 1.27 GB). Now its memory is `4 n²` plus O(rows).
#[test]
fn the_polisher_holds_no_table_of_rows_squared() {
    let model = TransferMatrix::wood_berry().discretize();
    let mpc = Mpc::new(&model, all_bounds(60, 40)).expect("valid settings");
    let internals = mpc.internals();
    let (n, rows) = (internals.qp.size(), internals.constraints.len());
    assert_eq!((n, rows), (80, 320));
    let held = internals.polisher.allocated_entries();
    assert!(held <= 4 * n * n + 4 * n + 8 * rows, "{held} entries");
    assert!(held < rows * rows, "{held} entries");
}

/// A fixed input (`u_min = u_max`, a degenerate QP: two opposite rows per move) makes
/// Clarabel's guess of the active set need corrections. The repair finds the exact
/// optimum; with the corrections cut off it gives up, and the step applies
/// Clarabel's answer with the first move clipped, counted as a polish fallback.
#[test]
fn a_polish_that_gives_up_applies_clarabels_answer_and_is_counted() {
    let model = TransferMatrix::wood_berry().discretize();
    let settings = MpcSettings {
        u_min: vec![None, Some(0.0)],
        u_max: vec![None, Some(0.0)],
        du_max: vec![Some(0.05), Some(0.05)],
        ..MpcSettings::paper(crate::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    let run = |round_limit: Option<usize>| {
        let mut mpc = Mpc::new(&model, settings.clone()).expect("valid settings");
        mpc.set_warm_start(false);
        if let Some(limit) = round_limit {
            mpc.set_polish_round_limit(limit);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut fallbacks = Vec::new();
        for k in 0..60 {
            let y = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
            let before = mpc.counters().polish_fallbacks;
            let last = mpc.input().to_vec();
            let outcome = mpc.step(&y).expect("finite");
            assert!(outcome.status.is_solved(), "{:?}", outcome.status);
            // u2 is fixed at 0, exactly.
            assert_abs_diff_eq!(outcome.input[1], 0.0, epsilon = 0.0);
            let path = outcome.path;
            if mpc.counters().polish_fallbacks > before {
                assert_eq!(path, SolvePath::Clarabel);
                // Clarabel's answer, the first move clipped into its bounds.
                let raw = mpc.internals().solver.solution().to_vec();
                let planned = mpc.planned_moves();
                assert_eq!(&planned[2..], &raw[2..]);
                assert_abs_diff_eq!(planned[0], raw[0].clamp(-0.05, 0.05), epsilon = 0.0);
                assert_abs_diff_eq!(planned[1], 0.0, epsilon = 0.0);
                assert_abs_diff_eq!(mpc.input()[0], last[0] + planned[0], epsilon = 0.0);
                fallbacks.push(k);
            }
        }
        (fallbacks, mpc.counters())
    };
    let (fallbacks, counters) = run(None);
    assert!(fallbacks.is_empty(), "the repair gave up at {fallbacks:?}");
    assert!(counters.qp_solves > 30, "{counters:?}");
    let (fallbacks, counters) = run(Some(0));
    assert!(!fallbacks.is_empty(), "no polish needed a correction");
    assert_eq!(counters.polish_fallbacks, fallbacks.len() as u64);
    assert_eq!(counters.failed_steps, 0);
}

/// Giving up leaves the caller's moves as they were: a start far from the optimum
/// with too few rounds to reach it, and rows that cannot all hold.
#[test]
fn a_polish_that_gives_up_leaves_the_moves_untouched() {
    let mut mpc = driven(all_bounds(100, 10), 3, 15, 2.0);
    mpc.set_warm_start(false);
    let outcome = mpc.step(&[1.5, -1.0]).expect("finite");
    assert_eq!(outcome.path, SolvePath::Clarabel);
    let internals = mpc.internals();
    let rows = internals.constraints.len();
    let active = internals
        .polisher
        .row_multipliers()
        .iter()
        .filter(|&&z| z > 0.0)
        .count();
    assert!(active >= 2, "{active} active rows");
    let mut polisher = internals.polisher.clone();
    polisher.set_round_limit(1);
    let original = vec![0.125; internals.qp.size()];
    let mut moves = original.clone();
    // The empty guess: reaching `active` rows takes more than one round.
    let polished = polisher.polish(
        internals.constraints,
        internals.unconstrained,
        &vec![1.0; rows],
        &vec![0.0; rows],
        &mut moves,
    );
    assert!(!polished);
    assert_eq!(moves, original);

    // Infeasible rows: u_max below u_min − du_max · M would be refused by
    // validation; here b is set by hand so that u(k) ≤ −1 and u(k) ≥ 0 conflict.
    let mut constraints = internals.constraints.clone();
    constraints.update(|_| 0.0);
    let mut polisher = internals.polisher.clone();
    let conflicting = constraints.with_bound_for_test(|shape, b| {
        if shape.cumulative && shape.sign > 0.0 {
            -1.0
        } else {
            b
        }
    });
    let polished = polisher.polish(
        &conflicting,
        internals.unconstrained,
        &vec![1.0; rows],
        &vec![0.0; rows],
        &mut moves,
    );
    assert!(!polished);
    assert_eq!(moves, original);
}
