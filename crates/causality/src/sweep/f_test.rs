//! The F test of one nested pair of models, the decision step of every order of
//! a sweep.

use crate::distributions::f_survival;

/// The Granger index, F statistic and p-value of one nested pair of models.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FTest {
    pub(crate) index: f64,
    pub(crate) f_stat: f64,
    pub(crate) p_value: f64,
}

/// AR(n) against ARX(n) with `m` input lags, from `explained = RSS_R − RSS_F`
/// (a sum of squares of the ARX factor, [`crate::least_squares::NestedFactor::explained_beyond`], so
/// never negative) and `RSS_F`; `n` counts every parameter of the restricted model
/// (AR lags plus intercepts): `F = (explained/m) / (RSS_F/(N_eff − n − m))`,
/// `g = ln(1 + explained/RSS_F)`. A non-finite or non-positive `RSS_F`, or a
/// non-finite `explained`, is `None`, and the caller refuses the pair rather than
/// reading it as "not causal".
pub(crate) fn f_test(
    explained: f64,
    rss_f: f64,
    n: usize,
    m: usize,
    n_eff: usize,
) -> Option<FTest> {
    if !(rss_f.is_finite() && rss_f > 0.0 && explained.is_finite() && explained >= 0.0) {
        return None;
    }
    let dof = (n_eff - n - m) as f64;
    let f_stat = (explained / m as f64) / (rss_f / dof);
    let test = FTest {
        index: (explained / rss_f).ln_1p(),
        f_stat,
        p_value: f_survival(f_stat, m as f64, dof),
    };
    (test.index.is_finite() && test.f_stat.is_finite() && !test.p_value.is_nan()).then_some(test)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f_test_refuses_nan_and_empty_residuals_instead_of_reading_not_causal() {
        assert!(f_test(f64::NAN, 1.0, 2, 2, 100).is_none());
        assert!(f_test(1.0, f64::NAN, 2, 2, 100).is_none());
        assert!(f_test(0.0, 0.0, 2, 2, 100).is_none());
        assert!(f_test(1.0, 0.0, 2, 2, 100).is_none());
        assert!(f_test(f64::INFINITY, 1.0, 2, 2, 100).is_none());
        assert!(f_test(-1e-15, 1.0, 2, 2, 100).is_none());
        // An input that explains nothing: F = g = 0, p = 1.
        let test = f_test(0.0, 1.0, 2, 2, 100).expect("a valid test");
        assert_eq!(test.f_stat.to_bits(), 0.0f64.to_bits());
        assert_eq!(test.index.to_bits(), 0.0f64.to_bits());
        assert!((test.p_value - 1.0).abs() < 1e-12);
        // Hand value: RSS_R = 2, RSS_F = 1, m = 2, dof = 100 − 2 − 2 = 96:
        // F = (1/2)/(1/96) = 48, g = ln 2.
        let test = f_test(1.0, 1.0, 2, 2, 100).expect("a valid test");
        assert!((test.f_stat - 48.0).abs() < 1e-12);
        assert!((test.index - std::f64::consts::LN_2).abs() < 1e-15);
    }
}
