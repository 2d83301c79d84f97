//! Reading a bench sweep's results: one directory per point, complete when it holds a `done`
//! file naming the point (`point=a:b:c`), and JSON result files.

use crate::error::input;
use anyhow::Result;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Every complete point under `dir`: its directory and the fields of the point it names
/// (`done`'s `point=` value split at `:`), in directory order; directories without `done`
/// are skipped (unfinished).
///
/// # Errors
/// An unreadable `dir`.
pub(crate) fn complete_points(dir: &Path) -> Result<Vec<(PathBuf, Vec<String>)>> {
    let name = dir.display().to_string();
    let entries = std::fs::read_dir(dir).map_err(|e| input(format!("{name}: cannot read: {e}")))?;
    Ok(entries
        .flatten()
        .filter_map(|e| {
            let p = e.path();
            let done = std::fs::read_to_string(p.join("done")).ok()?;
            let spec = done.trim().trim_start_matches("point=");
            let fields = spec.split(':').map(str::to_string).collect();
            Some((p, fields))
        })
        .collect())
}

/// The refusal for a point whose `done` file names no point of the sweep's form.
pub(crate) fn not_a_point(dir: &Path) -> anyhow::Error {
    input(format!("{}: `done` does not name a point", dir.display()))
}

/// The result files `{stem}-seed-{seed}.json` under `dir` that exist, for seeds 0 to 7.
///
/// # Errors
/// One of them unreadable or not JSON.
pub(crate) fn seed_results(dir: &Path, stem: &str) -> Result<Vec<Value>> {
    (0..8)
        .map(|seed| dir.join(format!("{stem}-seed-{seed}.json")))
        .filter(|f| f.exists())
        .map(|f| read_json(&f))
        .collect()
}

/// A JSON result file, its name in the error when it cannot be read or parsed.
pub(crate) fn read_json(path: &Path) -> Result<Value> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| input(format!("{name}: cannot read: {e}")))?;
    serde_json::from_str(&text).map_err(|e| input(format!("{name}: {e}")))
}

/// The `main` of a sweep's figure example: `[DIR] [OUT.png]` from the command line (defaults
/// `dir` and `out`), `draw(DIR, OUT)` returning how many points it drew, then one line saying
/// what was written, or the error and exit code 2.
///
/// # Example
/// ```no_run
/// use armflow_trainer::plot::sweep::figure_main;
/// fn main() -> std::process::ExitCode {
///     figure_main("target/capacity", "bench/capacity.png", |_dir, _out| Ok(0))
/// }
/// ```
pub fn figure_main(
    dir: &str,
    out: &str,
    draw: impl FnOnce(&Path, &Path) -> Result<usize>,
) -> std::process::ExitCode {
    let mut args = std::env::args_os().skip(1);
    let dir = args
        .next()
        .map_or_else(|| PathBuf::from(dir), PathBuf::from);
    let out = args
        .next()
        .map_or_else(|| PathBuf::from(out), PathBuf::from);
    match draw(&dir, &out) {
        Ok(n) => {
            println!("wrote {} ({n} points)", out.display());
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}
