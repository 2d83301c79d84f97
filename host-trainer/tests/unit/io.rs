//! Tests of `armflow_trainer::io`.

use anyhow::Result;
use armflow_trainer::error::exit_code;
use armflow_trainer::io::{write_atomic, write_atomic_with};
use std::io::Write;

/// What `write` writes, as text: a command's output in a unit test.
pub fn written(write: impl FnOnce(&mut dyn Write) -> Result<()>) -> String {
    let mut out = Vec::new();
    write(&mut out).unwrap();
    String::from_utf8(out).unwrap()
}

fn scratch(name: &str) -> crate::common::Scratch {
    crate::common::scratch("io", name)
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
    assert_eq!(exit_code(&e), 2);
}
