//! Wilson score intervals of rates `k/n`.

/// `z` of a two-sided 95 % interval, the 0.975 quantile of the standard normal.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval of `successes` out of `trials` at normal quantile `z`
/// (`z = 1.96` for 95 %): with `p̂ = k/n`,
/// `(p̂ + z²/2n ± z √(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n)`. It stays inside `[0, 1]`
/// and is not empty at `k = 0` or `k = n`, where the normal interval collapses.
/// `None` without trials.
pub fn wilson(successes: u64, trials: u64, z: f64) -> Option<(f64, f64)> {
    if trials == 0 {
        return None;
    }
    let n = trials as f64;
    let p = successes.min(trials) as f64 / n;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = z / denominator * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Some(((centre - half).max(0.0), (centre + half).min(1.0)))
}

/// A rate `k/n` with its Wilson 95 % bounds; `None`s without runs.
pub fn rate(successes: u64, runs: u64) -> [Option<f64>; 3] {
    match wilson(successes, runs, Z_95) {
        Some((lo, hi)) => [Some(successes as f64 / runs as f64), Some(lo), Some(hi)],
        None => [None; 3],
    }
}
