//! `armflow goals`, `armflow train --goal` and `armflow reach`: solutions that reach their
//! goals collision-free, the baseline, and every refusal the command promises.

use armflow_core::reach::Tolerance;
use armflow_trainer::commands::reach::read_goals;
use armflow_trainer::scene::LoadedScene;
mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

/// `armflow` run in the repository's root, where the scenes and weights are.
fn armflow(args: &[&str]) -> Output {
    common::armflow_in(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")), args)
}

/// `armflow <command> --scene <UR5> <args>`.
fn on_ur5(command: &str, args: &[&str]) -> Output {
    armflow(&[&[command, "--scene", UR5], args].concat())
}

/// Asserts that the run succeeded, showing its stderr if not, and hands it back.
fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// The run's stdout, read as JSON.
fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap()
}

fn scratch(name: &str) -> common::Scratch {
    common::scratch("reach", name)
}

/// `armflow goals` on the UR5 scene with `args`, into `g.csv` in the folder `d`: its path.
fn ur5_goals(d: &Path, args: &[&str]) -> PathBuf {
    let g = d.join("g.csv");
    ok(on_ur5("goals", &[args, &["--out", s(&g)]].concat()));
    g
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// One line on stderr that contains `want`, exit 2, nothing on stdout.
fn refused(o: &Output, want: &str) {
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.contains(want), "{e}");
    assert!(o.stdout.is_empty());
}

const UR5: &str = "scenes/ur5-cell.toml";

#[test]
fn baseline_solutions_reach_their_goals_free_and_distinct() {
    let d = scratch("baseline");
    let goals = ur5_goals(&d, &["--n", "12", "--seed", "3"]);
    let out = d.join("o.csv");
    let r = json(&ok(on_ur5(
        "reach",
        &[
            "--goals",
            s(&goals),
            "--baseline",
            "--iterations",
            "30",
            "--out",
            s(&out),
            "--json",
        ],
    )));
    assert_eq!(r["goals"], 12);
    assert_eq!(r["starts"], "baseline");
    assert!(r["raw_position_error_median_m"].is_null());
    let solved = r["solved"].as_u64().unwrap();
    assert!(solved >= 10, "{r}");
    assert!(r["valid_draws"].as_u64().unwrap() <= r["draws"].as_u64().unwrap());

    // Every kept row reaches its goal within the default tolerance, inside the limits and
    // collision-free, checked here with the core's own kinematics and check.
    let scene = LoadedScene::load(Some(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/ur5-cell.toml"
    ))))
    .unwrap();
    let goals = read_goals(&goals).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("goal,theta1,theta2,theta3,theta4,theta5,theta6")
    );
    let mut rows = 0;
    let mut per_goal: Vec<Vec<Vec<f32>>> = vec![Vec::new(); goals.len()];
    for line in lines {
        let v: Vec<f32> = line.split(',').map(|f| f.parse().unwrap()).collect();
        let (g, q) = (v[0] as usize, &v[1..]);
        let (p, [x, y, z, w]) = scene.check.tool_pose(q);
        let frame = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(p[0], p[1], p[2]),
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
        );
        let e = goals[g].error(&frame);
        // f32 forward kinematics through another path: a little slack on the tolerance.
        let tol = Tolerance::default();
        assert!(e.position_norm() <= tol.position * 1.01, "{e:?}");
        assert!(e.rotation_norm() <= tol.rotation * 1.01, "{e:?}");
        assert!(scene.check.is_free(q), "{line}");
        for other in &per_goal[g] {
            let dist = armflow_core::reach::distance(&scene.check.limits(), other, q);
            assert!(dist >= 0.05, "{line}");
        }
        per_goal[g].push(q.to_vec());
        rows += 1;
    }
    assert_eq!(rows, r["kept"].as_u64().unwrap());
    assert_eq!(
        per_goal.iter().filter(|k| !k.is_empty()).count() as u64,
        solved
    );
}

