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

    /// `P(χ²_k > w)` for even `k`: `e^{−w/2} Σ_{i<k/2} (w/2)^i / i!` (a closed form,
    /// independent of statrs).
    fn chi_square_even(w: f64, k: u32) -> f64 {
        let half = w / 2.0;
        let mut term = 1.0;
        let mut sum = 0.0;
        for i in 0..k / 2 {
            if i > 0 {
                term *= half / f64::from(i);
            }
            sum += term;
        }
        (sum.ln() - half).exp()
    }

    /// `P(F(d₁, d₂) > f)` for even `d₁`: with `x = d₂/(d₂ + d₁ f)`, `a = d₂/2`,
    /// `b = d₁/2`, `I_x(a, b) = x^a Σ_{i<b} (a)_i/i! (1 − x)^i` (a closed form for
    /// integer `b`, independent of statrs).
    fn f_even(f: f64, d1: u32, d2: f64) -> f64 {
        let x = d2 / (d2 + f64::from(d1) * f);
        let a = d2 / 2.0;
        let mut term = 1.0;
        let mut sum = 0.0;
        for i in 0..d1 / 2 {
            if i > 0 {
                term *= (a + f64::from(i) - 1.0) / f64::from(i) * (1.0 - x);
            }
            sum += term;
        }
        (a * x.ln() + sum.ln()).exp()
    }

    #[test]
    fn chi_square_tail_matches_the_closed_form_for_even_degrees() {
        for k in [2, 20, 40] {
            for w in [0.5, 5.0, 20.0, 35.0, 80.0, 200.0, 600.0] {
                let want = chi_square_even(w, k);
                assert_relative_eq!(
                    chi_square_survival(w, f64::from(k)),
                    want,
                    max_relative = 1e-9
                );
            }
        }
        assert_relative_eq!(
            chi_square_survival(200.0, 2.0),
            (-100.0f64).exp(),
            max_relative = 1e-12
        );
    }

    #[test]
    fn f_tail_matches_the_closed_form_at_the_test_orders_in_use() {
        // d₁ = m: 2 (paper-2), 20 and 40 (the full window at orders 10 and 20);
        // d₂ from a short window to N = 100 000.
        for d1 in [2, 20, 40] {
            for d2 in [60.0, 960.0, 4_940.0, 99_940.0, 199_940.0] {
                for f in [0.2, 1.0, 1.5, 3.0, 10.0, 40.0] {
                    let want = f_even(f, d1, d2);
                    if want < 1e-290 {
                        continue;
                    }
                    assert_relative_eq!(
                        f_survival(f, f64::from(d1), d2),
                        want,
                        max_relative = 1e-8
                    );
                }
            }
        }
    }

    #[test]
    fn edges() {
        assert_eq!(f_survival(0.0, 2.0, 10.0).to_bits(), 1.0f64.to_bits());
        assert_eq!(
            f_survival(f64::INFINITY, 2.0, 10.0).to_bits(),
            0.0f64.to_bits()
        );
        assert!(f_survival(f64::NAN, 2.0, 10.0).is_nan());
        assert_eq!(chi_square_survival(-1.0, 3.0).to_bits(), 1.0f64.to_bits());
        assert!(chi_square_survival(f64::NAN, 3.0).is_nan());
    }
}
