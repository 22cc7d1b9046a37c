//! Differential test against the independent numpy implementation
//! (`test_data/closed-loop-wood-berry-g21/`, see its README).

use mpc::{Mpc, MpcSettings, SolvePath};
use plant::{Channel, DiscretePlant, Mismatch, TransferMatrix};

const TRAJECTORY: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/closed-loop-wood-berry-g21/trajectory.csv"
);

/// Columns of the file: k, v_y1, v_y2, u1, u2, y1, y2, ds_y1, ds_y2.
fn read_trajectory() -> Vec<[f64; 9]> {
    let text = std::fs::read_to_string(TRAJECTORY).expect("reference trajectory in test_data");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("k,v_y1,v_y2,u1,u2,y1,y2,ds_y1,ds_y2"),
        "header of {TRAJECTORY}"
    );
    lines
        .map(|line| {
            let mut row = [0.0; 9];
            let mut fields = line.split(',');
            for value in &mut row {
                *value = fields.next().expect("9 columns").parse().expect("a number");
            }
            row
        })
        .collect()
}

fn close(ours: f64, theirs: f64, what: &str, k: usize) {
    let tolerance = 1e-9 * theirs.abs().max(1.0);
    assert!(
        (ours - theirs).abs() <= tolerance,
        "{what} at k = {k}: ours {ours}, reference {theirs}"
    );
}

#[test]
fn replaying_the_reference_noise_reproduces_u_y_and_ds() {
    let nominal = TransferMatrix::wood_berry();
    let mismatched = nominal
        .with_mismatch(&[Mismatch {
            gain: 1.5,
            ..Mismatch::none(Channel::new(1, 0))
        }])
        .expect("valid mismatch");
    let model = nominal.discretize();
    let mut plant = DiscretePlant::new(mismatched.discretize());
    let mut mpc = Mpc::new(
        &model,
        MpcSettings::paper(mpc::Size {
            outputs: 2,
            inputs: 2,
        }),
    )
    .expect("paper settings");

    let rows = read_trajectory();
    assert_eq!(rows.len(), 600);
    let mut y = [0.0; 2];
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0] as usize, k);
        plant.output(&mut y).expect("two outputs");
        for (yi, v) in y.iter_mut().zip(&row[1..3]) {
            *yi += v;
        }
        close(y[0], row[5], "y1", k);
        close(y[1], row[6], "y2", k);
        let outcome = mpc.step(&y).expect("finite measurement");
        assert_eq!(outcome.path, SolvePath::FastPath);
        let u = [outcome.input[0], outcome.input[1]];
        close(u[0], row[3], "u1", k);
        close(u[1], row[4], "u2", k);
        close(mpc.disturbance_estimate()[0], row[7], "ds_y1", k);
        close(mpc.disturbance_estimate()[1], row[8], "ds_y2", k);
        plant.advance(&u);
    }
    assert_eq!(mpc.counters().fast_path, 600);
}
