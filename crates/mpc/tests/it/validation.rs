//! Settings validation and bad measurements: typed errors naming the field.

use mpc::{Mpc, MpcError, MpcSettings};
use plant::{DiscreteModel, Fopdt, TransferMatrix};

fn wood_berry() -> DiscreteModel {
    TransferMatrix::wood_berry().discretize()
}

/// Checks that `change` applied to the paper settings is refused by both `validate`
/// and `Mpc::new`, naming `field`; returns the error for further checks.
fn refused(field: &str, change: impl FnOnce(&mut MpcSettings)) -> MpcError {
    let model = wood_berry();
    let mut settings = MpcSettings::paper(mpc::Size {
        outputs: 2,
        inputs: 2,
    });
    change(&mut settings);
    let error = settings.validate(&model).expect_err("invalid settings");
    assert_eq!(error.field(), Some(field), "{error}");
    assert!(error.to_string().contains(field), "{error}");
    let from_new = Mpc::new(&model, settings).expect_err("invalid settings");
    assert_eq!(from_new.to_string(), error.to_string());
    error
}

#[test]
fn the_paper_settings_sized_by_the_model_are_valid() {
    let settings = MpcSettings::for_model(&wood_berry());
    assert_eq!(
        settings,
        MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2
        })
    );
    let channel = plant::Fopdt {
        gain: 2.0,
        time_constant: 5.0,
        dead_time: 1.0,
    };
    let siso = TransferMatrix::new(vec![vec![channel]], 1.0)
        .expect("a valid plant")
        .discretize();
    let one = MpcSettings::for_model(&siso);
    assert_eq!((one.output_weight.len(), one.move_weight.len()), (1, 1));
    one.validate(&siso).expect("valid for the SISO plant");
    assert_eq!(settings.prediction_horizon, 100);
    assert_eq!(settings.control_horizon, 10);
    settings
        .validate(&wood_berry())
        .expect("paper settings are valid");
    // Shortest legal horizon: Wood-Berry's longest total lag is 8 (G21, d = 7).
    let short = MpcSettings {
        prediction_horizon: 9,
        control_horizon: 9,
        ..settings
    };
    short.validate(&wood_berry()).expect("P = 9 > 8");
}

#[test]
fn bad_horizons_are_refused() {
    refused("control_horizon", |s| s.control_horizon = 0);
    refused("prediction_horizon", |s| s.prediction_horizon = 9);
    let error = refused("prediction_horizon", |s| {
        s.prediction_horizon = 8;
        s.control_horizon = 8;
    });
    assert!(error.to_string().contains("lag"), "{error}");
    // Horizons too large for dense matrices are refused before anything is built.
    let error = refused("prediction_horizon", |s| {
        s.prediction_horizon = 1_000_000_000
    });
    assert!(error.to_string().contains("memory"), "{error}");
    refused("control_horizon", |s| {
        s.prediction_horizon = 5_000;
        s.control_horizon = 1_001;
    });
    // Θ of 2·50 000 × 2·500 = 1e8 entries is too large although each horizon alone fits.
    let error = refused("control_horizon", |s| {
        s.prediction_horizon = 50_000;
        s.control_horizon = 500;
    });
    assert!(error.to_string().contains("dynamic matrix"), "{error}");
    let mut largest = MpcSettings::paper(mpc::Size {
        outputs: 2,
        inputs: 2,
    });
    largest.prediction_horizon = mpc::MAX_PREDICTED_VALUES / 2;
    largest
        .validate(&wood_berry())
        .expect("the largest accepted horizon");
}

#[test]
fn bad_weights_are_refused_with_the_entry_named() {
    let error = refused("output_weight", |s| s.output_weight[1] = -1.0);
    assert!(error.to_string().contains("output 2"), "{error}");
    let error = refused("move_weight", |s| s.move_weight[0] = -0.1);
    assert!(error.to_string().contains("input 1"), "{error}");
    refused("move_weight", |s| s.move_weight[1] = f64::NAN);
    let error = refused("output_weight", |s| s.output_weight = vec![0.0, 0.0]);
    assert!(
        matches!(error, MpcError::NoOutputWeighted { .. }),
        "{error}"
    );
    refused("setpoint", |s| s.setpoint[0] = f64::INFINITY);
}

#[test]
fn bad_bounds_are_refused_with_the_input_named() {
    let error = refused("u_min", |s| {
        s.u_min = vec![None, Some(1.0)];
        s.u_max = vec![None, Some(0.5)];
    });
    assert!(error.to_string().contains("input 2"), "{error}");
    let error = refused("du_max", |s| s.du_max = vec![Some(0.0), None]);
    assert!(error.to_string().contains("input 1"), "{error}");
    refused("du_max", |s| s.du_max = vec![None, Some(-1.0)]);
    refused("u_max", |s| s.u_max = vec![Some(f64::INFINITY), None]);
    // Equal bounds pin the input: legal.
    let mut pinned = MpcSettings::paper(mpc::Size {
        outputs: 2,
        inputs: 2,
    });
    pinned.u_min = vec![Some(0.0), None];
    pinned.u_max = vec![Some(0.0), None];
    pinned
        .validate(&wood_berry())
        .expect("u_min = u_max is allowed");
}

