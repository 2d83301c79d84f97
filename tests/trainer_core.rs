//! Trainer against core: the network the trainer optimises and the core's evaluation of the
//! exported weights agree, for 2-, 3- and 4-link models; training is reproducible to the byte;
//! baking keeps the velocities bit for bit.

use armflow_core::format;
use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_trainer::components::{self, Method};
use armflow_trainer::data::{Rejection, rejection_sample};
use armflow_trainer::model;
use armflow_trainer::scene::LoadedScene;
use armflow_trainer::train::{Given, Mixture, Recipe, forward_batch, train};
use core::f32::consts::PI;

fn scene(name: &str) -> LoadedScene {
    let path = format!("{}/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    LoadedScene::load(Some(std::path::Path::new(&path))).unwrap()
}

/// A short training run: enough steps for weights far from their initialisation.
fn short(seed: u64) -> Recipe {
    Recipe {
        steps: 60,
        batch: 64,
        ot_chunk: 32,
        seed,
        log_every: 10,
        ..Recipe::default()
    }
}

/// A short training run's weight file, with a table of `k` components when `k > 1`.
fn trained_file(scene: &LoadedScene, recipe: &Recipe, k: usize) -> Vec<u8> {
    let mut rng = Prng::seed_from_u64(3);
    let data =
        rejection_sample(&*scene.check, 256, &mut rng, Rejection::default(), |_| {}).unwrap();
    let d = scene.joints();
    let mixture = (k > 1).then(|| {
        let p = components::find(&data, d, k, Method::PiecesKmeans, &mut rng);
        Mixture::of(&p)
    });
    let given = Given {
        mixture: mixture.as_ref(),
        ..Given::default()
    };
    let t = train(&data, d, recipe, given, |_| {}, |_, _| {}).unwrap();
    format::encode(&t.arch, &t.params).unwrap()
}

#[test]
fn trainer_forward_matches_the_core_for_2_3_and_4_links_with_and_without_components() {
    for (name, k) in [
        ("seed", 1),
        ("three-link", 1),
        ("four-link", 1),
        ("seed", 4),
        ("four-link", 8),
    ] {
        let scene = scene(name);
        let d = scene.joints();
        let bytes = trained_file(&scene, &short(1), k);
        let (_, field) = model::decode(&bytes).unwrap();
        let arch = *field.arch();
        let width = arch.cond as usize;
        assert_eq!(width > 0, k > 1, "{name}, {k}: {width} conditioning inputs");
        let mut rng = Prng::seed_from_u64(9);
        let n = 200;
        // Angles beyond [-pi, pi) too: the periodic features must agree there as well.
        let x: Vec<f32> = (0..n * d)
            .map(|_| uniform(&mut rng, -2.0 * PI, 2.0 * PI))
            .collect();
        let t: Vec<f32> = (0..n).map(|_| uniform(&mut rng, 0.0, 1.0)).collect();
        let mut cond = vec![0.0f32; n * width];
        for row in cond
            .chunks_exact_mut(width.max(1))
            .take(if width > 0 { n } else { 0 })
        {
            row[(uniform(&mut rng, 0.0, 1.0) * width as f32) as usize % width] = 1.0;
        }
        let trainer = forward_batch(&arch, field.params(), &x, &cond, &t).unwrap();
        let (mut num, mut den) = (0.0f64, 0.0f64);
        for i in 0..n {
            let c = &cond[i * width..(i + 1) * width];
            let core = field.velocity(&x[i * d..(i + 1) * d], c, t[i]).unwrap();
            for (a, b) in core.iter().zip(&trainer[i * d..(i + 1) * d]) {
                num += ((a - b) as f64).powi(2);
                den += (*a as f64).powi(2);
            }
        }
        let rel = (num / den).sqrt();
        assert!(rel < 1e-5, "{name}, {k}: relative difference {rel:e}");
        assert!(
            den > 1e-3,
            "{name}, {k}: the velocities are not trivially zero"
        );
    }
}

#[test]
fn training_twice_with_one_seed_gives_the_same_bytes() {
    let scene = scene("seed");
    for k in [1, 4] {
        let a = trained_file(&scene, &short(5), k);
        let b = trained_file(&scene, &short(5), k);
        assert_eq!(a, b);
        let c = trained_file(&scene, &short(6), k);
        assert_ne!(a, c, "another seed must give other weights");
    }
}

#[test]
fn baking_keeps_every_velocity_on_the_grid_bit_for_bit() {
    let scene = scene("seed");
    let bytes = trained_file(&scene, &short(2), 4);
    let (_, field) = model::decode(&bytes).unwrap();
    let (arch, params) = field.bake(armflow_core::Solver::Midpoint, 4).unwrap();
    assert_eq!(
        arch.components,
        field.arch().components,
        "the table survives baking"
    );
    assert!(arch.components > 1);
    let (_, baked) = model::decode(&format::encode(&arch, &params).unwrap()).unwrap();
    let mut rng = Prng::seed_from_u64(4);
    for k in 0..8 {
        let t = k as f32 / 8.0;
        for _ in 0..20 {
            let x = [uniform(&mut rng, -PI, PI), uniform(&mut rng, -PI, PI)];
            let mut code = vec![0.0; arch.components as usize];
            code[1] = 1.0;
            let a = field.velocity(&x, &code, t).unwrap();
            let b = baked.velocity(&x, &code, t).unwrap();
            assert_eq!(
                a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
        }
    }
}

#[test]
fn shipped_weights_are_what_the_readme_promises() {
    let bytes = include_bytes!("../weights/two-link.postcard");
    assert!(bytes.len() <= 32 * 1024, "{} bytes", bytes.len());
    let h = format::read_header(bytes).unwrap();
    assert_eq!(h.arch.joints, 2);
    assert!(h.arch.solver.nfe(h.arch.steps) <= 8);
    // A mixture of the seed scene's three pieces (padded to the compiled table of four).
    assert_eq!((h.arch.components, h.arch.cond), (4, 4));
    // The 40 x 3 files within 32 KiB; the 96 x 3 ones (arms of 3 to 7 joints, since
    // 2026-12-18) ship an int8 file within 64 KiB beside the f32 one.
    let root = env!("CARGO_MANIFEST_DIR");
    for name in [
        "three-link",
        "four-link",
        "eight-link",
        "cluttered",
        "ur5-cell",
        "panda-shelf",
        "iiwa-cell",
    ] {
        let bytes = std::fs::read(format!("{root}/weights/{name}.postcard")).unwrap();
        let int8 = std::fs::read(format!("{root}/weights/{name}.int8.postcard"));
        match int8 {
            Ok(q) if bytes.len() > 32 * 1024 => {
                assert!(q.len() <= 64 * 1024, "{name}: int8 {} bytes", q.len())
            }
            _ => assert!(bytes.len() <= 32 * 1024, "{name}: {} bytes", bytes.len()),
        }
        let (h, model) = model::decode(&bytes).unwrap();
        assert!(h.arch.components > 1, "{name} is a mixture");
        let t = model.components().unwrap();
        assert!((t.weights().iter().sum::<f32>() - 1.0).abs() < 1e-5);
    }
}

#[test]
fn readme_linking_example_runs() {
    use armflow_core::{Model, Sampler};
    static WEIGHTS: &[u8] = include_bytes!("../weights/two-link.postcard");
    let mut storage = [0.0f32; 5710];
    let model: Model<_, 2, 8, 40, 0, 3> = format::decode(WEIGHTS, &mut storage[..]).unwrap();
    let sampler = Sampler::for_model(model.arch()).unwrap();
    let mut rng = Prng::seed_from_u64(7);
    let q: [f32; 2] = sampler.sample(&model, &mut rng, &[]).unwrap();
    assert!(q.iter().all(|a| (-PI..PI).contains(a)));
    assert_eq!(sampler.nfe(), 8);
}
