//! The exact optimum of the constrained QP by a dual active-set method, started from
//! a guess of the active rows: Clarabel's (polishing) or the previous sample's (warm
//! start).
//!
//! An interior-point solution sits a barrier's width inside the feasible set: on
//! Wood-Berry with output noise of unit variance and a tight `du_max`, `H` has a
//! condition number near 1e5 and Clarabel's `ΔU` (default tolerances) is off the true
//! optimum by up to 1e-3, though its stationarity residual is 1e-8. Clarabel does
//! tell which rows are active (`z_r > s_r`), so we take those as the working set `W`,
//! solve the equality-constrained QP on them exactly and correct `W` until the KKT
//! conditions hold to round-off.
//!
//! With `x₀ = −H⁻¹g` and working rows `A_W x = b_W`:
//! `(A_W H⁻¹ A_Wᵀ) z = A_W x₀ − b_W`, `x = x₀ − H⁻¹ A_Wᵀ z`, so stationarity
//! `Hx + g + A_Wᵀ z = 0` and complementarity hold by construction; what is left to
//! check is `z ≥ 0` (dual) and `A x ≤ b` (primal feasibility).
//!
//! **The correction cannot cycle.** First every row with a negative multiplier is
//! dropped, most negative first, re-solving each time: `W` only shrinks, and ends
//! dual feasible (the empty set is). From there the correction is Goldfarb and
//! Idnani's dual method (Math. Programming 27, 1983): the most violated row `p` is
//! added with a step along the dual direction, and when a multiplier of `W` reaches
//! zero first that row is dropped and the step goes on (a *partial* step). Every full
//! step strictly increases `½xᵀHx + gᵀx`, and each `W` after a full step is the
//! optimal active set of the QP restricted to its own rows, so no `W` can come back:
//! the method ends after finitely many steps at the optimum, or with a row that no
//! step can satisfy (the QP is infeasible). Round-off is the only way to stray, so
//! the rounds are also capped ([`Polisher::round_limit`]).
//!
//! **Giving up.** When the rows cannot all hold, when the cap is reached or when the
//! answer is not finite, [`Polisher::solve`] returns `false` and leaves the caller's
//! `moves` untouched: after Clarabel the controller then applies Clarabel's own
//! answer (first move clipped into its bounds) and counts a
//! [`crate::Counters::polish_fallbacks`]; a warm start that gives up hands the step
//! to Clarabel.
//!
//! **Structure of the rows.** Every row is `±e_c` (a move bound) or `±Σ_{m' ≤ m}
//! e_{m' n_u + j}` (an input bound: a prefix sum of one input's moves). So `H⁻¹ a_r`
//! is a row of `H⁻¹` or of its prefix sum over moves `P`, and every Gram entry
//! `a_r H⁻¹ a_s` an entry of `H⁻¹`, `P` or its double prefix sum `D` — three
//! `n × n` tables built once, each entry O(1) to read; Gram entries are formed only
//! for the working set, while it is factored. Memory is `4 n²` (with the working
//! set's factor) plus O(rows), whatever the number of rows.
//!
//! One algorithm that reads best whole: the working-set solve, the drop phase and
//! the dual steps share the tables, the working set's factor and its updates, so
//! the file is kept in one piece past the workspace's ~400 lines.

use crate::qp::{CondensedQp, Constraints, RowShape};

/// Tolerance of the KKT check, relative to `max(1, |b_r|)` for feasibility and to
/// `max(1, max z)` for the multipliers' sign.
const ACCEPT: f64 = 1e-9;

/// A row whose Schur pivot falls below this share of its own `a H⁻¹ aᵀ` depends on
/// the rows already in the working set (e.g. `u_max` at moves m−1 and m with `du_max`
/// at move m) and is left out.
const DEPENDENT: f64 = 1e-10;

/// Correction rounds a warm start may take from the previous active set before the
/// step goes to Clarabel: each costs O(|W| n + rows), so even the worst accepted warm
/// start stays well below one Clarabel solve.
pub(crate) const WARM_START_ROUNDS: usize = 12;