#[test]
fn dimension_mismatches_are_refused() {
    for (field, change) in [
        (
            "output_weight",
            (|s: &mut MpcSettings| s.output_weight = vec![1.0; 3]) as fn(&mut _),
        ),
        ("move_weight", |s| s.move_weight = vec![1.0]),
        ("setpoint", |s| s.setpoint = Vec::new()),
        ("u_min", |s| s.u_min = vec![Some(0.0)]),
        ("u_max", |s| s.u_max = vec![None, None, None]),
        ("du_max", |s| s.du_max = vec![Some(1.0)]),
    ] {
        let error = refused(field, change);
        assert!(matches!(error, MpcError::Dimension { .. }), "{error}");
    }
}

#[test]
fn an_input_nothing_weighted_sees_needs_a_move_weight() {
    // Input 2 reaches only output 2, which is not weighted.
    let channel = |gain, time_constant, dead_time| Fopdt {
        gain,
        time_constant,
        dead_time,
    };
    let model = TransferMatrix::new(
        vec![
            vec![channel(1.0, 5.0, 1.0), Fopdt::ABSENT],
            vec![channel(0.5, 4.0, 0.0), channel(2.0, 3.0, 2.0)],
        ],
        1.0,
    )
    .expect("valid model")
    .discretize();
    let settings = MpcSettings {
        output_weight: vec![1.0, 0.0],
        move_weight: vec![1.0, 0.0],
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    settings.validate(&model).expect("each field is in range");
    let error = Mpc::new(&model, settings.clone()).expect_err("H is singular");
    assert!(matches!(error, MpcError::SingularHessian { .. }), "{error}");
    assert_eq!(error.field(), Some("move_weight"));
    let weighted = MpcSettings {
        move_weight: vec![1.0, 0.1],
        ..settings
    };
    Mpc::new(&model, weighted).expect("a move weight makes H definite");
}

#[test]
fn bad_measurements_are_errors_and_change_nothing() {
    let mut mpc = Mpc::new(
        &wood_berry(),
        MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        }),
    )
    .expect("valid");
    let error = mpc.step(&[1.0]).expect_err("one entry short");
    assert_eq!(
        error,
        MpcError::Length {
            what: "y",
            expected: 2,
            found: 1
        }
    );
    let error = mpc.step(&[0.0, f64::NAN]).expect_err("NaN");
    assert!(
        matches!(
            error,
            MpcError::NonFinite {
                what: "y",
                index: 2,
                ..
            }
        ),
        "{error}"
    );
    assert_eq!(mpc.counters(), mpc::Counters::default());
    assert!(mpc.input().iter().all(|u| u.abs() < 1e-300));
    assert!(mpc.set_setpoint(&[1.0, 2.0, 3.0]).is_err());
}

#[test]
fn horizons_cannot_change_on_a_running_controller() {
    let mut mpc = Mpc::new(
        &wood_berry(),
        MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        }),
    )
    .expect("valid");
    let error = mpc
        .update_settings(MpcSettings {
            control_horizon: 5,
            ..MpcSettings::paper(mpc::Size {
                outputs: 2,
                inputs: 2,
            })
        })
        .expect_err("init-only");
    assert_eq!(error.field(), Some("control_horizon"));
    let error = mpc
        .update_settings(MpcSettings {
            move_weight: vec![-1.0, 1.0],
            ..MpcSettings::paper(mpc::Size {
                outputs: 2,
                inputs: 2,
            })
        })
        .expect_err("negative weight");
    assert_eq!(error.field(), Some("move_weight"));
    assert_eq!(
        mpc.settings(),
        &MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2
        })
    );
}

/// A 2 × 2 model whose channel (1, 2) has a dead time of `delay` samples.
fn long_delay_model(delay: f64) -> DiscreteModel {
    let channel = |gain, dead_time| Fopdt {
        gain,
        time_constant: 5.0,
        dead_time,
    };
    TransferMatrix::new(
        vec![
            vec![channel(1.0, 1.0), channel(0.5, delay)],
            vec![channel(-0.5, 2.0), channel(1.0, 1.0)],
        ],
        1.0,
    )
    .expect("valid model")
    .discretize()
}

