//! The one multiple-testing rule of every p-value method (the Granger F-test, the
//! joint blocks, the partial correlation): Bonferroni over the channels.

use signal::Problem;

/// `α/(n_y n_u)`: the significance of each of the problem's `n_y n_u` channel
/// tests when the family-wise significance is `alpha`.
///
/// ```
/// use causality::{Data, LagMatrix, Problem, pair_alpha};
/// let ds = [vec![0.0, 1.0, 0.5], vec![1.0, 0.0, 0.2]];
/// let u = [vec![1.0, 0.0, 1.0], vec![0.0, 1.0, 1.0]];
/// let problem = Problem::new(Data::new(&ds, &u), LagMatrix::new(vec![vec![1, 1]; 2])?)?;
/// assert!((pair_alpha(0.01, &problem) - 0.0025).abs() < 1e-18);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn pair_alpha(alpha: f64, problem: &Problem<'_>) -> f64 {
    alpha / problem.channels() as f64
}
