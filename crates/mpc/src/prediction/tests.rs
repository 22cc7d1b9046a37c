//! The internal model against the plant, the dynamic matrix and a simulated copy.

use super::*;
use plant::{ChannelModel, DiscretePlant, Fopdt, Integrating, Sopdt, StepResponse, TransferMatrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn fractional_model() -> DiscreteModel {
    let channel = |gain, time_constant, dead_time| Fopdt {
        gain,
        time_constant,
        dead_time,
    };
    TransferMatrix::new(
        vec![
            vec![channel(2.0, 5.0, 1.5), channel(-1.0, 3.0, 0.0)],
            vec![Fopdt::ABSENT, channel(0.5, 8.0, 4.25)],
            vec![channel(1.5, 2.0, 2.0), channel(0.7, 1.0, 0.3)],
        ],
        1.0,
    )
    .expect("valid model")
    .discretize()
}

/// Every kind in one 3 × 3: SOPDT (underdamped, with a lead, fractional dead
/// time), integrating with and without a lag, curves that settle and ramp (one
/// longer than the horizon), blank channels.
fn mixed_model() -> DiscreteModel {
    let curve = |coefficients: Vec<f64>, ramps| {
        ChannelModel::from(StepResponse {
            coefficients,
            ramps,
        })
    };
    let long: Vec<f64> = (1..=45)
        .map(|l| {
            if l < 3 {
                0.0
            } else {
                1.0 - (-(l as f64 - 2.0) / 9.0).exp()
            }
        })
        .collect();
    TransferMatrix::new(
        vec![
            vec![
                ChannelModel::from(Sopdt {
                    gain: 1.5,
                    time_constant: 3.0,
                    damping: 0.5,
                    lead: 1.0,
                    dead_time: 1.4,
                }),
                curve(long, false),
                ChannelModel::None,
            ],
            vec![
                ChannelModel::from(Integrating {
                    slope: 0.1,
                    time_constant: 0.0,
                    dead_time: 2.5,
                }),
                curve(vec![0.0, 0.2, 0.5, 0.9, 1.4], true),
                ChannelModel::from(Sopdt::from_lags(-0.8, [4.0, 2.0], 0.0, 3.0)),
            ],
            vec![
                ChannelModel::None,
                ChannelModel::from(Integrating {
                    slope: -0.05,
                    time_constant: 2.0,
                    dead_time: 0.7,
                }),
                ChannelModel::from(Fopdt {
                    gain: 0.7,
                    time_constant: 1.0,
                    dead_time: 0.3,
                }),
            ],
        ],
        1.0,
    )
    .expect("valid model")
    .discretize()
}

#[test]
fn state_length_without_a_predictor_matches_the_predictor() {
    for model in [
        TransferMatrix::wood_berry().discretize(),
        fractional_model(),
        mixed_model(),
    ] {
        let predictor = Predictor::new(&model, 12);
        assert_eq!(state_len(&model), predictor.state_len());
        let basis = predictor.free_response_basis();
        assert_eq!(basis.len(), state_len(&model));
        assert!(
            basis
                .iter()
                .all(|column| column.len() == 12 * model.outputs())
        );
    }
    // Wood-Berry: 2 · 2 channel states + 2 inputs · (longest delay 7 + 2).
    let wood_berry = TransferMatrix::wood_berry().discretize();
    assert_eq!(longest_delay(&wood_berry), 7);
    assert_eq!(state_len(&wood_berry), 4 + 2 * 9);
}

#[test]
fn model_output_is_bit_identical_to_discrete_plant() {
    for model in [
        TransferMatrix::wood_berry().discretize(),
        fractional_model(),
    ] {
        let mut predictor = Predictor::new(&model, 30);
        let mut plant = DiscretePlant::new(model.clone());
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut ours = vec![0.0; model.outputs()];
        let mut theirs = vec![0.0; model.outputs()];
        let mut u = vec![0.0; model.inputs()];
        for _ in 0..200 {
            predictor.output(&mut ours);
            plant.output(&mut theirs).expect("lengths match");
            for (a, b) in ours.iter().zip(&theirs) {
                assert_eq!(a.to_bits(), b.to_bits());
            }
            for uj in &mut u {
                *uj = rng.random_range(-3.0..3.0);
            }
            predictor.advance(&u);
            plant.advance(&u);
        }
    }
}

#[test]
fn with_curves_the_model_output_is_the_plants_to_round_off() {
    // The plant runs a curve as an FIR on the input history, the predictor as a
    // DMC prediction vector: the same numbers by different sums.
    let model = mixed_model();
    let mut predictor = Predictor::new(&model, 30);
    let mut plant = DiscretePlant::new(model.clone());
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut ours, mut theirs) = (vec![0.0; 3], vec![0.0; 3]);
    let mut u = vec![0.0; 3];
    for _ in 0..400 {
        predictor.output(&mut ours);
        plant.output(&mut theirs).expect("lengths match");
        for (a, b) in ours.iter().zip(&theirs) {
            approx::assert_abs_diff_eq!(a, b, epsilon = 1e-11 * (1.0 + b.abs()));
        }
        for uj in &mut u {
            *uj = rng.random_range(-3.0..3.0);
        }
        predictor.advance(&u);
        plant.advance(&u);
    }
}

