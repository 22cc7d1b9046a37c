//! Every channel kind against closed forms: SOPDT (distinct, repeated and complex
//! poles, with a lead), integrating (with and without a lag), step-response curves,
//! blank channels; fractional dead times throughout.

use approx::assert_abs_diff_eq;
use plant::{
    Channel, ChannelModel, DiscretePlant, Fopdt, Integrating, Mismatch, PlantError, Sopdt,
    StepResponse, TransferMatrix,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The continuous step response at `t` time units after the step.
type Oracle = Box<dyn Fn(f64) -> f64>;

/// `K (τ_lead s + 1) / ((τ₁ s + 1)(τ₂ s + 1))`, τ₁ ≠ τ₂, by partial fractions.
fn distinct_lags(gain: f64, lag1: f64, lag2: f64, lead: f64) -> Oracle {
    Box::new(move |t: f64| {
        gain * (1.0
            - (lag1 - lead) / (lag1 - lag2) * (-t / lag1).exp()
            - (lag2 - lead) / (lag2 - lag1) * (-t / lag2).exp())
    })
}

/// `K (τ_lead s + 1) / (τ s + 1)²`.
fn repeated_lag(gain: f64, tau: f64, lead: f64) -> Oracle {
    Box::new(move |t: f64| {
        gain * (1.0 - (1.0 + t / tau) * (-t / tau).exp()
            + lead * t / (tau * tau) * (-t / tau).exp())
    })
}

/// `K (τ_lead s + 1) / (τ² s² + 2ζτ s + 1)`, ζ < 1.
fn underdamped(gain: f64, tau: f64, damping: f64, lead: f64) -> Oracle {
    Box::new(move |t: f64| {
        let root = (1.0 - damping * damping).sqrt();
        let omega = root / tau;
        let decay = (-damping * t / tau).exp();
        gain * (1.0 - decay * ((omega * t).cos() + damping / root * (omega * t).sin()))
            + lead * gain / (tau * root) * decay * (omega * t).sin()
    })
}

/// `k / (s (τ s + 1))` (τ = 0: `k / s`).
fn integrating(slope: f64, tau: f64) -> Oracle {
    Box::new(move |t: f64| {
        if tau == 0.0 {
            slope * t
        } else {
            slope * (t - tau * (1.0 - (-t / tau).exp()))
        }
    })
}

/// The sampled step response `S_l = y(l Ts − θ)` (0 before the dead time is over).
fn sampled(oracle: &Oracle, dead_time: f64, ts: f64, horizon: usize) -> Vec<f64> {
    (1..=horizon)
        .map(|l| {
            let t = l as f64 * ts - dead_time;
            if t <= 0.0 { 0.0 } else { oracle(t) }
        })
        .collect()
}

fn single(channel: impl Into<ChannelModel>, ts: f64) -> TransferMatrix {
    TransferMatrix::new(vec![vec![channel.into()]], ts).expect("valid channel")
}

/// The cases: (name, channel, oracle, dead time, sample time).
fn cases() -> Vec<(&'static str, ChannelModel, Oracle, f64, f64)> {
    vec![
        (
            "sopdt distinct lags, lead, θ = 2.6",
            Sopdt::from_lags(1.7, [5.0, 2.0], 3.0, 2.6).into(),
            distinct_lags(1.7, 5.0, 2.0, 3.0),
            2.6,
            1.0,
        ),
        (
            "sopdt distinct lags, inverse response, θ = 1.25, Ts = 0.5",
            Sopdt::from_lags(-2.0, [1.5, 8.0], -4.0, 1.3).into(),
            distinct_lags(-2.0, 1.5, 8.0, -4.0),
            1.3,
            0.5,
        ),
        (
            "sopdt repeated lag, lead, θ = 0.4",
            Sopdt::from_lags(3.0, [4.0, 4.0], 1.5, 0.4).into(),
            repeated_lag(3.0, 4.0, 1.5),
            0.4,
            1.0,
        ),
        (
            "sopdt underdamped ζ = 0.3, lead, θ = 3.7",
            Sopdt {
                gain: 0.8,
                time_constant: 3.0,
                damping: 0.3,
                lead: 2.0,
                dead_time: 3.7,
            }
            .into(),
            underdamped(0.8, 3.0, 0.3, 2.0),
            3.7,
            1.0,
        ),
        (
            "integrating, no lag, θ = 2.3",
            Integrating {
                slope: 0.05,
                time_constant: 0.0,
                dead_time: 2.3,
            }
            .into(),
            integrating(0.05, 0.0),
            2.3,
            1.0,
        ),
        (
            "integrating with a lag τ = 6, θ = 1.75, Ts = 0.5",
            Integrating {
                slope: -0.2,
                time_constant: 6.0,
                dead_time: 1.75,
            }
            .into(),
            integrating(-0.2, 6.0),
            1.75,
            0.5,
        ),
    ]
}

#[test]
fn every_kind_samples_its_continuous_step_response_exactly() {
    for (name, channel, oracle, dead_time, ts) in cases() {
        let model = single(channel, ts).discretize();
        let horizon = 120;
        let expected = sampled(&oracle, dead_time, ts, horizon);
        let scale = expected.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
        for (l, (value, exact)) in model
            .step_response(horizon)
            .iter()
            .zip(&expected)
            .enumerate()
        {
            assert!(
                (value - exact).abs() <= 1e-12 * scale,
                "{name}: S_{} = {value}, closed form {exact}",
                l + 1
            );
        }
        // The dead time: zero through d, non-zero from d + 1 on.
        let d = model.channel(Channel::new(0, 0)).delay;
        assert_eq!(d, (dead_time / ts).floor() as usize, "{name}");
        let s = model.step_response(d + 1);
        assert!(s[..d].iter().all(|&x| x == 0.0) && s[d] != 0.0, "{name}");
    }
}

#[test]
fn every_kind_simulates_any_input_as_the_superposition_of_its_steps() {
    // Under ZOH, y(k) = Σ_m Δu(m) S(k − m): an oracle for the fractional split of
    // the held input between u(k−d) and u(k−d−1), independent of the recurrence.
    for (name, channel, oracle, dead_time, ts) in cases() {
        let model = single(channel, ts).discretize();
        let samples = 150;
        let s = sampled(&oracle, dead_time, ts, samples);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let u: Vec<f64> = (0..samples).map(|_| rng.random_range(-1.0..1.0)).collect();
        let y = plant::simulate(&model, std::slice::from_ref(&u)).expect("lengths match");
        for k in 1..samples {
            let exact: f64 = (0..k)
                .map(|m| (u[m] - if m == 0 { 0.0 } else { u[m - 1] }) * s[k - m - 1])
                .sum();
            assert!(
                (y[0][k] - exact).abs() < 1e-11,
                "{name}: y({k}) = {}, superposition {exact}",
                y[0][k]
            );
        }
    }
}

/// The first `n` step-response coefficients of `channel` as a curve.
fn curve_of(channel: impl Into<ChannelModel>, ts: f64, n: usize, ramps: bool) -> StepResponse {
    StepResponse {
        coefficients: single(channel, ts).discretize().step_response(n),
        ramps,
    }
}

fn random_inputs(seed: u64, inputs: usize, samples: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..inputs)
        .map(|_| (0..samples).map(|_| rng.random_range(-2.0..2.0)).collect())
        .collect()
}

