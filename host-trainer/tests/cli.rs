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

/// `armflow import-urdf`: a malformed robot is one line naming the file and the element, exit
/// 2, nothing written; a good one writes a scene `armflow fk` reads.
#[test]
fn import_urdf_refuses_in_one_line_and_fk_reads_what_it_writes() {
    let d = scratch("urdf");
    let urdf = d.join("arm.urdf");
    let robot = |elbow: &str| {
        format!(
            "<robot name='two'><link name='base'/>\
             <link name='upper'><collision><geometry><sphere radius='0.05'/></geometry></collision></link>\
             <link name='fore'/>\
             <joint name='shoulder' type='revolute'><parent link='base'/><child link='upper'/>\
             <origin xyz='0 0 0.1'/><axis xyz='0 0 1'/><limit lower='-2' upper='2' effort='1' velocity='1'/></joint>\
             <joint name='elbow' type='{elbow}'><parent link='upper'/><child link='fore'/>\
             <origin xyz='0 0 0.4'/><axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>\
             </robot>"
        )
    };
    let out = d.join("arm.toml");
    let import = |extra: &[&str]| {
        let mut args = vec![
            "import-urdf",
            urdf.to_str().unwrap(),
            "--base-link",
            "base",
            "--tip-link",
            "fore",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        armflow(&args)
    };
    std::fs::write(&urdf, robot("prismatic")).unwrap();
    let o = import(&[]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with(&format!(
            "error: {}: joint `elbow`: a prismatic joint",
            urdf.display()
        )),
        "{err}"
    );
    assert!(!out.exists());
    std::fs::write(&urdf, robot("revolute")).unwrap();
    let o = import(&["--tool", "0,0,0.1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).starts_with(&format!("wrote {}: 2 joints, 3 links", out.display())));
    let q = d.join("q.csv");
    std::fs::write(&q, "0,0\n").unwrap();
    let o = armflow(&[
        "fk",
        "--scene",
        out.to_str().unwrap(),
        "--input",
        q.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    // Straight up: 0.1 + 0.4 to the tip, the tool 0.1 above it.
    assert_eq!(
        text.lines().nth(1),
        Some("0.0,0.0,0.6,0.0,0.0,0.0,1.0"),
        "{text}"
    );
    let o = armflow(&[
        "fk",
        "--scene",
        out.to_str().unwrap(),
        "--input",
        q.to_str().unwrap(),
        "--capsules",
    ]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.lines().nth(1).unwrap().starts_with("0,upper,"),
        "{text}"
    );
}
