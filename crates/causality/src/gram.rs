//! The `gram` solver: Gram matrices of lagged designs assembled from lagged
//! cross-products, and the nested factor `R` of `[X | x]` from their Cholesky
//! factorization.
//!
//! Every column of a design is `s(t − a)` for a series `s` and a lag `a ≤ L` over
//! the estimation rows (or the indicator of one row range, an intercept), so every
//! entry of `[X | x]ᵀ[X | x]` is one of
//! - `Σ_t p(t−a) q(t−b)`, a lagged cross-product of two series;
//! - `Σ_{t ∈ rows_k} p(t−a)`, a lagged sum over one row range;
//! - `n_k` (the rows of range `k`) or 0, for two intercepts.
//!
//! For one row range `[r₀, r₁)` and one lag difference `d = b − a`, the products
//! `Σ_{t=r₀}^{r₁−1} p(t−a) q(t−a−d)` for `a = a₀, a₀+1, …` are sums of
//! `f(u) = p(u) q(u−d)` over the windows `[r₀−a, r₁−a)`: one dot product of length
//! `r₁ − r₀` gives the first, and each next one adds `f(r₀−a)` and drops `f(r₁−a)`.
//! These are the exact sums over the estimation rows, edge terms included (not
//! the Toeplitz approximation that uses one autocovariance per lag difference).
//! The cost is `O(N (2L + 1))` per pair of series instead of the `O(N p²)` of a
//! Householder QR of the `N × p` design.
//!
//! The Cholesky factor `Rᵀ R = [X | x]ᵀ[X | x]` (positive diagonal) is the `R` of a
//! QR of `[X | x]` up to the signs of its rows, so residual sums, coefficients and
//! covariances of every column prefix follow from it exactly as from the QR's `R`.
//! What differs is the rounding: forming `XᵀX` squares the condition number. The
//! pivot ratio `ρ_k = R_kk / √G_kk` is the distance of column `k` from the span of
//! the earlier ones relative to its norm (the quantity the QR path tests against
//! [`crate::RANK_TOLERANCE`]); an error `δ` relative to `G_kk` in the formed Gram
//! matrix becomes an error `δ / ρ_k²` relative to the pivot `R_kk²`. A factor with
//! any `ρ_k` (the target's included) below [`GRAM_PIVOT_TOLERANCE`] is therefore
//! refused, and the caller factorizes that pair's designs by QR instead.

use faer::{Mat, Par};

use crate::sample::{Column, Design};

/// The smallest pivot ratio `ρ_k = R_kk / √G_kk` the `gram` solver accepts. With
/// Gram entries accurate to `δ ≈ 1e-15` relative (blocked summation over at most
/// 10⁶ rows), `ρ ≥ 1e-2` keeps every pivot, and so every residual sum, to about
/// `δ/ρ² ≈ 1e-11` relative, which leaves the p-values within 1e-8 relative of the
/// QR path's even where the F statistic amplifies that error a thousandfold (see
/// docs/method.md). Below it the pair falls back to Householder QR.
pub const GRAM_PIVOT_TOLERANCE: f64 = 1e-2;

/// Rows per partial sum of [`dot`]: partial sums of similar size keep the rounding
/// error of a long sum near that of pairwise summation.
const DOT_CHUNK: usize = 1024;

/// `Σ a_i b_i` in chunks of [`DOT_CHUNK`] with four accumulators each.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    let mut total = 0.0;
    for (ca, cb) in a.chunks(DOT_CHUNK).zip(b.chunks(DOT_CHUNK)) {
        let mut acc = [0.0f64; 4];
        let mut ia = ca.chunks_exact(4);
        let mut ib = cb.chunks_exact(4);
        for (x, y) in (&mut ia).zip(&mut ib) {
            acc[0] += x[0] * y[0];
            acc[1] += x[1] * y[1];
            acc[2] += x[2] * y[2];
            acc[3] += x[3] * y[3];
        }
        let mut part = (acc[0] + acc[1]) + (acc[2] + acc[3]);
        for (x, y) in ia.remainder().iter().zip(ib.remainder()) {
            part += x * y;
        }
        total += part;
    }
    total
}

/// Every lagged cross-product and lagged sum of a set of series, lags `0 … L`,
/// over the estimation rows of one design: the Gram matrix of any design built
/// from these series' lags (and the design's intercepts) is a lookup.
#[derive(Clone)]
pub(crate) struct LaggedSums<'a> {
    series: Vec<&'a [f64]>,
    max_lag: usize,
    /// The design's estimation rows.
    rows: Vec<std::ops::Range<usize>>,
    /// `cross[q(q+1)/2 + p][a·(L+1) + b] = Σ_rows p(t−a) q(t−b)`, for `p ≤ q`: the
    /// pairs of series `q` follow those of the series before it, so a series can
    /// be added ([`LaggedSums::with_series`]).
    cross: Vec<Vec<f64>>,
    /// `intercept[k][p·(L+1) + a] = Σ_{t ∈ rows_k} p(t−a)`; empty without intercepts.
    intercept: Vec<Vec<f64>>,
    /// `n_k`, the rows of each row range.
    counts: Vec<f64>,
}