/// The QP's structure, buffers for [`Polisher::solve`] and the last active set, all
/// allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Polisher {
    size: usize,
    /// Every row's shape, in the order of [`Constraints`].
    shapes: Vec<RowShape>,
    /// `H⁻¹`, row-major `n × n` (symmetric).
    inverse: Vec<f64>,
    /// `P[c][a] = Σ_{m' ≤ m} H⁻¹[m' n_u + j][a]` for `c = m n_u + j`: row c of `P` is
    /// `H⁻¹ a` for the input-bound row of `c` (sign +).
    prefix: Vec<f64>,
    /// `D[c][c'] = Σ_{m' ≤ m} P[c][m' n_u + j']` for `c' = m n_u + j'`.
    double: Vec<f64>,
    /// Working set `W`: row indices, in factor order.
    working: Vec<usize>,
    /// Membership of `W`, per row.
    in_working: Vec<bool>,
    /// Cholesky factor of `A_W H⁻¹ A_Wᵀ`, row-major lower with stride `n`.
    factor: Vec<f64>,
    /// `z_W`, in the order of `working`.
    multipliers: Vec<f64>,
    /// The iterate `x`.
    candidate: Vec<f64>,
    /// Scratch: `A_W H⁻¹ a_p`, then `r = (A_W H⁻¹ A_Wᵀ)⁻¹ A_W H⁻¹ a_p`.
    direction: Vec<f64>,
    /// Scratch: prefix sums of `x` per input (`Σ_{m' ≤ m} x_{m' n_u + j}`).
    cumulative: Vec<f64>,
    inputs: usize,
    /// The active set of the last successful solve (empty after a fast-path step).
    previous: Vec<usize>,
    /// Correction rounds allowed to the polish of Clarabel's guess (round-off only
    /// can use them up) and to the warm start (past them, Clarabel takes over).
    round_limit: usize,
    warm_start_rounds: usize,
}

impl Polisher {
    /// Tables and buffers for `qp` with `constraints`. Allocates `4 n²` entries
    /// (`n = n_u M`) and O(rows).
    pub(crate) fn new(qp: &CondensedQp, constraints: &Constraints) -> Self {
        let size = qp.size();
        let inputs = constraints.inputs();
        let inverse = qp.inverse_hessian();
        let prefix_rows = |table: &[f64]| -> Vec<f64> {
            // Row c = m n_u + j of the result: Σ_{m' ≤ m} row m' n_u + j of `table`.
            let mut out = table.to_vec();
            for c in inputs..size {
                let (done, rest) = out.split_at_mut(c * size);
                let before = &done[(c - inputs) * size..(c - inputs + 1) * size];
                for (x, y) in rest[..size].iter_mut().zip(before) {
                    *x += y;
                }
            }
            out
        };
        let prefix = prefix_rows(&inverse);
        // D[c][c'] = Σ_{m' ≤ m(c')} P[c][m' n_u + j(c')]: P's columns prefix-summed,
        // i.e. the prefix over rows of Pᵀ, transposed back (P's rows are those of Pᵀ's
        // columns by the symmetry of H⁻¹: D is symmetric).
        let mut transposed = vec![0.0; size * size];
        for r in 0..size {
            for c in 0..size {
                transposed[c * size + r] = prefix[r * size + c];
            }
        }
        let summed = prefix_rows(&transposed);
        let mut double = vec![0.0; size * size];
        for r in 0..size {
            for c in 0..size {
                double[r * size + c] = summed[c * size + r];
            }
        }
        let rows = constraints.len();
        Self {
            size,
            shapes: (0..rows).map(|r| constraints.shape(r)).collect(),
            inverse,
            prefix,
            double,
            working: Vec::with_capacity(size),
            in_working: vec![false; rows],
            factor: vec![0.0; size * size],
            multipliers: vec![0.0; size],
            candidate: vec![0.0; size],
            direction: vec![0.0; size],
            cumulative: vec![0.0; size],
            inputs,
            previous: Vec::with_capacity(size),
            round_limit: 2 * (rows + size) + 8,
            warm_start_rounds: WARM_START_ROUNDS,
        }
    }

    /// Entries of `f64` the polisher holds (tables, factor and buffers), for the size
    /// test.
    #[cfg(test)]
    pub(crate) fn allocated_entries(&self) -> usize {
        self.inverse.len()
            + self.prefix.len()
            + self.double.len()
            + self.factor.len()
            + self.multipliers.len()
            + self.candidate.len()
            + self.direction.len()
            + self.cumulative.len()
            + self.shapes.len() * 3
            + self.in_working.len()
            + self.working.capacity()
            + self.previous.capacity()
    }

    /// Caps the correction rounds of the polish (tests of the give-up path).
    #[cfg(test)]
    pub(crate) fn set_round_limit(&mut self, limit: usize) {
        self.round_limit = limit;
    }

    /// Sets the correction rounds a warm start may take.
    pub(crate) fn set_warm_start_rounds(&mut self, rounds: usize) {
        self.warm_start_rounds = rounds;
    }

