//! The two linear maps of the objective: a channel's response to its input over
//! each segment (through the plant crate's own discretization and recurrence),
//! and the noise model's whitening `H_i⁻¹(q)` of a demeaned series.

use plant::{DiscreteChannel, FirstOrder};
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
    respond_each([(channel, input)], segments, [out]);
}

/// [`respond`] of `N` channel–input pairs in one pass over the samples. Each
/// recurrence is a chain of dependent multiply-adds whose latency, not the
/// arithmetic, sets its speed; `N` independent chains advanced side by side
/// overlap in the processor, so the pass costs little more than one. First-order
/// sections of one delay (the estimator's unit channels at one dead time) run
/// without the dynamics' dispatch and the lag closure; the numbers are those of
/// `N` calls of [`respond`] either way, bit for bit (tested).
pub(crate) fn respond_each<const N: usize>(
    jobs: [(&DiscreteChannel, &[f64]); N],
    segments: &Segments,
    out: [&mut [f64]; N],
) {
    let delay = jobs[0].0.delay;
    let sections = jobs.map(|(c, _)| c.first_order().filter(|_| c.delay == delay));
    if sections.iter().all(Option::is_some) {
        let sections = sections.map(|s| *s.expect("checked: every job is first order"));
        respond_first_order(jobs, sections, delay, segments, out);
    } else {
        respond_any(jobs, segments, out);
    }
}

/// [`respond_each`] of any channels, through [`DiscreteChannel::advance`].
fn respond_any<const N: usize>(
    jobs: [(&DiscreteChannel, &[f64]); N],
    segments: &Segments,
    out: [&mut [f64]; N],
) {
    let mut internal: [Vec<f64>; N] = std::array::from_fn(|j| vec![0.0; jobs[j].0.internal_len()]);
    for range in segments.ranges() {
        if range.is_empty() {
            continue;
        }
        let inputs: [&[f64]; N] = std::array::from_fn(|j| &jobs[j].1[range.clone()]);
        let first: [f64; N] = std::array::from_fn(|j| inputs[j][0]);
        let mut x: [f64; N] =
            std::array::from_fn(|j| jobs[j].0.steady_state(first[j], &mut internal[j]));
        for j in 0..N {
            out[j][range.start] = x[j];
        }
        for k in 0..range.len() - 1 {
            for j in 0..N {
                let (u, first) = (inputs[j], first[j]);
                jobs[j].0.advance(&mut x[j], &mut internal[j], |lag| {
                    if lag <= k { u[k - lag] } else { first }
                });
                out[j][range.start + k + 1] = x[j];
            }
        }
    }
}

/// [`respond_each`] of first-order sections behind one delay `d`:
/// `x(k+1) = a x(k) + b1 u(k−d) + b2 u(k−d−1)` ([`plant::FirstOrder::next`]),
/// the first `d + 1` steps reading the segment's first input for the samples
/// before it, the rest straight from the slice.
fn respond_first_order<const N: usize>(
    jobs: [(&DiscreteChannel, &[f64]); N],
    sections: [FirstOrder; N],
    delay: usize,
    segments: &Segments,
    mut out: [&mut [f64]; N],
) {
    for range in segments.ranges() {
        let len = range.len();
        if len == 0 {
            continue;
        }
        let inputs: [&[f64]; N] = std::array::from_fn(|j| &jobs[j].1[range.clone()]);
        let first: [f64; N] = std::array::from_fn(|j| inputs[j][0]);
        let mut x: [f64; N] = std::array::from_fn(|j| jobs[j].0.steady_state(first[j], &mut []));
        let outs = out.each_mut().map(|o| &mut o[range.clone()]);
        for j in 0..N {
            outs[j][0] = x[j];
        }
        // Steps k = 0 … min(d, len − 2): u(k − d − 1) lies before the segment.
        let head = (delay + 1).min(len - 1);
        for k in 0..head {
            for j in 0..N {
                let u = inputs[j];
                let past = |lag: usize| if lag <= k { u[k - lag] } else { first[j] };
                x[j] = sections[j].next(x[j], past(delay), past(delay + 1));
                outs[j][k + 1] = x[j];
            }
        }
        // Steps k = d + 1 … len − 2: both lags inside; i = k − d − 1.
        let body = (len - 1).saturating_sub(delay + 1);
        let older: [&[f64]; N] = std::array::from_fn(|j| &inputs[j][..body]);
        let delayed: [&[f64]; N] = std::array::from_fn(|j| &inputs[j][1..=body]);
        let written: [&mut [f64]; N] = outs.map(|o| &mut o[len - body..]);
        for i in 0..body {
            for j in 0..N {
                x[j] = sections[j].next(x[j], delayed[j][i], older[j][i]);
                written[j][i] = x[j];
            }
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
            let mean = sum(&response[range.clone()]) / range.len() as f64;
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

/// `Σ x`, in four running sums: one serial sum is a chain of dependent adds
/// as long as the series, four independent ones run side by side.
fn sum(x: &[f64]) -> f64 {
    let mut lanes = [0.0; 4];
    let chunks = x.chunks_exact(4);
    let tail: f64 = chunks.remainder().iter().sum();
    for chunk in chunks {
        for (lane, v) in lanes.iter_mut().zip(chunk) {
            *lane += v;
        }
    }
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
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
    fn the_first_order_pass_gives_the_bits_of_the_general_recurrence() {
        // Fractional and whole dead times, segments shorter than the delay, one
        // sample long and long: the fast pass against `advance` through its
        // closure, to the last bit.
        let input: Vec<f64> = (0..400)
            .map(|t| ((t * 7919) % 23) as f64 * 0.37 - 4.0)
            .collect();
        let other: Vec<f64> = input.iter().map(|v| v.sin()).collect();
        let segments = Segments::new(vec![0..1, 3..6, 8..15, 20..400], 400).unwrap();
        for dead_time in [0.0, 0.4, 3.0, 5.75, 12.0] {
            let channel = |gain, time_constant| {
                Fopdt {
                    gain,
                    time_constant,
                    dead_time,
                }
                .discretize(1.0)
            };
            let (a, b, c) = (channel(1.0, 7.0), channel(-2.5, 0.3), channel(1.0, 70.0));
            let jobs = [(&a, &input[..]), (&b, &other[..]), (&c, &input[..])];
            let mut fast = [
                vec![f64::NAN; 400],
                vec![f64::NAN; 400],
                vec![f64::NAN; 400],
            ];
            let mut general = fast.clone();
            let [f0, f1, f2] = &mut fast;
            respond_each(jobs, &segments, [f0, f1, f2]);
            let [g0, g1, g2] = &mut general;
            respond_any(jobs, &segments, [g0, g1, g2]);
            for (f, g) in fast.iter().zip(&general) {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(f), bits(g), "dead time {dead_time}");
            }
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