#[test]
fn a_curve_built_from_a_channels_step_response_simulates_as_that_channel() {
    let fopdt = Fopdt {
        gain: 2.0,
        time_constant: 10.0,
        dead_time: 3.4,
    };
    let lagged = Integrating {
        slope: 0.1,
        time_constant: 4.0,
        dead_time: 2.0,
    };
    // 400 samples: the FOPDT has settled to e^{−40} of its gain, the lag of the
    // integrator to e^{−100}, so the held or ramped tail is the channel's own.
    let cases: [(ChannelModel, bool); 3] = [
        (fopdt.into(), false),
        (lagged.into(), true),
        (Sopdt::from_lags(-1.0, [6.0, 3.0], 2.0, 1.5).into(), false),
    ];
    for (channel, ramps) in cases {
        let parametric = single(channel.clone(), 1.0).discretize();
        let curve = single(curve_of(channel.clone(), 1.0, 400, ramps), 1.0).discretize();
        assert_eq!(
            curve.channel(Channel::new(0, 0)).delay,
            parametric.channel(Channel::new(0, 0)).delay
        );
        assert_eq!(curve.channel(Channel::new(0, 0)).is_integrating(), ramps);
        let u = random_inputs(9, 1, 2000);
        let a = plant::simulate(&parametric, &u).unwrap();
        let b = plant::simulate(&curve, &u).unwrap();
        let scale = a[0].iter().fold(1.0_f64, |m, x| m.max(x.abs()));
        for k in 0..2000 {
            assert!(
                (a[0][k] - b[0][k]).abs() < 1e-12 * scale,
                "{}: y({k}) {} vs {}",
                channel.kind(),
                a[0][k],
                b[0][k]
            );
        }
    }
}

