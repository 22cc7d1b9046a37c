//! Each rule on a seeded AR(1) series with one fault planted at known rows.

use quality::{Column, Kind, QualityError, Role, ScreenSettings, Untestable, screen};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// An output in engineering units: 50 + AR(1) noise (φ = 0.9, σ_e = 0.05), at
/// six significant digits as a historian exports it.
fn series(seed: u64, rows: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut v = 0.0;
    (0..rows)
        .map(|_| {
            let e: f64 = StandardNormal.sample(&mut rng);
            v = 0.9 * v + 0.05 * e;
            let y: f64 = 50.0 + v;
            (y * 1e4).round() / 1e4
        })
        .collect()
}

fn lines(rows: usize) -> Vec<usize> {
    (2..rows + 2).collect()
}

fn run(values: Vec<f64>, role: Role, settings: &ScreenSettings) -> (Column, quality::Screen) {
    let rows = values.len();
    let mut columns = vec![Column::from_values("AI-2", role, values)];
    let result = screen(&mut columns, &lines(rows), settings).unwrap();
    (columns.remove(0), result)
}

fn kinds(result: &quality::Screen) -> Vec<(Kind, usize, usize, usize)> {
    result
        .rows
        .iter()
        .map(|r| (r.kind, r.first_line, r.last_line, r.count))
        .collect()
}

#[test]
fn a_healthy_series_is_left_alone() {
    for seed in 0..20 {
        for role in [Role::Input, Role::Output] {
            let (_, result) = run(series(seed, 10_000), role, &ScreenSettings::default());
            assert!(result.rows.is_empty(), "seed {seed}: {:?}", result.rows);
            assert_eq!(result.columns[0].untestable, None);
            assert_eq!(result.columns[0].hold, None);
        }
    }
}

#[test]
fn a_sentinel_is_a_spike_and_the_test_can_be_turned_off() {
    let mut values = series(1, 10_000);
    values[4000] = -9999.0;
    let (column, result) = run(values.clone(), Role::Output, &ScreenSettings::default());
    assert_eq!(kinds(&result), vec![(Kind::Spike, 4002, 4002, 1)]);
    assert!(column.values[4000].is_nan());
    assert!(result.columns[0].spike_sigma.is_some());
    let off = ScreenSettings {
        spike_threshold: None,
        ..ScreenSettings::default()
    };
    let (_, result) = run(values, Role::Output, &off);
    assert!(result.rows.is_empty(), "{:?}", result.rows);
}

#[test]
fn a_sentinel_between_status_cells_is_found_and_the_reader_kinds_are_kept() {
    let mut values = series(2, 2000);
    let mut column = Column::from_values("TI-1", Role::Output, values.clone());
    column.flags[700..730].fill(Some(Kind::Status));
    values[700..730].fill(f64::NAN);
    column.values = values;
    column.values[730] = -9999.0;
    column.flags[1000] = Some(Kind::Empty);
    let mut columns = vec![column];
    let result = screen(&mut columns, &lines(2000), &ScreenSettings::default()).unwrap();
    assert_eq!(
        kinds(&result),
        vec![
            (Kind::Status, 702, 731, 30),
            (Kind::Spike, 732, 732, 1),
            (Kind::Empty, 1002, 1002, 1)
        ]
    );
    assert_eq!(result.columns[0].screened, 32);
    assert_eq!(
        result.columns[0].counts,
        vec![(Kind::Empty, 1), (Kind::Status, 30), (Kind::Spike, 1)]
    );
}

#[test]
fn calibration_zeros_are_spikes() {
    let mut values = series(3, 10_000);
    for day in 0..6 {
        for r in 0..10 {
            values[day * 1440 + 300 + r] = 0.0;
        }
    }
    let (_, result) = run(values, Role::Output, &ScreenSettings::default());
    let expected: Vec<_> = (0..6)
        .map(|day| {
            let first = day * 1440 + 302;
            (Kind::Spike, first, first + 9, 10)
        })
        .collect();
    assert_eq!(kinds(&result), expected);
}

#[test]
fn without_the_spike_test_calibration_zeros_are_flatlines() {
    let mut values = series(3, 5000);
    for r in 0..10 {
        values[1000 + r] = 0.0;
    }
    let off = ScreenSettings {
        spike_threshold: None,
        ..ScreenSettings::default()
    };
    let (_, result) = run(values, Role::Output, &off);
    assert_eq!(kinds(&result), vec![(Kind::Flatline, 1002, 1011, 10)]);
}

#[test]
fn a_real_step_is_not_a_spike() {
    let mut values = series(4, 5000);
    values[2500..].iter_mut().for_each(|v| *v += 30.0);
    let (_, result) = run(values, Role::Output, &ScreenSettings::default());
    assert!(result.rows.is_empty(), "{:?}", result.rows);
}