    /// `a_r H⁻¹ a_s`, read from the tables.
    pub(crate) fn gram(&self, r: usize, s: usize) -> f64 {
        let (a, b) = (self.shapes[r], self.shapes[s]);
        let n = self.size;
        let value = match (a.cumulative, b.cumulative) {
            (false, false) => self.inverse[a.column * n + b.column],
            (false, true) => self.prefix[b.column * n + a.column],
            (true, false) => self.prefix[a.column * n + b.column],
            (true, true) => self.double[b.column * n + a.column],
        };
        a.sign * b.sign * value
    }

    /// `H⁻¹ a_r` up to the sign `shapes[r].sign`.
    fn inverse_row(&self, r: usize) -> &[f64] {
        let shape = self.shapes[r];
        let table = if shape.cumulative {
            &self.prefix
        } else {
            &self.inverse
        };
        &table[shape.column * self.size..(shape.column + 1) * self.size]
    }

    /// `a_r x`, with `cumulative` holding the prefix sums of `x`.
    fn row_value(shape: RowShape, x: &[f64], cumulative: &[f64]) -> f64 {
        shape.sign
            * if shape.cumulative {
                cumulative[shape.column]
            } else {
                x[shape.column]
            }
    }

    fn accumulate(inputs: usize, x: &[f64], cumulative: &mut [f64]) {
        for c in 0..x.len() {
            cumulative[c] = if c < inputs {
                x[c]
            } else {
                cumulative[c - inputs] + x[c]
            };
        }
    }

    /// Forgets the last active set (a fast-path step: none was active).
    pub(crate) fn clear_previous(&mut self) {
        self.previous.clear();
    }

    /// Replaces the last active set by the rows with `z_r > s_r` (Clarabel's guess,
    /// kept after a polish that gave up).
    pub(crate) fn set_previous_from(&mut self, slacks: &[f64], multipliers: &[f64]) {
        self.previous.clear();
        for (r, (z, s)) in multipliers.iter().zip(slacks).enumerate() {
            if z > s && self.previous.len() < self.size {
                self.previous.push(r);
            }
        }
    }

    /// The warm start: the equality-constrained optimum on the last active set,
    /// corrected by at most [`WARM_START_ROUNDS`] rounds of the dual active-set
    /// method, written to `moves` when its KKT conditions hold (returns `true`);
    /// otherwise `moves` is untouched and `false` returned. Does not allocate.
    pub(crate) fn warm_start(
        &mut self,
        constraints: &Constraints,
        unconstrained: &[f64],
        moves: &mut [f64],
    ) -> bool {
        let start = std::mem::take(&mut self.previous);
        let limit = self.warm_start_rounds;
        let solved = self.solve(
            constraints,
            unconstrained,
            &mut start.iter().copied(),
            limit,
            moves,
        );
        self.previous = start;
        if solved {
            self.remember();
        }
        solved
    }

    /// Polishing: replaces `moves` by the exact QP optimum, starting from the rows
    /// Clarabel found active (`z_r > s_r`), when the correction succeeds; returns
    /// whether it did (see the module docs for what giving up leaves). `unconstrained`
    /// is `−H⁻¹g`. Does not allocate.
    pub(crate) fn polish(
        &mut self,
        constraints: &Constraints,
        unconstrained: &[f64],
        slacks: &[f64],
        multipliers: &[f64],
        moves: &mut [f64],
    ) -> bool {
        let mut guess = multipliers
            .iter()
            .zip(slacks)
            .enumerate()
            .filter(|(_, (z, s))| z > s)
            .map(|(r, _)| r);
        let limit = self.round_limit;
        let solved = self.solve(constraints, unconstrained, &mut guess, limit, moves);
        if solved {
            self.remember();
        } else {
            self.set_previous_from(slacks, multipliers);
        }
        solved
    }

    fn remember(&mut self) {
        self.previous.clear();
        self.previous.extend_from_slice(&self.working);
    }

    /// The multipliers of the last solve, one per constraint row (zero off the
    /// working set).
    #[cfg(test)]
    pub(crate) fn row_multipliers(&self) -> Vec<f64> {
        let mut z = vec![0.0; self.shapes.len()];
        for (&r, &value) in self.working.iter().zip(&self.multipliers) {
            z[r] = value;
        }
        z
    }