#[test]
fn a_blank_channel_is_exactly_zero_and_a_ramping_curve_goes_on_rising() {
    let matrix = TransferMatrix::new(
        vec![vec![
            ChannelModel::None,
            StepResponse {
                coefficients: vec![0.0, 0.0, 0.5, 1.5, 2.5],
                ramps: true,
            }
            .into(),
        ]],
        1.0,
    )
    .unwrap();
    let model = matrix.discretize();
    assert!(
        model.channel(Channel::new(0, 0)).is_absent()
            && model.channel(Channel::new(0, 0)).total_lag() == 0
    );
    assert_eq!(model.channel(Channel::new(0, 1)).delay, 2);
    assert_eq!(model.nominal_lags().to_rows(), vec![vec![1, 3]]);
    assert!(model.output_integrates(0) && matrix.output_integrates(0));
    let s = model.step_response(8);
    assert_eq!(
        (0..8).map(|l| s[l * 2 + 1]).collect::<Vec<_>>(),
        vec![0.0, 0.0, 0.5, 1.5, 2.5, 3.5, 4.5, 5.5]
    );
    assert!((0..8).all(|l| s[l * 2] == 0.0));
    let mut plant = DiscretePlant::new(model);
    let mut y = [0.0];
    for l in 1..=8 {
        plant.step(&[7.0, 1.0], &mut y).unwrap();
        assert_abs_diff_eq!(y[0], s[(l - 1) * 2 + 1], epsilon = 1e-15);
    }
}

#[test]
fn steady_states_hold_and_an_integrator_starts_its_integral_at_zero() {
    let matrix = TransferMatrix::new(
        vec![vec![
            ChannelModel::from(Sopdt {
                gain: 1.5,
                time_constant: 4.0,
                damping: 0.4,
                lead: 1.0,
                dead_time: 1.5,
            }),
            ChannelModel::from(Integrating {
                slope: 0.5,
                time_constant: 3.0,
                dead_time: 0.5,
            }),
            curve_of(
                Fopdt {
                    gain: -2.0,
                    time_constant: 2.0,
                    dead_time: 1.0,
                },
                1.0,
                60,
                false,
            )
            .into(),
        ]],
        1.0,
    )
    .unwrap();
    let mut plant = DiscretePlant::new(matrix.discretize());
    plant.set_steady_state(&[2.0, 0.0, 1.0]).unwrap();
    let mut y = [0.0];
    for _ in 0..50 {
        plant.step(&[2.0, 0.0, 1.0], &mut y).unwrap();
        assert_abs_diff_eq!(y[0], 1.5 * 2.0 - 2.0, epsilon = 1e-12);
    }
    // With a constant u₂ = 1 the integrator ramps from 0 at its slope × u₂ per time
    // unit, its lag already settled.
    plant.set_steady_state(&[0.0, 1.0, 0.0]).unwrap();
    plant.output(&mut y).unwrap();
    assert_abs_diff_eq!(y[0], 0.0);
    for k in 1..=20 {
        plant.step(&[0.0, 1.0, 0.0], &mut y).unwrap();
        assert_abs_diff_eq!(y[0], 0.5 * k as f64, epsilon = 1e-12);
    }
}

#[test]
fn bad_parameters_name_the_channel_and_the_key() {
    let good = ChannelModel::from(Fopdt {
        gain: 1.0,
        time_constant: 1.0,
        dead_time: 0.0,
    });
    let at_g21 = |bad: ChannelModel| {
        TransferMatrix::new(vec![vec![good.clone()], vec![bad]], 1.0)
            .unwrap_err()
            .to_string()
    };
    let sopdt = Sopdt::from_lags(1.0, [2.0, 3.0], 0.0, 1.0);
    for (bad, key) in [
        (
            Sopdt {
                damping: 0.0,
                ..sopdt
            }
            .into(),
            "damping",
        ),
        (
            Sopdt::from_lags(1.0, [-2.0, 3.0], 0.0, 1.0).into(),
            "time_constant",
        ),
        (
            Sopdt {
                lead: f64::NAN,
                ..sopdt
            }
            .into(),
            "lead",
        ),
        (
            Sopdt {
                dead_time: -1.0,
                ..sopdt
            }
            .into(),
            "dead_time",
        ),
        (
            Integrating {
                slope: f64::INFINITY,
                time_constant: 0.0,
                dead_time: 0.0,
            }
            .into(),
            "slope",
        ),
        (
            Integrating {
                slope: 1.0,
                time_constant: -1.0,
                dead_time: 0.0,
            }
            .into(),
            "time_constant",
        ),
        (
            StepResponse {
                coefficients: vec![],
                ramps: false,
            }
            .into(),
            "coefficients",
        ),
        (
            StepResponse {
                coefficients: vec![0.0, f64::NAN],
                ramps: false,
            }
            .into(),
            "coefficients",
        ),
        (
            StepResponse {
                coefficients: vec![1.0],
                ramps: true,
            }
            .into(),
            "coefficients",
        ),
    ] {
        let message = at_g21(bad);
        assert!(
            message.starts_with("G21 ") && message.contains(key),
            "{message}"
        );
    }
}

