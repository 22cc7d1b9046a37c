use approx::assert_relative_eq;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use signal::{Arma, variance};

#[test]
fn ar1_variance_matches_theory() {
    // φ = 0.9, σ² = 1: var v = 1 / (1 − 0.81) ≈ 5.263. A long series is within 3 %.
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let e: Vec<f64> = (0..400_000)
        .map(|_| StandardNormal.sample(&mut rng))
        .collect();
    let v = Arma::autoregressive(vec![0.9]).unwrap().filter(&e);
    let expected = 1.0 / (1.0 - 0.81);
    assert_relative_eq!(variance(&v[1000..]).unwrap(), expected, max_relative = 0.03);
}
