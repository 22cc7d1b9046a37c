//! Monic ARMA filters in regression signs, their inverses and expansions.

use crate::error::SignalError;
use crate::stats::check_finite;

/// A monic ARMA filter `H(q) = (1 + Σ ϑ_l q^{-l}) / (1 − Σ φ_l q^{-l})`, written in
/// regression signs:
///
/// `v(k) = Σ_l φ_l v(k−l) + e(k) + Σ_l ϑ_l e(k−l)`.
///
/// `ar` holds `φ_1..φ_p`, `ma` holds `ϑ_1..ϑ_q`. An empty `ar` and `ma` is the
/// identity (white noise).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Arma {
    ar: Vec<f64>,
    ma: Vec<f64>,
}

impl Arma {
    /// A filter with the given AR (`φ`) and MA (`ϑ`) coefficients. Fails when a
    /// coefficient is not finite. Stability is checked where it matters
    /// ([`Arma::check_stable`], [`Arma::check_invertible`]).
    pub fn new(ar: Vec<f64>, ma: Vec<f64>) -> Result<Self, SignalError> {
        check_finite(&ar, "ar coefficients")?;
        check_finite(&ma, "ma coefficients")?;
        Ok(Self { ar, ma })
    }

    /// A pure AR filter `1 / (1 − Σ φ_l q^{-l})`.
    pub fn autoregressive(ar: Vec<f64>) -> Result<Self, SignalError> {
        Self::new(ar, Vec::new())
    }

    /// The identity filter: `v = e`.
    pub fn white() -> Self {
        Self::default()
    }

    /// AR coefficients `φ_1..φ_p` (regression signs).
    pub fn ar(&self) -> &[f64] {
        &self.ar
    }

    /// MA coefficients `ϑ_1..ϑ_q` (regression signs).
    pub fn ma(&self) -> &[f64] {
        &self.ma
    }

    /// Whether every root of `1 − Σ φ_l z^{-l}` lies strictly inside the unit circle.
    pub fn is_stable(&self) -> bool {
        // Denominator polynomial a_0 = 1, a_l = −φ_l.
        let poly: Vec<f64> = self.ar.iter().map(|phi| -phi).collect();
        roots_inside_unit_circle(&poly)
    }

    /// Whether every root of `1 + Σ ϑ_l z^{-l}` lies strictly inside the unit circle.
    pub fn is_invertible(&self) -> bool {
        roots_inside_unit_circle(&self.ma)
    }

    /// `Ok` when the AR part is stable; needed to generate noise with this filter.
    pub fn check_stable(&self) -> Result<(), SignalError> {
        if self.is_stable() {
            Ok(())
        } else {
            Err(SignalError::UnstableAr {
                coefficients: self.ar.clone(),
            })
        }
    }

    /// `Ok` when the MA part is invertible; needed to whiten with this filter.
    pub fn check_invertible(&self) -> Result<(), SignalError> {
        if self.is_invertible() {
            Ok(())
        } else {
            Err(SignalError::NonInvertibleMa {
                coefficients: self.ma.clone(),
            })
        }
    }

    /// First `n` coefficients `α_1..α_n` of the infinite AR form
    /// `v(k) = Σ_k' α_k' v(k−k') + e(k)`, i.e. of `1 − H^{-1}(q)`. For a pure AR
    /// filter this is `φ` zero-padded (or truncated) to `n`.
    pub fn ar_expansion(&self, n: usize) -> Vec<f64> {
        // h = power series of H^{-1} = A(q)/C(q) with A = 1 − Σφ q^-l, C = 1 + Σϑ q^-l:
        // h_0 = 1, h_k = A_k − Σ_{l=1}^{min(k,q)} ϑ_l h_{k−l}; α_k = −h_k.
        let mut h = vec![0.0; n + 1];
        h[0] = 1.0;
        for k in 1..=n {
            let a_k = if k <= self.ar.len() {
                -self.ar[k - 1]
            } else {
                0.0
            };
            let feedback: f64 = (1..=k.min(self.ma.len()))
                .map(|l| self.ma[l - 1] * h[k - l])
                .sum();
            h[k] = a_k - feedback;
        }
        h[1..].iter().map(|x| -x).collect()
    }

    /// The first `n` samples of the impulse response of `H(q)`.
    pub fn impulse_response(&self, n: usize) -> Vec<f64> {
        let mut impulse = vec![0.0; n];
        if let Some(first) = impulse.first_mut() {
            *first = 1.0;
        }
        self.filter(&impulse)
    }

    /// `v = H(q) e` over a whole series, starting at rest.
    pub fn filter(&self, e: &[f64]) -> Vec<f64> {
        let mut state = ArmaFilter::new(self);
        e.iter().map(|&x| state.step(x)).collect()
    }

