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

use faer::Mat;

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
pub(crate) struct LaggedSums<'a> {
    series: Vec<&'a [f64]>,
    max_lag: usize,
    /// `cross[p·S + q][a·(L+1) + b] = Σ_rows p(t−a) q(t−b)`, for `p ≤ q`.
    cross: Vec<Vec<f64>>,
    /// `intercept[k][p·(L+1) + a] = Σ_{t ∈ rows_k} p(t−a)`; empty without intercepts.
    intercept: Vec<Vec<f64>>,
    /// `n_k`, the rows of each row range.
    counts: Vec<f64>,
}

impl<'a> LaggedSums<'a> {
    /// The sums of `series` (all of one length) with lags `0 … max_lag` over the
    /// rows of `design`; every row range must start at least `max_lag` samples into
    /// its segment, as the estimation rows of a design with largest lag `≥ max_lag`
    /// do.
    pub(crate) fn new(series: Vec<&'a [f64]>, max_lag: usize, design: &Design) -> Self {
        let width = max_lag + 1;
        let s = series.len();
        let mut cross = vec![Vec::new(); s * s];
        for p in 0..s {
            for q in p..s {
                let mut m = vec![0.0; width * width];
                for rows in &design.rows {
                    debug_assert!(rows.start >= max_lag);
                    add_cross(series[p], series[q], rows.clone(), max_lag, p == q, &mut m);
                }
                cross[p * s + q] = m;
            }
        }
        let intercept = if design.intercepts > 0 {
            design
                .rows
                .iter()
                .map(|rows| {
                    let mut sums = vec![0.0; s * width];
                    for (p, x) in series.iter().enumerate() {
                        let mut sum: f64 = x[rows.clone()].iter().sum();
                        sums[p * width] = sum;
                        for a in 1..=max_lag {
                            sum += x[rows.start - a] - x[rows.end - a];
                            sums[p * width + a] = sum;
                        }
                    }
                    sums
                })
                .collect()
        } else {
            Vec::new()
        };
        let counts = design.rows.iter().map(|r| r.len() as f64).collect();
        Self {
            series,
            max_lag,
            cross,
            intercept,
            counts,
        }
    }

    fn index_of(&self, series: &[f64]) -> Option<usize> {
        self.series
            .iter()
            .position(|s| std::ptr::eq(s.as_ptr(), series.as_ptr()) && s.len() == series.len())
    }

    /// The Gram entry of two columns; `None` for a series or lag these sums do not
    /// hold.
    fn entry(&self, a: Column<'_>, b: Column<'_>) -> Option<f64> {
        let width = self.max_lag + 1;
        match (a, b) {
            (Column::Intercept(i), Column::Intercept(j)) => {
                let n = *self.counts.get(i)?;
                self.counts.get(j)?;
                Some(if i == j { n } else { 0.0 })
            }
            (Column::Intercept(k), Column::Lag { series, lag })
            | (Column::Lag { series, lag }, Column::Intercept(k)) => {
                let p = self.index_of(series)?;
                if lag > self.max_lag {
                    return None;
                }
                self.intercept.get(k)?.get(p * width + lag).copied()
            }
            (
                Column::Lag {
                    series: first,
                    lag: a,
                },
                Column::Lag {
                    series: second,
                    lag: b,
                },
            ) => {
                let (p, q) = (self.index_of(first)?, self.index_of(second)?);
                if a > self.max_lag || b > self.max_lag {
                    return None;
                }
                let s = self.series.len();
                Some(if p <= q {
                    self.cross[p * s + q][a * width + b]
                } else {
                    self.cross[q * s + p][b * width + a]
                })
            }
        }
    }

