//! `model-corrected.toml` end to end: `mpm run --out` writes it, `mpm diagnose
//! --model` on it with the same data locates nothing, and its own `--out` writes
//! none when nothing was located.

use crate::{mpm, path, stdout};

#[test]
fn the_corrected_model_of_a_run_locates_nothing_on_the_same_data() {
    let dir = tempfile::tempdir().unwrap();
    let out = path(dir.path());
    let run = mpm(&["run", "wood-berry-g21-gain", "--out", out]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = stdout(&run);
    assert!(text.contains("G21: gain "), "{text}");
    assert!(text.contains("Corrected model: G21 gain 6.6 → "), "{text}");
    let corrected = dir.path().join("wood-berry-g21-gain-model-corrected.toml");
    let written = std::fs::read_to_string(&corrected).unwrap();
    assert!(written.contains("# G21: gain 6.6 → "), "{written}");

    let data = dir.path().join("wood-berry-g21-gain.csv");
    let again = dir.path().join("again");
    let diagnosis = mpm(&[
        "diagnose",
        "--model",
        path(&corrected),
        "--data",
        path(&data),
        "--skip",
        "500",
        "--json",
        "--out",
        path(&again),
    ]);
    assert!(
        diagnosis.status.success(),
        "{}",
        String::from_utf8_lossy(&diagnosis.stderr)
    );
    let report: serde_json::Value = serde_json::from_str(&stdout(&diagnosis)).unwrap();
    assert_eq!(report["located"]["granger_wald"], serde_json::json!([]));
    assert_eq!(report["estimates"]["rows"], serde_json::json!([]));
    assert!(!again.join("model-corrected.toml").exists());
}

/// `[analysis] estimate_rule = "joint"` chooses the joint Granger rule's
/// verdicts: both wrong channels of the one output are estimated together,
/// each text line names the other, and the JSON rows say so too;
/// `bias_correction = false` leaves the whole fit's values (`kind = "off"`).
#[test]
fn the_estimate_rule_is_an_analysis_key_and_the_text_names_the_joint_fit() {
    // The scenarios crate's 1 × 2 loop with G11 and G12 wrong, dithered.
    let scenario = |analysis: &str| {
        format!(
            "{}\n[analysis]\n{analysis}\n",
            include_str!("../../../scenarios/test_data/two-on-one-output.toml")
        )
    };
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("two.toml");
    std::fs::write(&file, scenario("estimate_rule = \"joint\"")).unwrap();
    let run = mpm(&["run", path(&file)]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = stdout(&run);
    assert!(text.contains("(granger_joint verdicts;"), "{text}");
    assert!(text.contains("split-half bias-corrected"), "{text}");
    for (channel, other) in [("G11", "G12"), ("G12", "G11")] {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{channel}: gain ")))
            .unwrap_or_else(|| panic!("no {channel} line: {text}"));
        assert!(
            line.ends_with(&format!("fitted jointly with {other}")),
            "{line}"
        );
    }

    std::fs::write(
        &file,
        scenario("estimate_rule = \"joint\"\nbias_correction = false"),
    )
    .unwrap();
    let run = mpm(&["run", path(&file), "--json"]);
    let report: serde_json::Value = serde_json::from_str(&stdout(&run)).unwrap();
    let rows = report["estimates"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2, "{rows:?}");
    for row in rows {
        assert_eq!(row["bias_correction"]["kind"], "off", "{row}");
        assert_eq!(row["jointly_with"].as_array().unwrap().len(), 1, "{row}");
    }

    std::fs::write(&file, scenario("estimate_rule = \"all\"")).unwrap();
    let bad = mpm(&["run", path(&file)]);
    assert_eq!(bad.status.code(), Some(2));
    let message = String::from_utf8_lossy(&bad.stderr);
    assert!(
        message.contains("analysis.estimate_rule")
            && message.contains("\"wald\", \"paper\" or \"joint\""),
        "{message}"
    );
}
