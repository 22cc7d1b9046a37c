//! The data screen (crate `quality`) on a year of one-minute data: 525 600 rows ×
//! 6 tags (3 inputs, 3 outputs), seeded AR(1) series in engineering units with a
//! sentinel, daily calibration zeros, a frozen day and a held analyzer planted.
//! The columns are built outside the timed part (`iter_batched`).

use std::hint::black_box;

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group};
use quality::{Column, Role, ScreenSettings, screen};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn series(seed: u64, rows: usize, level: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut v = 0.0;
    (0..rows)
        .map(|_| {
            let e: f64 = StandardNormal.sample(&mut rng);
            v = 0.9 * v + 0.05 * e;
            ((level + v) * 1e4).round() / 1e4
        })
        .collect()
}

fn columns(rows: usize) -> Vec<Column> {
    let mut out: Vec<Column> = (0..6)
        .map(|c| {
            let role = if c < 3 { Role::Input } else { Role::Output };
            Column::from_values(
                &format!("TAG-{c}"),
                role,
                series(c as u64, rows, 10.0 * (c + 1) as f64),
            )
        })
        .collect();
    out[3].values[rows / 3] = -9999.0;
    for day in 0..rows / 1440 {
        for r in day * 1440 + 300..day * 1440 + 310 {
            out[4].values[r] = 0.0;
        }
    }
    let stuck = out[5].values[2000];
    out[5].values[2000..2000 + 1440].fill(stuck);
    let mut last = 0.0;
    for (r, v) in out[2].values.iter_mut().enumerate() {
        if r % 10 == 0 {
            last = *v;
        }
        *v = last;
    }
    out
}

fn screen_year(c: &mut Criterion) {
    let mut group = c.benchmark_group("quality/screen");
    group.sample_size(10);
    for rows in [52_560usize, 525_600] {
        let lines: Vec<usize> = (2..rows + 2).collect();
        let template = columns(rows);
        group.bench_with_input(BenchmarkId::new("6_tags", rows), &rows, |b, _| {
            b.iter_batched(
                || template.clone(),
                |mut cols| {
                    screen(black_box(&mut cols), &lines, &ScreenSettings::default())
                        .expect("screen")
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, screen_year);
/// `criterion_main!` with one step first: the workspace turns on plotters'
/// `ab_glyph` text (for `figures`), and then criterion's plots find no font unless
/// one is registered.
fn main() {
    figures::register_font().expect("the embedded font loads");
    benches();
    Criterion::default().configure_from_args().final_summary();
}