#[test]
fn mismatch_acts_on_every_kind() {
    let sopdt = Sopdt::from_lags(2.0, [5.0, 2.0], 1.0, 1.0);
    let ramp = Integrating {
        slope: 0.1,
        time_constant: 0.0,
        dead_time: 1.0,
    };
    let curve = StepResponse {
        coefficients: vec![0.0, 1.0, 2.0, 3.0, 4.0],
        ramps: false,
    };
    let matrix = TransferMatrix::new(
        vec![vec![
            ChannelModel::from(sopdt),
            ramp.into(),
            curve.clone().into(),
        ]],
        1.0,
    )
    .unwrap();
    let change = |input, gain, time_constant, dead_time| Mismatch {
        gain,
        time_constant,
        dead_time,
        ..Mismatch::none(Channel::new(0, input))
    };
    let plant = matrix
        .with_mismatch(&[change(0, 1.5, 2.0, 0.5), change(1, 3.0, 1.0, 2.0)])
        .unwrap();
    assert_eq!(
        plant.channel(Channel::new(0, 0)),
        &ChannelModel::from(Sopdt {
            gain: 3.0,
            time_constant: sopdt.time_constant * 2.0,
            dead_time: 1.5,
            ..sopdt
        })
    );
    assert_eq!(
        plant.channel(Channel::new(0, 1)),
        &ChannelModel::from(Integrating {
            slope: 0.1 * 3.0,
            dead_time: 3.0,
            ..ramp
        })
    );
    // A curve: scaled, stretched (×2: s'(2l) = s(l), linear in between), shifted.
    let scaled = matrix.with_mismatch(&[change(2, 2.0, 1.0, 0.0)]).unwrap();
    let expected = |c: Vec<f64>| {
        ChannelModel::from(StepResponse {
            coefficients: c,
            ramps: false,
        })
    };
    assert_eq!(
        scaled.channel(Channel::new(0, 2)),
        &expected(vec![0.0, 2.0, 4.0, 6.0, 8.0])
    );
    let stretched = matrix.with_mismatch(&[change(2, 1.0, 2.0, 0.0)]).unwrap();
    assert_eq!(
        stretched.channel(Channel::new(0, 2)),
        &expected(vec![0.0, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0])
    );
    let shifted = matrix.with_mismatch(&[change(2, 1.0, 1.0, 2.0)]).unwrap();
    assert_eq!(
        shifted.channel(Channel::new(0, 2)),
        &expected(vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0])
    );
    let earlier = matrix.with_mismatch(&[change(2, 1.0, 1.0, -1.0)]).unwrap();
    assert_eq!(
        earlier.channel(Channel::new(0, 2)),
        &expected(vec![1.0, 2.0, 3.0, 4.0])
    );
    for (bad, key) in [
        (change(2, 1.0, 1.0, 0.5), "dead_time"),
        (change(2, 1.0, 1.0, -2.0), "dead_time"),
        (change(1, 1.0, 2.0, 0.0), "time_constant"),
    ] {
        let err = matrix.with_mismatch(&[bad]).unwrap_err();
        assert!(
            matches!(err, PlantError::InvalidMismatch { field, .. } if field == key),
            "{err}"
        );
        assert!(err.to_string().contains("G1"), "{err}");
    }
    // A blank channel has nothing to change; a missing channel is put in whole.
    let blank = TransferMatrix::new(vec![vec![ChannelModel::None]], 1.0).unwrap();
    assert!(blank.with_mismatch(&[change(0, 2.0, 1.0, 0.0)]).is_err());
    let with = blank
        .with_channel(Channel::new(0, 0), sopdt.into())
        .unwrap();
    assert_eq!(with.channel(Channel::new(0, 0)), &ChannelModel::from(sopdt));
}
