//! The subcommands as library calls: determinism, agreement with the core, output formats and
//! error messages.

use armflow_core::Sampler;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::cli::{CheckArgs, EvalArgs, ModelArgs, PlotArgs, SampleArgs, VelocityArgs};
use armflow_trainer::commands::{check, eval, sample, velocity};
use armflow_trainer::error::{exit_code, one_line};
use armflow_trainer::weights::LoadedWeights;
use std::path::{Path, PathBuf};

fn model(seed: u64) -> ModelArgs {
    ModelArgs {
        weights: None,
        seed,
        steps: None,
        solver: None,
        cond: None,
    }
}

/// An empty folder of its own for the test `name`, removed when dropped.
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("armflow-cmd-{name}-"))
        .tempdir()
        .unwrap()
}

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .join(name)
}

#[test]
fn sample_is_the_cores_sampler_and_deterministic() {
    let args = SampleArgs {
        model: model(11),
        n: 50,
        out: None,
        screen: None,
    };
    let mut a = Vec::new();
    sample::run_to(&args, &mut a).unwrap();
    let mut b = Vec::new();
    sample::run_to(&args, &mut b).unwrap();
    assert_eq!(a, b);
    let text = String::from_utf8(a).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("theta1,theta2"));
    // The same draws straight from the core.
    let w = LoadedWeights::load(None).unwrap();
    let s = Sampler::for_model(w.arch()).unwrap();
    let mut rng = Prng::seed_from_u64(11);
    for line in lines {
        let mut q = [0.0f32; 2];
        w.field.sample(&s, &mut rng, &[], &mut q).unwrap();
        let got: Vec<f32> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(got[0].to_bits(), q[0].to_bits());
        assert_eq!(got[1].to_bits(), q[1].to_bits());
        assert!(
            q.iter()
                .all(|a| (-std::f32::consts::PI..std::f32::consts::PI).contains(a))
        );
    }
    // --out writes the same bytes atomically.
    let d = scratch("sample");
    let out = d.path().join("s.csv");
    sample::run(&SampleArgs {
        out: Some(out.clone()),
        screen: None,
        ..args
    })
    .unwrap();
    assert_eq!(std::fs::read_to_string(&out).unwrap(), text);
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
}

#[test]
fn eval_json_has_the_promised_keys_and_is_deterministic() {
    let args = EvalArgs {
        scene: None,
        model: model(3),
        n: 400,
        seeds: None,
        json: true,
        screen: None,
        threshold: None,
    };
    let run = || {
        let r = eval::evaluate(&args).unwrap();
        let mut out = Vec::new();
        armflow_trainer::evaluation::write_report(&r, true, &mut out).unwrap();
        serde_json::from_slice::<serde_json::Value>(&out).unwrap()
    };
    let (mut a, mut b) = (run(), run());
    for key in [
        "free_rate",
        "free_rate_ci95",
        "uniform_free_rate",
        "nfe",
        "tv",
        "tv_floor",
        "coverage",
        "coverage_floor",
        "sample_seconds",
        "n",
    ] {
        assert!(a.get(key).is_some(), "missing {key}");
    }
    assert_eq!(a["n"], 400);
    // The shipped weights: midpoint with 4 steps.
    assert_eq!(a["nfe"], 8);
    let ci = a["free_rate_ci95"].as_array().unwrap();
    let f = a["free_rate"].as_f64().unwrap();
    assert!(ci[0].as_f64().unwrap() <= f && f <= ci[1].as_f64().unwrap());
    let u = a["uniform_free_rate"].as_f64().unwrap();
    assert!((u - 0.655).abs() < 0.01, "{u}");
    // At 400 samples both TVs are mostly sampling noise; a model as good as the shipped one sits
    // near the exact sampler's floor (either side of it).
    let (tv, floor) = (a["tv"].as_f64().unwrap(), a["tv_floor"].as_f64().unwrap());
    assert!(
        (0.0..1.0).contains(&floor) && (tv - floor).abs() < 0.1,
        "{tv} vs {floor}"
    );
    a.as_object_mut().unwrap().remove("sample_seconds");
    b.as_object_mut().unwrap().remove("sample_seconds");
    assert_eq!(a, b);
}

#[test]
fn mismatched_joints_and_bad_input_are_input_errors() {
    let args = EvalArgs {
        scene: Some(scene("three-link.toml")),
        model: model(0),
        n: 10,
        seeds: None,
        json: false,
        screen: None,
        threshold: None,
    };
    let e = eval::evaluate(&args).unwrap_err();
    assert_eq!(exit_code(&e), 2);
    assert!(one_line(&e).contains("has 3 joints but the model"), "{e}");

    let d = scratch("check");
    let input = d.path().join("x.csv");
    std::fs::write(&input, "theta1,theta2\n0.1,0.2\n0.1,0.2,0.3\n").unwrap();
    let args = CheckArgs {
        scene: None,
        input: Some(input.clone()),
    };
    let e = check::run_to(&args, &mut Vec::new()).unwrap_err();
    assert_eq!(exit_code(&e), 2);
    assert!(one_line(&e).ends_with("x.csv: line 3: expected 2 columns (one per joint), found 3"));

    std::fs::write(&input, "0.1,0.2\n").unwrap();
    let e = velocity::run_to(
        &VelocityArgs {
            weights: None,
            t: 0.3,
            input: Some(input.clone()),
            component: None,
            cond: None,
        },
        &mut Vec::new(),
    )
    .unwrap_err();
    assert!(one_line(&e).contains("baked time table"), "{e}");
    let mut out = Vec::new();
    velocity::run_to(
        &VelocityArgs {
            weights: None,
            t: 0.5,
            input: Some(input),
            component: None,
            cond: None,
        },
        &mut out,
    )
    .unwrap();
    let text = String::from_utf8(out).unwrap();
    assert!(
        text.starts_with("theta1,theta2\n") && text.lines().count() == 2,
        "{text}"
    );
}

