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
