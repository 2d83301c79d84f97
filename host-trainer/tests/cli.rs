//! The `armflow` binary itself: exit codes, one-line errors, nothing half written.

mod common;

use std::path::Path;
use std::process::Output;

/// `armflow` run in the trainer's package folder (where cargo runs the tests).
fn armflow(args: &[&str]) -> Output {
    common::armflow_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

fn scratch(name: &str) -> common::Scratch {
    common::scratch("cli", name)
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
            "65",
            "expected auto or a count from 1 (one Gaussian) to 64",
        ),
        ("--channels", "0", "expected a whole number from 1 to 1024"),
        ("--blocks", "65", "expected a whole number from 0 to 64"),
        ("--steps", "0", "must be at least 1"),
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
    // The table holds the components found (no padding to a compiled count): three pieces.
    assert_eq!(r["components"], 3);
    assert_eq!(r["pieces"], 3, "the seed scene's free space is three bands");
    let o = armflow(&["info", "--weights", out.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("components      3 ("), "{text}");
    assert_eq!(text.matches("  weight 0.").count(), 3, "{text}");
    // The positional form earlier releases took still works.
    let o = armflow(&["info", out.to_str().unwrap()]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), text);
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
        stderr(&o).contains("has components 0 to 2"),
        "{}",
        stderr(&o)
    );
}