    /// `e = H^{-1}(q) v` over a whole series (whitening), starting at rest.
    /// Fails when the MA part is not invertible.
    pub fn inverse_filter(&self, v: &[f64]) -> Result<Vec<f64>, SignalError> {
        let mut state = ArmaInverse::new(self)?;
        Ok(v.iter().map(|&x| state.step(x)).collect())
    }
}

/// Schur–Cohn step-down test for the monic polynomial `1 + Σ c_l z^{-l}`: all roots
/// strictly inside the unit circle iff every reflection coefficient has modulus < 1.
fn roots_inside_unit_circle(coefficients: &[f64]) -> bool {
    let mut poly: Vec<f64> = coefficients.to_vec();
    while poly.last() == Some(&0.0) {
        poly.pop();
    }
    while let Some(&reflection) = poly.last() {
        if reflection.abs() >= 1.0 || !reflection.is_finite() {
            return false;
        }
        let m = poly.len();
        let scale = 1.0 - reflection * reflection;
        // c_i^(m−1) = (c_i − k c_{m−i}) / (1 − k²), i = 1..m−1 (1-based).
        let lower: Vec<f64> = (1..m)
            .map(|i| (poly[i - 1] - reflection * poly[m - i - 1]) / scale)
            .collect();
        poly = lower;
    }
    true
}

/// Streaming form of [`Arma`]: `step(e(k))` returns `v(k)`. Allocates its history
/// buffers once in [`ArmaFilter::new`]; `step` does not allocate.
#[derive(Debug, Clone)]
pub struct ArmaFilter {
    ar: Vec<f64>,
    ma: Vec<f64>,
    /// Past outputs, most recent first: `v(k−1), v(k−2), …`.
    past_out: Vec<f64>,
    /// Past inputs, most recent first: `e(k−1), e(k−2), …`.
    past_in: Vec<f64>,
}

impl ArmaFilter {
    /// A filter at rest (all past values zero).
    pub fn new(model: &Arma) -> Self {
        Self {
            ar: model.ar.clone(),
            ma: model.ma.clone(),
            past_out: vec![0.0; model.ar.len()],
            past_in: vec![0.0; model.ma.len()],
        }
    }

    /// Feed `e(k)`, get `v(k) = Σ φ_l v(k−l) + e(k) + Σ ϑ_l e(k−l)`.
    pub fn step(&mut self, input: f64) -> f64 {
        let ar_part: f64 = self.ar.iter().zip(&self.past_out).map(|(a, v)| a * v).sum();
        let ma_part: f64 = self.ma.iter().zip(&self.past_in).map(|(b, e)| b * e).sum();
        let output = ar_part + input + ma_part;
        shift_in(&mut self.past_out, output);
        shift_in(&mut self.past_in, input);
        output
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.past_out.fill(0.0);
        self.past_in.fill(0.0);
    }
}

/// Streaming inverse (whitening) filter: `step(v(k))` returns
/// `e(k) = v(k) − Σ φ_l v(k−l) − Σ ϑ_l e(k−l)`.
#[derive(Debug, Clone)]
pub struct ArmaInverse {
    ar: Vec<f64>,
    ma: Vec<f64>,
    /// Past filter inputs `v(k−1), …`.
    past_in: Vec<f64>,
    /// Past filter outputs `e(k−1), …`.
    past_out: Vec<f64>,
}

impl ArmaInverse {
    /// An inverse filter at rest. Fails when the MA part is not invertible.
    pub fn new(model: &Arma) -> Result<Self, SignalError> {
        model.check_invertible()?;
        Ok(Self {
            ar: model.ar.clone(),
            ma: model.ma.clone(),
            past_in: vec![0.0; model.ar.len()],
            past_out: vec![0.0; model.ma.len()],
        })
    }

    /// Feed `v(k)`, get `e(k)`.
    pub fn step(&mut self, input: f64) -> f64 {
        let ar_part: f64 = self.ar.iter().zip(&self.past_in).map(|(a, v)| a * v).sum();
        let ma_part: f64 = self.ma.iter().zip(&self.past_out).map(|(b, e)| b * e).sum();
        let output = input - ar_part - ma_part;
        shift_in(&mut self.past_in, input);
        shift_in(&mut self.past_out, output);
        output
    }
}

/// Push `value` at the front of a most-recent-first history, dropping the oldest.
fn shift_in(history: &mut [f64], value: f64) {
    if history.is_empty() {
        return;
    }
    history.copy_within(..history.len() - 1, 1);
    history[0] = value;
}

#[cfg(test)]
mod tests;
