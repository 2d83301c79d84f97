//! The `armflow` binary itself: exit codes, one-line errors, nothing half written.

use std::path::PathBuf;
use std::process::{Command, Output};

fn armflow(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_armflow"))
        .args(args)
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armflow-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn malformed_scene_is_one_line_exit_two_and_writes_nothing() {
    let d = scratch("scene");
    let bad = d.join("bad.toml");
    std::fs::write(
        &bad,
        "[arm]\nlinks = [1.0, 1.0]\n[[obstacles]]\ncenter = [1.0, 1.0]\nradius = -1\n",
    )
    .unwrap();
    let out_dir = d.join("plots");
    let o = armflow(&[
        "plot",
        "--scene",
        bad.to_str().unwrap(),
        "--out-dir",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.starts_with("error: ")
            && e.contains("bad.toml: obstacles[0].radius: must be positive, got -1"),
        "{e}"
    );
    assert!(o.stdout.is_empty());
    assert!(!out_dir.exists());
}

#[test]
fn usage_and_input_errors_exit_two() {
    let o = armflow(&["sample", "--solver", "rk4"]);
    assert_eq!(o.status.code(), Some(2));
    let o = armflow(&["sample", "--n", "99999999999"]);
    assert_eq!(o.status.code(), Some(2));
    let d = scratch("input");
    let missing = d.join("none").join("s.csv");
    let o = armflow(&["sample", "--n", "5", "--out", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).lines().count(), 1);
    let o = armflow(&["info", d.join("nope.postcard").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).starts_with("error: "));
    let o = armflow(&["sample", "--steps", "0"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn sample_to_file_then_check_it() {
    let d = scratch("roundtrip");
    let csv = d.join("s.csv");
    let o = armflow(&[
        "sample",
        "--n",
        "20",
        "--seed",
        "9",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let o = armflow(&["check", "--input", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert_eq!(text.lines().next(), Some("free,clearance"));
    assert_eq!(text.lines().count(), 21);
    let o = armflow(&["info", "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["supported"], true);
}

#[test]
fn component_flags_are_checked_and_info_prints_the_table() {
    let d = scratch("components");
    let out = d.join("w.postcard");
    for (flag, value, says) in [
        (
            "--components",
            "3",
            "expected auto or one of 1, 4, 8, 16, 32",
        ),
        ("--component-method", "dbscan", "unknown method `dbscan`"),
        ("--spread", "0", "--spread must be positive"),
        ("--data", "0", "--data must be at least 1"),
    ] {
        let o = armflow(&["train", flag, value, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        let e = stderr(&o);
        assert!(e.contains(says), "{flag}: {e}");
        assert!(!out.exists());
    }
    // A short mixture training: the table is in the file and `info` shows it.
    let o = armflow(&[
        "train",
        "--steps",
        "50",
        "--data",
        "4000",
        "--components",
        "4",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["components"], 4);
    assert_eq!(r["pieces"], 3, "the seed scene's free space is three bands");
    let o = armflow(&["info", out.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("components      4 ("), "{text}");
    assert_eq!(text.matches("  weight 0.").count(), 4, "{text}");
    let o = armflow(&["sample", "--weights", out.to_str().unwrap(), "--n", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = armflow(&[
        "velocity",
        "--weights",
        out.to_str().unwrap(),
        "--t",
        "0",
        "--component",
        "9",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("has components 0 to 3"),
        "{}",
        stderr(&o)
    );
}
