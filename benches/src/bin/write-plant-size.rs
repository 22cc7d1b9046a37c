//! Writes the plant-size model and data of `benches::plant_size` as files, for
//! timing `mpm diagnose` as a whole process:
//!
//! ```text
//! write-plant-size OUTPUTS INPUTS SAMPLES DIR
//! mpm diagnose --model DIR/model.toml --data DIR/data.csv --baseline DIR/baseline.csv
//! ```

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::process::ExitCode;

use benches::plant_size::{model_toml, open_loop_data};

fn write_csv(path: &Path, inputs: &[Vec<f64>], outputs: &[Vec<f64>]) -> std::io::Result<()> {
    let mut out = BufWriter::new(File::create(path)?);
    let mut header = vec!["t".to_owned()];
    header.extend((1..=inputs.len()).map(|j| format!("u{j}")));
    header.extend((1..=outputs.len()).map(|i| format!("y{i}")));
    writeln!(out, "{}", header.join(","))?;
    for k in 0..inputs.first().map_or(0, Vec::len) {
        write!(out, "{k}")?;
        for series in inputs.iter().chain(outputs) {
            write!(out, ",{}", series[k])?;
        }
        writeln!(out)?;
    }
    out.flush()
}

fn run(args: &[String]) -> Result<(), String> {
    let [outputs, inputs, samples, dir] = args else {
        return Err("usage: write-plant-size OUTPUTS INPUTS SAMPLES DIR".to_owned());
    };
    let number = |text: &str| {
        text.parse::<usize>()
            .ok()
            .filter(|&n| n > 0)
            .ok_or(format!("`{text}`: expected a positive integer"))
    };
    let (outputs, inputs, samples) = (number(outputs)?, number(inputs)?, number(samples)?);
    let dir = Path::new(dir);
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let text = model_toml(outputs, inputs);
    let model = scenarios::ModelSpec::from_toml(&text, "model.toml").map_err(|e| e.to_string())?;
    std::fs::write(dir.join("model.toml"), &text).map_err(|e| e.to_string())?;
    for (name, seed, healthy) in [("data.csv", 1, false), ("baseline.csv", 2, true)] {
        let data = open_loop_data(&model.matrix, samples, seed, healthy);
        let path = dir.join(name);
        write_csv(&path, &data.inputs, &data.outputs)
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("write-plant-size: {message}");
            ExitCode::from(2)
        }
    }
}
