//! Helpers the trainer's command-line tests share: running the `armflow` binary and a fresh
//! scratch folder.

use std::path::Path;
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
/// temporary folder, removed with everything in it when dropped (when the test ends, passed or
/// failed).
pub fn scratch(suite: &str, name: &str) -> Scratch {
    Scratch(
        tempfile::Builder::new()
            .prefix(&format!("armflow-{suite}-{name}-"))
            .tempdir()
            .unwrap(),
    )
}

/// A test's scratch folder ([`scratch`]): its path, and the folder removed on drop.
pub struct Scratch(tempfile::TempDir);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}
