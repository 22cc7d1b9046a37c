use plant::{NoiseGenerator, NoiseModel, PlantError};
use signal::Arma;

fn draw(seed: u64, n: usize) -> Vec<[f64; 2]> {
    let mut generator = NoiseGenerator::new(&NoiseModel::wood_berry(), seed);
    (0..n)
        .map(|_| {
            let mut v = [0.0; 2];
            generator.next_sample(&mut v);
            v
        })
        .collect()
}

#[test]
fn same_seed_gives_bit_identical_noise() {
    let a = draw(42, 1000);
    let b = draw(42, 1000);
    assert!(
        a.iter()
            .zip(&b)
            .all(|(x, y)| x[0].to_bits() == y[0].to_bits() && x[1].to_bits() == y[1].to_bits())
    );
}

#[test]
fn different_seeds_differ() {
    let a = draw(1, 100);
    let b = draw(2, 100);
    assert!(
        a.iter()
            .zip(&b)
            .filter(|(x, y)| x[0].to_bits() != y[0].to_bits())
            .count()
            > 95
    );
}

#[test]
fn stream_does_not_depend_on_threads() {
    let reference = draw(7, 500);
    let handles: Vec<_> = (0..4)
        .map(|_| std::thread::spawn(|| draw(7, 500)))
        .collect();
    for handle in handles {
        let other = handle.join().unwrap();
        assert!(
            reference
                .iter()
                .zip(&other)
                .all(|(x, y)| x[0].to_bits() == y[0].to_bits() && x[1].to_bits() == y[1].to_bits())
        );
    }
}

#[test]
fn draw_order_is_output_order_from_one_stream() {
    // With white filters and unit variance, the noise is the raw StandardNormal
    // stream: output 1 takes draws 0, 2, 4, …; output 2 takes 1, 3, 5, ….
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let white = NoiseModel::new(vec![Arma::white(), Arma::white()], vec![1.0, 4.0]).unwrap();
    let mut generator = NoiseGenerator::new(&white, 9);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    for _ in 0..50 {
        let mut v = [0.0; 2];
        generator.next_sample(&mut v);
        let e1: f64 = StandardNormal.sample(&mut rng);
        let e2: f64 = StandardNormal.sample(&mut rng);
        assert_eq!(v[0].to_bits(), e1.to_bits());
        assert_eq!(v[1].to_bits(), (2.0 * e2).to_bits());
    }
}

#[test]
fn noise_models_are_validated() {
    let unstable = NoiseModel::new(vec![Arma::autoregressive(vec![1.05]).unwrap()], vec![1.0]);
    assert!(matches!(unstable, Err(PlantError::Noise { output: 1, .. })));
    let negative = NoiseModel::new(vec![Arma::white()], vec![-1.0]);
    assert!(matches!(
        negative,
        Err(PlantError::InvalidVariance { output: 1, .. })
    ));
    let ragged = NoiseModel::new(vec![Arma::white()], vec![1.0, 1.0]);
    assert!(matches!(ragged, Err(PlantError::Length { .. })));
}

#[test]
fn a_noise_model_is_built_from_this_crate_alone() {
    // `plant::Arma` is `signal::Arma`, re-exported: no fourth dependency needed.
    let filters = vec![
        plant::Arma::autoregressive(vec![0.8]).unwrap(),
        plant::Arma::white(),
    ];
    let noise = plant::NoiseModel::new(filters, vec![1.0, 0.5]).unwrap();
    assert_eq!(noise.filters()[0].ar(), &[0.8]);
    let unstable = plant::Arma::autoregressive(vec![1.5]).unwrap();
    assert!(matches!(
        unstable.check_stable(),
        Err(plant::SignalError::UnstableAr { .. })
    ));
}
