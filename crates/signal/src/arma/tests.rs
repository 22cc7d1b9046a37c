use super::*;
use approx::assert_relative_eq;

#[test]
fn impulse_response_of_arma_1_1() {
    // H = (1 + 0.5 q⁻¹)/(1 − 0.8 q⁻¹): h0 = 1, h_k = 0.8^{k−1} (0.8 + 0.5) for k ≥ 1.
    let h = Arma::new(vec![0.8], vec![0.5]).unwrap();
    let response = h.impulse_response(10);
    assert_relative_eq!(response[0], 1.0);
    for (k, value) in response.iter().enumerate().skip(1) {
        assert_relative_eq!(
            *value,
            0.8_f64.powi(k as i32 - 1) * 1.3,
            max_relative = 1e-12
        );
    }
}

#[test]
fn impulse_response_of_ar_2() {
    // v(k) = 0.5 v(k−1) − 0.3 v(k−2) + e(k): h = 1, 0.5, 0.25 − 0.3, …
    let h = Arma::autoregressive(vec![0.5, -0.3]).unwrap();
    let r = h.impulse_response(4);
    assert_relative_eq!(r[1], 0.5);
    assert_relative_eq!(r[2], -0.05, max_relative = 1e-12);
    assert_relative_eq!(r[3], 0.5 * -0.05 - 0.3 * 0.5, max_relative = 1e-12);
}

#[test]
fn ar_expansion_of_pure_ar_is_its_coefficients_padded() {
    let h = Arma::autoregressive(vec![0.8]).unwrap();
    let alpha = h.ar_expansion(5);
    assert_relative_eq!(alpha[0], 0.8);
    assert!(alpha[1..].iter().all(|a| a.abs() < 1e-15));
}

#[test]
fn ar_expansion_of_ma_1_is_geometric() {
    // H = 1 + ϑ q⁻¹ → H⁻¹ = Σ (−ϑ)^k q^{-k}, α_k = −(−ϑ)^k.
    let theta = 0.4;
    let h = Arma::new(vec![], vec![theta]).unwrap();
    for (k, a) in h.ar_expansion(8).iter().enumerate() {
        assert_relative_eq!(*a, -(-theta).powi(k as i32 + 1), max_relative = 1e-12);
    }
}

#[test]
fn ar_expansion_predicts_the_filtered_series() {
    // v(k) − Σ α_k v(k−k') must give back e(k) once the truncation tail is negligible.
    let h = Arma::new(vec![0.6, -0.2], vec![0.3]).unwrap();
    let e: Vec<f64> = (0..200)
        .map(|k| ((k * 37 % 11) as f64 - 5.0) / 3.0)
        .collect();
    let v = h.filter(&e);
    let alpha = h.ar_expansion(60);
    for k in 100..200 {
        let predicted: f64 = (1..=60).map(|l| alpha[l - 1] * v[k - l]).sum();
        assert_relative_eq!(v[k] - predicted, e[k], epsilon = 1e-10);
    }
}

#[test]
fn filter_then_inverse_returns_input() {
    let h = Arma::new(vec![1.2, -0.5], vec![0.4, 0.2]).unwrap();
    let e: Vec<f64> = (0..500)
        .map(|k| (k as f64 * 0.37).sin() + (k % 7) as f64)
        .collect();
    let back = h.inverse_filter(&h.filter(&e)).unwrap();
    for (a, b) in back.iter().zip(&e) {
        assert_relative_eq!(*a, *b, epsilon = 1e-9);
    }
}

#[test]
fn stability_test_matches_known_roots() {
    assert!(Arma::autoregressive(vec![0.9]).unwrap().is_stable());
    assert!(!Arma::autoregressive(vec![1.0]).unwrap().is_stable());
    assert!(!Arma::autoregressive(vec![-1.1]).unwrap().is_stable());
    // (1 − 0.5z⁻¹)(1 − 0.9z⁻¹) = 1 − 1.4z⁻¹ + 0.45z⁻² → φ = [1.4, −0.45], stable.
    assert!(Arma::autoregressive(vec![1.4, -0.45]).unwrap().is_stable());
    // (1 − 0.5z⁻¹)(1 − 1.2z⁻¹) = 1 − 1.7z⁻¹ + 0.6z⁻² → φ = [1.7, −0.6], unstable.
    assert!(!Arma::autoregressive(vec![1.7, -0.6]).unwrap().is_stable());
    // Complex pair of modulus 0.95 vs 1.05: φ = [2r cos w, −r²].
    let w = 0.7_f64;
    assert!(
        Arma::autoregressive(vec![2.0 * 0.95 * w.cos(), -0.95 * 0.95])
            .unwrap()
            .is_stable()
    );
    assert!(
        !Arma::autoregressive(vec![2.0 * 1.05 * w.cos(), -1.05 * 1.05])
            .unwrap()
            .is_stable()
    );
    // Trailing zeros do not matter; white noise is stable.
    assert!(
        Arma::autoregressive(vec![0.5, 0.0, 0.0])
            .unwrap()
            .is_stable()
    );
    assert!(Arma::white().is_stable());
}

#[test]
fn non_invertible_ma_is_refused_for_whitening() {
    let h = Arma::new(vec![0.5], vec![1.5]).unwrap();
    assert!(matches!(
        h.inverse_filter(&[1.0, 2.0]),
        Err(SignalError::NonInvertibleMa { .. })
    ));
    assert!(ArmaInverse::new(&h).is_err());
}

#[test]
fn non_finite_coefficients_are_refused() {
    let err = Arma::new(vec![0.5, f64::NAN], vec![]).unwrap_err();
    assert!(
        matches!(&err, SignalError::NonFinite { what, index: 1, .. } if what == "ar coefficients")
    );
    assert!(err.to_string().contains("index 1"));
    assert!(Arma::new(vec![], vec![f64::INFINITY]).is_err());
}

#[test]
fn streaming_matches_whole_series_and_resets() {
    let h = Arma::new(vec![0.7], vec![0.2]).unwrap();
    let e = [0.3, -1.0, 2.0, 0.5];
    let whole = h.filter(&e);
    let mut f = ArmaFilter::new(&h);
    let streamed: Vec<f64> = e.iter().map(|&x| f.step(x)).collect();
    assert_eq!(whole, streamed);
    f.reset();
    assert_relative_eq!(f.step(1.0), 1.0);
}
