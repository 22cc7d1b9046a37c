use approx::assert_abs_diff_eq;
use plant::{Channel, DiscretePlant, Mismatch, PlantError, TransferMatrix, estimated_disturbance};

fn excitation(k: usize, j: usize) -> f64 {
    ((k * (3 + j)) % 17) as f64 / 8.0 - 1.0
}

#[test]
fn without_mismatch_ds_is_the_added_noise() {
    let model = TransferMatrix::wood_berry().discretize();
    let n = 300;
    let inputs: Vec<Vec<f64>> = (0..2)
        .map(|j| (0..n).map(|k| excitation(k, j)).collect())
        .collect();
    let noise: Vec<Vec<f64>> = (0..2)
        .map(|i| (0..n).map(|k| ((k + i) as f64).sin()).collect())
        .collect();
    let mut plant = DiscretePlant::new(model.clone());
    let mut outputs = vec![vec![0.0; n]; 2];
    let mut y = [0.0; 2];
    for k in 0..n {
        plant.output(&mut y).unwrap();
        for i in 0..2 {
            outputs[i][k] = y[i] + noise[i][k];
        }
        plant.advance(&[inputs[0][k], inputs[1][k]]);
    }
    let ds = estimated_disturbance(&model, &inputs, &outputs).unwrap();
    for i in 0..2 {
        for k in 0..n {
            assert_abs_diff_eq!(ds[i][k], noise[i][k], epsilon = 1e-10);
        }
    }
}

#[test]
fn with_mismatch_ds_carries_the_model_error_of_that_output_only() {
    let matrix = TransferMatrix::wood_berry();
    let mut change = Mismatch::none(Channel::new(1, 0));
    change.gain = 1.5;
    let plant_matrix = matrix.with_mismatch(&[change]).unwrap();
    let n = 200;
    let inputs: Vec<Vec<f64>> = (0..2)
        .map(|j| (0..n).map(|k| excitation(k, j)).collect())
        .collect();
    let outputs = plant::simulate(&plant_matrix.discretize(), &inputs).unwrap();
    let ds = estimated_disturbance(&matrix.discretize(), &inputs, &outputs).unwrap();
    // Output 1 is untouched; output 2 carries 0.5 · G21 u1.
    assert!(ds[0].iter().all(|x| x.abs() < 1e-10));
    let half_g21 = {
        let single = TransferMatrix::new(
            vec![vec![plant::Fopdt {
                gain: 0.5 * 6.6,
                time_constant: 10.9,
                dead_time: 7.0,
            }]],
            1.0,
        )
        .unwrap();
        plant::simulate(&single.discretize(), &inputs[..1]).unwrap()
    };
    for k in 0..n {
        assert_abs_diff_eq!(ds[1][k], half_g21[0][k], epsilon = 1e-10);
    }
}

#[test]
fn recorded_series_are_checked() {
    let model = TransferMatrix::wood_berry().discretize();
    let good = vec![vec![0.0; 10]; 2];
    let mut bad = good.clone();
    bad[1][4] = f64::NAN;
    assert!(matches!(
        estimated_disturbance(&model, &bad, &good),
        Err(PlantError::NonFinite { index: 4, ref what, .. }) if what == "input 2"
    ));
    let short = vec![vec![0.0; 9]; 2];
    assert!(matches!(
        estimated_disturbance(&model, &good, &short),
        Err(PlantError::Length {
            expected: 10,
            found: 9,
            ..
        })
    ));
    assert!(matches!(
        estimated_disturbance(&model, &good[..1], &good),
        Err(PlantError::Length {
            expected: 2,
            found: 1,
            ..
        })
    ));
}

/// A plant that has sat at the operating point `u0` long enough to settle, then is
/// recorded while the inputs move about `u0`: from the steady state of `u(0)`, `ds`
/// is the noise plus the outputs' offset, with no start-up ramp. From rest it is not.
#[test]
fn from_the_steady_state_of_the_first_input_ds_has_no_start_up_transient() {
    // Fractional dead times and one absent channel on purpose.
    let matrix = TransferMatrix::new(
        vec![
            vec![
                plant::Fopdt {
                    gain: 1.7,
                    time_constant: 6.0,
                    dead_time: 2.5,
                },
                plant::Fopdt {
                    gain: 0.0,
                    time_constant: 1.0,
                    dead_time: 0.0,
                },
            ],
            vec![
                plant::Fopdt {
                    gain: -0.8,
                    time_constant: 11.0,
                    dead_time: 0.0,
                },
                plant::Fopdt {
                    gain: 2.4,
                    time_constant: 4.0,
                    dead_time: 4.3,
                },
            ],
        ],
        1.0,
    )
    .unwrap();
    let model = matrix.discretize();
    let u0 = [45.0, 85.0];
    let offset = [3.0, -12.0];
    let settle = 2000;
    let n = 300;
    let inputs: Vec<Vec<f64>> = (0..2)
        .map(|j| (0..n).map(|k| u0[j] + excitation(k, j)).collect())
        .collect();
    // Settled at the first recorded input.
    let mut plant = DiscretePlant::new(model.clone());
    for _ in 0..settle {
        plant.advance(&[inputs[0][0], inputs[1][0]]);
    }
    let mut outputs = vec![vec![0.0; n]; 2];
    let mut y = [0.0; 2];
    for k in 0..n {
        plant.output(&mut y).unwrap();
        for i in 0..2 {
            outputs[i][k] = y[i] + offset[i];
        }
        plant.advance(&[inputs[0][k], inputs[1][k]]);
    }
    let steady = plant::estimated_disturbance_from(
        &model,
        &inputs,
        &outputs,
        plant::InitialCondition::SteadyAtFirstInput,
    )
    .unwrap();
    for (series, expected) in steady.iter().zip(offset) {
        for value in series {
            assert_abs_diff_eq!(*value, expected, epsilon = 1e-9);
        }
    }
    // From rest, ŷ ramps up from 0: ds starts at the whole operating point.
    let rest = estimated_disturbance(&model, &inputs, &outputs).unwrap();
    let k_u0 = 1.7 * inputs[0][0];
    assert_abs_diff_eq!(rest[0][0], offset[0] + k_u0, epsilon = 1e-9);
}

#[test]
fn a_plant_set_to_steady_state_stays_there() {
    let model = TransferMatrix::wood_berry().discretize();
    let mut plant = DiscretePlant::new(model);
    let u = [2.0, -1.5];
    plant.set_steady_state(&u).unwrap();
    let expected = [12.8 * 2.0 - 18.9 * -1.5, 6.6 * 2.0 - 19.4 * -1.5];
    let mut y = [0.0; 2];
    for _ in 0..50 {
        plant.step(&u, &mut y).unwrap();
        for i in 0..2 {
            assert_abs_diff_eq!(y[i], expected[i], epsilon = 1e-9);
        }
    }
    assert!(matches!(
        plant.set_steady_state(&[1.0]),
        Err(PlantError::Length { .. })
    ));
}