    /// The exact optimum from the starting rows `start` (dependent ones left out),
    /// corrected in at most `limit` rounds; on success written to `moves`.
    pub(crate) fn solve(
        &mut self,
        constraints: &Constraints,
        unconstrained: &[f64],
        start: &mut dyn Iterator<Item = usize>,
        limit: usize,
        moves: &mut [f64],
    ) -> bool {
        let bound = constraints.bound();
        for &r in &self.working {
            self.in_working[r] = false;
        }
        self.working.clear();
        for r in start {
            if self.working.len() < self.size && !self.in_working[r] {
                self.push_row(r);
            }
        }
        self.solve_equality(bound, unconstrained);
        let mut rounds = 0;
        loop {
            // Dual feasibility: drop the most negative multiplier.
            let k = self.working.len();
            let largest = self.multipliers[..k].iter().fold(1.0f64, |m, z| m.max(*z));
            let most_negative = (0..k)
                .filter(|&p| self.multipliers[p] < -ACCEPT * largest)
                .min_by(|&a, &b| self.multipliers[a].total_cmp(&self.multipliers[b]));
            if let Some(p) = most_negative {
                if rounds >= limit {
                    return false;
                }
                rounds += 1;
                self.remove_at(p);
                self.solve_equality(bound, unconstrained);
                continue;
            }
            // Primal feasibility: the most violated row.
            let Some(p) = self.most_violated(bound) else {
                if !self.candidate.iter().all(|x| x.is_finite()) {
                    return false;
                }
                moves.copy_from_slice(&self.candidate);
                return true;
            };
            // A violated working row means round-off beyond the tolerance.
            if rounds >= limit || self.in_working[p] {
                return false;
            }
            // Add p by full and partial dual steps.
            loop {
                if rounds >= limit {
                    return false;
                }
                rounds += 1;
                let Some(step) = self.dual_step(p, bound) else {
                    // No step satisfies row p: the rows cannot all hold.
                    return false;
                };
                let k = self.working.len();
                let row = self.shapes[p];
                // x −= t (H⁻¹ a_p − Σ r_i H⁻¹ a_i); z_W −= t r; z_p += t.
                let t = step.length;
                let sign = row.sign;
                for c in 0..self.size {
                    let mut s = sign * self.inverse_row(p)[c];
                    for q in 0..k {
                        let w = self.working[q];
                        s -= self.direction[q] * self.shapes[w].sign * self.inverse_row(w)[c];
                    }
                    self.candidate[c] -= t * s;
                }
                for q in 0..k {
                    self.multipliers[q] = (self.multipliers[q] - t * self.direction[q]).max(0.0);
                }
                match step.blocking {
                    Some(q) => {
                        // Partial step: row q's multiplier reached zero; drop it and
                        // go on towards p.
                        self.multipliers[q] = 0.0;
                        self.remove_at(q);
                    }
                    None => {
                        if !self.push_row(p) {
                            return false;
                        }
                        // The same point (z_p = the steps' total length), solved
                        // afresh on W: no drift from the steps.
                        self.solve_equality(bound, unconstrained);
                        break;
                    }
                }
            }
        }
    }

    /// The most violated row at `candidate` (relative excess over [`ACCEPT`]).
    fn most_violated(&mut self, bound: &[f64]) -> Option<usize> {
        Self::accumulate(self.inputs, &self.candidate, &mut self.cumulative);
        let mut worst: Option<(usize, f64)> = None;
        for (r, (&shape, &b)) in self.shapes.iter().zip(bound).enumerate() {
            let value = Self::row_value(shape, &self.candidate, &self.cumulative);
            let excess = (value - b) / b.abs().max(1.0);
            if excess > ACCEPT && worst.is_none_or(|(_, e)| excess > e) {
                worst = Some((r, excess));
            }
        }
        worst.map(|(r, _)| r)
    }

    /// The dual step towards adding row `p`: fills `direction[..k]` with
    /// `r = (A_W H⁻¹ A_Wᵀ)⁻¹ A_W H⁻¹ a_p` and returns the step length and the blocking
    /// working row (position in `working`) for a partial step; `None` when no step
    /// can satisfy `p`.
    fn dual_step(&mut self, p: usize, bound: &[f64]) -> Option<Step> {
        let k = self.working.len();
        for q in 0..k {
            self.direction[q] = self.gram(self.working[q], p);
        }
        self.solve_factor(k);
        let diagonal = self.gram(p, p);
        let schur = diagonal
            - (0..k)
                .map(|q| self.gram(self.working[q], p) * self.direction[q])
                .sum::<f64>();
        Self::accumulate(self.inputs, &self.candidate, &mut self.cumulative);
        let violation =
            Self::row_value(self.shapes[p], &self.candidate, &self.cumulative) - bound[p];
        let full = (schur > DEPENDENT * diagonal).then(|| violation / schur);
        let partial = (0..k)
            .filter(|&q| self.direction[q] > 0.0)
            .map(|q| (q, self.multipliers[q] / self.direction[q]))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match (full, partial) {
            (None, None) => None,
            (Some(length), None) => Some(Step {
                length,
                blocking: None,
            }),
            (None, Some((q, length))) => Some(Step {
                length,
                blocking: Some(q),
            }),
            (Some(f), Some((q, d))) if d < f => Some(Step {
                length: d,
                blocking: Some(q),
            }),
            (Some(length), Some(_)) => Some(Step {
                length,
                blocking: None,
            }),
        }
    }

