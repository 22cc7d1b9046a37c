//! Step-response curves from a CSV beside the model file: the binary reads it
//! (the library does no IO), and a curve inline or from the file is the same model.

use std::fs;

use crate::{assert_bad_input, mpm, path, stderr, stdout};

const SISO: &str = include_str!("../../../scenarios/scenarios/siso-dither.toml");

/// 2 e^{−2s}/(10s + 1) sampled at Ts = 1 for 80 samples, as a controller stores it.
fn curve() -> Vec<f64> {
    (1..=80)
        .map(|l| {
            let t = l as f64 - 2.0;
            if t <= 0.0 {
                0.0
            } else {
                2.0 * (1.0 - (-t / 10.0).exp())
            }
        })
        .collect()
}

#[test]
fn a_curve_from_the_csv_beside_the_model_is_the_inline_curve() {
    let dir = tempfile::tempdir().unwrap();
    let values: Vec<String> = curve().iter().map(|s| format!("{s:?}")).collect();
    let with =
        |source: &str| SISO.replace("delay = [[2.0]]\n", &format!("delay = [[2.0]]\n{source}\n"));
    let inline = with(&format!(
        "\n[[model.channel]]\noutput = 1\ninput = 1\nkind = \"step_response\"\ncoefficients = [{}]",
        values.join(", ")
    ));
    let from_file = with("step_response_file = \"curves.csv\"");
    fs::create_dir(dir.path().join("model")).unwrap();
    fs::write(
        dir.path().join("model/curves.csv"),
        format!("G11\n{}\n", values.join("\n")),
    )
    .unwrap();
    let a = dir.path().join("inline.toml");
    let b = dir.path().join("model/file.toml");
    fs::write(&a, inline).unwrap();
    fs::write(&b, from_file).unwrap();
    let run = |p: &std::path::Path| mpm(&["run", path(p), "--samples", "2000"]);
    let (x, y) = (run(&a), run(&b));
    assert!(
        x.status.success() && y.status.success(),
        "{}{}",
        stderr(&x),
        stderr(&y)
    );
    assert_eq!(
        stdout(&x).replace("inline.toml", "F"),
        stdout(&y).replace("file.toml", "F")
    );
    assert!(stdout(&x).contains("G11"), "{}", stdout(&x));

    // A file that is not there, or not numbers: exit 2 naming the key and file.
    fs::remove_file(dir.path().join("model/curves.csv")).unwrap();
    assert_bad_input(&run(&b), &["model.step_response_file", "curves.csv"]);
    fs::write(dir.path().join("model/curves.csv"), "G11\n0\nzero\n").unwrap();
    assert_bad_input(&run(&b), &["curves.csv", "line 3", "G11"]);
}
