//! Atomic file writes (a temporary file in the same directory, then a rename), reads that name
//! the file they fail on, and buffered writes to stdout.

use crate::error::input;
use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary name used while `path` is being written (`.name.<pid>.tmp` beside it).
fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Writes the file at `path` through `fill`, so that it either appears complete or not at all.
///
/// `fill` writes into a temporary file beside `path`; on success the file is flushed, synced
/// and renamed over `path`; on any error the temporary file is removed and `path` is untouched.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> Result<()>,
) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(input(format!(
            "{}: directory {} does not exist",
            path.display(),
            dir.display()
        )));
    }
    let tmp = temp_path(path);
    let result = (|| -> Result<()> {
        let file = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot create {}", tmp.display()))?;
        let mut w = std::io::BufWriter::new(file);
        fill(&mut w)?;
        let file = w
            .into_inner()
            .map_err(|e| anyhow::anyhow!("cannot write {}: {}", tmp.display(), e.error()))?;
        file.sync_all()
            .with_context(|| format!("cannot sync {}", tmp.display()))?;
        std::fs::rename(&tmp, path)
            .with_context(|| format!("cannot rename {} to {}", tmp.display(), path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| {
        w.write_all(bytes)?;
        Ok(())
    })
}

/// Runs `write` on a buffered, locked stdout, then flushes it: the `run` of a command that
/// writes through its `run_to`.
pub fn to_stdout(write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    write(&mut out)?;
    out.flush()?;
    Ok(())
}

/// Prints a command's result on stdout (through [`to_stdout`]): one line of JSON with `json`,
/// else the text `text` writes for it.
pub fn report<R: serde::Serialize>(
    r: &R,
    json: bool,
    text: impl FnOnce(&mut dyn Write, &R) -> Result<()>,
) -> Result<()> {
    to_stdout(|out| {
        if json {
            writeln!(out, "{}", serde_json::to_string(r)?)?;
            Ok(())
        } else {
            text(out, r)
        }
    })
}

/// Reads a whole file, with an input error naming it when it cannot be read.
pub fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| input(format!("{}: cannot read: {e}", path.display())))
}
