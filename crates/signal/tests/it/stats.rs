use approx::assert_relative_eq;
use signal::lag::{lag_columns, lagged};
use signal::{SignalError, correlation, covariance, demeaned, mean, variance};

#[test]
fn hand_computed_statistics() {
    let x = [1.0, 2.0, 3.0, 4.0];
    let y = [2.0, 1.0, 4.0, 3.0];
    assert_relative_eq!(mean(&x).unwrap(), 2.5);
    assert_relative_eq!(variance(&x).unwrap(), 1.25);
    // Σ(x−2.5)(y−2.5) = (−1.5)(−0.5)+(−0.5)(−1.5)+(0.5)(1.5)+(1.5)(0.5) = 3
    assert_relative_eq!(covariance(&x, &y).unwrap(), 0.75);
    assert_relative_eq!(correlation(&x, &y).unwrap(), 0.6, max_relative = 1e-12);
    let d = demeaned(&x).unwrap();
    assert_relative_eq!(d.iter().sum::<f64>(), 0.0);
}

#[test]
fn undefined_statistics_are_errors() {
    assert!(matches!(mean(&[]), Err(SignalError::Empty { .. })));
    assert!(matches!(
        correlation(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]),
        Err(SignalError::Constant { what }) if what == "x"
    ));
    assert!(matches!(
        correlation(&[1.0, 2.0], &[1.0, 2.0, 3.0]),
        Err(SignalError::LengthMismatch {
            left_len: 2,
            right_len: 3,
            ..
        })
    ));
}

#[test]
fn lagged_columns_align_on_the_estimation_sample() {
    let x: Vec<f64> = (0..10).map(f64::from).collect();
    // start = 3: t = 3..9, lag 2 → x(1..7)
    assert_eq!(
        lagged(&x, 2, 3).unwrap(),
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
    );
    assert_relative_eq!(lagged(&x, 0, 3).unwrap()[0], 3.0);
    let cols = lag_columns(&x, 1, 3, 3).unwrap();
    assert_eq!(cols.len(), 3);
    assert_relative_eq!(cols[2][0], 0.0);
    assert!(matches!(
        lagged(&x, 4, 3),
        Err(SignalError::LagTooLong { lag: 4, start: 3 })
    ));
}
