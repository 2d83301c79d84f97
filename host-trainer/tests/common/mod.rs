//! Helpers the trainer's command-line tests share: running the `armflow` binary and a fresh
//! scratch folder.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `armflow` binary with `args` in the folder `cwd`.
pub fn armflow_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_armflow"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

/// An empty folder of its own for the test `name` of the suite `suite`, under the system's
/// temporary folder.
pub fn scratch(suite: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armflow-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