/// A column of a design resolved against one [`LaggedSums`]: which of its
/// series, at which lag (or which intercept).
#[derive(Clone, Copy)]
enum Resolved {
    Intercept(usize),
    Lag { series: usize, lag: usize },
}

impl<'a> LaggedSums<'a> {
    /// The sums of `series` (all of one length) with lags `0 … max_lag` over the
    /// rows of `design`; every row range must start at least `max_lag` samples into
    /// its segment, as the estimation rows of a design with largest lag `≥ max_lag`
    /// do.
    pub(crate) fn new(series: Vec<&'a [f64]>, max_lag: usize, design: &Design) -> Self {
        let mut sums = Self {
            series: Vec::with_capacity(series.len()),
            max_lag,
            rows: design.rows.clone(),
            cross: Vec::new(),
            intercept: vec![Vec::new(); design.intercepts],
            counts: design.rows.iter().map(|r| r.len() as f64).collect(),
        };
        for s in series {
            sums.push(s);
        }
        sums
    }

    /// These sums and those of one more series (of the same length) with itself
    /// and with every series here: `O(N (2L + 1))` per series here, where
    /// [`LaggedSums::new`] on all of them would redo every pair.
    pub(crate) fn with_series(&self, series: &'a [f64]) -> Self {
        let mut sums = self.clone();
        sums.push(series);
        sums
    }

    fn push(&mut self, series: &'a [f64]) {
        let width = self.max_lag + 1;
        self.series.push(series);
        let q = self.series.len() - 1;
        for p in 0..=q {
            let mut m = vec![0.0; width * width];
            for rows in &self.rows {
                debug_assert!(rows.start >= self.max_lag);
                let (first, second) = (self.series[p], self.series[q]);
                add_cross(first, second, rows.clone(), self.max_lag, p == q, &mut m);
            }
            self.cross.push(m);
        }
        for (sums, rows) in self.intercept.iter_mut().zip(&self.rows) {
            let mut sum: f64 = series[rows.clone()].iter().sum();
            sums.push(sum);
            for a in 1..=self.max_lag {
                sum += series[rows.start - a] - series[rows.end - a];
                sums.push(sum);
            }
        }
    }

    fn index_of(&self, series: &[f64]) -> Option<usize> {
        self.series
            .iter()
            .position(|s| std::ptr::eq(s.as_ptr(), series.as_ptr()) && s.len() == series.len())
    }

    /// `column` as one of these series and a lag; `None` for a series, lag or
    /// intercept these sums do not hold.
    fn resolve(&self, column: Column<'_>) -> Option<Resolved> {
        match column {
            Column::Intercept(k) => (k < self.counts.len() && k < self.intercept.len())
                .then_some(Resolved::Intercept(k)),
            Column::Lag { series, lag } => {
                let series = self.index_of(series)?;
                (lag <= self.max_lag).then_some(Resolved::Lag { series, lag })
            }
        }
    }

    /// The Gram entry of two resolved columns.
    fn entry(&self, a: Resolved, b: Resolved) -> f64 {
        let width = self.max_lag + 1;
        match (a, b) {
            (Resolved::Intercept(i), Resolved::Intercept(j)) => {
                if i == j {
                    self.counts[i]
                } else {
                    0.0
                }
            }
            (Resolved::Intercept(k), Resolved::Lag { series, lag })
            | (Resolved::Lag { series, lag }, Resolved::Intercept(k)) => {
                self.intercept[k][series * width + lag]
            }
            (Resolved::Lag { series: p, lag: a }, Resolved::Lag { series: q, lag: b }) => {
                if p <= q {
                    self.cross[q * (q + 1) / 2 + p][a * width + b]
                } else {
                    self.cross[p * (p + 1) / 2 + q][b * width + a]
                }
            }
        }
    }

