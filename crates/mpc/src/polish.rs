//! Polishing Clarabel's answer to the exact optimum of the QP.
//!
//! An interior-point solution sits a barrier's width inside the feasible set: on
//! Wood-Berry with output noise of unit variance and a tight `du_max`, `H` has a
//! condition number near 1e5 and Clarabel's `ΔU` (default tolerances) is off the true
//! optimum by up to 1e-3, though its stationarity residual is 1e-8. Clarabel does
//! tell which rows are active (`z_r > s_r`), so we take those as the working set,
//! solve the equality-constrained QP on them exactly, and correct the set with a few
//! active-set rounds (drop the most negative multiplier, else add the most violated
//! row) until the KKT conditions hold to round-off. If they do not within
//! [`MAX_ROUNDS`], Clarabel's answer stands.
//!
//! With `x₀ = −H⁻¹g` and working rows `A_w x = b_w`:
//! `(A_w H⁻¹ A_wᵀ) z = A_w x₀ − b_w`, `x = x₀ − H⁻¹ A_wᵀ z`.

use crate::qp::{CondensedQp, Constraints};

/// Tolerance of the KKT check, relative to `max(1, |b_r|)` for feasibility and to
/// `max(1, max z)` for the multipliers' sign.
const ACCEPT: f64 = 1e-9;

/// Active-set corrections tried after Clarabel's guess.
pub(crate) const MAX_ROUNDS: usize = 8;

/// A row whose Schur pivot falls below this share of its own `a H⁻¹ aᵀ` depends on
/// the rows already in the working set (e.g. `u_max` at moves m−1 and m with `du_max`
/// at move m) and is left out.
const DEPENDENT: f64 = 1e-10;

/// Buffers for [`Polisher::polish`], allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Polisher {
    size: usize,
    rows: usize,
    /// `A`, dense row-major (`rows × size`).
    dense_rows: Vec<f64>,
    /// `H⁻¹ a_r` for every row r, row-major (`rows × size`).
    inverse_rows: Vec<f64>,
    /// `a_r H⁻¹ a_s`, row-major (`rows × rows`).
    gram: Vec<f64>,
    /// Working set as asked for, and the independent rows actually used.
    wanted: Vec<bool>,
    working: Vec<usize>,
    /// Cholesky factor of `A_w H⁻¹ A_wᵀ`, row-major with stride `size`.
    factor: Vec<f64>,
    multipliers: Vec<f64>,
    candidate: Vec<f64>,
}

impl Polisher {
    /// Buffers for `qp` with `constraints`.
    pub(crate) fn new(qp: &CondensedQp, constraints: &Constraints) -> Self {
        let size = qp.size();
        let rows = constraints.len();
        let mut dense_rows = vec![0.0; rows * size];
        let mut unit = vec![0.0; size];
        let mut column = vec![0.0; rows];
        for c in 0..size {
            unit[c] = 1.0;
            constraints.times(&unit, &mut column);
            unit[c] = 0.0;
            for (r, &value) in column.iter().enumerate() {
                dense_rows[r * size + c] = value;
            }
        }
        let inverse = qp.inverse_hessian();
        let mut inverse_rows = vec![0.0; rows * size];
        for r in 0..rows {
            for c in 0..size {
                inverse_rows[r * size + c] = dot(
                    &inverse[c * size..(c + 1) * size],
                    &dense_rows[r * size..(r + 1) * size],
                );
            }
        }
        let mut gram = vec![0.0; rows * rows];
        for r in 0..rows {
            for t in 0..rows {
                gram[r * rows + t] = dot(
                    &dense_rows[r * size..(r + 1) * size],
                    &inverse_rows[t * size..(t + 1) * size],
                );
            }
        }
        Self {
            size,
            rows,
            dense_rows,
            inverse_rows,
            gram,
            wanted: vec![false; rows],
            working: Vec::with_capacity(size),
            factor: vec![0.0; size * size],
            multipliers: vec![0.0; size],
            candidate: vec![0.0; size],
        }
    }

