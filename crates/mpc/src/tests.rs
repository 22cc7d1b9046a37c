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
            ..MpcSettings::paper(2, 2)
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
        ..MpcSettings::paper(2, 2)
    };
    let mut checked = 0;
    for seed in 0..12 {
        let mut mpc = driven(settings.clone(), seed, 15, 2.0);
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
