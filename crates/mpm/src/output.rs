//! Where the commands' output goes: standard output, or a file written
//! atomically. Both take a writer callback, so CSV, JSON and text are streamed
//! through a `BufWriter` instead of being built as one `String` first.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::Result;

use crate::error::BadInput;

/// The IO error in `err`'s chain, if any.
fn io_error(err: &anyhow::Error) -> Option<&io::Error> {
    err.chain()
        .find_map(|cause| cause.downcast_ref::<io::Error>())
}

/// Runs `write` on a buffered standard output and flushes it. A reader that
/// went away (`mpm run | head`) ends the program quietly with success, as for any
/// Unix filter, instead of a panic; another write error is reported. An error of
/// `write` that is not about writing (a simulation that diverged midway) is
/// returned as it is, after what was written so far is flushed.
pub fn to_stdout(write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let result = write(&mut out).and_then(|()| Ok(out.flush()?));
    match result {
        Ok(()) => Ok(()),
        Err(err) => match io_error(&err) {
            Some(io) if io.kind() == io::ErrorKind::BrokenPipe => std::process::exit(0),
            Some(io) => Err(anyhow::anyhow!("cannot write to standard output: {io}")),
            None => {
                // Keep what was written before the failure; the error follows it.
                let _ = out.flush();
                Err(err)
            }
        },
    }
}

/// Writes `text` to standard output (see [`to_stdout`]).
pub fn emit(text: &str) -> Result<()> {
    to_stdout(|out| Ok(out.write_all(text.as_bytes())?))
}

/// Writes the file `path` through `write` so that a failure leaves no partial
/// file: the bytes go through a `BufWriter` to a temporary file beside it, which
/// is synced and renamed into place at the end, and removed on any error (of the
/// writing or of `write` itself).
pub fn to_file(path: &Path, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let file_name = path
        .file_name()
        .ok_or_else(|| BadInput::new(format!("{}: not a file path", path.display())))?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let temp = dir.join(format!(
        ".{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> Result<()> {
        let mut out = BufWriter::new(fs::File::create(&temp)?);
        write(&mut out)?;
        let file = out.into_inner().map_err(io::IntoInnerError::into_error)?;
        file.sync_all()?;
        fs::rename(&temp, path)?;
        Ok(())
    })();
    if let Err(err) = result {
        let _ = fs::remove_file(&temp);
        return Err(match io_error(&err) {
            Some(io) => BadInput::new(format!("{}: cannot write: {io}", path.display())).into(),
            None => err,
        });
    }
    Ok(())
}

/// Writes `contents` to `path` atomically (see [`to_file`]).
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<()> {
    to_file(path, |out| Ok(out.write_all(contents)?))
}

/// Writes `value` as pretty JSON and a line end, the form of every report file.
pub fn write_json(out: &mut dyn Write, value: &impl serde::Serialize) -> Result<()> {
    // An IO error inside serde_json's error becomes the io::Error it wraps, so a
    // closed pipe is still seen as one.
    serde_json::to_writer_pretty(&mut *out, value).map_err(io::Error::from)?;
    out.write_all(b"\n")?;
    Ok(())
}
