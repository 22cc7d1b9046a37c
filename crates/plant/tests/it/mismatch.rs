use plant::{Channel, Fopdt, Mismatch, PlantError, TransferMatrix};

#[test]
fn mismatch_changes_exactly_the_named_channels() {
    let model = TransferMatrix::wood_berry();
    let mut g12 = Mismatch::none(Channel::new(0, 1));
    g12.gain = 1.5;
    let mut g21 = Mismatch::none(Channel::new(1, 0));
    g21.time_constant = 2.0;
    g21.dead_time = 0.5;
    let plant = model.with_mismatch(&[g12, g21]).unwrap();
    for (channel, nominal) in model.channels() {
        let changed = plant.channel(channel).as_fopdt().unwrap();
        let nominal = nominal.as_fopdt().unwrap();
        match (channel.output, channel.input) {
            (0, 1) => assert_eq!(
                *changed,
                Fopdt {
                    gain: nominal.gain * 1.5,
                    ..*nominal
                }
            ),
            (1, 0) => assert_eq!(
                *changed,
                Fopdt {
                    time_constant: nominal.time_constant * 2.0,
                    dead_time: nominal.dead_time + 0.5,
                    ..*nominal
                }
            ),
            _ => assert_eq!(changed, nominal, "{channel} must be untouched"),
        }
    }
    // The model itself is not modified.
    assert_eq!(model, TransferMatrix::wood_berry());
}

#[test]
fn bad_mismatches_name_the_channel_and_field() {
    let model = TransferMatrix::wood_berry();
    let out_of_range = Mismatch::none(Channel::new(2, 0));
    let err = model.with_mismatch(&[out_of_range]).unwrap_err();
    assert!(matches!(err, PlantError::MismatchOutOfRange { .. }));
    assert!(err.to_string().contains("G31"), "{err}");

    let mut bad_tau = Mismatch::none(Channel::new(1, 0));
    bad_tau.time_constant = 0.0;
    let err = model.with_mismatch(&[bad_tau]).unwrap_err();
    assert!(err.to_string().contains("G21") && err.to_string().contains("time_constant"));

    let mut negative_delay = Mismatch::none(Channel::new(0, 0));
    negative_delay.dead_time = -2.0;
    let err = model.with_mismatch(&[negative_delay]).unwrap_err();
    assert!(
        matches!(
            err,
            PlantError::InvalidChannel {
                field: "dead_time",
                ..
            }
        ),
        "{err}"
    );

    let absent = TransferMatrix::new(
        vec![vec![
            Fopdt::ABSENT,
            Fopdt {
                gain: 1.0,
                time_constant: 1.0,
                dead_time: 0.0,
            },
        ]],
        1.0,
    )
    .unwrap();
    let err = absent
        .with_mismatch(&[Mismatch::none(Channel::new(0, 0))])
        .unwrap_err();
    assert!(err.to_string().contains("G11"), "{err}");
}
