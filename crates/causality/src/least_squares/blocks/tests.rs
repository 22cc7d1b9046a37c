//! Every block left out of one factor against a factor of the design with that
//! block last (the path the joint rule took before: one QR per block).

use super::*;
use crate::sample::{MeanHandling, Segments};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Seeded AR(1) series with coefficient `phi`, so that lags are correlated.
fn ar1(seed: u64, len: usize, phi: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut value = 0.0;
    (0..len)
        .map(|_| {
            let e: f64 = StandardNormal.sample(&mut rng);
            value = phi * value + e;
            value
        })
        .collect()
}

/// What the factor of `columns` with `block` moved last gives: the block's sum of
/// squares of `c` and its pivot ratios `|R_kk|/‖X_k‖`.
fn with_block_last(
    columns: &[Column<'_>],
    block: Range<usize>,
    target: Column<'_>,
    design: &Design,
) -> (f64, Vec<f64>) {
    let permuted: Vec<Column<'_>> = (0..columns.len())
        .filter(|k| !block.contains(k))
        .chain(block.clone())
        .map(|k| columns[k])
        .collect();
    let factor = NestedFactor::new(&permuted, target, design, "test", &|k| k.to_string())
        .expect("full rank");
    let (width, n) = (permuted.len(), block.len());
    let ratios = (width - n..width)
        .map(|k| factor.r()[(k, k)].abs() / factor.norm(k))
        .collect();
    (factor.explained(width - n, width), ratios)
}

/// A design like the joint rule's: intercepts, the target's own lags, then a
/// block of lags per input.
struct JointLike {
    target: Vec<f64>,
    inputs: Vec<Vec<f64>>,
    order: usize,
    design: Design,
}

impl JointLike {
    fn new(inputs: usize, order: usize, len: usize, mean: MeanHandling) -> Self {
        let inputs: Vec<Vec<f64>> = (0..inputs)
            .map(|j| ar1(10 + j as u64, len, 0.3 + 0.1 * j as f64))
            .collect();
        let noise = ar1(99, len, 0.5);
        // The target depends on the first input's lag 2 and its own past.
        let mut target = vec![0.0; len];
        for t in 2..len {
            target[t] = 0.4 * target[t - 1] + 0.3 * inputs[0][t - 2] + noise[t];
        }
        let segments = Segments::new(vec![0..len / 3, len / 3 + 5..len], len).expect("segments");
        let design = Design::new(&segments, order, mean);
        Self {
            target,
            inputs,
            order,
            design,
        }
    }

    fn columns(&self) -> (Vec<Column<'_>>, Vec<Range<usize>>) {
        let c = self.design.intercepts;
        let mut columns: Vec<Column<'_>> = (0..c).map(Column::Intercept).collect();
        let order = self.order;
        columns.extend((1..=order).map(|lag| Column::Lag {
            series: &self.target,
            lag,
        }));
        let mut blocks = Vec::new();
        for input in &self.inputs {
            let from = columns.len();
            columns.extend((1..=order).map(|lag| Column::Lag { series: input, lag }));
            blocks.push(from..columns.len());
        }
        (columns, blocks)
    }

    fn target(&self) -> Column<'_> {
        Column::Lag {
            series: &self.target,
            lag: 0,
        }
    }

    fn sums(&self) -> LaggedSums<'_> {
        let series = std::iter::once(self.target.as_slice())
            .chain(self.inputs.iter().map(Vec::as_slice))
            .collect();
        LaggedSums::dense(series, self.order, &self.design)
    }

    fn left_out(&self, solver: Solver) -> BlocksLeftOut {
        let (columns, blocks) = self.columns();
        let sums = self.sums();
        leave_each_block_out(
            solver,
            Some(&sums),
            &columns,
            self.target(),
            &self.design,
            "test",
            &|k| k.to_string(),
            &blocks,
        )
        .expect("full rank")
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

/// Both solvers, with and without intercepts: every block's explained sum and
/// pivot ratios equal those of the factor with that block last, and the
/// covariance block equals the factor's own `(XᵀX)⁻¹`.
#[test]
fn each_block_left_out_equals_the_factor_with_that_block_last() {
    for mean in [MeanHandling::Intercept, MeanHandling::Demean] {
        let case = JointLike::new(4, 3, 600, mean);
        let (columns, blocks) = case.columns();
        for solver in [Solver::Gram, Solver::Qr] {
            let left_out = case.left_out(solver);
            assert_eq!(left_out.factor().solver(), solver, "{mean:?}");
            let mut ratios = left_out.pivot_ratios.iter();
            for (b, block) in blocks.iter().enumerate() {
                let (explained, want) =
                    with_block_last(&columns, block.clone(), case.target(), &case.design);
                let got = left_out.explained(b);
                assert!(
                    relative(got, explained) < 1e-9,
                    "{mean:?} {solver:?} block {b}: {got} against {explained}"
                );
                for (k, want) in block.clone().zip(want) {
                    let (column, ratio) = *ratios.next().expect("a ratio per column");
                    assert_eq!(column, k);
                    assert!(
                        relative(ratio, want) < 1e-9,
                        "column {k}: {ratio} against {want}"
                    );
                }
            }
            // The first input's block explains much, the others little: a real test.
            assert!(left_out.explained(0) > 10.0 * left_out.explained(1));
            let width = columns.len();
            let full = left_out.factor().unscaled_covariance(width);
            let range = case.design.intercepts..case.design.intercepts + case.order;
            let got = left_out.unscaled_covariance(range.clone());
            let k = range.len();
            for a in 0..k {
                for b in 0..k {
                    let want = full[(range.start + a) * width + range.start + b];
                    assert!(
                        (got[a * k + b] - want).abs() <= 1e-10 * want.abs().max(1e-3),
                        "({a}, {b}): {} against {want}",
                        got[a * k + b]
                    );
                }
            }
        }
    }
}

/// A design wider than the blocked Cholesky's threshold (136 columns): the Gram
/// path (faer's kernel) gives QR's numbers.
#[test]
fn a_wide_design_gives_the_same_numbers_with_both_solvers() {
    let case = JointLike::new(3, 34, 3000, MeanHandling::Intercept);
    assert!(case.columns().0.len() + 1 >= crate::gram::BLOCKED_CHOLESKY_WIDTH);
    let (gram, qr) = (case.left_out(Solver::Gram), case.left_out(Solver::Qr));
    assert_eq!(gram.factor().solver(), Solver::Gram);
    let width = case.columns().0.len();
    assert!(relative(gram.factor().rss(width), qr.factor().rss(width)) < 1e-10);
    for b in 0..3 {
        let (g, q) = (gram.explained(b), qr.explained(b));
        assert!(relative(g, q) < 1e-8, "block {b}: {g} against {q}");
    }
}

/// Three unit columns `a = x + y + ε z`, `b = x`, `c = y` (`x, y, z` orthogonal):
/// in the order `a, b, c` the smallest pivot ratio is `c`'s, `ε/√(1 + ε²)`, but
/// with `a` last it is `ε/√(2 + ε²)`, about `1/√2` of that. So a design whose one
/// factor passes can fail with a block last, and must be refused as its own
/// factor would be.
fn three_columns(epsilon: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let len = 400;
    let wave = |k: f64, phase: f64| -> Vec<f64> {
        (0..len)
            .map(|t| (2.0 * std::f64::consts::PI * k * t as f64 / len as f64 + phase).sin())
            .collect()
    };
    let (x, y, z) = (
        wave(1.0, 0.0),
        wave(1.0, std::f64::consts::FRAC_PI_2),
        wave(2.0, 0.0),
    );
    let a = (0..len).map(|t| x[t] + y[t] + epsilon * z[t]).collect();
    let target = (0..len)
        .map(|t| x[t] - y[t] + (0.37 * t as f64).sin())
        .collect();
    (a, x, y, target)
}

/// [`leave_each_block_out`] on [`three_columns`], each column a block; also
/// whether the one Gram factor (order `a, b, c`) passes its pivot test.
fn left_out_of_three(
    epsilon: f64,
    solver: Solver,
) -> (Result<BlocksLeftOut, CausalityError>, bool) {
    let (a, b, c, target) = three_columns(epsilon);
    let design = Design::new(&Segments::whole(a.len()), 0, MeanHandling::Demean);
    let columns: Vec<Column<'_>> = [&a, &b, &c]
        .into_iter()
        .map(|series| Column::Lag { series, lag: 0 })
        .collect();
    let sums = LaggedSums::dense(vec![&a, &b, &c, &target], 0, &design);
    let target = Column::Lag {
        series: &target,
        lag: 0,
    };
    let one_factor_passes =
        NestedFactor::from_lagged_sums(&sums, &columns, target, &design).is_some();
    let left_out = leave_each_block_out(
        solver,
        Some(&sums),
        &columns,
        target,
        &design,
        "test",
        &|k| ["a", "b", "c"][k].to_owned(),
        &[0..1, 1..2, 2..3],
    );
    (left_out, one_factor_passes)
}

#[test]
fn a_block_whose_pivot_fails_only_when_last_falls_back_to_qr() {
    // ε = 1.3e-2 passes the Gram tolerance in the order a, b, c; with a last
    // (0.92e-2) it does not.
    let (kept, passes) = left_out_of_three(2.0e-2, Solver::Gram);
    assert!(passes);
    assert_eq!(kept.expect("full rank").factor().solver(), Solver::Gram);
    let (refused, passes) = left_out_of_three(1.3e-2, Solver::Gram);
    assert!(passes, "the one factor passes");
    assert_eq!(refused.expect("full rank").factor().solver(), Solver::Qr);
}

#[test]
fn a_block_rank_deficient_only_when_last_is_named() {
    // ε = 1.3e-10 passes the rank tolerance in the order a, b, c (QR accepts the
    // one factor); with a last (0.92e-10) it does not, and a is named.
    let design = {
        let (a, b, c, target) = three_columns(1.3e-10);
        let design = Design::new(&Segments::whole(a.len()), 0, MeanHandling::Demean);
        let columns: Vec<Column<'_>> = [&a, &b, &c]
            .into_iter()
            .map(|series| Column::Lag { series, lag: 0 })
            .collect();
        let target = Column::Lag {
            series: &target,
            lag: 0,
        };
        NestedFactor::new(&columns, target, &design, "test", &|k| k.to_string()).is_ok()
    };
    assert!(design, "the one QR factor passes");
    match left_out_of_three(1.3e-10, Solver::Qr).0 {
        Err(CausalityError::RankDeficient { column, ratio, .. }) => {
            assert_eq!(column, "a");
            assert!(ratio < RANK_TOLERANCE && ratio > 0.8e-10, "{ratio}");
        }
        Err(other) => panic!("unexpected {other:?}"),
        Ok(_) => panic!("accepted"),
    }
    assert!(left_out_of_three(2.0e-10, Solver::Qr).0.is_ok());
}
