use plant::{Channel, DiscretePlant, Fopdt, PlantError, TransferMatrix};

fn one(gain: f64, time_constant: f64, dead_time: f64) -> Result<TransferMatrix, PlantError> {
    let ok = Fopdt {
        gain: 1.0,
        time_constant: 1.0,
        dead_time: 0.0,
    };
    let bad = Fopdt {
        gain,
        time_constant,
        dead_time,
    };
    // The bad channel sits at output 2, input 1: G21.
    TransferMatrix::new(vec![vec![ok, ok], vec![bad, ok]], 1.0)
}

fn assert_names(result: Result<TransferMatrix, PlantError>, field: &str) {
    let err = result.unwrap_err();
    let text = err.to_string();
    assert!(text.contains("G21") && text.contains(field), "{text}");
}

#[test]
fn bad_channel_parameters_name_field_and_channel() {
    assert_names(one(f64::NAN, 1.0, 0.0), "gain");
    assert_names(one(f64::INFINITY, 1.0, 0.0), "gain");
    assert_names(one(1.0, -1.0, 0.0), "time_constant");
    assert_names(one(1.0, 0.0, 0.0), "time_constant");
    assert_names(one(1.0, f64::NAN, 0.0), "time_constant");
    assert_names(one(1.0, 1.0, -0.5), "dead_time");
    assert_names(one(1.0, 1.0, f64::INFINITY), "dead_time");
    // An absent channel may have a zero time constant.
    assert!(one(0.0, 0.0, 0.0).is_ok());
}

#[test]
fn bad_shapes_are_errors() {
    let g = vec![vec![1.0, 2.0], vec![3.0, 4.0]];
    let ragged = vec![vec![1.0, 2.0], vec![3.0]];
    let err = TransferMatrix::from_parameters(&ragged, &g, &g, 1.0).unwrap_err();
    assert_eq!(
        err,
        PlantError::RaggedMatrix {
            field: "gain",
            row: 2,
            expected: 2,
            found: 1
        }
    );
    let err = TransferMatrix::from_parameters(&g, &g[..1], &g, 1.0).unwrap_err();
    assert!(matches!(
        err,
        PlantError::ShapeMismatch {
            field: "time_constant",
            rows: 1,
            ..
        }
    ));
    let err = TransferMatrix::from_parameters(&[], &[], &[], 1.0).unwrap_err();
    assert_eq!(err, PlantError::EmptyMatrix { field: "gain" });
    let err = TransferMatrix::from_parameters(&[vec![]], &[vec![]], &[vec![]], 1.0).unwrap_err();
    assert_eq!(err, PlantError::EmptyMatrix { field: "gain" });
    for ts in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            TransferMatrix::from_parameters(&g, &g, &g, ts),
            Err(PlantError::InvalidSampleTime { .. })
        ));
    }
}

#[test]
fn wrong_signal_lengths_are_errors() {
    let mut plant = DiscretePlant::new(TransferMatrix::wood_berry().discretize());
    let mut y = [0.0; 2];
    let err = plant.step(&[1.0], &mut y).unwrap_err();
    assert_eq!(
        err,
        PlantError::Length {
            what: "u".into(),
            expected: 2,
            found: 1
        }
    );
    let mut y3 = [0.0; 3];
    assert!(matches!(
        plant.step(&[1.0, 0.0], &mut y3),
        Err(PlantError::Length { .. })
    ));
    assert!(matches!(
        plant.output(&mut y3),
        Err(PlantError::Length { .. })
    ));
}

#[test]
fn dead_times_longer_than_a_delay_line_can_hold_are_refused() {
    let err = one(1.0, 1.0, 2e6).unwrap_err();
    assert!(matches!(
        err,
        PlantError::InvalidChannel {
            field: "dead_time",
            ..
        }
    ));
    assert!(err.to_string().contains("G21"), "{err}");
    // A long but reasonable dead time is fine.
    assert!(one(1.0, 1.0, 5000.0).is_ok());
}

#[test]
fn a_sample_time_too_small_for_the_time_constant_is_refused() {
    let fopdt = Fopdt {
        gain: 1.0,
        time_constant: 5.0,
        dead_time: 0.0,
    };
    let err = TransferMatrix::new(vec![vec![fopdt]], 1e-17).unwrap_err();
    assert!(
        matches!(
            err,
            PlantError::InvalidChannel {
                field: "time_constant",
                ..
            }
        ),
        "{err}"
    );
    let err = TransferMatrix::new(vec![vec![fopdt]], 1e-300).unwrap_err();
    assert!(err.to_string().contains("G11"), "{err}");
    // The discretized channel of an accepted model is never mistaken for absent.
    let model = TransferMatrix::new(vec![vec![fopdt]], 1e-6)
        .unwrap()
        .discretize();
    assert!(!model.channel(Channel::new(0, 0)).is_absent());
}
