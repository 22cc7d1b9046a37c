use approx::assert_abs_diff_eq;
use plant::{Channel, DiscretePlant, Fopdt, TransferMatrix};
use proptest::prelude::*;

#[test]
fn wood_berry_coefficients_match_the_spec_table() {
    let model = TransferMatrix::wood_berry().discretize();
    // (output, input, a, b1, d) from SPEC §2.2.
    let table = [
        (0, 0, 0.941877, 0.743970, 1),
        (0, 1, 0.953497, -0.878908, 3),
        (1, 0, 0.912339, 0.578559, 7),
        (1, 1, 0.932912, -1.301508, 3),
    ];
    for (i, j, a, b1, d) in table {
        let c = model.channel(Channel::new(i, j));
        let section = c.first_order().unwrap();
        assert_abs_diff_eq!(section.a, a, epsilon = 1e-6);
        assert_abs_diff_eq!(section.b1, b1, epsilon = 1e-6);
        assert_abs_diff_eq!(section.b2, 0.0);
        assert_eq!(c.delay, d);
        assert!(!c.fractional);
    }
    assert_eq!(model.max_total_lag(), 8);
}

#[test]
fn step_responses_wait_out_the_dead_time_and_settle_to_the_gain() {
    let matrix = TransferMatrix::wood_berry();
    let longest_tau = 21.0;
    let horizon = (30.0 * longest_tau) as usize + 10;
    let model = matrix.discretize();
    let s = model.step_response(horizon);
    for (channel, fopdt) in matrix.channels() {
        let fopdt = fopdt.as_fopdt().unwrap();
        let (i, j) = (channel.output, channel.input);
        let d = model.channel(Channel::new(i, j)).delay;
        let at = |l: usize| s[(l - 1) * 4 + i * 2 + j];
        for l in 1..=d {
            assert_abs_diff_eq!(at(l), 0.0);
        }
        assert!(at(d + 1).abs() > 0.0, "{channel}: first response at d + 1");
        let settle = d + (30.0 * fopdt.time_constant) as usize;
        assert_abs_diff_eq!(at(settle), fopdt.gain, epsilon = 1e-6 * fopdt.gain.abs());
    }
}

#[test]
fn plant_simulation_reproduces_the_step_response() {
    let model = TransferMatrix::wood_berry().discretize();
    let s = model.step_response(60);
    let mut plant = DiscretePlant::new(model);
    let mut y = [0.0; 2];
    for l in 1..=60 {
        plant.step(&[0.0, 1.0], &mut y).unwrap();
        assert_abs_diff_eq!(y[0], s[(l - 1) * 4 + 1], epsilon = 1e-12);
        assert_abs_diff_eq!(y[1], s[(l - 1) * 4 + 3], epsilon = 1e-12);
    }
}

fn analytic_step(fopdt: &Fopdt, t: f64) -> f64 {
    if t <= fopdt.dead_time {
        0.0
    } else {
        fopdt.gain * (1.0 - (-(t - fopdt.dead_time) / fopdt.time_constant).exp())
    }
}

#[test]
fn fractional_dead_time_matches_the_continuous_response() {
    let fopdt = Fopdt {
        gain: 2.5,
        time_constant: 4.0,
        dead_time: 2.6,
    };
    let matrix = TransferMatrix::new(vec![vec![fopdt]], 1.0).unwrap();
    let model = matrix.discretize();
    let channel = model.channel(Channel::new(0, 0));
    assert_eq!(channel.delay, 2);
    assert!(channel.fractional && channel.first_order().unwrap().b2 != 0.0);
    assert_eq!(model.max_total_lag(), 4);
    let s = model.step_response(40);
    for (l, value) in s.iter().enumerate() {
        let t = (l + 1) as f64;
        assert_abs_diff_eq!(*value, analytic_step(&fopdt, t), epsilon = 1e-12);
    }
}

#[test]
fn dead_time_of_whole_samples_at_a_small_sample_time_is_whole() {
    let fopdt = Fopdt {
        gain: 1.0,
        time_constant: 1.0,
        dead_time: 3.0,
    };
    let model = TransferMatrix::new(vec![vec![fopdt]], 0.1)
        .unwrap()
        .discretize();
    let c = model.channel(Channel::new(0, 0));
    assert_eq!((c.delay, c.fractional), (30, false));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// ZOH is exact for a step: every sample equals the continuous response.
    #[test]
    fn zoh_step_is_exact(
        gain in -20.0..20.0_f64,
        tau in 0.2..30.0_f64,
        dead in 0.0..12.0_f64,
        ts in 0.1..2.0_f64,
    ) {
        let fopdt = Fopdt { gain, time_constant: tau, dead_time: dead };
        let model = TransferMatrix::new(vec![vec![fopdt]], ts).unwrap().discretize();
        for (l, value) in model.step_response(80).iter().enumerate() {
            let t = (l + 1) as f64 * ts;
            prop_assert!((value - analytic_step(&fopdt, t)).abs() < 1e-9 * (1.0 + gain.abs()));
        }
    }
}

/// `1 − e^{−x}` by its Taylor series, exact to f64 for `x ≤ 1e-3`: an independent
/// value for the slow-channel coefficients.
fn one_minus_exp_neg(x: f64) -> f64 {
    let mut term = x;
    let mut sum = 0.0;
    for k in 1..30 {
        sum += term;
        term *= -x / (k + 1) as f64;
    }
    sum
}

#[test]
fn slow_channels_keep_every_digit_of_their_zoh_coefficients() {
    // τ/Ts = 1e6 and 1e9 (the largest allowed): b1 = K (1 − c) and b2 = K (c − a)
    // are differences of numbers within 1e-6 of 1, which lose digits unless computed
    // through expm1.
    for ratio in [1e6, 1e9] {
        let whole = Fopdt {
            gain: 2.0,
            time_constant: ratio,
            dead_time: 3.0,
        }
        .discretize(1.0);
        let delay = whole.delay;
        let whole = *whole.first_order().unwrap();
        assert_eq!(delay, 3);
        let x = 1.0 / ratio;
        let b1 = 2.0 * one_minus_exp_neg(x);
        assert!(
            ((whole.b1 - b1) / b1).abs() < 1e-14,
            "τ/Ts = {ratio}: b1 {} vs {b1}",
            whole.b1
        );
        // θ = 2.25 Ts: f = 0.25, c = e^{−0.75 x}, c − a = c (1 − e^{−0.25 x}).
        let fractional = Fopdt {
            gain: 2.0,
            time_constant: ratio,
            dead_time: 2.25,
        }
        .discretize(1.0);
        assert_eq!(fractional.delay, 2);
        let fractional = *fractional.first_order().unwrap();
        let c = (-0.75 * x).exp();
        let b1 = 2.0 * one_minus_exp_neg(0.75 * x);
        let b2 = 2.0 * c * one_minus_exp_neg(0.25 * x);
        assert!(((fractional.b1 - b1) / b1).abs() < 1e-14, "τ/Ts = {ratio}");
        assert!(
            ((fractional.b2 - b2) / b2).abs() < 1e-14,
            "τ/Ts = {ratio}: b2 {} vs {b2}",
            fractional.b2
        );
    }
}
