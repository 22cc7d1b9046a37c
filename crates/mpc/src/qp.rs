//! The condensed QP of SPEC §3: dynamic matrix `Θ`, Hessian `H`, gradient map,
//! Cholesky factor, and the constraint rows `A ΔU ≤ b`.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{LltError, cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Accum, Mat, MatRef, Par};
use plant::DiscreteModel;

use crate::error::MpcError;
use crate::settings::{MpcSettings, bound};

/// A pivot of the Cholesky factor this small relative to the largest diagonal entry
/// of `H` means `H` is singular in practice (an input with no weighted effect and no
/// move weight): `L_ii² ≤ SINGULAR_PIVOT · max_i H_ii`.
const SINGULAR_PIVOT: f64 = 1e-13;

/// The dynamic matrix `Θ` of SPEC §3 for `model` and the horizons of `settings`
/// (`P = prediction_horizon`, `M = control_horizon`): `Ŷ = Ŷ_free + Θ ΔU`, so
/// `Θ` is `n_y P × n_u M` with the block of prediction step `l` (1 … P) and move
/// `m` (0 … M−1) equal to the step-response coefficients `S_{l−m}` (zero for
/// `l ≤ m`). Rows are sample-major (`(l − 1) n_y + i`), columns move-major
/// (`m n_u + j`), as in the controller's QP.
///
/// ```
/// let model = plant::TransferMatrix::wood_berry().discretize();
/// let settings = mpc::MpcSettings::paper(mpc::Size { outputs: 2, inputs: 2 });
/// let theta = mpc::dynamic_matrix(&model, &settings);
/// assert_eq!((theta.nrows(), theta.ncols()), (2 * 100, 2 * 10));
/// // The first move acts on y1 at l = 1 through G11's first step coefficient…
/// let response = model.step_response(100);
/// assert_eq!(theta[(0, 0)].to_bits(), response[0].to_bits());
/// // …and the second move (m = 1) not before l = 2.
/// assert_eq!(theta[(0, 2)].to_bits(), 0.0_f64.to_bits());
/// assert_eq!(theta[(2, 2)].to_bits(), response[0].to_bits());
/// ```
pub fn dynamic_matrix(model: &DiscreteModel, settings: &MpcSettings) -> Mat<f64> {
    let (outputs, inputs) = (model.outputs(), model.inputs());
    let (horizon, moves) = (settings.prediction_horizon, settings.control_horizon);
    let response = model.step_response(horizon);
    let block = outputs * inputs;
    Mat::from_fn(outputs * horizon, inputs * moves, |row, col| {
        let (l, i) = (row / outputs + 1, row % outputs);
        let (m, j) = (col / inputs, col % inputs);
        if l > m {
            response[(l - m - 1) * block + i * inputs + j]
        } else {
            0.0
        }
    })
}

/// `Θ`, `H = 2(ΘᵀQ̄Θ + Λ̄)` and its Cholesky factor, and the per-sample maps.
///
/// Orderings: `ΔU` is move-major, entry `m n_u + j` is `Δu_j(k+m)`; `Ŷ` is
/// sample-major, entry `(l − 1) n_y + i` is `ŷ_i(k+l)`.
///
/// `Ŷ_free − R̄ = F z` is linear in the *prediction state* `z` (the internal model's
/// channel states and input history, then `d̂_i − r_i` per output), so with
/// `G = 2ΘᵀQ̄` the gradient is `g = (G F) z` and the unconstrained optimum
/// `ΔU = −H⁻¹ g = −(H⁻¹ G F) z`. Both maps are built once, with the Cholesky factor
/// of `H`; a step costs two `n_u M × n_z` products (Wood-Berry: 20 × 24) instead of
/// a `P`-sample simulation and a `n_u M × n_y P` product.
#[derive(Debug, Clone)]
pub(crate) struct CondensedQp {
    /// `Θ[(l−1) n_y + i, m n_u + j] = S_{l−m}[i][j]` for `l > m`, else 0.
    theta: Mat<f64>,
    /// `F`, `n_y P × n_z`.
    basis: Mat<f64>,
    hessian: Mat<f64>,
    factor: Mat<f64>,
    /// `G F`, row-major `n_u M × n_z`.
    state_gradient: Vec<f64>,
    /// `−H⁻¹ G F`, row-major `n_u M × n_z`.
    state_moves: Vec<f64>,
    /// `−H⁻¹`, row-major, when the model has step-response curves (their part of
    /// `g` comes from the predictor, not from `z`); empty otherwise.
    negative_inverse: Option<Vec<f64>>,
}

