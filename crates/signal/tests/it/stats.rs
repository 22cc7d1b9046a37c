use approx::assert_relative_eq;
use signal::{
    SignalError, check_varying, correlation, correlation_named, covariance, demeaned, mean,
    variance,
};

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
fn constant_means_relative_range_or_underflowing_squares() {
    // Varies: ordinary noise, and a tiny but relatively large spread.
    assert!(check_varying(&[1.0, -0.5, 0.25], "u_1").is_ok());
    assert!(check_varying(&[1e-100, 3e-100], "u_1").is_ok());
    // A large offset with a spread of 1e-13 of it is constant, in any units.
    for scale in [1e-6, 1.0, 1e6] {
        let series = [scale, scale * (1.0 + 1e-13), scale];
        assert!(
            matches!(
                check_varying(&series, "ds_2"),
                Err(SignalError::Constant { what }) if what == "ds_2"
            ),
            "scale {scale}"
        );
    }
    // Noise of magnitude 1e-300: squares underflow, so it is constant too.
    let tiny: Vec<f64> = [0.3, -1.2, 0.7, 2.0, -0.4]
        .iter()
        .map(|v| v * 1e-300)
        .collect();
    assert!(matches!(
        check_varying(&tiny, "u_2"),
        Err(SignalError::Constant { what }) if what == "u_2"
    ));
    assert!(matches!(
        check_varying(&[], "u_3"),
        Err(SignalError::Constant { what }) if what == "u_3"
    ));
    assert!(matches!(
        check_varying(&[1.0, f64::NAN], "u_4"),
        Err(SignalError::NonFinite { what, index: 1, .. }) if what == "u_4"
    ));
    // A huge spread is not mistaken for a constant by an overflowing square.
    assert!(check_varying(&[-1e308, 1e308], "u_5").is_ok());
}

#[test]
fn named_correlation_names_the_offending_series() {
    let varying = [1.0, 2.0, 4.0, 3.0, 5.0];
    let tiny: Vec<f64> = varying.iter().map(|v| v * 1e-300).collect();
    assert!(matches!(
        correlation_named(&tiny, "data u_1", &varying, "data ds_1"),
        Err(SignalError::Constant { what }) if what == "data u_1"
    ));
    assert!(matches!(
        correlation_named(&varying, "data u_1", &[7.0; 5], "data ds_2"),
        Err(SignalError::Constant { what }) if what == "data ds_2"
    ));
    assert!(matches!(
        correlation_named(&varying, "data u_1", &[1.0; 4], "data ds_2"),
        Err(SignalError::LengthMismatch { left, right, .. })
            if left == "data u_1" && right == "data ds_2"
    ));
    assert_relative_eq!(
        correlation_named(&varying, "a", &varying, "b").unwrap(),
        1.0,
        max_relative = 1e-12
    );
}

#[test]
fn constant_on_segments_means_constant_within_every_segment() {
    use signal::{Segments, check_varying_in, is_constant};
    let series = [1.0, 1.0, 1.0, 1.0, 2.0, 3.0];
    let both = Segments::new(vec![0..3, 3..6], 6).unwrap();
    let first = Segments::new(std::iter::once(0..3).collect(), 6).unwrap();
    assert!(!is_constant(&series, &both));
    assert!(is_constant(&series, &first));
    // A step between two constant segments is constant within each of them.
    let steps = [1.0, 1.0, 1.0, 4.0, 4.0, 4.0];
    assert!(is_constant(&steps, &both));
    assert!(!is_constant(&steps, &Segments::whole(6)));
    // One whole segment is check_varying's rule.
    assert!(check_varying_in(&steps, &Segments::whole(6), "u_1").is_ok());
    assert!(matches!(
        check_varying_in(&steps, &both, "u_1"),
        Err(SignalError::Constant { what }) if what == "u_1"
    ));
    // A NaN outside the segments is not read; inside, it is named with its index.
    let gap = [1.0, 2.0, f64::NAN, 3.0, 5.0];
    let around = Segments::new(vec![0..2, 3..5], 5).unwrap();
    assert!(check_varying_in(&gap, &around, "u_1").is_ok());
    assert!(matches!(
        check_varying_in(&gap, &Segments::whole(5), "u_1"),
        Err(SignalError::NonFinite { index: 2, .. })
    ));
}
