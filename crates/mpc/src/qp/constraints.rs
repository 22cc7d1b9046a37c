//! The constraint rows `A ΔU ≤ b` of SPEC §3: which rows exist, their shape (a
//! move bound or an input bound's prefix sum), `b` as `u(k−1)` moves, products
//! with `A` and its Clarabel CSC form.

use crate::settings::{MpcSettings, bound};

/// Which inequality a constraint row states, for input `input` at move `step`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RowKind {
    /// `Δu_j(k+m) ≤ du_max_j`
    MoveUpper,
    /// `−Δu_j(k+m) ≤ du_max_j`
    MoveLower,
    /// `Σ_{m' ≤ m} Δu_j(k+m') ≤ u_max_j − u_j(k−1)`
    InputUpper,
    /// `−Σ_{m' ≤ m} Δu_j(k+m') ≤ u_j(k−1) − u_min_j`
    InputLower,
}

/// Row `r` of `A` as `sign · e_c` (a move bound) or `sign · Σ_{m' ≤ m} e_{m' n_u + j}`
/// (an input bound, `cumulative`), with `c = m n_u + j`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RowShape {
    /// `+1` or `−1`.
    pub(crate) sign: f64,
    /// The column `c = m n_u + j` of the row's move (the last one of a prefix sum).
    pub(crate) column: usize,
    /// Whether the row sums the moves `m' ≤ m` of input `j`.
    pub(crate) cumulative: bool,
}

#[derive(Debug, Clone, Copy)]
struct Row {
    kind: RowKind,
    input: usize,
    step: usize,
}

/// The bounds of SPEC §3 as rows `A ΔU ≤ b` (Clarabel: `A ΔU + s = b`, `s ≥ 0`).
/// Only inputs with a bound get rows, so the pattern is fixed at construction; the
/// `u_min`/`u_max` rows' `b` moves with `u(k−1)` each sample.
#[derive(Debug, Clone)]
pub(crate) struct Constraints {
    inputs: usize,
    moves: usize,
    rows: Vec<Row>,
    /// `b`, in the order of `rows`.
    bound: Vec<f64>,
    /// Per input: `u_min`, `u_max`, `du_max` (`±∞` when absent).
    u_min: Vec<f64>,
    u_max: Vec<f64>,
    du_max: Vec<f64>,
}

impl Constraints {
    /// The rows for `settings` (validated by the caller), `b` for `u(k−1) = 0`.
    pub(crate) fn new(settings: &MpcSettings, inputs: usize) -> Self {
        let moves = settings.control_horizon;
        let each = |bounds: &[Option<f64>], absent: f64| -> Vec<f64> {
            (0..inputs)
                .map(|j| bound(bounds, j).unwrap_or(absent))
                .collect()
        };
        let u_min = each(&settings.u_min, f64::NEG_INFINITY);
        let u_max = each(&settings.u_max, f64::INFINITY);
        let du_max = each(&settings.du_max, f64::INFINITY);
        let mut rows = Vec::new();
        for input in 0..inputs {
            for step in 0..moves {
                let mut push = |present: bool, kind| {
                    if present {
                        rows.push(Row { kind, input, step });
                    }
                };
                push(du_max[input].is_finite(), RowKind::MoveUpper);
                push(du_max[input].is_finite(), RowKind::MoveLower);
                push(u_max[input].is_finite(), RowKind::InputUpper);
                push(u_min[input].is_finite(), RowKind::InputLower);
            }
        }
        let mut constraints = Self {
            inputs,
            moves,
            bound: vec![0.0; rows.len()],
            rows,
            u_min,
            u_max,
            du_max,
        };
        constraints.update(|_| 0.0);
        constraints
    }

    /// Number of inputs `n_u`.
    pub(crate) fn inputs(&self) -> usize {
        self.inputs
    }

    /// Number of rows.
    pub(crate) fn len(&self) -> usize {
        self.rows.len()
    }

    /// `b` for the current `u(k−1)`.
    pub(crate) fn bound(&self) -> &Vec<f64> {
        &self.bound
    }

    /// Sets `b` for `u(k−1)`, given as `last_input(j)`.
    pub(crate) fn update(&mut self, last_input: impl Fn(usize) -> f64) {
        for (b, row) in self.bound.iter_mut().zip(&self.rows) {
            let j = row.input;
            *b = match row.kind {
                RowKind::MoveUpper | RowKind::MoveLower => self.du_max[j],
                RowKind::InputUpper => self.u_max[j] - last_input(j),
                RowKind::InputLower => last_input(j) - self.u_min[j],
            };
        }
    }

