//! The spatial check on the host, one thread: forward kinematics two ways (the hand-written
//! 3x4 product that `Chain::points` uses against nalgebra's isometry products), the collision
//! check of a 7-joint Panda-like scene (capsules, limits, 6 obstacles, self pairs) per
//! configuration, and the seed's planar scene checked by the planar `Scene` and by its
//! `SpatialScene::from_planar` image.
//!
//! Run with `cargo bench -p armflow-core --bench spatial`. Every check bench cycles through
//! the same 1,024 configurations drawn beforehand, so a figure is the mean over free and
//! colliding ones (colliding ones stop early); "ready pose" is a free configuration, the
//! full cost of one check.

#[path = "../tests/chains/mod.rs"]
mod chains;

use armflow_core::Scene;
use armflow_core::rng::{Prng, SeedableRng, uniform_config};
use armflow_core::spatial::{Chain, Convention, SpatialScene};
use chains::{PANDA_READY, panda, panda_scene, row};
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

/// Configurations each check bench cycles through.
const DRAWS: usize = 1024;

fn bench_kinematics(c: &mut Criterion) {
    let panda = panda();
    let planar = Chain::new(
        Convention::Dh,
        [row(1.5, 0.0, 0.0), row(1.0, 0.0, 0.0)],
        [0.0; 3],
        None,
    )
    .unwrap();
    let q7 = [0.3, -0.7, 0.2, -2.1, 0.4, 1.6, 0.9];
    let q2 = [0.3, -1.2];
    let mut g = c.benchmark_group("spatial forward kinematics");
    g.throughput(Throughput::Elements(1));
    g.bench_function("panda 7 + tool, hand-written 3x4 (points)", |b| {
        b.iter(|| panda.points(black_box(&q7)))
    });
    g.bench_function(
        "panda 7 + tool, nalgebra isometries (points_nalgebra)",
        |b| b.iter(|| panda.points_nalgebra(black_box(&q7))),
    );
    g.bench_function("planar 2, hand-written 3x4 (points)", |b| {
        b.iter(|| planar.points(black_box(&q2)))
    });
    g.bench_function("planar 2, nalgebra isometries (points_nalgebra)", |b| {
        b.iter(|| planar.points_nalgebra(black_box(&q2)))
    });
    g.finish();
}

/// Benches `check` over `draws`, one configuration an iteration, cycling through them.
fn cycle<Q, R>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    draws: &[Q],
    check: impl Fn(&Q) -> R,
) {
    g.bench_function(name, |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % DRAWS;
            check(black_box(&draws[i]))
        })
    });
}

fn bench_checks(c: &mut Criterion) {
    let panda = panda_scene();
    let mut rng = Prng::seed_from_u64(11);
    let panda_q: Vec<[f32; 7]> = (0..DRAWS).map(|_| panda.uniform(&mut rng)).collect();
    let free = panda_q.iter().filter(|q| panda.is_free(q)).count();
    println!("panda scene: {free} of {DRAWS} drawn configurations free");
    assert!(panda.is_free(&PANDA_READY));

    let planar: Scene<2, 8> = Scene::two_link().unwrap();
    let spatial = SpatialScene::from_planar(&planar);
    let seed_q: Vec<[f32; 2]> = (0..DRAWS).map(|_| uniform_config(&mut rng)).collect();
    assert!(
        seed_q
            .iter()
            .all(|q| planar.is_free(q) == spatial.is_free(q))
    );

    let mut g = c.benchmark_group("spatial collision check");
    g.throughput(Throughput::Elements(1));
    cycle(
        &mut g,
        "panda scene is_free, uniform draws",
        &panda_q,
        |q| panda.is_free(q),
    );
    g.bench_function("panda scene is_free, ready pose (free: every pair)", |b| {
        b.iter(|| panda.is_free(black_box(&PANDA_READY)))
    });
    cycle(
        &mut g,
        "panda scene clearance, uniform draws",
        &panda_q,
        |q| panda.clearance(q),
    );
    cycle(&mut g, "seed scene, planar Scene::is_free", &seed_q, |q| {
        planar.is_free(q)
    });
    cycle(
        &mut g,
        "seed scene, SpatialScene::from_planar is_free",
        &seed_q,
        |q| spatial.is_free(q),
    );
    g.finish();
}

criterion_group!(benches, bench_kinematics, bench_checks);
criterion_main!(benches);