impl CondensedQp {
    /// Builds `Θ` from the step response of `model`, takes the free-response map `F`
    /// (`basis`, `n_y P × n_z`), and builds the weighted matrices from `settings`
    /// (validated by the caller).
    pub(crate) fn new(
        model: &DiscreteModel,
        settings: &MpcSettings,
        basis: Mat<f64>,
        curves: bool,
    ) -> Result<Self, MpcError> {
        let theta = dynamic_matrix(model, settings);
        let size = model.inputs() * settings.control_horizon;
        let mut qp = Self {
            theta,
            basis,
            hessian: Mat::zeros(size, size),
            factor: Mat::zeros(size, size),
            state_gradient: Vec::new(),
            state_moves: Vec::new(),
            negative_inverse: curves.then(Vec::new),
        };
        qp.set_weights(&settings.output_weight, &settings.move_weight)?;
        Ok(qp)
    }

    /// Rebuilds `H`, its factor and the per-sample maps for new weights (this
    /// allocates). On error the previous weights stay in force.
    pub(crate) fn set_weights(
        &mut self,
        output_weight: &[f64],
        move_weight: &[f64],
    ) -> Result<(), MpcError> {
        let (outputs, inputs) = (output_weight.len(), move_weight.len());
        let size = self.theta.ncols();
        let gradient_map = Mat::from_fn(size, self.theta.nrows(), |col, row| {
            2.0 * output_weight[row % outputs] * self.theta[(row, col)]
        });
        let mut hessian = Mat::zeros(size, size);
        matmul(
            hessian.as_mut(),
            Accum::Replace,
            gradient_map.as_ref(),
            self.theta.as_ref(),
            1.0,
            Par::Seq,
        );
        // Exactly symmetric (the product is only symmetric to round-off), plus 2Λ̄.
        for c in 0..size {
            for r in 0..c {
                let mean = 0.5 * (hessian[(r, c)] + hessian[(c, r)]);
                hessian[(r, c)] = mean;
                hessian[(c, r)] = mean;
            }
            hessian[(c, c)] += 2.0 * move_weight[c % inputs];
        }

        let mut factor = hessian.clone();
        let mut buffer = MemBuffer::new(cholesky_in_place_scratch::<f64>(
            size,
            Par::Seq,
            Default::default(),
        ));
        let singular = |pivot: usize| MpcError::SingularHessian {
            field: "move_weight",
            pivot: pivot + 1,
            size,
        };
        match cholesky_in_place(
            factor.as_mut(),
            Default::default(),
            Par::Seq,
            MemStack::new(&mut buffer),
            Default::default(),
        ) {
            Ok(_) => {}
            Err(LltError::NonPositivePivot { index }) => return Err(singular(index)),
        }
        let largest = (0..size).map(|c| hessian[(c, c)]).fold(0.0, f64::max);
        if let Some(pivot) = (0..size).find(|&c| factor[(c, c)].powi(2) <= SINGULAR_PIVOT * largest)
        {
            return Err(singular(pivot));
        }
        for c in 0..size {
            for r in 0..c {
                factor[(r, c)] = 0.0;
            }
        }

        let mut state_gradient = Mat::zeros(size, self.basis.ncols());
        matmul(
            state_gradient.as_mut(),
            Accum::Replace,
            gradient_map.as_ref(),
            self.basis.as_ref(),
            1.0,
            Par::Seq,
        );
        // −H⁻¹ G F by the two triangular solves, on all columns at once.
        let mut state_moves = -&state_gradient;
        solve_lower_triangular_in_place(factor.as_ref(), state_moves.as_mut(), Par::Seq);
        solve_upper_triangular_in_place(factor.transpose(), state_moves.as_mut(), Par::Seq);

        let row_major = |m: &Mat<f64>| -> Vec<f64> {
            (0..m.nrows())
                .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
                .collect()
        };
        self.state_gradient = row_major(&state_gradient);
        self.state_moves = row_major(&state_moves);
        self.hessian = hessian;
        self.factor = factor;
        if self.negative_inverse.is_some() {
            self.negative_inverse = Some(self.inverse_hessian().iter().map(|x| -x).collect());
        }
        Ok(())
    }

