//! Output noise `v_i = H_i(q) e_i` with a fixed, portable random stream.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use signal::{Arma, ArmaFilter};

use crate::error::PlantError;

/// Per-output noise filters `H_i` and innovation variances `σ_i²` (SPEC §2.3).
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseModel {
    filters: Vec<Arma>,
    variances: Vec<f64>,
}

impl NoiseModel {
    /// One stable filter and one variance `≥ 0` per output.
    pub fn new(filters: Vec<Arma>, variances: Vec<f64>) -> Result<Self, PlantError> {
        if filters.len() != variances.len() {
            return Err(PlantError::Length {
                what: "noise variance".to_owned(),
                expected: filters.len(),
                found: variances.len(),
            });
        }
        for (i, (filter, &variance)) in filters.iter().zip(&variances).enumerate() {
            if !(variance.is_finite() && variance >= 0.0) {
                return Err(PlantError::InvalidVariance {
                    output: i + 1,
                    value: variance,
                });
            }
            filter.check_stable().map_err(|source| PlantError::Noise {
                output: i + 1,
                source,
            })?;
        }
        Ok(Self { filters, variances })
    }

    /// Wood-Berry defaults: `φ = [0.8]` on y1, `φ = [0.9]` on y2, `σ² = 1`.
    pub fn wood_berry() -> Self {
        Self {
            filters: vec![
                Arma::autoregressive(vec![0.8]).expect("finite"),
                Arma::autoregressive(vec![0.9]).expect("finite"),
            ],
            variances: vec![1.0, 1.0],
        }
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.filters.len()
    }

    /// The filter `H_i` of each output.
    pub fn filters(&self) -> &[Arma] {
        &self.filters
    }

    /// The innovation variance `σ_i²` of each output.
    pub fn variances(&self) -> &[f64] {
        &self.variances
    }
}

/// Draws output noise sample by sample. One `ChaCha8Rng::seed_from_u64(seed)`; at
/// each sample it draws `e_1(k), …, e_ny(k)` in output order from `StandardNormal`,
/// scales each by `σ_i` and passes it through `H_i` (filters start at rest). The
/// stream is the same on every machine and does not depend on threads.
#[derive(Debug, Clone)]
pub struct NoiseGenerator {
    rng: ChaCha8Rng,
    filters: Vec<ArmaFilter>,
    std_devs: Vec<f64>,
}

impl NoiseGenerator {
    /// A generator at rest for `model`, seeded with `seed`.
    pub fn new(model: &NoiseModel, seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            filters: model.filters.iter().map(ArmaFilter::new).collect(),
            std_devs: model.variances.iter().map(|v| v.sqrt()).collect(),
        }
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.filters.len()
    }

    /// Writes the next sample's noise `v(k)` into `noise` (one entry per output).
    /// Panics when `noise` has the wrong length (a programming error).
    pub fn next_sample(&mut self, noise: &mut [f64]) {
        assert_eq!(noise.len(), self.filters.len(), "noise buffer length");
        for ((v, filter), sd) in noise.iter_mut().zip(&mut self.filters).zip(&self.std_devs) {
            let draw: f64 = StandardNormal.sample(&mut self.rng);
            *v = filter.step(sd * draw);
        }
    }
}