    /// The Gram matrix of `[columns | target]`, row-major; `None` when a column is
    /// not covered by these sums.
    pub(crate) fn gram(&self, columns: &[Column<'_>], target: Column<'_>) -> Option<Vec<f64>> {
        let all: Vec<Resolved> = columns
            .iter()
            .copied()
            .chain([target])
            .map(|c| self.resolve(c))
            .collect::<Option<_>>()?;
        let n = all.len();
        let mut g = vec![0.0; n * n];
        for i in 0..n {
            for j in i..n {
                let v = self.entry(all[i], all[j]);
                g[i * n + j] = v;
                g[j * n + i] = v;
            }
        }
        Some(g)
    }
}

/// Adds `Σ_{t ∈ rows} p(t−a) q(t−b)` to `m[a·(L+1) + b]` for all `a, b ≤ L`; with
/// `same` (`p` is `q`) only `b ≥ a` is summed and mirrored.
fn add_cross(
    p: &[f64],
    q: &[f64],
    rows: std::ops::Range<usize>,
    max_lag: usize,
    same: bool,
    m: &mut [f64],
) {
    let width = max_lag + 1;
    let (r0, r1) = (rows.start, rows.end);
    let lag = max_lag as isize;
    let lowest = if same { 0 } else { -lag };
    for d in lowest..=lag {
        // a from a_lo to a_hi with b = a + d inside 0 … L.
        let a_lo = (-d).max(0) as usize;
        let a_hi = (lag - d).min(lag) as usize;
        let b_lo = (a_lo as isize + d) as usize;
        let mut sum = dot(&p[r0 - a_lo..r1 - a_lo], &q[r0 - b_lo..r1 - b_lo]);
        let mut put = |a: usize, sum: f64| {
            let b = (a as isize + d) as usize;
            m[a * width + b] += sum;
            if same && b != a {
                m[b * width + a] += sum;
            }
        };
        put(a_lo, sum);
        for a in a_lo + 1..=a_hi {
            let b = (a as isize + d) as usize;
            sum += p[r0 - a] * q[r0 - b] - p[r1 - a] * q[r1 - b];
            put(a, sum);
        }
    }
}

/// Designs at least this wide are factored by faer's blocked Cholesky kernel; the
/// narrower ones (every pairwise family: at most `2L + 2` columns and the
/// intercepts) by the column loop of [`cholesky_factor`], as fast at that size
/// and the rounding their reports were checked with.
pub(crate) const BLOCKED_CHOLESKY_WIDTH: usize = 128;

/// The upper-triangular Cholesky factor `R` (`Rᵀ R = G`, positive diagonal) of the
/// `n × n` row-major `gram`, or `None` when a pivot ratio `R_kk / √G_kk` is below
/// [`GRAM_PIVOT_TOLERANCE`] (or not a positive number).
pub(crate) fn cholesky_factor(gram: &[f64], n: usize) -> Option<Mat<f64>> {
    if n >= BLOCKED_CHOLESKY_WIDTH {
        blocked_cholesky_factor(gram, n)
    } else {
        column_cholesky_factor(gram, n)
    }
}

/// [`cholesky_factor`] column by column, each entry one dot product.
fn column_cholesky_factor(gram: &[f64], n: usize) -> Option<Mat<f64>> {
    // Column-major R: column j holds R[0..=j, j].
    let mut r = vec![0.0; n * n];
    for j in 0..n {
        let diagonal = gram[j * n + j];
        if !(diagonal.is_finite() && diagonal > 0.0) {
            return None;
        }
        for i in 0..j {
            let (ci, cj) = (&r[i * n..i * n + i], &r[j * n..j * n + i]);
            let known: f64 = ci.iter().zip(cj).map(|(a, b)| a * b).sum();
            r[j * n + i] = (gram[i * n + j] - known) / r[i * n + i];
        }
        let column = &r[j * n..j * n + j];
        let pivot = diagonal - column.iter().map(|v| v * v).sum::<f64>();
        if !pivot_passes(pivot, diagonal) {
            return None;
        }
        r[j * n + j] = pivot.sqrt();
    }
    Some(Mat::from_fn(
        n,
        n,
        |i, j| if i <= j { r[j * n + i] } else { 0.0 },
    ))
}

/// The pivot test of [`cholesky_factor`]: `R_kk² = pivot` against `G_kk = diagonal`.
fn pivot_passes(pivot: f64, diagonal: f64) -> bool {
    // NaN fails the comparison too.
    pivot > 0.0 && pivot >= GRAM_PIVOT_TOLERANCE * GRAM_PIVOT_TOLERANCE * diagonal
}

/// [`cholesky_factor`] by faer's blocked left-looking `L Lᵀ` (sequential), `R = Lᵀ`:
/// `n³/3` flops in matrix-product kernels, where the column loop's dot products
/// run at a fraction of that speed on the joint rule's thousand-column designs.
fn blocked_cholesky_factor(gram: &[f64], n: usize) -> Option<Mat<f64>> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};

    if !(0..n).all(|j| gram[j * n + j].is_finite() && gram[j * n + j] > 0.0) {
        return None;
    }
    // Symmetric: the row-major matrix read column-major is the same matrix.
    let mut lower = Mat::from_fn(n, n, |i, j| gram[j * n + i]);
    let mut scratch = MemBuffer::new(cholesky_in_place_scratch::<f64>(
        n,
        Par::Seq,
        Default::default(),
    ));
    cholesky_in_place(
        lower.as_mut(),
        Default::default(),
        Par::Seq,
        MemStack::new(&mut scratch),
        Default::default(),
    )
    .ok()?;
    let passes = (0..n).all(|k| {
        let pivot = lower[(k, k)] * lower[(k, k)];
        pivot_passes(pivot, gram[k * n + k])
    });
    passes.then(|| Mat::from_fn(n, n, |i, j| if i <= j { lower[(j, i)] } else { 0.0 }))
}

#[cfg(test)]
mod tests;
