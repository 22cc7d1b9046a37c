//! The Gram path against explicit design matrices and a hand factor.

use super::*;

/// The design's columns and the target, filled out row by row: what the Gram
/// matrix must equal as `XᵀX`.
fn explicit_columns(columns: &[Column<'_>], target: Column<'_>, design: &Design) -> Vec<Vec<f64>> {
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

/// Every entry of the row-major `gram` against the explicit product of the
/// filled columns, to `tolerance` relative (absolute below 1).
fn explicit_mismatch(gram: &[f64], filled: &[Vec<f64>], tolerance: f64) -> Option<String> {
    let n = filled.len();
    for i in 0..n {
        for j in 0..n {
            let want: f64 = filled[i].iter().zip(&filled[j]).map(|(a, b)| a * b).sum();
            let got = gram[i * n + j];
            if (got - want).abs() > tolerance * want.abs().max(1.0) {
                return Some(format!("({i}, {j}): {got} against {want}"));
            }
        }
    }
    None
}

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
        let sums = LaggedSums::dense(vec![&x, &z], start, &design);
        let mut columns: Vec<Column<'_>> = (0..design.intercepts).map(Column::Intercept).collect();
        for lag in [1, 6, 3, 0, 2] {
            columns.push(Column::Lag { series: &z, lag });
            columns.push(Column::Lag { series: &x, lag });
        }
        let target = Column::Lag { series: &x, lag: 0 };
        let gram = sums.gram(&columns, target).expect("covered");
        let filled = explicit_columns(&columns, target, &design);
        assert_eq!(explicit_mismatch(&gram, &filled, 1e-12), None, "{mean:?}");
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
        let sums = LaggedSums::dense(vec![&x, &z], start, &design);
        let mut columns: Vec<Column<'_>> =
            (0..design.intercepts).map(Column::Intercept).collect();
        for (lag, of_x) in lags {
            let lag = lag.min(start);
            columns.push(Column::Lag { series: if of_x { &x } else { &z }, lag });
        }
        let target = Column::Lag { series: &x, lag: 0 };
        let gram = sums.gram(&columns, target).expect("covered");
        let filled = explicit_columns(&columns, target, &design);
        let mismatch = explicit_mismatch(&gram, &filled, 1e-11);
        proptest::prop_assert!(mismatch.is_none(), "{}", mismatch.unwrap_or_default());
    }
}

#[test]
fn a_series_or_lag_not_summed_is_not_covered() {
    let x = series(100, 1.0);
    let other = series(100, 2.0);
    let design = Design::new(&Segments::whole(100), 3, MeanHandling::Intercept);
    let sums = LaggedSums::dense(vec![&x], 3, &design);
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

/// faer's blocked kernel and the column loop factor the same Gram matrix (of a
/// seeded 150-column design, on both sides of the threshold's size) alike, and
/// refuse the same pivots.
#[test]
fn the_blocked_cholesky_equals_the_column_loop() {
    let len = 2000;
    let series: Vec<Vec<f64>> = (0..3)
        .map(|s| {
            use rand::SeedableRng;
            use rand_distr::Distribution;
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(s);
            let mut value = 0.0;
            (0..len)
                .map(|_| {
                    let e: f64 = rand_distr::StandardNormal.sample(&mut rng);
                    value = 0.6 * value + e;
                    value
                })
                .collect()
        })
        .collect();
    let design = Design::new(&Segments::whole(len), 50, MeanHandling::Intercept);
    let sums = LaggedSums::dense(series.iter().map(Vec::as_slice).collect(), 50, &design);
    let mut columns = vec![Column::Intercept(0)];
    for s in &series {
        columns.extend((1..=50).map(|lag| Column::Lag { series: s, lag }));
    }
    let target = Column::Lag {
        series: &series[0],
        lag: 0,
    };
    let gram = sums.gram(&columns, target).expect("covered");
    let n = columns.len() + 1;
    assert!(n >= BLOCKED_CHOLESKY_WIDTH);
    let (blocked, column) = (
        blocked_cholesky_factor(&gram, n),
        column_cholesky_factor(&gram, n),
    );
    let blocked = blocked.expect("the blocked kernel accepts a well-posed design");
    let column = column.expect("the column loop accepts it");
    for j in 0..n {
        for i in 0..=j {
            let (a, b) = (blocked[(i, j)], column[(i, j)]);
            // Entries of R are bounded by the norms of their columns.
            let scale = gram[j * n + j].sqrt();
            assert!(
                (a - b).abs() <= 1e-12 * scale,
                "({i}, {j}): {a} against {b}"
            );
        }
    }
    // A repeated column: both refuse.
    let mut repeated = columns.clone();
    repeated.push(columns[1]);
    let gram = sums.gram(&repeated, target).expect("covered");
    let n = repeated.len() + 1;
    assert!(blocked_cholesky_factor(&gram, n).is_none());
    assert!(column_cholesky_factor(&gram, n).is_none());
}

/// Sums held only at the lags a design uses are the dense table's to the last
/// bit (the same running sums, fewer of them), in far less memory; a lag between
/// two held ones is not covered.
#[test]
fn sums_at_the_used_lags_are_the_dense_ones_to_the_last_bit() {
    let len = 700;
    let x = series(len, 1.9);
    let z = series(len, 0.4);
    let segments = Segments::new(vec![0..330, 345..700], len).unwrap();
    let start = 61;
    let z_lags = vec![1, 2, 3, 60, 61];
    for mean in [MeanHandling::Intercept, MeanHandling::Demean] {
        let design = Design::new(&segments, start, mean);
        let dense = LaggedSums::dense(vec![&x, &z], start, &design);
        let sparse =
            LaggedSums::new(vec![(&x, all_lags(3)), (&z, z_lags.clone())], &design).expect("small");
        let mut columns: Vec<Column<'_>> = (0..design.intercepts).map(Column::Intercept).collect();
        for &lag in z_lags.iter().rev() {
            columns.push(Column::Lag { series: &z, lag });
        }
        for lag in [2, 1, 3] {
            columns.push(Column::Lag { series: &x, lag });
        }
        let target = Column::Lag { series: &x, lag: 0 };
        let want = dense.gram(&columns, target).expect("covered");
        let got = sparse.gram(&columns, target).expect("covered");
        let bits = |g: &[f64]| g.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&got), bits(&want), "{mean:?}");
        assert!(
            sparse.held * 40 < dense.held,
            "{} against {}",
            sparse.held,
            dense.held
        );
        let between = [Column::Lag {
            series: &z,
            lag: 30,
        }];
        assert!(dense.gram(&between, target).is_some());
        assert!(sparse.gram(&between, target).is_none());
        let beyond = [Column::Lag { series: &x, lag: 4 }];
        assert!(sparse.gram(&beyond, target).is_none());
    }
}

