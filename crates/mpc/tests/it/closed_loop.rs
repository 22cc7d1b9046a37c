//! Closed loop on the nominal Wood-Berry plant, noise-free (SPEC §2.4 timing).

use approx::assert_abs_diff_eq;
use mpc::{Mpc, MpcSettings};
use plant::{Channel, DiscreteModel, DiscretePlant, Mismatch, TransferMatrix};

/// Runs `samples` steps; `setpoint(k)` and the additive output disturbance `d(k)`
/// are applied at sample k. Returns the noise-free plant outputs and the inputs.
pub(crate) fn run(
    model: &DiscreteModel,
    plant_model: DiscreteModel,
    settings: MpcSettings,
    samples: usize,
    setpoint: impl Fn(usize) -> [f64; 2],
    disturbance: impl Fn(usize) -> [f64; 2],
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Mpc) {
    let mut mpc = Mpc::new(model, settings).expect("valid settings");
    let mut plant = DiscretePlant::new(plant_model);
    let (mut outputs, mut inputs) = (Vec::new(), Vec::new());
    let mut y = [0.0; 2];
    for k in 0..samples {
        mpc.set_setpoint(&setpoint(k))
            .expect("two finite set-points");
        plant.output(&mut y).expect("two outputs");
        outputs.push(y);
        let d = disturbance(k);
        let measured = [y[0] + d[0], y[1] + d[1]];
        let u = mpc.step(&measured).expect("finite measurement").input;
        let u = [u[0], u[1]];
        inputs.push(u);
        plant.advance(&u);
    }
    (outputs, inputs, mpc)
}

#[test]
fn a_setpoint_step_on_y1_is_tracked_without_offset_and_y2_returns() {
    let model = TransferMatrix::wood_berry().discretize();
    let (outputs, _, mpc) = run(
        &model,
        model.clone(),
        MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        }),
        500,
        |k| if k >= 20 { [1.0, 0.0] } else { [0.0, 0.0] },
        |_| [0.0, 0.0],
    );
    // Before the step nothing moves; the step response of the loop then settles.
    assert!(
        outputs[..20]
            .iter()
            .all(|y| y[0].abs() < 1e-15 && y[1].abs() < 1e-15)
    );
    assert!(outputs[60][0] > 0.5, "y1 is on its way: {}", outputs[60][0]);
    let excursion = outputs.iter().map(|y| y[1].abs()).fold(0.0, f64::max);
    assert!(
        excursion > 1e-3,
        "the step disturbs y2 on the way: {excursion}"
    );
    for y in &outputs[400..] {
        assert_abs_diff_eq!(y[0], 1.0, epsilon = 1e-6);
        assert_abs_diff_eq!(y[1], 0.0, epsilon = 1e-6);
    }
    // Nominal plant, no disturbance: the estimate stays zero.
    assert_abs_diff_eq!(mpc.disturbance_estimate()[0], 0.0, epsilon = 1e-12);
    assert_eq!(mpc.counters().fast_path, 500);
}

#[test]
fn a_step_output_disturbance_is_rejected_without_offset() {
    let model = TransferMatrix::wood_berry().discretize();
    let disturbance = |k: usize| if k >= 30 { [0.8, -0.5] } else { [0.0, 0.0] };
    let (outputs, _, mpc) = run(
        &model,
        model.clone(),
        MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        }),
        500,
        |_| [0.0, 0.0],
        disturbance,
    );
    // The measured output y + d returns to the set-point 0.
    for (k, y) in outputs.iter().enumerate().skip(400) {
        let d = disturbance(k);
        assert_abs_diff_eq!(y[0] + d[0], 0.0, epsilon = 1e-6);
        assert_abs_diff_eq!(y[1] + d[1], 0.0, epsilon = 1e-6);
    }
    // The estimate is exactly the disturbance on the nominal plant.
    assert_abs_diff_eq!(mpc.disturbance_estimate()[0], 0.8, epsilon = 1e-12);
    assert_abs_diff_eq!(mpc.disturbance_estimate()[1], -0.5, epsilon = 1e-12);
}

#[test]
fn with_a_mismatched_plant_the_loop_is_still_offset_free() {
    let nominal = TransferMatrix::wood_berry();
    let plant_model = nominal
        .with_mismatch(&[Mismatch {
            gain: 1.5,
            ..Mismatch::none(Channel::new(1, 0))
        }])
        .expect("valid mismatch")
        .discretize();
    let (outputs, _, _) = run(
        &nominal.discretize(),
        plant_model,
        MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        }),
        700,
        |k| if k >= 10 { [1.0, -0.5] } else { [0.0, 0.0] },
        |_| [0.0, 0.0],
    );
    for y in &outputs[600..] {
        assert_abs_diff_eq!(y[0], 1.0, epsilon = 1e-6);
        assert_abs_diff_eq!(y[1], -0.5, epsilon = 1e-6);
    }
}