#[test]
fn plot_writes_every_figure_and_no_temporary_file() {
    let d = scratch("plot");
    let args = PlotArgs {
        scene: None,
        model: model(1),
        out_dir: d.path().to_path_buf(),
        n: 200,
        loss: None,
        goal: None,
    };
    let written = armflow_trainer::commands::plot::render(&args).unwrap();
    // The default weights carry their loss curve built in, so all six figures are drawn.
    assert_eq!(written.len(), 6);
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "1-workspace-cspace.png",
            "2-transport.png",
            "3-velocity.png",
            "4-loss.png",
            "5-collisions.png",
            "6-free-rate.png"
        ]
    );
    for n in &names {
        let bytes = std::fs::read(d.path().join(n)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{n}");
    }
}

#[test]
fn wider_arms_run_end_to_end() {
    let d = scratch("eight");
    let w = d.path().join("w8.postcard");
    let bytes = armflow_trainer::weights::random_preset(8, 8, 16).unwrap();
    armflow_trainer::io::write_atomic(&w, &bytes).unwrap();
    let m = ModelArgs {
        weights: Some(w.clone()),
        seed: 2,
        steps: None,
        solver: None,
        cond: None,
    };
    let args = EvalArgs {
        scene: Some(scene("eight-link.toml")),
        model: m.clone(),
        n: 100,
        seeds: None,
        json: true,
        screen: None,
        threshold: None,
    };
    let r = eval::evaluate(&args).unwrap();
    assert_eq!(r.nfe, 16);
    assert!((r.uniform_free_rate - 0.444).abs() < 0.01);
    let out = d.path().join("plots");
    let args = PlotArgs {
        scene: Some(scene("eight-link.toml")),
        model: m,
        out_dir: out,
        n: 100,
        loss: None,
        goal: None,
    };
    assert_eq!(
        armflow_trainer::commands::plot::render(&args)
            .unwrap()
            .len(),
        5
    );
}

#[test]
fn import_torch_of_the_seed_shape_runs_through_the_cli() {
    use armflow_core::rng::uniform;
    use safetensors::{Dtype, tensor::TensorView};
    let (c, d, dt, l) = (512usize, 2usize, 512usize, 5usize);
    let mut rng = Prng::seed_from_u64(1);
    let mut t: Vec<(String, Vec<usize>, Vec<u8>)> = Vec::new();
    let mut add = |name: String, shape: Vec<usize>, fan_in: usize| {
        let b = 1.0 / (fan_in as f32).sqrt();
        let n: usize = shape.iter().product();
        let bytes = (0..n)
            .flat_map(|_| uniform(&mut rng, -b, b).to_le_bytes())
            .collect();
        t.push((name, shape, bytes));
    };
    add("in_proj.weight".into(), vec![c, d], d);
    add("in_proj.bias".into(), vec![c], d);
    add("t_proj.weight".into(), vec![c, dt], dt);
    add("t_proj.bias".into(), vec![c], dt);
    for i in 0..l {
        add(format!("blocks.{i}.0.weight"), vec![c, c], c);
        add(format!("blocks.{i}.0.bias"), vec![c], c);
    }
    add("out_proj.weight".into(), vec![d, c], c);
    add("out_proj.bias".into(), vec![d], c);
    let views: Vec<(String, TensorView<'_>)> = t
        .iter()
        .map(|(k, s, b)| {
            (
                k.clone(),
                TensorView::new(Dtype::F32, s.clone(), b).unwrap(),
            )
        })
        .collect();
    let dir = scratch("torch");
    let st = dir.path().join("seed.safetensors");
    std::fs::write(&st, safetensors::serialize(views, None).unwrap()).unwrap();
    let out = dir.path().join("two-link.postcard");
    armflow_trainer::commands::import_torch::run(&armflow_trainer::cli::ImportTorchArgs {
        safetensors: st,
        out: out.clone(),
    })
    .unwrap();
    let w = LoadedWeights::load(Some(&out)).unwrap();
    assert_eq!(*w.arch(), armflow_core::Arch::published());
    let m = ModelArgs {
        weights: Some(out),
        seed: 0,
        steps: Some(4),
        solver: None,
        cond: None,
    };
    let mut csv = Vec::new();
    sample::run_to(
        &SampleArgs {
            model: m,
            n: 3,
            out: None,
            screen: None,
        },
        &mut csv,
    )
    .unwrap();
    assert_eq!(String::from_utf8(csv).unwrap().lines().count(), 4);
}
