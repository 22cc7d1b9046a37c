//! Standard output of the commands.

use anyhow::Result;

/// Writes to standard output. A reader that went away (`mpm run | head`) ends the
/// program quietly with success, as for any Unix filter, instead of a panic.
pub fn emit(text: &str) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(err) => Err(anyhow::anyhow!("cannot write to standard output: {err}")),
    }
}
