//! From "G21 is wrong" to "G21's gain is 9.9, put that in the controller": run
//! the Wood-Berry column under MPC while the real plant's G21 gain is 1.5 × the
//! model's, then estimate G21 from the same closed-loop data, whitened by the
//! configured noise model of y2. Checks its own result: the gain within 3 % of
//! the truth and inside its 95 % interval, the dead time exact.
//!
//! `cargo run -p mpm-estimate --example correct_g21`

use estimate::{EstimateSettings, Outcome, estimate};
use mpc::{Mpc, MpcSettings};
use plant::{Channel, DiscretePlant, Mismatch, NoiseGenerator, NoiseModel, TransferMatrix};
use signal::{Data, Problem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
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

    let (burn_in, samples) = (500, 5000);
    let mut u = vec![vec![0.0; burn_in + samples]; 2];
    let mut y = vec![vec![0.0; burn_in + samples]; 2];
    let (mut yk, mut vk) = ([0.0; 2], [0.0; 2]);
    for k in 0..burn_in + samples {
        plant.output(&mut yk)?;
        noise.next_sample(&mut vk);
        for i in 0..2 {
            yk[i] += vk[i];
            y[i][k] = yk[i];
        }
        let input = controller.step(&yk)?.input;
        for j in 0..2 {
            u[j][k] = input[j];
        }
        plant.advance(input);
    }

    let ds = plant::estimated_disturbance(&nominal, &u, &y)?;
    let problem = Problem::new(Data::new(&ds, &u).skip(burn_in), nominal.nominal_lags())?;
    let whitening = noise_model.filters()[g21.output].ar_expansion(20);
    let outcome = estimate(
        &problem,
        &model,
        g21,
        &whitening,
        &EstimateSettings::default(),
    )?;
    let Outcome::Estimated(fit) = outcome else {
        return Err(format!("G21 not estimated: {outcome:?}").into());
    };
    let (k, tau) = (fit.gain, fit.time_constant);
    println!(
        "{g21}: gain {:.2} [{:.2}, {:.2}] (model {}, × {:.2}), τ {:.1} [{:.1}, {:.1}] (model {}), dead time {} (model {})",
        k.value,
        k.low,
        k.high,
        fit.model.gain,
        k.value / fit.model.gain,
        tau.value,
        tau.low,
        tau.high,
        fit.model.time_constant,
        fit.dead_time,
        fit.model.dead_time
    );
    let truth = 1.5 * 6.6;
    #[allow(clippy::float_cmp)]
    let dead_time_right = fit.dead_time == 7.0;
    if !(k.contains(truth) && (k.value / truth - 1.0).abs() < 0.03 && dead_time_right) {
        return Err(format!("expected gain {truth} and dead time 7, got {fit:?}").into());
    }
    Ok(())
}
