//! A new user's first program, with `mpm-plant`, `mpm-mpc` and `mpm-causality`
//! only: run the Wood-Berry column under MPC with output noise while the real
//! plant's G21 gain is 1.5 × the model's, then ask the Granger diagnosis which
//! channel is wrong. The nominal lags come from the model, the burn-in is cut by
//! borrowing, and no series is copied.
//!
//! `cargo run -p mpm-causality --example new_user`

use causality::{Data, GrangerSettings, NoiseReference, Problem, diagnose};
use mpc::{Mpc, MpcSettings};
use plant::{Channel, DiscretePlant, Mismatch, NoiseGenerator, NoiseModel, TransferMatrix};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The controller's model, and the real plant with one wrong channel.
    let model = TransferMatrix::wood_berry();
    let g21 = Channel::new(1, 0);
    let real = model.with_mismatch(&[Mismatch {
        gain: 1.5,
        ..Mismatch::none(g21)
    }])?;
    let nominal = model.discretize();
    let mut plant = DiscretePlant::new(real.discretize());
    let mut controller = Mpc::new(&nominal, MpcSettings::for_model(&nominal))?;
    let noise_model = NoiseModel::wood_berry();
    let mut noise = NoiseGenerator::new(&noise_model, 7);

    // Closed loop: measure y = plant output + noise, let the MPC move, record.
    let (burn_in, samples) = (500, 5000);
    let (n_y, n_u) = (nominal.outputs(), nominal.inputs());
    let mut u = vec![vec![0.0; burn_in + samples]; n_u];
    let mut y = vec![vec![0.0; burn_in + samples]; n_y];
    let (mut yk, mut vk) = (vec![0.0; n_y], vec![0.0; n_y]);
    for k in 0..burn_in + samples {
        plant.output(&mut yk)?;
        noise.next_sample(&mut vk);
        for i in 0..n_y {
            yk[i] += vk[i];
            y[i][k] = yk[i];
        }
        let input = controller.step(&yk)?.input;
        for j in 0..n_u {
            u[j][k] = input[j];
        }
        plant.advance(input);
    }

    // ds = y − Ĝu, then the Granger tests and the assistant noise model.
    let ds = plant::estimated_disturbance(&nominal, &u, &y)?;
    let settings = GrangerSettings::default();
    let reference = NoiseReference::Configured(
        noise_model
            .filters()
            .iter()
            .map(|h| h.ar_expansion(settings.test_order))
            .collect(),
    );
    let data = Data::new(&ds, &u).skip(burn_in);
    let problem = Problem::new(data, nominal.nominal_lags())?;
    let diagnosis = diagnose(&problem, &reference, &settings)?;

    for pair in &diagnosis.granger {
        println!(
            "{}: F = {:8.2}, p = {:.2e}, causal: {}",
            pair.channel(),
            pair.f_stat(),
            pair.p_value(),
            pair.causal
        );
    }
    let located = &diagnosis.located.granger_wald;
    let shown: Vec<String> = located.iter().map(ToString::to_string).collect();
    println!("Wald rule locates: {}", shown.join(", "));
    if located != &[g21] {
        return Err(format!("expected G21, located {shown:?}").into());
    }
    Ok(())
}
