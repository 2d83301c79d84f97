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

/// What `write` writes, as text: a command's output in a unit test.
#[cfg(test)]
pub(crate) fn written(write: impl FnOnce(&mut dyn Write) -> Result<()>) -> String {
    let mut out = Vec::new();
    write(&mut out).unwrap();
    String::from_utf8(out).unwrap()
}

/// Reads a whole file, with an input error naming it when it cannot be read.
pub fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| input(format!("{}: cannot read: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("armflow-io-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn writes_whole_file_and_leaves_no_temp() {
        let d = scratch("ok");
        let p = d.join("a.csv");
        write_atomic(&p, b"hello").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"hello");
        write_atomic(&p, b"again").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"again");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
    }

    #[test]
    fn failure_leaves_old_file_and_no_temp() {
        let d = scratch("fail");
        let p = d.join("a.csv");
        write_atomic(&p, b"old").unwrap();
        let r = write_atomic_with(&p, |w| {
            w.write_all(b"half")?;
            anyhow::bail!("boom")
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        let missing = d.join("nope").join("x.csv");
        let e = write_atomic(&missing, b"x").unwrap_err();
        assert_eq!(crate::error::exit_code(&e), 2);
    }
}