/// Sums that would hold more than the memory limit are not built (nothing is
/// allocated for them): the caller falls back to QR.
#[test]
fn sums_over_the_memory_limit_are_refused_before_allocation() {
    let len = 30_000;
    let x = series(len, 0.3);
    let design = Design::new(&Segments::whole(len), 20_000, MeanHandling::Intercept);
    // 20 001² sums of x with itself: 3.2 GB.
    assert!(LaggedSums::new(vec![(&x, all_lags(20_000))], &design).is_none());
    // A small table, then a series whose pairs go over: refused as a whole.
    let one = LaggedSums::new(vec![(&x, all_lags(2))], &design).expect("small");
    assert_eq!(one.held, 3 * 3 + 3);
    let z = series(len, 0.8);
    assert!(one.with_series(&z, all_lags(20_000)).is_none());
    assert!(one.with_series(&z, vec![5, 20_000]).is_some());
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    /// Any lags held of each series (with gaps between them) and any columns at
    /// those lags: the lookup equals the explicit product of the filled columns.
    #[test]
    fn any_held_lags_give_the_explicit_gram_matrix(
        x_lags in proptest::collection::btree_set(0usize..40, 1..6),
        z_lags in proptest::collection::btree_set(0usize..40, 1..6),
        picks in proptest::collection::vec((0usize..6, proptest::bool::ANY), 1..7),
        intercept in proptest::bool::ANY,
    ) {
        let len = 260;
        let x = series(len, 2.3);
        let z = series(len, 1.1);
        let segments = Segments::new(vec![0..120, 125..260], len).unwrap();
        let x_lags: Vec<usize> = x_lags.into_iter().collect();
        let z_lags: Vec<usize> = z_lags.into_iter().collect();
        let start = x_lags.last().max(z_lags.last()).copied().unwrap_or(0);
        let mean = if intercept { MeanHandling::Intercept } else { MeanHandling::Demean };
        let design = Design::new(&segments, start, mean);
        let sums = LaggedSums::new(vec![(&x, x_lags.clone()), (&z, z_lags.clone())], &design)
            .expect("small");
        let mut columns: Vec<Column<'_>> =
            (0..design.intercepts).map(Column::Intercept).collect();
        for (pick, of_x) in picks {
            let (series, lags) = if of_x { (&x, &x_lags) } else { (&z, &z_lags) };
            columns.push(Column::Lag { series, lag: lags[pick % lags.len()] });
        }
        let target = Column::Lag { series: &z, lag: z_lags[0] };
        let gram = sums.gram(&columns, target).expect("covered");
        let filled = explicit_columns(&columns, target, &design);
        let mismatch = explicit_mismatch(&gram, &filled, 1e-11);
        proptest::prop_assert!(mismatch.is_none(), "{}", mismatch.unwrap_or_default());
    }
}

/// Three series, their columns in every order (a later series' column before an
/// earlier one's reads the table of that pair transposed): the explicit products.
/// Without intercepts no intercept column is covered.
#[test]
fn three_series_in_any_column_order_give_the_explicit_gram_matrix() {
    let len = 300;
    let (a, b, c) = (series(len, 0.9), series(len, 1.7), series(len, 2.6));
    let segments = Segments::new(vec![0..140, 150..300], len).unwrap();
    let design = Design::new(&segments, 5, MeanHandling::Demean);
    let sums = LaggedSums::new(
        vec![(&a, vec![0, 2, 5]), (&b, vec![1, 3]), (&c, vec![0, 4, 5])],
        &design,
    )
    .expect("small");
    let lag = |series, lag| Column::Lag { series, lag };
    let columns = [
        lag(&c, 4),
        lag(&b, 3),
        lag(&a, 2),
        lag(&c, 0),
        lag(&b, 1),
        lag(&a, 5),
    ];
    let target = lag(&c, 5);
    let gram = sums.gram(&columns, target).expect("covered");
    let filled = explicit_columns(&columns, target, &design);
    assert_eq!(explicit_mismatch(&gram, &filled, 1e-12), None);
    assert!(sums.gram(&[Column::Intercept(0)], target).is_none());
}