#[test]
fn a_goal_model_trains_loads_and_draws() {
    let d = scratch("model");
    let w = d.join("w.postcard");
    ok(on_ur5(
        "train",
        &[
            "--goal",
            "pose",
            "--steps",
            "40",
            "--data",
            "3000",
            "--channels",
            "16",
            "--margin",
            "0",
            "--int8",
            "--out",
            s(&w),
            "--json",
        ],
    ));
    ok(armflow(&["info", "--weights", s(&w), "--json"]));
    let goals = ur5_goals(&d, &["--n", "4"]);
    // The f32 model and its quantised copy (calibrated on the scene's goals) both draw.
    for file in [w.clone(), d.join("w.int8.postcard")] {
        let r = json(&ok(on_ur5(
            "reach",
            &["--weights", s(&file), "--goals", s(&goals), "--json"],
        )));
        assert_eq!(r["starts"], "model");
        assert!(r["raw_position_error_median_m"].as_f64().unwrap() > 0.0);
        assert!(r["raw_rotation_error_median_rad"].as_f64().is_some());
    }

    // A student reflowed from it: every training configuration paired with the teacher's
    // end; a teacher of another goal kind, or a missing one, refused with nothing written.
    let student = d.join("student.postcard");
    let base = [
        "--goal",
        "pose",
        "--steps",
        "20",
        "--data",
        "500",
        "--channels",
        "16",
        "--margin",
        "0",
    ];
    let r = json(&ok(on_ur5(
        "train",
        &[
            &base[..],
            &[
                "--reflow",
                s(&w),
                "--reflow-steps",
                "2",
                "--out",
                s(&student),
                "--json",
            ],
        ]
        .concat(),
    )));
    assert_eq!(r["reflow"]["pairs"], 500);
    assert_eq!(r["reflow"]["steps"], 2);
    assert!(r["reflow"]["teacher_ends"].as_u64().unwrap() <= 500);
    let other = d.join("other.postcard");
    let o = on_ur5(
        "train",
        &[
            "--goal",
            "position",
            "--steps",
            "5",
            "--data",
            "200",
            "--margin",
            "0",
            "--reflow",
            s(&w),
            "--out",
            s(&other),
        ],
    );
    refused(
        &o,
        "the teacher is conditioned on pose but the student on position",
    );
    let o = on_ur5(
        "train",
        &[
            &base[..],
            &["--reflow", s(&d.join("none.postcard")), "--out", s(&other)],
        ]
        .concat(),
    );
    refused(&o, "none.postcard");
    let o = on_ur5(
        "train",
        &[
            &base[..],
            &[
                "--reflow",
                s(&w),
                "--one-step",
                "--solver",
                "midpoint",
                "--out",
                s(&other),
            ],
        ]
        .concat(),
    );
    refused(&o, "--one-step trains for one Euler step");
    // A one-step student with a pose loss says so; the loss needs --one-step.
    let posed = d.join("posed.postcard");
    let r = json(&ok(on_ur5(
        "train",
        &[
            &base[..],
            &[
                "--reflow",
                s(&w),
                "--reflow-steps",
                "2",
                "--one-step",
                "--pose-loss",
                "0.3",
                "--pose-rotation",
                "0.05",
                "--out",
                s(&posed),
                "--json",
            ],
        ]
        .concat(),
    )));
    assert_eq!(r["pose_loss"], serde_json::json!([0.3, 0.05]));
    let o = on_ur5(
        "train",
        &[
            &base[..],
            &["--reflow", s(&w), "--pose-loss", "1", "--out", s(&other)],
        ]
        .concat(),
    );
    // Clap's usage error: its lines name the missing flag, then point to --help.
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("--one-step") && e.contains("--help"), "{e}");
    let o = on_ur5(
        "train",
        &[
            &base[..],
            &[
                "--reflow",
                s(&w),
                "--one-step",
                "--pose-loss",
                "1001",
                "--out",
                s(&other),
            ],
        ]
        .concat(),
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.lines()
            .next()
            .unwrap()
            .contains("expected a number from 0 to 1000"),
        "{e}"
    );
    assert!(!other.exists());

    // Position goals against a pose model: refused, naming both kinds.
    let pos = d.join("p.csv");
    std::fs::write(&pos, "x,y,z\n0.3,0.1,0.4\n").unwrap();
    let o = on_ur5("reach", &["--weights", s(&w), "--goals", s(&pos)]);
    refused(&o, "takes pose goals but");
    // A planar scene cannot take a goal.
    let o = armflow(&[
        "train",
        "--goal",
        "pose",
        "--steps",
        "1",
        "--out",
        s(&d.join("x.postcard")),
    ]);
    refused(&o, "needs a spatial arm");
    assert!(!d.join("x.postcard").exists());
}