    /// The Gram matrix of `[columns | target]`, row-major; `None` when a column is
    /// not covered by these sums.
    pub(crate) fn gram(&self, columns: &[Column<'_>], target: Column<'_>) -> Option<Vec<f64>> {
        let all: Vec<Column<'_>> = columns.iter().copied().chain([target]).collect();
        let n = all.len();
        let mut g = vec![0.0; n * n];
        for i in 0..n {
            for j in i..n {
                let v = self.entry(all[i], all[j])?;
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

/// The upper-triangular Cholesky factor `R` (`Rᵀ R = G`, positive diagonal) of the
/// `n × n` row-major `gram`, or `None` when a pivot ratio `R_kk / √G_kk` is below
/// [`GRAM_PIVOT_TOLERANCE`] (or not a positive number).
pub(crate) fn cholesky_factor(gram: &[f64], n: usize) -> Option<Mat<f64>> {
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
        // NaN fails the comparison too.
        if !(pivot > 0.0 && pivot >= GRAM_PIVOT_TOLERANCE * GRAM_PIVOT_TOLERANCE * diagonal) {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The design's columns and the target, filled out row by row: what the Gram
    /// matrix must equal as `XᵀX`.
    fn explicit_columns(
        columns: &[Column<'_>],
        target: Column<'_>,
        design: &Design,
    ) -> Vec<Vec<f64>> {
        columns
            .iter()
            .chain([&target])
            .map(|c| {
                let mut out = vec![0.0; design.effective_samples];
                c.fill(&design.rows, &mut out);
                out
            })
            .collect()
    }
    use crate::sample::{MeanHandling, Segments};

    /// A deterministic, non-periodic series.
    fn series(len: usize, seed: f64) -> Vec<f64> {
        (0..len)
            .map(|t| {
                let t = t as f64;
                (t * 0.37 + seed).sin() + 0.5 * (t * 0.011 * seed).cos() + 0.1 * seed
            })
            .collect()
    }

    /// The Gram entries from lagged sums equal the explicit `XᵀX` of the filled
    /// columns: segments, intercepts and both orders of a pair of series. The
    /// Toeplitz approximation (one sum per lag difference) would differ by the edge
    /// terms, far beyond the tolerance.
    #[test]
    fn lagged_sums_give_the_explicit_gram_matrix() {
        let len = 400;
        let x = series(len, 1.3);
        let z = series(len, 2.9);
        let segments = Segments::new(vec![0..150, 160..170, 180..400], len).unwrap();
        let start = 6;
        for mean in [MeanHandling::Intercept, MeanHandling::Demean] {
            let design = Design::new(&segments, start, mean);
            let sums = LaggedSums::new(vec![&x, &z], start, &design);
            let mut columns: Vec<Column<'_>> =
                (0..design.intercepts).map(Column::Intercept).collect();
            for lag in [1, 6, 3, 0, 2] {
                columns.push(Column::Lag { series: &z, lag });
                columns.push(Column::Lag { series: &x, lag });
            }
            let target = Column::Lag { series: &x, lag: 0 };
            let gram = sums.gram(&columns, target).expect("covered");
            let filled = explicit_columns(&columns, target, &design);
            let n = filled.len();
            for i in 0..n {
                for j in 0..n {
                    let want: f64 = filled[i].iter().zip(&filled[j]).map(|(a, b)| a * b).sum();
                    let got = gram[i * n + j];
                    assert!(
                        (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                        "{mean:?} ({i}, {j}): {got} against {want}"
                    );
                }
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Any segments, largest lag and column order: the lookup equals the
        /// explicit product of the filled columns.
        #[test]
        fn any_segments_and_lags_give_the_explicit_gram_matrix(
            cuts in proptest::collection::btree_set(1usize..299, 0..6),
            start in 0usize..8,
            lags in proptest::collection::vec((0usize..8, proptest::bool::ANY), 1..6),
            intercept in proptest::bool::ANY,
        ) {
            let len = 300;
            let x = series(len, 0.7);
            let z = series(len, 3.1);
            // Segments between the cuts, each shortened by one sample so that
            // borders are gaps too.
            let bounds: Vec<usize> = std::iter::once(0).chain(cuts).chain([len]).collect();
            let ranges: Vec<std::ops::Range<usize>> = bounds
                .windows(2)
                .filter(|w| w[1] - w[0] > 1)
                .map(|w| w[0]..w[1] - 1)
                .collect();
            let segments = Segments::new(ranges, len).unwrap();
            let mean = if intercept { MeanHandling::Intercept } else { MeanHandling::Demean };
            let design = Design::new(&segments, start, mean);
            proptest::prop_assume!(design.effective_samples > 0);
            let sums = LaggedSums::new(vec![&x, &z], start, &design);
            let mut columns: Vec<Column<'_>> =
                (0..design.intercepts).map(Column::Intercept).collect();
            for (lag, of_x) in lags {
                let lag = lag.min(start);
                columns.push(Column::Lag { series: if of_x { &x } else { &z }, lag });
            }
            let target = Column::Lag { series: &x, lag: 0 };
            let gram = sums.gram(&columns, target).expect("covered");
            let filled = explicit_columns(&columns, target, &design);
            let n = filled.len();
            for i in 0..n {
                for j in 0..n {
                    let want: f64 = filled[i].iter().zip(&filled[j]).map(|(a, b)| a * b).sum();
                    let got = gram[i * n + j];
                    proptest::prop_assert!(
                        (got - want).abs() <= 1e-11 * want.abs().max(1.0),
                        "({}, {}): {} against {}", i, j, got, want
                    );
                }
            }
        }
    }

    #[test]
    fn a_series_or_lag_not_summed_is_not_covered() {
        let x = series(100, 1.0);
        let other = series(100, 2.0);
        let design = Design::new(&Segments::whole(100), 3, MeanHandling::Intercept);
        let sums = LaggedSums::new(vec![&x], 3, &design);
        let target = Column::Lag { series: &x, lag: 0 };
        assert!(
            sums.gram(&[Column::Lag { series: &x, lag: 3 }], target)
                .is_some()
        );
        assert!(
            sums.gram(&[Column::Lag { series: &x, lag: 4 }], target)
                .is_none()
        );
        assert!(
            sums.gram(
                &[Column::Lag {
                    series: &other,
                    lag: 1
                }],
                target
            )
            .is_none()
        );
        assert!(sums.gram(&[Column::Intercept(1)], target).is_none());
    }

    #[test]
    fn cholesky_factor_matches_a_hand_factor_and_refuses_small_pivots() {
        // G = [[4, 2], [2, 5]]: R = [[2, 1], [0, 2]].
        let r = cholesky_factor(&[4.0, 2.0, 2.0, 5.0], 2).expect("well conditioned");
        let want = [[2.0, 1.0], [0.0, 2.0]];
        for (i, row) in want.iter().enumerate() {
            for (j, w) in row.iter().enumerate() {
                assert!((r[(i, j)] - w).abs() < 1e-15);
            }
        }
        // Columns at angle θ: ρ_2 = sin θ. Just above and below the tolerance.
        for (sine, accepted) in [
            (1.01 * GRAM_PIVOT_TOLERANCE, true),
            (0.99 * GRAM_PIVOT_TOLERANCE, false),
        ] {
            let cosine = (1.0f64 - sine * sine).sqrt();
            let g = [1.0, cosine, cosine, 1.0];
            assert_eq!(cholesky_factor(&g, 2).is_some(), accepted, "sin θ = {sine}");
        }
        assert!(cholesky_factor(&[0.0, 0.0, 0.0, 1.0], 2).is_none());
        assert!(cholesky_factor(&[f64::NAN, 0.0, 0.0, 1.0], 2).is_none());
        assert!(cholesky_factor(&[1.0, 2.0, 2.0, 1.0], 2).is_none());
    }
}
