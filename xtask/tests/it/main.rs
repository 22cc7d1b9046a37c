//! `cargo xtask reproduce-figures --quick` as a user runs it: the binary is
//! spawned into temporary folders.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use scenarios::sweep::{FAMILIES, RATES};

/// Runs `reproduce-figures --quick --out DIR` in a new temporary folder.
fn reproduce_quick() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let output = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["reproduce-figures", "--quick", "--out"])
        .arg(dir.path())
        .output()
        .expect("the xtask binary starts");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    dir
}

/// One quick run shared by the tests of this binary.
fn shared_run() -> &'static Path {
    static RUN: OnceLock<tempfile::TempDir> = OnceLock::new();
    RUN.get_or_init(reproduce_quick).path()
}

/// Every figure with text its SVG must hold: the case in the title and the axes.
const FIGURES: &[(&str, &[&str])] = &[
    (
        "fig3",
        &[
            "Figure 3",
            "healthy plant",
            "model order n (lags, samples)",
            "residual variance σ² (ds units²)",
        ],
    ),
    (
        "fig4",
        &[
            "Figure 4",
            "G21 gain 50 % high",
            "model order n (lags, samples)",
            "ds_y2 ~ u1",
        ],
    ),
    (
        "fig5",
        &[
            "Figure 5",
            "G21 gain 50 % high",
            "AR coefficient α_k (dimensionless)",
            "ds_y2 ~ u2",
        ],
    ),
    (
        "fig6",
        &[
            "Figure 6",
            "ds_y2 ~ u1 against the noise model",
            "coefficient index k (lag, samples)",
        ],
    ),
    (
        "fig7",
        &[
            "Figure 7",
            "ds_y2 ~ u2 against the noise model",
            "coefficient index k (lag, samples)",
        ],
    ),
    (
        "fig8",
        &[
            "Figure 8",
            "G12 gain 50 % high, G21 τ doubled",
            "model order n (lags, samples)",
        ],
    ),
    (
        "fig9",
        &[
            "Figure 9",
            "G12 gain 50 % high, G21 τ doubled",
            "AR coefficient α_k (dimensionless)",
            "ds_y1 ~ u2",
        ],
    ),
    (
        "trajectories-wood-berry-healthy",
        &[
            "Closed loop",
            "healthy plant",
            "time t (min)",
            "y (deviation, model units)",
        ],
    ),
    (
        "trajectories-wood-berry-g21-gain",
        &[
            "Closed loop",
            "G21 gain 50 % high",
            "time t (min)",
            "ds (output units)",
        ],
    ),
    (
        "trajectories-wood-berry-g12-gain-g21-tau",
        &[
            "Closed loop",
            "G21 τ doubled",
            "time t (min)",
            "u (deviation, model units)",
        ],
    ),
    (
        "wald-wood-berry-g21-gain",
        &[
            "Wald rule",
            "G21 gain 50 % high",
            "Wald statistic W (dimensionless, log scale)",
            "critical value",
        ],
    ),
    (
        "wald-wood-berry-g12-gain-g21-tau",
        &[
            "Wald rule",
            "G21 τ doubled",
            "causal pair (channel: input → output)",
        ],
    ),
    (
        "decussation-wood-berry-healthy",
        &[
            "Decussation",
            "healthy plant",
            "MQI (dimensionless)",
            "input u_j",
        ],
    ),
    (
        "decussation-wood-berry-g21-gain",
        &["Decussation", "G21 gain 50 % high", "CAID on the baseline"],
    ),
    (
        "decussation-wood-berry-g12-gain-g21-tau",
        &["Decussation", "G21 τ doubled", "disturbance ds_i"],
    ),
];

fn read(path: PathBuf) -> Vec<u8> {
    std::fs::read(&path).unwrap_or_else(|err| panic!("{}: {err}", path.display()))
}

#[test]
fn quick_run_writes_every_figure_as_svg_and_png_with_titles_and_axes() {
    let dir = shared_run();
    for (stem, needles) in FIGURES {
        let svg = read(dir.join(format!("{stem}.svg")));
        let text = String::from_utf8(svg).expect("SVG is UTF-8");
        assert!(text.starts_with("<svg"), "{stem}.svg: no SVG header");
        assert!(
            text.trim_end().ends_with("</svg>"),
            "{stem}.svg: not closed"
        );
        for needle in *needles {
            assert!(text.contains(needle), "{stem}.svg lacks `{needle}`");
        }
        let png = read(dir.join(format!("{stem}.png")));
        assert!(
            png.starts_with(&[0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a]),
            "{stem}.png: no PNG signature"
        );
        assert!(png.len() > 10_000, "{stem}.png: only {} bytes", png.len());
    }
    // Nothing else but the tables, the evaluation and its plots (every family ×
    // every rate, SVG and PNG) and the chart of the channel estimates.
    let mut written: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    written.sort();
    assert_eq!(
        written.len(),
        2 * FIGURES.len() + 1 + 2 + 2 * FAMILIES.len() * RATES.len() + 2,
        "{written:?}"
    );

    let tables = String::from_utf8(read(dir.join("tables.md"))).unwrap();
    assert!(tables.starts_with("<!-- reproduce-figures: begin"));
    assert!(
        tables
            .trim_end()
            .ends_with("<!-- reproduce-figures: end -->")
    );
    for needle in [
        "Quick run",
        "### Table 3",
        "### Table 4",
        "### Table 5",
        "### Table 6",
        "| MQI(2), G21 gain (Table 5) | 0.9697 |",
        "ds_y2 ~ u2, G21 gain (Fig. 7) | 8 of 20 |",
    ] {
        assert!(tables.contains(needle), "tables.md lacks `{needle}`");
    }
}

