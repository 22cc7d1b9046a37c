//! The plain Granger test against R's `lmtest::grangertest` on statsmodels'
//! `macrodata` (test_data/README.md), and its checks.

use causality::{CausalityError, GrangerTestSettings, granger_test};

const MACRODATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../test_data/macrodata/macrodata.csv"
);

/// The named column of the macro data.
fn macro_column(name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(MACRODATA).expect("the macro data");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(|h| h.trim().trim_matches('"').to_owned())
        .collect();
    let index = header.iter().position(|h| h == name).expect("a column");
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .nth(index)
                .expect("a field")
                .trim()
                .parse()
                .expect("a number")
        })
        .collect()
}

/// `scale · Δ log x`.
fn growth(x: &[f64], scale: f64) -> Vec<f64> {
    x.windows(2)
        .map(|w| scale * (w[1].ln() - w[0].ln()))
        .collect()
}

#[test]
fn consumption_on_gdp_at_order_two_is_rs_grangertest() {
    let gdp = growth(&macro_column("realgdp"), 1.0);
    let consumption = growth(&macro_column("realcons"), 1.0);
    assert_eq!(gdp.len(), 202);
    let test = granger_test(&consumption, &gdp, 2, &GrangerTestSettings::default()).unwrap();
    assert_eq!((test.df_num, test.df_denom), (2, 195));
    // R prints 0.243097 and 0.7844328: half a unit of the last digit.
    assert!((test.f_stat - 0.243097).abs() < 5e-7, "F = {}", test.f_stat);
    assert!(
        (test.p_value - 0.7844328).abs() < 5e-8,
        "p = {}",
        test.p_value
    );
    let f = ((test.rss_restricted - test.rss_full) / 2.0) / (test.rss_full / 195.0);
    assert!((f - test.f_stat).abs() < 1e-9 * test.f_stat);
}

#[test]
fn gdp_on_investment_at_order_four_is_rs_grangertest() {
    let gdp = growth(&macro_column("realgdp"), 400.0);
    let investment = growth(&macro_column("realinv"), 400.0);
    let test = granger_test(&gdp, &investment, 4, &GrangerTestSettings::default()).unwrap();
    assert_eq!((test.df_num, test.df_denom), (4, 189));
    let relative = |a: f64, b: f64| (a - b).abs() / b;
    assert!(
        relative(test.f_stat, 1.589672703015157) < 1e-10,
        "F = {}",
        test.f_stat
    );
    assert!(
        relative(test.p_value, 0.178717196987075) < 1e-10,
        "p = {}",
        test.p_value
    );
}

#[test]
fn the_sample_rule_is_a_setting_and_bad_input_is_named() {
    let gdp = growth(&macro_column("realgdp"), 1.0);
    let consumption = growth(&macro_column("realcons"), 1.0);
    // 202 rows: order 9 leaves 193 ≥ 10 · 19; order 10 leaves 192 < 10 · 21.
    let default = GrangerTestSettings::default();
    assert!(granger_test(&consumption, &gdp, 9, &default).is_ok());
    assert!(matches!(
        granger_test(&consumption, &gdp, 10, &default),
        Err(CausalityError::TooFewSamples { regressors: 21, .. })
    ));
    // One residual degree of freedom, as R and statsmodels ask: order 66 leaves
    // 136 rows for 133 regressors.
    let loose = GrangerTestSettings {
        samples_per_regressor: 1,
    };
    let test = granger_test(&consumption, &gdp, 66, &loose).unwrap();
    assert_eq!(test.df_denom, 136 - 133);
    assert!(matches!(
        granger_test(&consumption, &gdp, 0, &default),
        Err(CausalityError::InvalidSetting { field: "order", .. })
    ));
    let err = granger_test(&consumption[1..], &gdp, 2, &default).unwrap_err();
    assert!(err.to_string().contains("cause has 202"), "{err}");
    let err = granger_test(&consumption, &vec![1.0; 202], 2, &default).unwrap_err();
    assert_eq!(
        err,
        CausalityError::ConstantSeries {
            series: "cause".into()
        }
    );
}

#[test]
fn both_pairs_at_orders_one_to_nine_are_statsmodels_grangercausalitytests() {
    // Exported once by test_data/macrodata/export-statsmodels.py (statsmodels
    // 0.15.0, `ssr_ftest`); the same per-lag sample as R.
    let exported = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../test_data/macrodata/statsmodels-granger.csv"
    ))
    .expect("the exported values");
    let pairs = [
        (
            "realcons~realgdp",
            growth(&macro_column("realcons"), 1.0),
            growth(&macro_column("realgdp"), 1.0),
        ),
        (
            "realgdp~realinv",
            growth(&macro_column("realgdp"), 400.0),
            growth(&macro_column("realinv"), 400.0),
        ),
    ];
    let mut checked = 0;
    for line in exported.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let (_, target, cause) = pairs
            .iter()
            .find(|(name, ..)| *name == cells[0])
            .expect("a known pair");
        let order: usize = cells[1].parse().unwrap();
        let (f, p): (f64, f64) = (cells[2].parse().unwrap(), cells[3].parse().unwrap());
        let df: (usize, usize) = (cells[4].parse().unwrap(), cells[5].parse().unwrap());
        let test = granger_test(target, cause, order, &GrangerTestSettings::default()).unwrap();
        assert_eq!((test.df_num, test.df_denom), df, "{line}");
        assert!(
            (test.f_stat - f).abs() <= 1e-10 * f,
            "{line}: F = {}",
            test.f_stat
        );
        assert!(
            (test.p_value - p).abs() <= 1e-10 * p,
            "{line}: p = {}",
            test.p_value
        );
        checked += 1;
    }
    assert_eq!(checked, 18);
}
