//! A closed loop from a transfer matrix (`mpm-plant` + `mpm-mpc`): a 3 × 3 FOPDT
//! plant under MPC with move limits follows a set-point step on y1 while y2 and y3
//! are held; the program prints the settling and how each step was solved.
//!
//! `cargo run -p mpm-mpc --example closed_loop`

use mpc::{Mpc, MpcSettings};
use plant::{DiscretePlant, TransferMatrix};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Gains, time constants and dead times (minutes), sample time 1 min.
    let model = TransferMatrix::from_parameters(
        &[
            vec![1.5, 0.4, 0.0],
            vec![0.3, 2.0, -0.5],
            vec![0.0, 0.6, 1.2],
        ],
        &[
            vec![10.0, 15.0, 1.0],
            vec![12.0, 8.0, 20.0],
            vec![1.0, 9.0, 6.0],
        ],
        &[
            vec![2.0, 4.0, 0.0],
            vec![3.0, 1.0, 5.0],
            vec![0.0, 2.5, 1.5],
        ],
        1.0,
    )?
    .discretize();
    let mut settings = MpcSettings::for_model(&model);
    settings.prediction_horizon = 60;
    settings.control_horizon = 5;
    settings.setpoint = vec![1.0, 0.0, 0.0];
    settings.du_max = vec![Some(0.05); 3];
    let mut controller = Mpc::new(&model, settings)?;
    let mut plant = DiscretePlant::new(model);

    let mut y = vec![0.0; 3];
    let mut settled_at = None;
    for k in 0..300 {
        plant.output(&mut y)?;
        if settled_at.is_none() && (y[0] - 1.0).abs() < 0.01 && y[1].abs() < 0.01 {
            settled_at = Some(k);
        }
        let input = controller.step(&y)?.input;
        plant.advance(input);
    }
    plant.output(&mut y)?;
    let c = controller.counters();
    println!("y after 300 samples: {y:.6?}");
    println!("within 1 % of the set-points from sample {settled_at:?}");
    println!(
        "steps: {} fast path, {} constrained ({} warm starts, {} Clarabel), {} failed",
        c.fast_path,
        c.qp_solves,
        c.warm_starts,
        c.qp_solves - c.warm_starts,
        c.failed_steps
    );
    let off = (y[0] - 1.0).abs().max(y[1].abs()).max(y[2].abs());
    if off > 1e-6 || c.failed_steps > 0 {
        return Err(format!("the loop did not settle: largest offset {off:e}").into());
    }
    Ok(())
}
