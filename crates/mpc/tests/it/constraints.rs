//! Bounds: applied inputs respect them, an infeasible QP is a status, and the
//! constrained optimum agrees with an independent brute-force solution.

use approx::assert_abs_diff_eq;
use mpc::{Mpc, MpcSettings, QpFailure, QpStatus, SolvePath};
use plant::{DiscretePlant, TransferMatrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::closed_loop::run;

/// Round-off allowed on `u(k) − u(k−1)` and on `u(k)` against a bound: the applied
/// move is clipped into its interval exactly, the subtraction back is not exact.
const ROUND_OFF: f64 = 1e-12;

/// Set-point steps both ways plus AR(1)-like noise: the moves want to be large.
fn demanding_setpoint(k: usize) -> [f64; 2] {
    match k {
        0..40 => [0.0, 0.0],
        40..200 => [2.0, -1.0],
        _ => [-1.0, 1.0],
    }
}

fn noise(seed: u64, samples: usize) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut v = [0.0; 2];
    (0..samples)
        .map(|_| {
            for (vi, phi) in v.iter_mut().zip([0.8, 0.9]) {
                let e: f64 = rng.sample(StandardNormal);
                *vi = phi * *vi + 0.3 * e;
            }
            v
        })
        .collect()
}

#[test]
fn no_applied_move_exceeds_du_max() {
    let model = TransferMatrix::wood_berry().discretize();
    let du_max = [0.04, 0.03];
    let settings = MpcSettings {
        du_max: vec![Some(du_max[0]), Some(du_max[1])],
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    let v = noise(3, 350);
    let (_, inputs, mpc) = run(
        &model,
        model.clone(),
        settings,
        350,
        demanding_setpoint,
        |k| v[k],
    );
    let mut at_bound = 0;
    let mut previous = [0.0; 2];
    for u in &inputs {
        for j in 0..2 {
            let step = (u[j] - previous[j]).abs();
            assert!(step <= du_max[j] + ROUND_OFF, "|Δu{}| = {step}", j + 1);
            if step > du_max[j] - 1e-9 {
                at_bound += 1;
            }
        }
        previous = *u;
    }
    let counters = mpc.counters();
    assert!(at_bound > 20, "the bound was active {at_bound} times");
    assert!(counters.qp_solves > 20, "{counters:?}");
    assert_eq!(counters.failed_steps, 0);
    assert_eq!(counters.fast_path + counters.qp_solves, 350);
}

#[test]
fn no_applied_input_leaves_the_box() {
    let model = TransferMatrix::wood_berry().discretize();
    let (lo, hi) = ([-0.15, -0.1], [0.1, 0.12]);
    let settings = MpcSettings {
        u_min: vec![Some(lo[0]), Some(lo[1])],
        u_max: vec![Some(hi[0]), Some(hi[1])],
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    let v = noise(4, 350);
    let (_, inputs, mpc) = run(
        &model,
        model.clone(),
        settings,
        350,
        demanding_setpoint,
        |k| v[k],
    );
    let mut saturated = 0;
    for u in &inputs {
        for j in 0..2 {
            assert!(
                u[j] >= lo[j] - ROUND_OFF && u[j] <= hi[j] + ROUND_OFF,
                "u{} = {}",
                j + 1,
                u[j]
            );
            if u[j] < lo[j] + 1e-9 || u[j] > hi[j] - 1e-9 {
                saturated += 1;
            }
        }
    }
    assert!(saturated > 50, "the box was active {saturated} times");
    assert_eq!(mpc.counters().failed_steps, 0);
}

#[test]
fn an_infeasible_qp_is_a_status_and_the_input_is_held() {
    let model = TransferMatrix::wood_berry().discretize();
    let mut settings = MpcSettings {
        setpoint: vec![1.0, 0.0],
        du_max: vec![Some(0.1), Some(0.1)],
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    let mut mpc = Mpc::new(&model, settings.clone()).expect("valid settings");
    let mut plant = DiscretePlant::new(model);
    let mut y = [0.0; 2];
    for _ in 0..30 {
        plant.output(&mut y).expect("two outputs");
        let u = mpc.step(&y).expect("finite").input.to_vec();
        plant.advance(&u);
    }
    let held = mpc.input().to_vec();
    assert!(held[0] > 0.05, "u1 moved away from 0: {}", held[0]);
    // u(k−1) now sits 1.0 above the tightened u_max: one move of 0.1 cannot get back.
    settings.u_max = vec![Some(held[0] - 1.0), None];
    mpc.update_settings(settings).expect("tunable fields only");
    let before = mpc.counters();

    plant.output(&mut y).expect("two outputs");
    let outcome = mpc.step(&y).expect("a failed QP is not an error");
    assert_eq!(outcome.path, SolvePath::Clarabel);
    assert_eq!(
        outcome.status,
        QpStatus::Failed(QpFailure::PrimalInfeasible)
    );
    assert!(!outcome.status.is_solved());
    assert_eq!(outcome.input, held.as_slice());
    let after = mpc.counters();
    assert_eq!(after.failed_steps, before.failed_steps + 1);
    assert_eq!(after.qp_solves, before.qp_solves + 1);
    assert!(mpc.planned_moves().iter().all(|du| du.abs() < 1e-300));

    // The controller keeps running: the next step fails again, still held.
    let outcome = mpc.step(&y).expect("not an error");
    assert!(!outcome.status.is_solved());
    assert_eq!(mpc.input(), held.as_slice());
    assert_eq!(mpc.counters().failed_steps, before.failed_steps + 2);
}

/// The reference: `J(ΔU)` of SPEC §3 evaluated by simulating a copy of the model
/// (nothing of the controller's condensed matrices), its quadratic form recovered
/// exactly by polarization, and the QP solved by enumerating active sets.
struct Reference {
    hessian: Vec<Vec<f64>>,
    gradient: Vec<f64>,
    rows: Vec<(Vec<f64>, f64)>,
}

impl Reference {
    fn new(
        model_state: &DiscretePlant,
        y: &[f64; 2],
        settings: &MpcSettings,
        last_input: [f64; 2],
    ) -> Self {
        let (horizon, moves) = (settings.prediction_horizon, settings.control_horizon);
        let size = 2 * moves;
        let mut scratch = model_state.clone();
        let mut y_model = [0.0; 2];
        model_state.output(&mut y_model).expect("two outputs");
        let d = [y[0] - y_model[0], y[1] - y_model[1]];
        let cost = |du: &[f64], scratch: &mut DiscretePlant| -> f64 {
            scratch.copy_state_from(model_state);
            let mut u = last_input;
            let mut j_value = 0.0;
            let mut out = [0.0; 2];
            for l in 0..horizon {
                if l < moves {
                    for j in 0..2 {
                        u[j] += du[2 * l + j];
                        j_value += settings.move_weight[j] * du[2 * l + j].powi(2);
                    }
                }
                scratch.step(&u, &mut out).expect("two outputs");
                for i in 0..2 {
                    j_value +=
                        settings.output_weight[i] * (out[i] + d[i] - settings.setpoint[i]).powi(2);
                }
            }
            j_value
        };
        let unit = |a: usize, scale: f64| {
            let mut e = vec![0.0; size];
            e[a] = scale;
            e
        };
        let zero = cost(&vec![0.0; size], &mut scratch);
        let mut hessian = vec![vec![0.0; size]; size];
        let mut gradient = vec![0.0; size];
        for a in 0..size {
            let plus = cost(&unit(a, 1.0), &mut scratch);
            let minus = cost(&unit(a, -1.0), &mut scratch);
            gradient[a] = 0.5 * (plus - minus);
            hessian[a][a] = plus + minus - 2.0 * zero;
        }
        for a in 0..size {
            for b in 0..a {
                let mut e = unit(a, 1.0);
                e[b] = 1.0;
                let both = cost(&e, &mut scratch);
                // J(e_a + e_b) = J0 + g_a + g_b + ½(H_aa + H_bb) + H_ab
                let h =
                    both - zero - gradient[a] - gradient[b] - 0.5 * (hessian[a][a] + hessian[b][b]);
                hessian[a][b] = h;
                hessian[b][a] = h;
            }
        }
        let mut rows = Vec::new();
        for j in 0..2 {
            for m in 0..moves {
                let move_row = |sign: f64| {
                    let mut a = vec![0.0; size];
                    a[2 * m + j] = sign;
                    a
                };
                let sum_row = |sign: f64| {
                    let mut a = vec![0.0; size];
                    for m2 in 0..=m {
                        a[2 * m2 + j] = sign;
                    }
                    a
                };
                if let Some(Some(rate)) = settings.du_max.get(j) {
                    rows.push((move_row(1.0), *rate));
                    rows.push((move_row(-1.0), *rate));
                }
                if let Some(Some(hi)) = settings.u_max.get(j) {
                    rows.push((sum_row(1.0), hi - last_input[j]));
                }
                if let Some(Some(lo)) = settings.u_min.get(j) {
                    rows.push((sum_row(-1.0), last_input[j] - lo));
                }
            }
        }
        Self {
            hessian,
            gradient,
            rows,
        }
    }

    /// The optimum: the one active set whose equality-constrained optimum is feasible
    /// with multipliers ≥ 0 (strictly convex QP). Returns it and its active rows.
    fn solve(&self) -> (Vec<f64>, usize) {
        let size = self.gradient.len();
        let count = self.rows.len();
        let mut best: Option<(f64, Vec<f64>, usize)> = None;
        for mask in 0u32..(1 << count) {
            let active: Vec<usize> = (0..count).filter(|r| mask & (1 << r) != 0).collect();
            if active.len() > size {
                continue;
            }
            // [H Aᵀ; A 0] [x; z] = [−g; b]
            let n = size + active.len();
            let mut kkt = vec![vec![0.0; n + 1]; n];
            for (a, row) in kkt.iter_mut().take(size).enumerate() {
                row[..size].copy_from_slice(&self.hessian[a]);
                row[n] = -self.gradient[a];
            }
            for (p, &r) in active.iter().enumerate() {
                for (a, &value) in self.rows[r].0.iter().enumerate() {
                    kkt[a][size + p] = value;
                    kkt[size + p][a] = value;
                }
                kkt[size + p][n] = self.rows[r].1;
            }
            let Some(solution) = gauss(kkt) else { continue };
            let (x, z) = solution.split_at(size);
            let feasible = self.rows.iter().all(|(a, b)| dot(a, x) <= b + 1e-9);
            if !feasible || z.iter().any(|&zi| zi < -1e-9) {
                continue;
            }
            let value = 0.5 * quad(&self.hessian, x) + dot(&self.gradient, x);
            if best.as_ref().is_none_or(|(v, _, _)| value < *v) {
                best = Some((value, x.to_vec(), active.len()));
            }
        }
        let (_, x, active) = best.expect("a feasible QP has a KKT point");
        (x, active)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn quad(h: &[Vec<f64>], x: &[f64]) -> f64 {
    h.iter().zip(x).map(|(row, xi)| xi * dot(row, x)).sum()
}

/// Gaussian elimination with partial pivoting on an augmented matrix; `None` when
/// singular.
fn gauss(mut m: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let n = m.len();
    for c in 0..n {
        let pivot = (c..n).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if m[pivot][c].abs() < 1e-10 {
            return None;
        }
        m.swap(c, pivot);
        let (top, bottom) = m.split_at_mut(c + 1);
        let pivot_row = &top[c];
        for row in bottom {
            let f = row[c] / pivot_row[c];
            for (x, p) in row[c..].iter_mut().zip(&pivot_row[c..]) {
                *x -= f * p;
            }
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| m[r][k] * x[k]).sum();
        x[r] = (m[r][n] - s) / m[r][r];
    }
    Some(x)
}

#[test]
fn the_constrained_optimum_agrees_with_a_brute_force_reference() {
    let model = TransferMatrix::wood_berry().discretize();
    let settings = MpcSettings {
        prediction_horizon: 10,
        control_horizon: 2,
        output_weight: vec![1.0, 2.0],
        move_weight: vec![0.5, 1.0],
        setpoint: vec![1.0, -0.5],
        u_min: vec![Some(-0.1), Some(-0.2)],
        u_max: vec![Some(0.12), None],
        du_max: vec![Some(0.05), Some(0.08)],
    };
    let mut mpc = Mpc::new(&model, settings.clone()).expect("valid settings");
    let mut replica = DiscretePlant::new(model);
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut clarabel_steps = 0;
    for _ in 0..25 {
        let y = [rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0)];
        let last = [mpc.input()[0], mpc.input()[1]];
        let (reference, active) = Reference::new(&replica, &y, &settings, last).solve();
        let outcome = mpc.step(&y).expect("finite");
        assert!(outcome.status.is_solved(), "{:?}", outcome.status);
        if outcome.path != SolvePath::FastPath {
            clarabel_steps += 1;
            assert!(active > 0);
        }
        for (ours, theirs) in mpc.planned_moves().iter().zip(&reference) {
            assert_abs_diff_eq!(ours, theirs, epsilon = 1e-9);
        }
        for j in 0..2 {
            assert_abs_diff_eq!(mpc.input()[j], last[j] + reference[j], epsilon = 1e-9);
        }
        let u = mpc.input().to_vec();
        replica.advance(&u);
    }
    assert!(
        clarabel_steps >= 10,
        "bounds active in {clarabel_steps} steps"
    );
}