#[test]
fn quick_run_writes_the_evaluation_with_its_headline_numbers_and_plots() {
    let dir = shared_run();
    let doc = String::from_utf8(read(dir.join("evaluation.md"))).unwrap();
    for needle in [
        "# Evaluation: Monte-Carlo rates of every method",
        "**Quick mode** (2 runs per cell, N = 1000)",
        "## Headline numbers (N = 1000, 2 runs)",
        "| Granger+Wald |",
        "The F-test's false-alarm rate",
        "## Reading",
        "### `g21-gain`",
        "### `two-mismatch`",
        "### `noise-change`",
        "### `g11-tau`",
        "### `level-slope`",
        "### `random-8x8`",
        "How this family was chosen",
        "How often a location is confidently wrong",
        "Confidently false (a healthy channel in the located set",
        "![exact rate, wood-berry-g21-gain](sweep-wood-berry-g21-gain-exact.svg)",
        "<!-- estimate-accuracy: begin -->",
        "## Channel estimates over seeds (issue 24)",
        "| G21 gain × 1.5 | G21 | 1.5, 1 |",
        "| healthy plant | — |",
        "![Estimates against the plant](estimate-accuracy.svg)",
    ] {
        assert!(doc.contains(needle), "evaluation.md lacks `{needle}`");
    }
    let csv = String::from_utf8(read(dir.join("evaluation-rates.csv"))).unwrap();
    // (2 magnitudes × 5 scaled families + 1) cells × 8 methods, and the header.
    assert_eq!(csv.lines().count(), 1 + 11 * 8, "{csv}");
    assert!(csv.starts_with("method,scenario,magnitude,samples,runs,detected,detected_lo"));
    for family in [
        "wood-berry-g21-gain",
        "wood-berry-g12-gain-g21-tau",
        "wood-berry-noise-change",
        "wood-berry-g11-tau",
        "column-level-g22-slope",
        "random-8x8-g34-gain",
    ] {
        for rate in [
            "detected",
            "exact",
            "false-channel",
            "ambiguous",
            "confident-false",
        ] {
            let svg =
                String::from_utf8(read(dir.join(format!("sweep-{family}-{rate}.svg")))).unwrap();
            assert!(svg.contains("N = 1000 samples, 2 runs"), "{family} {rate}");
        }
    }
}

#[test]
fn the_same_seed_gives_byte_identical_svgs() {
    let first = shared_run();
    let second = reproduce_quick();
    for (stem, _) in FIGURES {
        let name = format!("{stem}.svg");
        assert!(
            read(first.join(&name)) == read(second.path().join(&name)),
            "{name} differs between two runs"
        );
    }
    assert_eq!(
        read(first.join("tables.md")),
        read(second.path().join("tables.md"))
    );
    for name in [
        "evaluation.md",
        "sweep-wood-berry-g21-gain-exact.svg",
        "estimate-accuracy.svg",
    ] {
        assert!(
            read(first.join(name)) == read(second.path().join(name)),
            "{name} differs between two runs"
        );
    }
}

/// `estimate-accuracy` rewrites only its block: the text around it stays, a
/// second run leaves the file as the first wrote it, and the chart is there.
#[test]
fn estimate_accuracy_replaces_only_its_block() {
    let dir = tempfile::tempdir().unwrap();
    let doc = dir.path().join("evaluation.md");
    std::fs::write(
        &doc,
        "# Before\n\n<!-- estimate-accuracy: begin -->\nold\n<!-- estimate-accuracy: end -->\n\nAfter.\n",
    )
    .unwrap();
    let run = || {
        let output = Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(["estimate-accuracy", "--quick", "--doc"])
            .arg(&doc)
            .arg("--out")
            .arg(dir.path())
            .output()
            .expect("the xtask binary starts");
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        String::from_utf8(read(doc.clone())).unwrap()
    };
    let first = run();
    assert!(
        first.starts_with("# Before\n\n<!-- estimate-accuracy: begin -->\n## Channel estimates"),
        "{first}"
    );
    assert!(
        first.ends_with("<!-- estimate-accuracy: end -->\n\nAfter.\n"),
        "{first}"
    );
    assert!(!first.contains("\nold\n"), "{first}");
    assert!(first.contains("**Quick mode**"), "{first}");
    assert_eq!(run(), first);
    let svg = String::from_utf8(read(dir.path().join("estimate-accuracy.svg"))).unwrap();
    assert!(svg.contains("Channel estimates against the plant"), "{svg}");
    assert!(read(dir.path().join("estimate-accuracy.png")).starts_with(&[0x89, b'P', b'N', b'G']));
}

#[test]
fn bad_arguments_exit_with_usage() {
    let output = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["reproduce-figures", "--bogus"])
        .output()
        .expect("the xtask binary starts");
    assert_eq!(output.status.code(), Some(2));
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(err.contains("unknown argument `--bogus`"), "{err}");
    assert!(err.contains("usage: cargo xtask"), "{err}");
}
