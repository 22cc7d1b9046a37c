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

use crate::least_squares::within_memory_limit;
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

/// The lags `0 … max_lag`: every lag of a series up to `max_lag`.
pub(crate) fn all_lags(max_lag: usize) -> Vec<usize> {
    (0..=max_lag).collect()
}

/// Every lagged cross-product and lagged sum of a set of series at the lags each
/// series is used with, over the estimation rows of one design: the Gram matrix of
/// any design built from those (series, lag) columns (and the design's intercepts)
/// is a lookup. Only the lags a design uses are held, so a pair whose input enters
/// at lags `1 … P` and `s, s + 1` with a dead time of thousands of samples needs
/// at most `(P + 2)²` sums per pair of series, not `(s + 2)²`.
#[derive(Clone)]
pub(crate) struct LaggedSums<'a> {
    series: Vec<&'a [f64]>,
    /// The lags held of each series, ascending and without repeats.
    lags: Vec<Vec<usize>>,
    /// The design's estimation rows.
    rows: Vec<std::ops::Range<usize>>,
    /// `cross[q(q+1)/2 + p][i·|A_q| + j] = Σ_rows p(t − A_p[i]) q(t − A_q[j])` for
    /// `p ≤ q`, `A_p` the lags of series `p`: the pairs of series `q` follow those of
    /// the series before it, so a series can be added ([`LaggedSums::with_series`]).
    cross: Vec<Vec<f64>>,
    /// `intercept[k][offset_p + i] = Σ_{t ∈ rows_k} p(t − A_p[i])`; empty without
    /// intercepts.
    intercept: Vec<Vec<f64>>,
    /// `offset_p = Σ_{p' < p} |A_p'|`, where series `p`'s lagged sums start in
    /// `intercept[k]`.
    offsets: Vec<usize>,
    /// `n_k`, the rows of each row range.
    counts: Vec<f64>,
    /// The `f64`s held, checked against [`crate::MEMORY_LIMIT_BYTES`].
    held: usize,
}

/// A column of a design resolved against one [`LaggedSums`]: which of its
/// series, at which of that series' lags (or which intercept).
#[derive(Clone, Copy)]
enum Resolved {
    Intercept(usize),
    Lag { series: usize, index: usize },
}