    /// Appends row `r` to the working set and its row to the factor; `false` (and
    /// nothing changed) when it depends on the rows already there.
    fn push_row(&mut self, r: usize) -> bool {
        let n = self.size;
        let p = self.working.len();
        let (pivot, diagonal) = self.factor_row(p, r);
        if pivot <= DEPENDENT * diagonal {
            return false;
        }
        self.factor[p * n + p] = pivot.sqrt();
        self.working.push(r);
        self.in_working[r] = true;
        true
    }

    /// Removes the working row at position `q` (its multiplier too) and rebuilds the
    /// factor from row `q` on (a subset of independent rows stays independent).
    fn remove_at(&mut self, q: usize) {
        let r = self.working.remove(q);
        self.in_working[r] = false;
        let k = self.working.len();
        self.multipliers.copy_within(q + 1..k + 1, q);
        self.refactor_from(q);
    }

    /// Rebuilds factor rows `from..k` for the current `working`.
    fn refactor_from(&mut self, from: usize) {
        let n = self.size;
        let k = self.working.len();
        for p in from..k {
            let (pivot, _) = self.factor_row(p, self.working[p]);
            self.factor[p * n + p] = pivot.max(f64::MIN_POSITIVE).sqrt();
        }
    }

    /// Fills the off-diagonal entries of factor row `p` for constraint row `r`
    /// against working rows `0..p`; returns the pivot (the squared diagonal entry
    /// to be) and `r`'s own Gram entry, for the caller to judge dependence.
    fn factor_row(&mut self, p: usize, r: usize) -> (f64, f64) {
        let n = self.size;
        for q in 0..p {
            let entry = self.gram(r, self.working[q]);
            let sum = dot(
                &self.factor[p * n..p * n + q],
                &self.factor[q * n..q * n + q],
            );
            self.factor[p * n + q] = (entry - sum) / self.factor[q * n + q];
        }
        let diagonal = self.gram(r, r);
        let row = &self.factor[p * n..p * n + p];
        (diagonal - dot(row, row), diagonal)
    }

    /// `direction[..k] ← (L Lᵀ)⁻¹ direction[..k]` with the working set's factor.
    fn solve_factor(&mut self, k: usize) {
        let n = self.size;
        for p in 0..k {
            let sum = dot(&self.factor[p * n..p * n + p], &self.direction[..p]);
            self.direction[p] = (self.direction[p] - sum) / self.factor[p * n + p];
        }
        for p in (0..k).rev() {
            let mut sum = self.direction[p];
            for t in p + 1..k {
                sum -= self.factor[t * n + p] * self.direction[t];
            }
            self.direction[p] = sum / self.factor[p * n + p];
        }
    }

    /// The equality-constrained optimum on `working`: fills `multipliers[..k]` and
    /// `candidate`.
    fn solve_equality(&mut self, bound: &[f64], unconstrained: &[f64]) {
        let k = self.working.len();
        Self::accumulate(self.inputs, unconstrained, &mut self.cumulative);
        for q in 0..k {
            let r = self.working[q];
            self.direction[q] =
                Self::row_value(self.shapes[r], unconstrained, &self.cumulative) - bound[r];
        }
        self.solve_factor(k);
        self.multipliers[..k].copy_from_slice(&self.direction[..k]);
        // x = x₀ − Σ_q z_q H⁻¹ a_q
        self.candidate.copy_from_slice(unconstrained);
        for q in 0..k {
            let r = self.working[q];
            let z = self.multipliers[q] * self.shapes[r].sign;
            let n = self.size;
            let shape = self.shapes[r];
            let table = if shape.cumulative {
                &self.prefix
            } else {
                &self.inverse
            };
            for (x, h) in self
                .candidate
                .iter_mut()
                .zip(&table[shape.column * n..(shape.column + 1) * n])
            {
                *x -= z * h;
            }
        }
    }
}

/// A dual step: its length and, for a partial step, the working row (position) whose
/// multiplier it brings to zero.
#[derive(Debug, Clone, Copy)]
struct Step {
    length: f64,
    blocking: Option<usize>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
