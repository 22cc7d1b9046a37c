//! The two linear maps of the objective: a channel's response to its input over
//! each segment (through the plant crate's own discretization and recurrence),
//! and the noise model's whitening `H_i⁻¹(q)` of a demeaned series.

use plant::DiscreteChannel;
use signal::Segments;

/// `channel`'s contribution to its output over each segment of `input`, written
/// into `out` (same length as `input`; samples outside the segments are left
/// alone). Each segment starts from the steady state of its first input, and
/// `u(k)` before the segment's start is that first input: recorded data in
/// segments give no earlier input, and the warm-up rows absorb the difference.
pub(crate) fn respond(
    channel: &DiscreteChannel,
    input: &[f64],
    segments: &Segments,
    out: &mut [f64],
) {
    let mut internal = vec![0.0; channel.internal_len()];
    for range in segments.ranges() {
        let u = &input[range.clone()];
        let Some(&first) = u.first() else { continue };
        let mut x = channel.steady_state(first, &mut internal);
        let y = &mut out[range.clone()];
        y[0] = x;
        for k in 0..u.len() - 1 {
            channel.advance(&mut x, &mut internal, |lag| {
                if lag <= k { u[k - lag] } else { first }
            });
            y[k + 1] = x;
        }
    }
}

/// The rows of the objective and the whitening filter `H_i⁻¹(q) = 1 − Σ α_k q^{−k}`.
#[derive(Clone, Debug)]
pub(crate) struct Whitening {
    /// `α_1 … α_n` of the noise model's AR form.
    coefficients: Vec<f64>,
    /// Each segment's range; residual rows are `start + warm_up … end`.
    ranges: Vec<std::ops::Range<usize>>,
    warm_up: usize,
    rows: usize,
}

impl Whitening {
    /// `warm_up ≥ coefficients.len()` (checked by the caller).
    pub(crate) fn new(coefficients: &[f64], segments: &Segments, warm_up: usize) -> Self {
        let ranges = segments.ranges().to_vec();
        let rows = ranges.iter().map(|r| r.len().saturating_sub(warm_up)).sum();
        Self {
            coefficients: coefficients.to_vec(),
            ranges,
            warm_up,
            rows,
        }
    }

    /// Residual rows: the samples past each segment's warm-up.
    pub(crate) fn rows(&self) -> usize {
        self.rows
    }

    /// `1 − Σ_k α_k`, what the filter makes of a constant.
    fn static_gain(&self) -> f64 {
        1.0 - self.coefficients.iter().sum::<f64>()
    }

    /// `v(t) = u(t) − Σ_k α_k u(t−k)` on every sample of each segment (samples
    /// outside the segments are zero), with `u` before a segment's start taken as
    /// its first sample, the past [`respond`] assumes. Both filters are linear
    /// and time-invariant and that constant past makes each segment a
    /// bi-infinite signal, so `H⁻¹(G u) = G(H⁻¹ u)`: `respond(G, v)` is the
    /// whitened response on every row without filtering it again (see
    /// [`Whitening::rows_of_whitened`]). `v`'s own past is the constant
    /// `(1 − Σα) u(0) = v(0)`, again what [`respond`] assumes.
    pub(crate) fn filter_input(&self, input: &[f64]) -> Vec<f64> {
        let mut filtered = vec![0.0; input.len()];
        for range in &self.ranges {
            let part = &input[range.clone()];
            let Some(&first) = part.first() else { continue };
            for (t, v) in filtered[range.clone()].iter_mut().enumerate() {
                let lagged: f64 = self
                    .coefficients
                    .iter()
                    .enumerate()
                    .map(|(k, a)| a * t.checked_sub(k + 1).map_or(first, |s| part[s]))
                    .sum();
                *v = part[t] - lagged;
            }
        }
        filtered
    }

