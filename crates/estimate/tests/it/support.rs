//! Simulated data: Wood-Berry under MPC with AR output noise (the closed loop of
//! SPEC §2–3), and a single channel driven in open loop.

use mpc::{Mpc, MpcSettings};
use plant::{DiscretePlant, Mismatch, NoiseGenerator, NoiseModel, TransferMatrix};

/// `ds` and `u` of the analysed window (burn-in cut), one vector per series.
pub struct Record {
    pub ds: Vec<Vec<f64>>,
    pub u: Vec<Vec<f64>>,
}

/// The Wood-Berry column under the paper's MPC with the plant's `mismatch`,
/// noise `φ = [0.8], [0.9]`, σ² = 1, seed `seed`; 500 burn-in samples dropped.
pub fn wood_berry(mismatch: &[Mismatch], samples: usize, seed: u64) -> Record {
    let model = TransferMatrix::wood_berry();
    let real = model.with_mismatch(mismatch).unwrap();
    let nominal = model.discretize();
    let mut plant = DiscretePlant::new(real.discretize());
    let mut controller = Mpc::new(&nominal, MpcSettings::for_model(&nominal)).unwrap();
    let mut noise = NoiseGenerator::new(&NoiseModel::wood_berry(), seed);
    let burn_in = 500;
    let total = burn_in + samples;
    let mut u = vec![vec![0.0; total]; 2];
    let mut y = vec![vec![0.0; total]; 2];
    let (mut yk, mut vk) = ([0.0; 2], [0.0; 2]);
    for k in 0..total {
        plant.output(&mut yk).unwrap();
        noise.next_sample(&mut vk);
        for i in 0..2 {
            yk[i] += vk[i];
            y[i][k] = yk[i];
        }
        let input = controller.step(&yk).unwrap().input;
        for j in 0..2 {
            u[j][k] = input[j];
        }
        plant.advance(input);
    }
    let ds = plant::estimated_disturbance(&nominal, &u, &y).unwrap();
    let cut = |s: Vec<Vec<f64>>| s.into_iter().map(|v| v[burn_in..].to_vec()).collect();
    Record {
        ds: cut(ds),
        u: cut(u),
    }
}

/// The noise AR form of output `i` of the Wood-Berry defaults.
pub fn wood_berry_noise(output: usize) -> Vec<f64> {
    NoiseModel::wood_berry().filters()[output].ar_expansion(20)
}
