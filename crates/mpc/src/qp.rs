//! The condensed QP of SPEC §3: dynamic matrix `Θ`, Hessian `H`, gradient map,
//! Cholesky factor, and the constraint rows `A ΔU ≤ b` (`constraints.rs`, which
//! this file does not read).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{LltError, cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Accum, Mat, MatRef, Par};
use plant::DiscreteModel;

use crate::error::MpcError;
use crate::settings::MpcSettings;

mod constraints;

pub(crate) use constraints::{Constraints, RowShape};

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