#[test]
fn bad_goal_files_are_one_line_naming_the_row_and_write_nothing() {
    let d = scratch("refusals");
    let out = d.join("o.csv");
    let run = |text: &str| {
        let g = d.join("g.csv");
        std::fs::write(&g, text).unwrap();
        on_ur5("reach", &["--goals", s(&g), "--baseline", "--out", s(&out)])
    };
    refused(
        &run("x,y,z,qx,qy,qz,qw\n0.3,0.1,0.4,0,0,0,1\n0.3,0.1,0.4,0,0,0,2\n"),
        "g.csv: row 1: the goal's quaternion is not of unit length",
    );
    refused(
        &run("x,y,z\n0.3,0.1,0.4\n0.3,NaN,0.4\n"),
        "g.csv: row 1: a goal or a configuration is not finite",
    );
    refused(
        &run("x,y,z\n0.3,0.1\n"),
        "row 0: expected 3 numbers, found 2",
    );
    refused(&run("a,b,c\n1,2,3\n"), "the header must be");
    refused(&run("x,y,z\n"), "no goals after the header");
    assert!(!out.exists());
    // An unconditioned model, and no model without --baseline.
    let g = d.join("ok.csv");
    std::fs::write(&g, "x,y,z,qx,qy,qz,qw\n0.3,0.1,0.4,0,0,0,1\n").unwrap();
    let o = on_ur5(
        "reach",
        &["--weights", "weights/ur5-cell.postcard", "--goals", s(&g)],
    );
    refused(&o, "not a goal-conditioned model");
    refused(&on_ur5("reach", &["--goals", s(&g)]), "--weights");
    refused(
        &armflow(&["reach", "--goals", s(&g), "--baseline"]),
        "needs a spatial arm",
    );
    let o = on_ur5(
        "reach",
        &["--goals", s(&g), "--baseline", "--solutions", "65"],
    );
    assert_eq!(o.status.code(), Some(2));
}

/// `plot --goal` with the shipped UR5 pose model: the usual figures for that goal's samples,
/// and `7-reach.png`, the solutions drawn with the target frame; a goal the model does not
/// take, or one on a model without goals, is refused in one line.
#[test]
fn plot_draws_the_solutions_of_one_goal() {
    let d = scratch("plot");
    let g = ur5_goals(&d, &["--n", "1", "--seed", "4"]);
    let text = std::fs::read_to_string(&g).unwrap();
    let goal = text.lines().nth(1).unwrap();
    let figs = d.join("figs");
    let weights = "weights/ur5-cell.pose.postcard";
    let plot = |extra: &[&str]| {
        let base = ["--weights", weights, "--n", "200", "--out-dir", s(&figs)];
        on_ur5("plot", &[&base[..], extra].concat())
    };
    ok(plot(&["--goal", goal]));
    let png = std::fs::read(figs.join("7-reach.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 30_000);
    assert!(figs.join("1-arm-poses.png").exists());
    // A position goal (its first number negative: a value, not a flag) on a pose model.
    refused(
        &plot(&["--goal", "-0.3,0.2,0.5"]),
        "the model takes pose goals",
    );
    let plain = on_ur5(
        "plot",
        &[
            "--weights",
            "weights/ur5-cell.postcard",
            "--out-dir",
            s(&figs),
            "--goal",
            goal,
        ],
    );
    refused(&plain, "not a goal-conditioned model");
    // A malformed goal is clap's usage error: the problem on the first line, exit 2.
    let bad = plot(&["--goal", "1,2"]);
    assert_eq!(bad.status.code(), Some(2));
    let first = String::from_utf8_lossy(&bad.stderr)
        .lines()
        .next()
        .map(str::to_owned);
    assert!(first.unwrap().contains("a goal is x,y,z,qx,qy,qz,qw"));
}