#[test]
fn the_curves_gradient_sums_equal_the_product_with_the_dynamic_matrix() {
    // g_mj = 2 Σ_i q_i Σ_{l=m+1}^{P} s_ij(l − m) W_i(l), computed directly from the
    // prediction vector, against the recursion kept by `advance`.
    let model = mixed_model();
    let (outputs, inputs, horizon) = (3, 3, 30);
    let weights = [1.0, 0.5, 2.0];
    let steps = model.step_response(horizon);
    let mut predictor = Predictor::new(&model, horizon);
    assert!(predictor.has_curves());
    // Weights changed after a few steps: the sums are rebuilt from W.
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    for _ in 0..7 {
        let u: Vec<f64> = (0..inputs).map(|_| rng.random_range(-3.0..3.0)).collect();
        predictor.advance(&u);
    }
    predictor.set_weights(&weights);
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut u = vec![0.0; inputs];
    for _ in 0..200 {
        for uj in &mut u {
            *uj = rng.random_range(-3.0..3.0);
        }
        predictor.advance(&u);
        let mut w = vec![0.0; outputs * horizon];
        predictor.add_curve_response(&mut w);
        let mut ours = vec![0.0; inputs * horizon];
        predictor.add_curve_gradient(&mut ours);
        for m in 0..horizon {
            for j in 0..inputs {
                let direct: f64 = (0..outputs)
                    .map(|i| {
                        // Only the curve channels: G12 and G22 of the mixed model.
                        let curve = matches!(
                            model.channel(Channel::new(i, j)).dynamics,
                            plant::Dynamics::StepResponse(_)
                        );
                        let s = |l: usize| {
                            if curve {
                                steps[(l - 1) * outputs * inputs + i * inputs + j]
                            } else {
                                0.0
                            }
                        };
                        2.0 * weights[i]
                            * (m + 1..=horizon)
                                .map(|l| s(l - m) * w[(l - 1) * outputs + i])
                                .sum::<f64>()
                    })
                    .sum();
                approx::assert_abs_diff_eq!(
                    ours[m * inputs + j],
                    direct,
                    epsilon = 1e-10 * (1.0 + direct.abs())
                );
            }
        }
    }
}

#[test]
fn free_response_equals_simulating_a_copy_with_the_input_held() {
    for model in [
        TransferMatrix::wood_berry().discretize(),
        fractional_model(),
        mixed_model(),
    ] {
        let (outputs, inputs) = (model.outputs(), model.inputs());
        let horizon = 30;
        let mut predictor = Predictor::new(&model, 30);
        let mut plant = DiscretePlant::new(model.clone());
        let mut scratch = DiscretePlant::new(model.clone());
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut u = vec![0.0; inputs];
        let mut y = vec![0.0; outputs];
        for _ in 0..40 {
            for uj in &mut u {
                *uj = rng.random_range(-3.0..3.0);
            }
            predictor.advance(&u);
            plant.advance(&u);

            let mut response = vec![0.0; outputs * horizon];
            predictor.add_free_response(&mut response);
            scratch.copy_state_from(&plant);
            for l in 1..=horizon {
                scratch.step(&u, &mut y).expect("lengths match");
                for i in 0..outputs {
                    approx::assert_abs_diff_eq!(
                        response[(l - 1) * outputs + i],
                        y[i],
                        epsilon = 1e-11 * (1.0 + y[i].abs())
                    );
                }
            }
            for (j, &uj) in u.iter().enumerate() {
                approx::assert_abs_diff_eq!(predictor.last_input(j), uj);
            }
            // The same response from the linear map of the state.
            // The same response from the linear map of the state (plus the
            // curves' prediction vector, which is not in the state).
            let basis = predictor.free_response_basis();
            let mut state = vec![0.0; predictor.state_len()];
            predictor.write_state(&mut state);
            let mut curves = vec![0.0; outputs * horizon];
            predictor.add_curve_response(&mut curves);
            for (row, value) in response.iter().enumerate() {
                let mapped: f64 = curves[row]
                    + basis
                        .iter()
                        .zip(&state)
                        .map(|(col, z)| col[row] * z)
                        .sum::<f64>();
                approx::assert_abs_diff_eq!(mapped, value, epsilon = 1e-11 * (1.0 + value.abs()));
            }
        }
    }
}