    /// What [`Whitening::apply`] makes of a response `y = G u`, from
    /// `whitened = G v` (`v` from [`Whitening::filter_input`]) and `y` itself
    /// for its segment means: `(y − m) − Σ α_k (y₋ₖ − m) = G v − (1 − Σα) m`
    /// on the rows, one pass over each instead of the filter's `n` taps.
    pub(crate) fn rows_of_whitened(&self, whitened: &[f64], response: &[f64], out: &mut [f64]) {
        let static_gain = self.static_gain();
        let mut row = 0;
        for range in &self.ranges {
            if range.len() <= self.warm_up {
                continue;
            }
            let mean = response[range.clone()].iter().sum::<f64>() / range.len() as f64;
            let level = static_gain * mean;
            for &w in &whitened[range.start + self.warm_up..range.end] {
                out[row] = w - level;
                row += 1;
            }
        }
    }

    /// `e(t) = s̃(t) − Σ_k α_k s̃(t−k)` on the residual rows, `s̃` the series
    /// demeaned over its segment (the per-segment level is not a model of the
    /// channel), written into `out` (length [`Whitening::rows`]).
    pub(crate) fn apply(&self, series: &[f64], out: &mut [f64]) {
        let mut row = 0;
        for range in &self.ranges {
            if range.len() <= self.warm_up {
                continue;
            }
            let part = &series[range.clone()];
            let mean = part.iter().sum::<f64>() / part.len() as f64;
            for t in self.warm_up..part.len() {
                let lagged: f64 = self
                    .coefficients
                    .iter()
                    .enumerate()
                    .map(|(k, a)| a * (part[t - k - 1] - mean))
                    .sum();
                out[row] = part[t] - mean - lagged;
                row += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plant::Fopdt;

    #[test]
    fn a_step_response_from_rest_follows_the_zoh_recurrence() {
        // Input zero then one from sample 2; K = 2, τ = Ts/ln 2 (a = 0.5), θ = 1.
        let channel = Fopdt {
            gain: 2.0,
            time_constant: 1.0 / std::f64::consts::LN_2,
            dead_time: 1.0,
        }
        .discretize(1.0);
        let input = [0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
        let mut out = [f64::NAN; 6];
        respond(&channel, &input, &Segments::whole(6), &mut out);
        // x(k+1) = 0.5 x(k) + 1.0 u(k−1): u(2) reaches x(4).
        let expected = [0.0, 0.0, 0.0, 0.0, 1.0, 1.5];
        for (o, e) in out.iter().zip(expected) {
            approx::assert_abs_diff_eq!(*o, e, epsilon = 1e-12);
        }
    }

    #[test]
    fn each_segment_starts_at_the_steady_state_of_its_first_input() {
        let channel = Fopdt {
            gain: 3.0,
            time_constant: 5.0,
            dead_time: 0.0,
        }
        .discretize(1.0);
        let input = [1.0, 1.0, 1.0, 7.0, 2.0, 2.0, 2.0];
        let segments = Segments::new(vec![0..3, 4..7], 7).unwrap();
        let mut out = [f64::NAN; 7];
        respond(&channel, &input, &segments, &mut out);
        for t in [0, 1, 2] {
            approx::assert_abs_diff_eq!(out[t], 3.0, epsilon = 1e-12);
        }
        assert!(out[3].is_nan(), "outside the segments nothing is written");
        for t in [4, 5, 6] {
            approx::assert_abs_diff_eq!(out[t], 6.0, epsilon = 1e-12);
        }
    }

    #[test]
    fn whitening_inverts_an_ar_filter_after_the_warm_up() {
        // v(t) = 0.9 v(t−1) + e(t) with known e: the whitened v is e − mean effect.
        let e = [1.0, -2.0, 0.5, 3.0, -1.0, 0.25, 2.0, -0.5];
        let mut v = vec![0.0; e.len()];
        for t in 0..e.len() {
            v[t] = e[t] + if t > 0 { 0.9 * v[t - 1] } else { 0.0 };
        }
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let whitening = Whitening::new(&[0.9], &Segments::whole(v.len()), 2);
        assert_eq!(whitening.rows(), 6);
        let mut out = vec![0.0; 6];
        whitening.apply(&v, &mut out);
        for (row, t) in (2..8).enumerate() {
            // (v − m) − 0.9 (v₋₁ − m) = e − 0.1 m.
            approx::assert_abs_diff_eq!(out[row], e[t] - 0.1 * mean, epsilon = 1e-12);
        }
    }
}