    /// Row `r` of `A` as a [`RowShape`].
    pub(crate) fn shape(&self, r: usize) -> RowShape {
        let row = self.rows[r];
        let (sign, cumulative) = match row.kind {
            RowKind::MoveUpper => (1.0, false),
            RowKind::MoveLower => (-1.0, false),
            RowKind::InputUpper => (1.0, true),
            RowKind::InputLower => (-1.0, true),
        };
        RowShape {
            sign,
            column: row.step * self.inputs + row.input,
            cumulative,
        }
    }

    /// Calls `each(r, a_r ΔU)` for every row in order, in O(rows + n): the rows of an
    /// input come in increasing move order, so one running prefix sum serves them.
    fn for_each_value(&self, moves: &[f64], mut each: impl FnMut(usize, f64)) {
        let (mut input, mut summed, mut sum) = (usize::MAX, 0, 0.0);
        for (r, row) in self.rows.iter().enumerate() {
            if row.input != input {
                (input, summed, sum) = (row.input, 0, 0.0);
            }
            let at = |m: usize| moves[m * self.inputs + row.input];
            while summed <= row.step {
                sum += at(summed);
                summed += 1;
            }
            each(
                r,
                match row.kind {
                    RowKind::MoveUpper => at(row.step),
                    RowKind::MoveLower => -at(row.step),
                    RowKind::InputUpper => sum,
                    RowKind::InputLower => -sum,
                },
            );
        }
    }

    /// `A ΔU` into `out` (one entry per row).
    #[cfg(test)]
    pub(crate) fn times(&self, moves: &[f64], out: &mut [f64]) {
        self.for_each_value(moves, |r, value| out[r] = value);
    }

    /// Whether `A ΔU ≤ b` holds exactly, row by row.
    pub(crate) fn satisfied(&self, moves: &[f64]) -> bool {
        let mut all = true;
        self.for_each_value(moves, |r, value| all &= value <= self.bound[r]);
        all
    }

    /// A copy with every `b_r` replaced by `bound(shape_r, b_r)` (tests of
    /// infeasible rows).
    #[cfg(test)]
    pub(crate) fn with_bound_for_test(&self, bound: impl Fn(RowShape, f64) -> f64) -> Self {
        let mut changed = self.clone();
        for (r, b) in changed.bound.iter_mut().enumerate() {
            *b = bound(self.shape(r), *b);
        }
        changed
    }

    /// Clips the first move `Δu(k)` into its own feasible interval
    /// `[max(−du_max, u_min − u(k−1)), min(du_max, u_max − u(k−1))]` when that interval
    /// is not empty: an interior-point solution meets the bounds only to the solver's
    /// tolerance, and the applied input must meet them exactly.
    pub(crate) fn clip_first_move(&self, first: &mut [f64], last_input: impl Fn(usize) -> f64) {
        for (j, du) in first.iter_mut().enumerate() {
            let lower = (-self.du_max[j]).max(self.u_min[j] - last_input(j));
            let upper = self.du_max[j].min(self.u_max[j] - last_input(j));
            if lower <= upper {
                *du = du.clamp(lower, upper);
            }
        }
    }

    /// `A` in compressed sparse columns (column `m n_u + j` of `ΔU`): `(colptr,
    /// rowval, nzval)`.
    pub(crate) fn csc(&self) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
        let columns = self.inputs * self.moves;
        let mut colptr = Vec::with_capacity(columns + 1);
        let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
        colptr.push(0);
        for column in 0..columns {
            let (m, j) = (column / self.inputs, column % self.inputs);
            for (r, row) in self.rows.iter().enumerate() {
                let value = match row.kind {
                    _ if row.input != j => continue,
                    RowKind::MoveUpper if row.step == m => 1.0,
                    RowKind::MoveLower if row.step == m => -1.0,
                    RowKind::InputUpper if m <= row.step => 1.0,
                    RowKind::InputLower if m <= row.step => -1.0,
                    _ => continue,
                };
                rowval.push(r);
                nzval.push(value);
            }
            colptr.push(rowval.len());
        }
        (colptr, rowval, nzval)
    }
}