/// On an arm of more than two joints `train` defaults to the wide preset (96 channels); an
/// explicit `--channels` wins.
#[test]
fn more_joints_train_the_wide_preset_unless_told() {
    let d = scratch("preset");
    let wide = d.join("three.postcard");
    for (channels, expect) in [(None, "96"), (Some("24"), "24")] {
        let mut args = vec![
            "train",
            "--scene",
            "../scenes/three-link.toml",
            "--steps",
            "20",
            "--data",
            "2000",
            "--components",
            "1",
            "--margin",
            "0",
            "--solver",
            "euler",
            "--sample-steps",
            "2",
            "--out",
            wide.to_str().unwrap(),
        ];
        if let Some(c) = channels {
            args.extend(["--channels", c]);
        }
        let o = armflow(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let o = armflow(&["info", "--weights", wide.to_str().unwrap()]);
        let info = String::from_utf8_lossy(&o.stdout);
        let line = info.lines().find(|l| l.starts_with("channels")).unwrap();
        assert_eq!(line.split_whitespace().nth(1), Some(expect), "{info}");
    }
}

/// A weight file of `arch` with small random weights and a valid component table (even
/// weights, centres in [-2, 2], scales 0.5), its time table baked for midpoint x 2.
fn random_file(arch: armflow_core::Arch, seed: u64) -> Vec<u8> {
    use armflow_core::rng::{Prng, SeedableRng, uniform};
    use armflow_core::{Solver, Tensor};
    let mut rng = Prng::seed_from_u64(seed);
    let mut p: Vec<f32> = (0..arch.param_count())
        .map(|_| uniform(&mut rng, -0.3, 0.3))
        .collect();
    let k = arch.components as usize;
    let mut set = |role, f: &mut dyn FnMut() -> f32| {
        if let Some(r) = arch.tensor_range(role) {
            p[r].iter_mut().for_each(|v| *v = f());
        }
    };
    set(Tensor::ComponentWeights, &mut || 1.0 / k as f32);
    set(Tensor::ComponentMeans, &mut || uniform(&mut rng, -2.0, 2.0));
    set(Tensor::ComponentScales, &mut || 0.5);
    let model = armflow_trainer::model::from_params(arch, p).unwrap();
    let (baked, params) = model.bake(Solver::Midpoint, 2).unwrap();
    armflow_core::format::encode(&baked, &params).unwrap()
}

#[test]
fn files_of_shapes_no_build_compiled_load_sample_and_quantise() {
    use armflow_core::{Activation, Arch, Features, Limits, Solver, TimeConditioning};
    let d = scratch("shapes");
    // (joints, channels, blocks, components, caller's conditioning inputs)
    let shapes = [
        (2, 24, 2, 3, 0),
        (3, 96, 6, 12, 0),
        (4, 24, 6, 0, 9),
        (2, 96, 2, 3, 6),
    ];
    for (i, &(joints, channels, blocks, k, extra)) in shapes.iter().enumerate() {
        let arch = Arch {
            joints,
            cond: k + extra,
            components: k,
            features: Features::Periodic,
            channels,
            blocks,
            activation: Activation::Relu,
            residual: false,
            time: TimeConditioning::Embedding {
                dim: 8,
                scale: 10_000.0,
            },
            solver: Solver::Midpoint,
            steps: 2,
            limits: Limits::NONE,
            goal: None,
        };
        let w = d.join(format!("w{i}.postcard"));
        std::fs::write(&w, random_file(arch, i as u64)).unwrap();
        let w = w.to_str().unwrap();
        let cond = vec!["0.5"; extra as usize].join(",");
        let mut args = vec!["sample", "--weights", w, "--n", "50"];
        if extra > 0 {
            args.extend(["--cond", &cond]);
        }
        let o = armflow(&args);
        assert!(o.status.success(), "{arch:?}: {}", stderr(&o));
        let csv = String::from_utf8(o.stdout).unwrap();
        assert_eq!(csv.lines().count(), 51, "{arch:?}");
        assert_eq!(
            csv.lines().next().unwrap().split(',').count(),
            joints as usize
        );
        if extra > 0 {
            // Without its conditioning inputs the model is refused in one line, exit 2.
            let o = armflow(&["sample", "--weights", w, "--n", "5"]);
            assert_eq!(o.status.code(), Some(2), "{arch:?}");
            let e = stderr(&o);
            assert!(
                e.contains(&format!("takes {extra} conditioning inputs")),
                "{e}"
            );
            assert_eq!(e.lines().count(), 1, "{e}");
        } else {
            // Quantised, the same shape loads and samples too.
            let w8 = d.join(format!("w{i}.int8.postcard"));
            let o = armflow(&["quantize", "--weights", w, "--out", w8.to_str().unwrap()]);
            assert!(o.status.success(), "{arch:?}: {}", stderr(&o));
            let o = armflow(&["sample", "--weights", w8.to_str().unwrap(), "--n", "20"]);
            assert!(o.status.success(), "{arch:?}: {}", stderr(&o));
        }
        let o = armflow(&["info", "--weights", w, "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(j["supported"], true);
        assert_eq!(j["channels"], channels);
    }
}

/// `armflow import-urdf`: a malformed robot is one line naming the file and the element, exit
/// 2, nothing written; a good one writes a scene `armflow fk` reads.
#[cfg(feature = "urdf")]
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
    let fk = [
        "fk",
        "--scene",
        out.to_str().unwrap(),
        "--input",
        q.to_str().unwrap(),
    ];
    let o = armflow(&fk);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    // Straight up: 0.1 + 0.4 to the tip, the tool 0.1 above it.
    assert_eq!(
        text.lines().nth(1),
        Some("0.0,0.0,0.6,0.0,0.0,0.0,1.0"),
        "{text}"
    );
    let o = armflow(&[&fk[..], &["--capsules"]].concat());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.lines().nth(1).unwrap().starts_with("0,upper,"),
        "{text}"
    );
}

/// `armflow eval --seeds`: each seed's report is the one `--seed` gives alone, and the summary
/// is their mean and range; `--seed` with `--seeds` is a usage error.
#[test]
fn eval_over_seeds_summarises_the_single_seed_reports() {
    let json = |args: &[&str]| {
        let o = armflow(args);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let summary = json(&["eval", "--n", "500", "--seeds", "4,5,6", "--json"]);
    assert_eq!(summary["seeds"], serde_json::json!([4, 5, 6]));
    let runs = summary["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    let mut free = Vec::new();
    for (run, seed) in runs.iter().zip(["4", "5", "6"]) {
        let alone = json(&["eval", "--n", "500", "--seed", seed, "--json"]);
        for key in [
            "free_rate",
            "tv",
            "tv_floor",
            "coverage",
            "uniform_free_rate",
        ] {
            assert_eq!(run[key], alone[key], "seed {seed}, {key}");
        }
        free.push(run["free_rate"].as_f64().unwrap());
    }
    let f = &summary["free_rate"];
    let mean = free.iter().sum::<f64>() / 3.0;
    assert!((f["mean"].as_f64().unwrap() - mean).abs() < 1e-12);
    assert_eq!(
        f["min"].as_f64().unwrap(),
        free.iter().copied().fold(1.0, f64::min)
    );
    assert_eq!(
        f["max"].as_f64().unwrap(),
        free.iter().copied().fold(0.0, f64::max)
    );

    let o = armflow(&["eval", "--n", "10", "--seed", "1", "--seeds", "2,3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
}

/// `armflow demo`, the README's first command, on fewer samples: the table beside the seed's,
/// every figure and the report, its figures the mean over the sampling seeds.
#[test]
fn demo_reports_over_seeds_and_writes_the_figures() {
    let d = scratch("demo");
    let out = d.join("out");
    let o = armflow(&[
        "demo",
        "--n",
        "300",
        "--seeds",
        "0,1",
        "--out-dir",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("seed (published)"), "{text}");
    assert!(text.contains("mean over sampling seeds 0, 1"), "{text}");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["eval"]["seeds"], serde_json::json!([0, 1]));
    assert_eq!(report["eval"]["runs"].as_array().unwrap().len(), 2);
    let f = &report["eval"]["free_rate"];
    let (lo, mean, hi) = (
        f["min"].as_f64().unwrap(),
        f["mean"].as_f64().unwrap(),
        f["max"].as_f64().unwrap(),
    );
    assert!(lo <= mean && mean <= hi && hi <= 1.0 && lo > 0.9, "{f}");
    let figures = report["figures"].as_array().unwrap();
    assert_eq!(figures.len(), 6);
    for f in figures {
        let png = std::fs::read(f.as_str().unwrap()).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

/// `armflow screen` and `--screen`: a small screen trained on the seed scene screens the
/// default model's samples (all free, the report says how many candidates it drew); bad input
/// is one line, exit 2, nothing written.
#[test]
fn screen_trains_screens_and_refuses_bad_input_in_one_line() {
    let d = scratch("screen");
    let s = d.join("seed.screen");
    let s_str = s.to_str().unwrap();
    let o = armflow(&[
        "screen",
        "--out",
        s_str,
        "--channels",
        "16",
        "--blocks",
        "1",
        "--data",
        "20000",
        "--steps",
        "4000",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // The seed scene is planar: chain features, the two angles' and their sum's (6 inputs).
    assert_eq!(r["features"], "chain");
    assert_eq!(r["params"], 16 * 6 + 16 + 16 * 16 + 16 + 16 + 1);
    assert!(r["uniform_accuracy"].as_f64().unwrap() > 0.85, "{r}");
    let o = armflow(&["eval", "--screen", s_str, "--n", "2000", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = e["screen"]["candidates_per_sample"].as_f64().unwrap();
    assert!((1.0..1.2).contains(&c), "{e}");
    let o = armflow(&["sample", "--screen", s_str, "--n", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 6);
    // Bad input: a missing screen, a flow file as a screen, a screen of another joint count,
    // a threshold out of range, a goal model; each one line, exit 2, and no file written.
    let missing = d.join("missing.screen");
    let three = d.join("three.screen");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["eval", "--screen", missing.to_str().unwrap()],
            "cannot read",
        ),
        (
            vec!["eval", "--screen", "../weights/two-link.postcard"],
            "version",
        ),
        (
            vec!["eval", "--screen", s_str, "--threshold", "1.5"],
            "probability",
        ),
        (
            vec![
                "screen",
                "--out",
                three.to_str().unwrap(),
                "--threshold",
                "0",
            ],
            "probability",
        ),
        (
            vec![
                "screen",
                "--out",
                three.to_str().unwrap(),
                "--features",
                "radial",
            ],
            "periodic or chain",
        ),
        (
            vec![
                "screen",
                "--scene",
                "../scenes/panda-shelf.toml",
                "--weights",
                "../weights/panda-shelf.pose.postcard",
                "--out",
                three.to_str().unwrap(),
            ],
            "goal-conditioned",
        ),
        (
            vec![
                "screen",
                "--scene",
                "../scenes/three-link.toml",
                "--out",
                three.to_str().unwrap(),
            ],
            "joints",
        ),
    ];
    for (args, needle) in cases {
        let o = armflow(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        // One line, or clap's usage error: its line, then its pointer to --help.
        let usage = e.contains("For more information, try '--help'");
        assert!(usage || e.lines().count() == 1, "{args:?}: {e}");
        assert!(e.lines().next().unwrap().contains(needle), "{args:?}: {e}");
        assert!(!three.exists());
    }
}