    /// Dimension of `ΔU`, `n_u M`.
    pub(crate) fn size(&self) -> usize {
        self.theta.ncols()
    }

    /// The Hessian `H`.
    pub(crate) fn hessian(&self) -> MatRef<'_, f64> {
        self.hessian.as_ref()
    }

    /// `H⁻¹`, row-major, from the Cholesky factor (allocates).
    pub(crate) fn inverse_hessian(&self) -> Vec<f64> {
        let size = self.size();
        let mut inverse = Mat::<f64>::identity(size, size);
        solve_lower_triangular_in_place(self.factor.as_ref(), inverse.as_mut(), Par::Seq);
        solve_upper_triangular_in_place(self.factor.transpose(), inverse.as_mut(), Par::Seq);
        (0..size)
            .flat_map(|r| (0..size).map(move |c| (r, c)))
            .map(|(r, c)| 0.5 * (inverse[(r, c)] + inverse[(c, r)]))
            .collect()
    }

    /// `g = G F z` for the prediction state `z`.
    pub(crate) fn gradient(&self, state: &[f64], gradient: &mut [f64]) {
        row_major_times(&self.state_gradient, state, gradient);
    }

    /// The unconstrained optimum `ΔU = −H⁻¹ g` for the prediction state `z`, plus
    /// `−H⁻¹ g_curves` for the curves' part of the gradient (zeros without curves).
    pub(crate) fn unconstrained(&self, state: &[f64], curves: &[f64], moves: &mut [f64]) {
        row_major_times(&self.state_moves, state, moves);
        if let Some(inverse) = &self.negative_inverse {
            for (value, row) in moves.iter_mut().zip(inverse.chunks_exact(curves.len())) {
                *value += row.iter().zip(curves).map(|(a, b)| a * b).sum::<f64>();
            }
        }
    }

    /// `ΔU = −H⁻¹ g` for a given `g`, by the two triangular solves (the reference the
    /// precomputed map is checked against).
    #[cfg(test)]
    pub(crate) fn solve_unconstrained(&self, gradient: &[f64]) -> Vec<f64> {
        let mut moves: Vec<f64> = gradient.iter().map(|g| -g).collect();
        let size = moves.len();
        let mut rhs = faer::MatMut::from_column_major_slice_mut(&mut moves, size, 1);
        solve_lower_triangular_in_place(self.factor.as_ref(), rhs.as_mut(), Par::Seq);
        solve_upper_triangular_in_place(self.factor.transpose(), rhs, Par::Seq);
        moves
    }
}

/// `out = M x` with `M` row-major, `out.len()` rows and `x.len()` columns.
fn row_major_times(matrix: &[f64], x: &[f64], out: &mut [f64]) {
    for (value, row) in out.iter_mut().zip(matrix.chunks_exact(x.len())) {
        *value = row.iter().zip(x).map(|(a, b)| a * b).sum();
    }
}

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