#[test]
fn a_free_response_map_too_large_for_memory_is_refused() {
    // d = 20000 samples and P = 20005: P · n_y = 40010 passes MAX_PREDICTED_VALUES,
    // but F would be 40010 × (4 + 2 · 20002 + 2) = 1.6e9 entries (12.8 GB).
    let model = long_delay_model(20_000.0);
    let settings = MpcSettings {
        prediction_horizon: 20_005,
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    assert!(settings.prediction_horizon * model.outputs() <= mpc::MAX_PREDICTED_VALUES);
    let error = settings.validate(&model).expect_err("F is too large");
    assert_eq!(error.field(), Some("prediction_horizon"), "{error}");
    let text = error.to_string();
    for part in [
        "prediction_horizon = 20005",
        "d_max = 20000",
        "n_z",
        "40010",
        "memory",
    ] {
        assert!(text.contains(part), "{part:?} missing from {text}");
    }
    // Mpc::new refuses it the same way, before building anything.
    let from_new = Mpc::new(&model, settings).expect_err("F is too large");
    assert_eq!(from_new.to_string(), text);
    // No horizon fits this model: the message says so.
    assert!(text.contains("no horizon fits"), "{text}");

    // The paper's Wood-Berry controller is far below the cap:
    // F is 200 × (4 + 2 · 9 + 2) = 4800 entries.
    MpcSettings::paper(mpc::Size {
        outputs: 2,
        inputs: 2,
    })
    .validate(&wood_berry())
    .expect("Wood-Berry with P = 100");
}

#[test]
fn the_free_response_cap_is_exactly_the_allocated_size() {
    // d = 100: n_z = 4 + 2 · 102 + 2 = 210, so F has 2 P · 210 entries and the
    // largest accepted P is MAX_FREE_RESPONSE_ENTRIES / 420.
    let model = long_delay_model(100.0);
    let largest = mpc::MAX_FREE_RESPONSE_ENTRIES / (2 * 210);
    let accepted = MpcSettings {
        prediction_horizon: largest,
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    accepted.validate(&model).expect("at the cap");
    let refused = MpcSettings {
        prediction_horizon: largest + 1,
        ..accepted
    };
    let error = refused.validate(&model).expect_err("one past the cap");
    assert_eq!(error.field(), Some("prediction_horizon"), "{error}");
    assert!(
        error.to_string().contains(&format!("at most {largest}")),
        "{error}"
    );
    assert!(!error.to_string().contains("no horizon fits"), "{error}");
}

#[test]
fn state_maps_too_large_for_memory_are_refused_on_the_control_horizon() {
    // 1 output, 2000 inputs, longest delay 97: n_z = 2000 + 2000 · 99 + 1 = 200001.
    // With P = 99 (the total lag is 98), F (99 × n_z = 19.8e6 entries) fits; G F (2000 M × n_z) does not, even at M = 1.
    let inputs = 2_000;
    let row: Vec<Fopdt> = (0..inputs)
        .map(|j| Fopdt {
            gain: 1.0,
            time_constant: 3.0,
            dead_time: if j == 0 { 97.0 } else { 1.0 },
        })
        .collect();
    let model = TransferMatrix::new(vec![row], 1.0)
        .expect("valid model")
        .discretize();
    let settings = MpcSettings {
        prediction_horizon: 99,
        control_horizon: 1,
        ..MpcSettings::paper(mpc::Size { outputs: 1, inputs })
    };
    let error = settings.validate(&model).expect_err("G F is too large");
    assert_eq!(error.field(), Some("control_horizon"), "{error}");
    let text = error.to_string();
    for part in ["200001", "d_max = 97", "no control horizon fits"] {
        assert!(text.contains(part), "{part:?} missing from {text}");
    }
}

/// Every input with all three bounds: four constraint rows per input and move.
fn all_bounds(settings: &mut MpcSettings) {
    settings.u_min = vec![Some(-1.0), Some(-1.0)];
    settings.u_max = vec![Some(1.0), Some(1.0)];
    settings.du_max = vec![Some(0.1), Some(0.1)];
}

#[test]
fn a_constrained_qp_too_large_for_memory_is_refused_on_the_control_horizon() {
    // P = M = 1 000 with all bounds once passed validation, then the polisher's
    // dense tables took 1.27 GB. 8 000 rows × 2 000 moves = 1.6e7 > the cap.
    let error = refused("control_horizon", |s| {
        s.prediction_horizon = 1_000;
        s.control_horizon = 1_000;
        all_bounds(s);
    });
    let text = error.to_string();
    assert!(text.contains("8000 constraint rows"), "{text}");
    assert!(text.contains("memory"), "{text}");
    // The largest M it names passes, one more does not: rows · n = 16 M² ≤ 4e6.
    let most = (mpc::MAX_CONSTRAINT_ENTRIES as f64 / 16.0).sqrt().floor() as usize;
    assert!(text.contains(&format!("at most {most} ")), "{text}");
    let mut settings = MpcSettings::paper(mpc::Size {
        outputs: 2,
        inputs: 2,
    });
    all_bounds(&mut settings);
    settings.prediction_horizon = 1_000;
    settings.control_horizon = most;
    settings.validate(&wood_berry()).expect("at the cap");
    settings.control_horizon = most + 1;
    settings.validate(&wood_berry()).expect_err("past the cap");
    // Without bounds the same horizons are fine: the cap is on the constrained path.
    let free = MpcSettings {
        prediction_horizon: 1_000,
        control_horizon: 1_000,
        ..MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        })
    };
    free.validate(&wood_berry()).expect("no constraint rows");
    assert_eq!(free.constraint_rows(2), 0);
}