impl<'a> LaggedSums<'a> {
    /// The sums of `series` (all of one length), each at its lags (ascending, no
    /// repeats), over the rows of `design`; every row range must start at least
    /// the largest lag into its segment, as the estimation rows of a design with
    /// that largest lag do. `None` when the sums would hold more than
    /// [`crate::MEMORY_LIMIT_BYTES`]: the caller factorizes by QR instead, whose
    /// memory does not grow with the lags.
    pub(crate) fn new(series: Vec<(&'a [f64], Vec<usize>)>, design: &Design) -> Option<Self> {
        let mut sums = Self {
            series: Vec::with_capacity(series.len()),
            lags: Vec::with_capacity(series.len()),
            rows: design.rows.clone(),
            cross: Vec::new(),
            intercept: vec![Vec::new(); design.intercepts],
            offsets: Vec::with_capacity(series.len()),
            counts: design.rows.iter().map(|r| r.len() as f64).collect(),
            held: 0,
        };
        for (s, lags) in series {
            sums.push(s, lags)?;
        }
        Some(sums)
    }

    /// Every series at every lag `0 … max_lag`, for the tests.
    #[cfg(test)]
    pub(crate) fn dense(series: Vec<&'a [f64]>, max_lag: usize, design: &Design) -> Self {
        let series = series.into_iter().map(|s| (s, all_lags(max_lag))).collect();
        Self::new(series, design).expect("under the memory limit")
    }

    /// These sums and those of one more series (of the same length) at `lags` with
    /// itself and with every series here: one new pair per series here, where
    /// [`LaggedSums::new`] on all of them would redo every pair. `None` over the
    /// memory limit, as [`LaggedSums::new`].
    pub(crate) fn with_series(&self, series: &'a [f64], lags: Vec<usize>) -> Option<Self> {
        let mut sums = self.clone();
        sums.push(series, lags)?;
        Some(sums)
    }

    fn push(&mut self, series: &'a [f64], lags: Vec<usize>) -> Option<()> {
        debug_assert!(lags.windows(2).all(|w| w[0] < w[1]), "ascending lags");
        let added: usize = self
            .lags
            .iter()
            .map(|held| held.len())
            .chain([lags.len()])
            .sum::<usize>()
            .checked_mul(lags.len())?
            .checked_add(self.intercept.len().checked_mul(lags.len())?)?;
        let held = self.held.checked_add(added)?;
        if !within_memory_limit(Some(held)) {
            return None;
        }
        self.held = held;
        self.offsets
            .push(self.lags.iter().map(Vec::len).sum::<usize>());
        self.series.push(series);
        self.lags.push(lags);
        let q = self.series.len() - 1;
        for p in 0..=q {
            let mut m = vec![0.0; self.lags[p].len() * self.lags[q].len()];
            let lags = (&self.lags[p][..], &self.lags[q][..]);
            let entries = entries_by_difference(lags, p == q);
            for rows in &self.rows {
                let (first, second) = (self.series[p], self.series[q]);
                add_cross(
                    (first, second),
                    lags,
                    &entries,
                    rows.clone(),
                    p == q,
                    &mut m,
                );
            }
            self.cross.push(m);
        }
        let lags = &self.lags[q];
        for (sums, rows) in self.intercept.iter_mut().zip(&self.rows) {
            debug_assert!(lags.last().is_none_or(|&l| rows.start >= l));
            let mut sum: f64 = series[rows.clone()].iter().sum();
            let mut a = 0;
            for &lag in lags {
                while a < lag {
                    a += 1;
                    sum += series[rows.start - a] - series[rows.end - a];
                }
                sums.push(sum);
            }
        }
        Some(())
    }

    fn index_of(&self, series: &[f64]) -> Option<usize> {
        self.series
            .iter()
            .position(|s| std::ptr::eq(s.as_ptr(), series.as_ptr()) && s.len() == series.len())
    }

    /// `column` as one of these series and one of its lags; `None` for a series,
    /// lag or intercept these sums do not hold.
    fn resolve(&self, column: Column<'_>) -> Option<Resolved> {
        match column {
            // Sums of an intercept exist for every row range or for none.
            Column::Intercept(k) => (k < self.intercept.len()).then_some(Resolved::Intercept(k)),
            Column::Lag { series, lag } => {
                let series = self.index_of(series)?;
                let index = self.lags[series].binary_search(&lag).ok()?;
                Some(Resolved::Lag { series, index })
            }
        }
    }

    /// The Gram entry of two resolved columns.
    fn entry(&self, a: Resolved, b: Resolved) -> f64 {
        match (a, b) {
            (Resolved::Intercept(i), Resolved::Intercept(j)) => {
                if i == j {
                    self.counts[i]
                } else {
                    0.0
                }
            }
            (Resolved::Intercept(k), Resolved::Lag { series, index })
            | (Resolved::Lag { series, index }, Resolved::Intercept(k)) => {
                self.intercept[k][self.offsets[series] + index]
            }
            (
                Resolved::Lag {
                    series: p,
                    index: i,
                },
                Resolved::Lag {
                    series: q,
                    index: j,
                },
            ) => {
                if p <= q {
                    self.cross[q * (q + 1) / 2 + p][i * self.lags[q].len() + j]
                } else {
                    self.cross[p * (p + 1) / 2 + q][j * self.lags[p].len() + i]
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

/// `(d, i, j)`, `d = B[j] − A[i]`, of every entry of the table of lags `(A, B)`
/// (with `same`, `A` is `B`: only `B[j] ≥ A[i]`), sorted by lag difference and
/// then by lag (`A` ascends): the order [`add_cross`] sums them in, the same for
/// every row range.
fn entries_by_difference(
    (first, second): (&[usize], &[usize]),
    same: bool,
) -> Vec<(isize, usize, usize)> {
    let mut entries = Vec::with_capacity(first.len() * second.len());
    for (i, &a) in first.iter().enumerate() {
        for (j, &b) in second.iter().enumerate() {
            if !same || b >= a {
                entries.push((b as isize - a as isize, i, j));
            }
        }
    }
    entries.sort_unstable();
    entries
}

/// Adds `Σ_{t ∈ rows} p(t − A[i]) q(t − B[j])` to `m[i·|B| + j]` for the lags
/// `(A, B)` of the series `(p, q)` and the `entries` of
/// [`entries_by_difference`]; with `same` (`p` is `q`, `A` is `B`) each entry
/// `B[j] ≥ A[i]` is mirrored.
///
/// The entries of one lag difference `d = b − a` are one running sum: a dot
/// product at `a = max(0, −d)` and one step per lag from there (add `f(r₀ − a)`,
/// drop `f(r₁ − a)`), through the lags between held ones too. With `A` and `B`
/// all of `0 … L` these are the very operations of the dense table, so the sums
/// are the same to the last bit; with sparse lags only the differences some
/// entry needs are summed, each in `O(N + L)`.
fn add_cross(
    (p, q): (&[f64], &[f64]),
    (first, second): (&[usize], &[usize]),
    entries: &[(isize, usize, usize)],
    rows: std::ops::Range<usize>,
    same: bool,
    m: &mut [f64],
) {
    let width = second.len();
    let (r0, r1) = (rows.start, rows.end);
    for group in entries.chunk_by(|x, y| x.0 == y.0) {
        let d = group[0].0;
        let mut a = (-d).max(0) as usize;
        let lagged = |a: usize| (a as isize + d) as usize;
        debug_assert!(r0 >= lagged(first[group[group.len() - 1].1]));
        let b = lagged(a);
        let mut sum = dot(&p[r0 - a..r1 - a], &q[r0 - b..r1 - b]);
        for &(_, i, j) in group {
            while a < first[i] {
                a += 1;
                let b = lagged(a);
                sum += p[r0 - a] * q[r0 - b] - p[r1 - a] * q[r1 - b];
            }
            m[i * width + j] += sum;
            if same && i != j {
                m[j * width + i] += sum;
            }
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
