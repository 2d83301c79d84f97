//! The shipped scenes parse, and their uniform free shares stay where their comments say.

use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::data::uniform_free_share;
use armflow_trainer::scene::{Geometry, LoadedScene};
use std::path::Path;

fn share(name: &str) -> f64 {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .join(name);
    let scene = LoadedScene::load(Some(&path)).unwrap();
    let s = uniform_free_share(&*scene.check, 200_000, &mut Prng::seed_from_u64(1), |_| {});
    let obstacles = match &scene.geometry {
        Geometry::Planar(p) => p.obstacles.len(),
        Geometry::Spatial(p) => p.obstacles.len(),
    };
    println!(
        "{name}: {} joints, {obstacles} obstacles, uniform free share {s:.4}",
        scene.joints(),
    );
    s
}

#[test]
fn shipped_scenes_have_their_free_shares() {
    let seed = share("seed.toml");
    assert!((seed - 0.655).abs() < 0.005, "{seed}");
    let three = share("three-link.toml");
    assert!((three - 0.714).abs() < 0.01, "{three}");
    let four = share("four-link.toml");
    assert!(
        (0.30..0.60).contains(&four) && (four - 0.49).abs() < 0.01,
        "{four}"
    );
    let cluttered = share("cluttered.toml");
    assert!(
        (0.01..0.15).contains(&cluttered) && (cluttered - 0.051).abs() < 0.005,
        "{cluttered}"
    );
    let eight = share("eight-link.toml");
    assert!((eight - 0.444).abs() < 0.01, "{eight}");
}
