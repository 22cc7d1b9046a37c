//! Project automation, the matklad way: `cargo xtask <command>`.
//!
//! - `cargo xtask ci`: run the CI script `.ci/run` (formatting, lints, docs, the
//!   README's test command, benchmark compilation) from the workspace root.

use std::path::PathBuf;
use std::process::{Command, ExitCode};

fn workspace_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map_or(manifest.clone(), PathBuf::from)
}

fn main() -> ExitCode {
    let task = std::env::args().nth(1);
    match task.as_deref() {
        Some("ci") => {
            let root = workspace_root();
            match Command::new("bash")
                .arg(root.join(".ci/run"))
                .current_dir(&root)
                .status()
            {
                Ok(status) if status.success() => ExitCode::SUCCESS,
                Ok(_) => ExitCode::FAILURE,
                Err(err) => {
                    eprintln!("xtask: cannot run .ci/run: {err}");
                    ExitCode::FAILURE
                }
            }
        }
        _ => {
            eprintln!("usage: cargo xtask ci");
            ExitCode::from(2)
        }
    }
}
