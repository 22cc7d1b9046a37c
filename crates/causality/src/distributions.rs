//! Upper tails of the F and chi-square distributions, from statrs' regularized
//! incomplete beta and gamma functions.
//!
//! `1 − cdf` loses all relative precision once the tail is below `ε ≈ 1e-16`, and
//! causal pairs have p-values far below that, so the tails are evaluated directly:
//! `P(F(d₁, d₂) > f) = I_{d₂/(d₂ + d₁ f)}(d₂/2, d₁/2)` and
//! `P(χ²_k > w) = Q(k/2, w/2)` (upper regularized gamma).

use statrs::function::beta::checked_beta_reg;
use statrs::function::gamma::checked_gamma_ur;

/// `P(F(d₁, d₂) > f)`; 1 for `f ≤ 0`. `d₁, d₂ > 0`.
pub fn f_survival(f: f64, d1: f64, d2: f64) -> f64 {
    if f.is_nan() {
        return f64::NAN;
    }
    if f <= 0.0 {
        return 1.0;
    }
    if f.is_infinite() {
        return 0.0;
    }
    checked_beta_reg(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f)).unwrap_or(f64::NAN)
}

/// `P(χ²_k > w)`; 1 for `w ≤ 0`. `k > 0`.
pub fn chi_square_survival(w: f64, k: f64) -> f64 {
    if w.is_nan() {
        return f64::NAN;
    }
    if w <= 0.0 {
        return 1.0;
    }
    if w.is_infinite() {
        return 0.0;
    }
    checked_gamma_ur(k / 2.0, w / 2.0).unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use statrs::distribution::{ChiSquared, ContinuousCDF, FisherSnedecor};

    #[test]
    fn tails_agree_with_statrs_distributions_where_both_are_accurate() {
        let f = FisherSnedecor::new(3.0, 40.0).unwrap();
        for x in [0.1, 0.5, 1.0, 2.5, 6.0] {
            assert_relative_eq!(f_survival(x, 3.0, 40.0), f.sf(x), max_relative = 1e-10);
        }
        let c = ChiSquared::new(20.0).unwrap();
        for x in [1.0, 10.0, 20.0, 35.0] {
            assert_relative_eq!(chi_square_survival(x, 20.0), c.sf(x), max_relative = 1e-10);
        }
    }

    #[test]
    fn known_values() {
        // χ²_2 survival is exp(−w/2); F(2, d₂) survival is (1 + 2f/d₂)^(−d₂/2).
        assert_relative_eq!(
            chi_square_survival(200.0, 2.0),
            (-100.0f64).exp(),
            max_relative = 1e-10
        );
        for (f, d2) in [
            (30.0, 100.0),
            (3.0, 4_960.0),
            (40.0, 4_960.0),
            (2.0, 199_960.0),
        ] {
            assert_relative_eq!(
                f_survival(f, 2.0, d2),
                (1.0 + 2.0 * f / d2).powf(-d2 / 2.0),
                max_relative = 1e-9
            );
        }
    }
}