#[test]
fn a_frozen_day_is_a_flatline_and_the_limit_is_per_tag() {
    let mut values = series(5, 10_000);
    let frozen = values[3000];
    values[3000..3000 + 1440]
        .iter_mut()
        .for_each(|v| *v = frozen);
    let (_, result) = run(values.clone(), Role::Output, &ScreenSettings::default());
    assert_eq!(
        kinds(&result),
        vec![(Kind::Flatline, 3002, 3002 + 1439, 1440)]
    );
    assert!((result.columns[0].screened_share() - 0.144).abs() < 1e-12);
    // Inputs: off by default, on per tag.
    let (_, result) = run(values.clone(), Role::Input, &ScreenSettings::default());
    assert!(result.rows.is_empty());
    let mut columns = vec![Column::from_values("FIC-1", Role::Input, values.clone())];
    columns[0].flatline_samples = Some(Some(60));
    let result = screen(&mut columns, &lines(10_000), &ScreenSettings::default()).unwrap();
    assert_eq!(
        kinds(&result),
        vec![(Kind::Flatline, 3002, 3002 + 1439, 1440)]
    );
    // A run of exactly the limit + 1 identical values stays; one more is flagged.
    for (run_len, flagged) in [(6, false), (7, true)] {
        let mut values = series(6, 1000);
        let v = values[100];
        values[100..100 + run_len].iter_mut().for_each(|x| *x = v);
        let (_, result) = run(values, Role::Output, &ScreenSettings::default());
        assert_eq!(!result.rows.is_empty(), flagged, "run {run_len}");
    }
}

/// Every `period` samples the analyzer reports the process value of that row.
fn staircase(values: &[f64], period: usize, phase: usize) -> Vec<f64> {
    let mut held = values.to_vec();
    let mut last = values[0];
    for (r, v) in held.iter_mut().enumerate() {
        if r % period == phase {
            last = values[r];
        }
        *v = last;
    }
    held
}

#[test]
fn a_held_analyzer_is_detected_with_its_period_and_phase() {
    for (period, phase) in [(10, 3), (2, 1), (7, 0), (60, 17)] {
        let held = staircase(&series(7, 10_000), period, phase);
        let (_, result) = run(held.clone(), Role::Output, &ScreenSettings::default());
        let c = &result.columns[0];
        let hold = c.hold.expect("held");
        assert_eq!(
            (hold.period, hold.phase, hold.declared),
            (period, phase, false)
        );
        assert_eq!(c.untestable, Some(Untestable::Held(hold)));
        assert_eq!(kinds(&result), vec![(Kind::Hold, 2, 10_001, 10_000)]);
        // A held input is reported but stays testable.
        let (_, result) = run(held, Role::Input, &ScreenSettings::default());
        assert_eq!(result.columns[0].hold, Some(hold));
        assert_eq!(result.columns[0].untestable, None);
    }
}

#[test]
fn a_frozen_held_analyzer_is_a_flatline_beyond_its_period() {
    let mut held = staircase(&series(8, 10_000), 10, 3);
    let v = held[5003];
    held[5003..5003 + 200].iter_mut().for_each(|x| *x = v);
    let (_, result) = run(held, Role::Output, &ScreenSettings::default());
    assert_eq!(
        kinds(&result),
        vec![
            (Kind::Flatline, 5005, 5005 + 199, 200),
            (Kind::Hold, 2, 10_001, 10_000)
        ]
    );
}

#[test]
fn a_declared_period_overrides_the_detection() {
    let held = staircase(&series(9, 3000), 10, 4);
    let mut columns = vec![Column::from_values("AI-2", Role::Output, held.clone())];
    columns[0].hold = Some(1);
    columns[0].flatline_samples = Some(None);
    let result = screen(&mut columns, &lines(3000), &ScreenSettings::default()).unwrap();
    assert_eq!(result.columns[0].hold, None);
    assert_eq!(result.columns[0].untestable, None);
    // A declared period on a column the detection misses (updates with jitter).
    let mut jittered = series(9, 3000);
    let mut last = jittered[0];
    for (r, v) in jittered.iter_mut().enumerate() {
        if r % 10 == 4 && r % 70 != 4 {
            last = *v;
        }
        *v = last;
    }
    let mut columns = vec![Column::from_values("AI-2", Role::Output, jittered)];
    columns[0].hold = Some(10);
    let result = screen(&mut columns, &lines(3000), &ScreenSettings::default()).unwrap();
    let hold = result.columns[0].hold.unwrap();
    assert_eq!((hold.period, hold.phase, hold.declared), (10, 4, true));
}

#[test]
fn a_constant_column_is_untestable_even_with_bad_cells() {
    let mut values = vec![3.2; 5000];
    values[100] = -9999.0;
    values[200] = f64::NAN;
    let mut column = Column::from_values("AI-2", Role::Input, values);
    column.flags[100] = Some(Kind::BadValue);
    let mut columns = vec![column];
    let result = screen(&mut columns, &lines(5000), &ScreenSettings::default()).unwrap();
    assert_eq!(result.columns[0].untestable, Some(Untestable::Constant));
    assert_eq!(
        kinds(&result),
        vec![
            (Kind::BadValue, 102, 102, 1),
            (Kind::Nan, 202, 202, 1),
            (Kind::Constant, 2, 5001, 5000)
        ]
    );
}

#[test]
fn bad_settings_and_lengths_are_refused_by_name() {
    let mut columns = vec![Column::from_values("AI-2", Role::Output, vec![1.0; 10])];
    let err = screen(&mut columns, &lines(9), &ScreenSettings::default()).unwrap_err();
    assert!(
        matches!(
            err,
            QualityError::Length {
                len: 10,
                rows: 9,
                ..
            }
        ),
        "{err}"
    );
    let bad = ScreenSettings {
        spike_threshold: Some(-1.0),
        ..ScreenSettings::default()
    };
    let err = screen(&mut columns, &lines(10), &bad).unwrap_err();
    assert!(err.to_string().contains("data.spike_threshold"), "{err}");
    columns[0].hold = Some(0);
    let err = screen(&mut columns, &lines(10), &ScreenSettings::default()).unwrap_err();
    assert!(err.to_string().contains("data.hold.AI-2"), "{err}");
}
