//! The spatial check agrees with the planar one on every shipped planar scene: the scene mapped
//! by [`SpatialSpec::from_planar`] and built by [`SpatialSpec::build`] gives the planar core
//! check's answer on 10^6 uniform configurations per scene, except within 1e-6 of a threshold
//! (planar `clearance(q).abs() < 1e-6`), where the two kinematics may round differently.

use armflow_core::rng::{Prng, SeedableRng, uniform_config};
use armflow_core::spatial::SpatialScene;
use armflow_core::{Arm, Circle, Scene};
use armflow_scene_file::{MAX_OBSTACLES, PlanarSpec, SpatialSpec, read_planar};
use std::path::Path;

const DRAWS: u32 = 1_000_000;

/// Within this of a threshold the answers may differ.
const NEAR: f32 = 1e-6;

fn planar(name: &str) -> PlanarSpec {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .join(format!("{name}.toml"));
    read_planar(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// What [`agree`] counted.
struct Counts {
    /// Configurations the planar check calls free.
    free: u32,
    /// Disagreements within [`NEAR`] of a threshold.
    near: u32,
    /// Disagreements elsewhere.
    far: u32,
}

fn agree<const N: usize>(spec: &PlanarSpec, seed: u64) -> Counts {
    let links: [f32; N] = spec.links.as_slice().try_into().unwrap();
    let circles: Vec<Circle> = spec
        .obstacles
        .iter()
        .map(|c| Circle::new(c.center[0], c.center[1], c.radius))
        .collect();
    let flat: Scene<N, MAX_OBSTACLES> = Scene::new(Arm::new(links).unwrap(), &circles).unwrap();
    let spatial = SpatialSpec::from_planar(spec)
        .build::<N, MAX_OBSTACLES>()
        .unwrap();
    // The file's mapping and the core's own give the same check (its skip table is stored
    // differently, so it is compared pair by pair).
    let core_map = SpatialScene::from_planar(&flat);
    assert_eq!(spatial.chain(), core_map.chain());
    assert_eq!(spatial.obstacles(), core_map.obstacles());
    assert_eq!(spatial.limits(), core_map.limits());
    assert_eq!(spatial.links(), core_map.links());
    for a in 0..N {
        assert_eq!(spatial.radius(a), core_map.radius(a));
        for b in 0..N {
            assert_eq!(
                spatial.is_skipped(a, b),
                core_map.is_skipped(a, b),
                "[{a}, {b}]"
            );
        }
    }
    let mut rng = Prng::seed_from_u64(seed);
    let (mut free, mut near, mut far) = (0, 0, 0);
    for _ in 0..DRAWS {
        let q: [f32; N] = uniform_config(&mut rng);
        let is_free = flat.is_free(&q);
        free += u32::from(is_free);
        if is_free != spatial.is_free(&q) {
            if flat.clearance(&q).abs() < NEAR {
                near += 1;
            } else {
                far += 1;
                if far <= 5 {
                    eprintln!("q = {q:?}: planar clearance {}", flat.clearance(&q));
                }
            }
        }
    }
    Counts { free, near, far }
}

fn check(name: &str) {
    let spec = planar(name);
    let start = std::time::Instant::now();
    let Counts { free, near, far } = match spec.joints() {
        2 => agree::<2>(&spec, 0),
        3 => agree::<3>(&spec, 0),
        4 => agree::<4>(&spec, 0),
        8 => agree::<8>(&spec, 0),
        n => panic!("{name}: no shipped planar scene has {n} joints"),
    };
    println!(
        "{name}: {DRAWS} draws, {free} free; disagreements: {near} within {NEAR} of a threshold, \
         {far} elsewhere ({:.2} s)",
        start.elapsed().as_secs_f64()
    );
    assert_eq!(far, 0, "{name}");
    // Both answers occur, so agreeing is not trivial.
    assert!(free > 0 && free < DRAWS, "{name}: {free} free");
}

#[test]
fn seed() {
    check("seed");
}

#[test]
fn three_link() {
    check("three-link");
}

#[test]
fn four_link() {
    check("four-link");
}

#[test]
fn eight_link() {
    check("eight-link");
}

#[test]
fn cluttered() {
    check("cluttered");
}

/// Every planar file in `scenes/` is one of the five above.
#[test]
fn the_five_are_every_shipped_planar_scene() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| {
            matches!(
                armflow_scene_file::read(p),
                Ok(armflow_scene_file::SceneSpec::Planar(_))
            )
        })
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["cluttered", "eight-link", "four-link", "seed", "three-link"]
    );
}
