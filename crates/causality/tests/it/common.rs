//! Shared helpers: reference data and simulated ARX systems.

use causality::{
    CausalityError, Data, Diagnosis, GrangerSettings, JointDiagnosis, LagMatrix, NoiseReference,
    Problem, Segments, SeriesNames, VerdictSettings,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Columns of a headed CSV file of numbers, by header name.
pub fn read_csv(path: &str) -> Vec<(String, Vec<f64>)> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header row")
        .split(',')
        .map(|h| h.trim().to_owned())
        .collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for line in lines.filter(|l| !l.trim().is_empty()) {
        for (c, field) in line.split(',').enumerate() {
            columns[c].push(field.trim().parse().expect("a number"));
        }
    }
    header.into_iter().zip(columns).collect()
}

/// The named column.
pub fn column(table: &[(String, Vec<f64>)], name: &str) -> Vec<f64> {
    table
        .iter()
        .find(|(h, _)| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
        .1
        .clone()
}

/// Gaussian white noise of variance `variance`.
pub fn white(rng: &mut ChaCha8Rng, n: usize, variance: f64) -> Vec<f64> {
    let sd = variance.sqrt();
    (0..n)
        .map(|_| {
            let e: f64 = StandardNormal.sample(&mut *rng);
            sd * e
        })
        .collect()
}

/// `x(t) = Σ a_k x(t−k) + Σ_l b_l z(t−lag−l) + e(t)` with `z` an AR(1) with
/// coefficient `z_ar`, unit-variance innovations everywhere, from rest; the first
/// 200 samples are dropped.
pub fn simulate_arx(
    seed: u64,
    n: usize,
    a: &[f64],
    b: &[f64],
    lag: usize,
    z_ar: f64,
) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let burn = 200;
    let total = n + burn;
    let ez = white(&mut rng, total, 1.0);
    let ex = white(&mut rng, total, 1.0);
    let mut z = vec![0.0; total];
    let mut x = vec![0.0; total];
    for t in 0..total {
        z[t] = ez[t] + if t > 0 { z_ar * z[t - 1] } else { 0.0 };
        let mut value = ex[t];
        for (k, ak) in a.iter().enumerate() {
            if t > k {
                value += ak * x[t - k - 1];
            }
        }
        for (l, bl) in b.iter().enumerate() {
            if t >= lag + l {
                value += bl * z[t - lag - l];
            }
        }
        x[t] = value;
    }
    (x.split_off(burn), z.split_off(burn))
}

/// [`causality::diagnose`] of `data` with the nominal lags `lags` as one
/// [`Problem`] over every sample (numbered names): the set-up most tests share.
pub fn diagnose_lags(
    data: &Data<'_>,
    lags: &[Vec<usize>],
    reference: &NoiseReference<'_>,
    settings: &GrangerSettings,
) -> Result<Diagnosis, CausalityError> {
    let problem = Problem::new(data.clone(), LagMatrix::new(lags.to_vec())?)?;
    causality::diagnose(&problem, reference, settings)
}

/// [`causality::diagnose_joint`] with the set-up of [`diagnose_lags`].
pub fn joint_lags(
    data: &Data<'_>,
    lags: &[Vec<usize>],
    reference: &NoiseReference<'_>,
    settings: &GrangerSettings,
    verdicts: &VerdictSettings,
) -> Result<JointDiagnosis, CausalityError> {
    let problem = Problem::new(data.clone(), LagMatrix::new(lags.to_vec())?)?;
    causality::diagnose_joint(&problem, reference, settings, verdicts)
}

/// [`causality::diagnose`] of `data` in `segments`, series named `names`.
pub fn diagnose_in(
    data: &Data<'_>,
    segments: &Segments,
    names: &SeriesNames,
    lags: &[Vec<usize>],
    reference: &NoiseReference<'_>,
    settings: &GrangerSettings,
) -> Result<Diagnosis, CausalityError> {
    let problem = Problem::builder(data.clone(), LagMatrix::new(lags.to_vec())?)
        .segments(segments.clone())
        .names(names.clone())
        .build()?;
    causality::diagnose(&problem, reference, settings)
}