    /// Replaces `moves` by the exact QP optimum, starting from the rows Clarabel found
    /// active (`z_r > s_r`), when the KKT check passes within [`MAX_ROUNDS`]
    /// corrections; returns whether it did. `unconstrained` is `−H⁻¹g`. Does not
    /// allocate.
    pub(crate) fn polish(
        &mut self,
        constraints: &Constraints,
        unconstrained: &[f64],
        slacks: &[f64],
        multipliers: &[f64],
        moves: &mut [f64],
    ) -> bool {
        for (wanted, (z, s)) in self.wanted.iter_mut().zip(multipliers.iter().zip(slacks)) {
            *wanted = z > s;
        }
        for _ in 0..=MAX_ROUNDS {
            self.solve_working_set(constraints, unconstrained);
            let k = self.working.len();

            // Dual feasibility: drop the most negative multiplier.
            let largest = self.multipliers[..k].iter().fold(1.0f64, |m, z| m.max(*z));
            let most_negative = (0..k)
                .filter(|&p| self.multipliers[p] < -ACCEPT * largest)
                .min_by(|&a, &b| self.multipliers[a].total_cmp(&self.multipliers[b]));
            if let Some(p) = most_negative {
                self.wanted[self.working[p]] = false;
                continue;
            }
            // Primal feasibility: add the most violated row.
            let bound = constraints.bound();
            let mut worst: Option<(usize, f64)> = None;
            for (r, &b) in bound.iter().enumerate() {
                let excess = (dot(self.row(r), &self.candidate) - b) / b.abs().max(1.0);
                if excess > ACCEPT && worst.is_none_or(|(_, e)| excess > e) {
                    worst = Some((r, excess));
                }
            }
            match worst {
                Some((r, _)) if !self.wanted[r] => self.wanted[r] = true,
                // A violated row already wanted was dropped as dependent: give up.
                Some(_) => return false,
                None => {
                    if !self.candidate.iter().all(|x| x.is_finite()) {
                        return false;
                    }
                    moves.copy_from_slice(&self.candidate);
                    return true;
                }
            }
        }
        false
    }

    /// The multipliers of the last polish, one per constraint row (zero off the
    /// working set).
    #[cfg(test)]
    pub(crate) fn row_multipliers(&self) -> Vec<f64> {
        let mut z = vec![0.0; self.rows];
        for (&r, &value) in self.working.iter().zip(&self.multipliers) {
            z[r] = value;
        }
        z
    }

    fn row(&self, r: usize) -> &[f64] {
        &self.dense_rows[r * self.size..(r + 1) * self.size]
    }

    /// The equality-constrained optimum on the wanted rows (dependent ones left out):
    /// fills `working`, `multipliers[..k]` and `candidate`.
    fn solve_working_set(&mut self, constraints: &Constraints, unconstrained: &[f64]) {
        let n = self.size;
        let bound = constraints.bound();
        self.working.clear();
        for r in 0..self.wanted.len() {
            if !self.wanted[r] || self.working.len() == n {
                continue;
            }
            let p = self.working.len();
            // Row p of the Cholesky factor of A_w H⁻¹ A_wᵀ, grown by one row.
            let gram = &self.gram[r * self.rows..(r + 1) * self.rows];
            for q in 0..p {
                let entry = gram[self.working[q]];
                let sum = dot(
                    &self.factor[p * n..p * n + q],
                    &self.factor[q * n..q * n + q],
                );
                self.factor[p * n + q] = (entry - sum) / self.factor[q * n + q];
            }
            let diagonal = gram[r];
            let pivot = diagonal
                - dot(
                    &self.factor[p * n..p * n + p],
                    &self.factor[p * n..p * n + p],
                );
            if pivot <= DEPENDENT * diagonal {
                continue;
            }
            self.factor[p * n + p] = pivot.sqrt();
            self.multipliers[p] = dot(self.row(r), unconstrained) - bound[r];
            self.working.push(r);
        }
        let k = self.working.len();
        // Forward and back substitution for z.
        for p in 0..k {
            let sum = dot(&self.factor[p * n..p * n + p], &self.multipliers[..p]);
            self.multipliers[p] = (self.multipliers[p] - sum) / self.factor[p * n + p];
        }
        for p in (0..k).rev() {
            let mut sum = self.multipliers[p];
            for t in p + 1..k {
                sum -= self.factor[t * n + p] * self.multipliers[t];
            }
            self.multipliers[p] = sum / self.factor[p * n + p];
        }
        // x = x₀ − Σ_p z_p H⁻¹ a_p
        self.candidate.copy_from_slice(unconstrained);
        for (&r, &z) in self.working.iter().zip(&self.multipliers[..k]) {
            for (x, h) in self
                .candidate
                .iter_mut()
                .zip(&self.inverse_rows[r * n..(r + 1) * n])
            {
                *x -= z * h;
            }
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
