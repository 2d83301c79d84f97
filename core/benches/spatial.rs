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

use armflow_core::Scene;
use armflow_core::rng::{Prng, SeedableRng, uniform_config};
use armflow_core::spatial::{Aabb, Chain, Convention, DhJoint, Obstacle, SpatialScene, Sphere};
use core::f32::consts::{FRAC_PI_2, FRAC_PI_4};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

/// Configurations each check bench cycles through.
const DRAWS: usize = 1024;

fn row(a: f32, alpha: f32, d: f32) -> DhJoint {
    DhJoint {
        a,
        alpha,
        d,
        offset: 0.0,
    }
}

/// Franka Panda, modified DH, with the flange as the tool point.
fn panda() -> Chain<7> {
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let alpha = [
        0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2,
    ];
    Chain::new(
        Convention::Mdh,
        core::array::from_fn(|i| row(a[i], alpha[i], d[i])),
        [0.0; 3],
        Some([0.0, 0.0, 0.107]),
    )
    .unwrap()
}

/// The Panda-like scene of `tests/spatial.rs`: Franka's limits, a table, a wall, a shelf and
/// three spheres; 17 self pairs checked (of the 21 non-adjacent ones, the 4 that touch in
/// every pose are skipped).
fn panda_scene() -> SpatialScene<7, 8> {
    let obstacles = [
        Obstacle::Box(Aabb::from_corners([-1.0, -1.0, -0.17], [1.0, 1.0, -0.07])),
        Obstacle::Box(Aabb::from_corners([-0.8, -1.0, -0.07], [-0.7, 1.0, 1.2])),
        Obstacle::Box(Aabb::from_corners([0.45, -0.3, 0.35], [0.75, 0.3, 0.38])),
        Obstacle::Sphere(Sphere::new([0.5, 0.4, 0.3], 0.1)),
        Obstacle::Sphere(Sphere::new([0.3, -0.45, 0.6], 0.12)),
        Obstacle::Sphere(Sphere::new([0.0, 0.55, 0.9], 0.08)),
    ];
    let limits = [
        [-2.8973, 2.8973],
        [-1.7628, 1.7628],
        [-2.8973, 2.8973],
        [-3.0718, -0.0698],
        [-2.8973, 2.8973],
        [-0.0175, 3.7525],
        [-2.8973, 2.8973],
    ];
    SpatialScene::new(
        panda(),
        [0.06, 0.06, 0.06, 0.05, 0.05, 0.05, 0.04],
        Some(0.03),
        limits.map(Some),
        &obstacles,
        &[[0, 2], [2, 4], [4, 6], [5, 7]],
    )
    .unwrap()
}

const PANDA_READY: [f32; 7] = [
    0.0,
    -FRAC_PI_4,
    0.0,
    -3.0 * FRAC_PI_4,
    0.0,
    FRAC_PI_2,
    FRAC_PI_4,
];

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
    g.bench_function("panda scene is_free, uniform draws", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % DRAWS;
            panda.is_free(black_box(&panda_q[i]))
        })
    });
    g.bench_function("panda scene is_free, ready pose (free: every pair)", |b| {
        b.iter(|| panda.is_free(black_box(&PANDA_READY)))
    });
    g.bench_function("panda scene clearance, uniform draws", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % DRAWS;
            panda.clearance(black_box(&panda_q[i]))
        })
    });
    g.bench_function("seed scene, planar Scene::is_free", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % DRAWS;
            planar.is_free(black_box(&seed_q[i]))
        })
    });
    g.bench_function("seed scene, SpatialScene::from_planar is_free", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % DRAWS;
            spatial.is_free(black_box(&seed_q[i]))
        })
    });
    g.finish();
}

criterion_group!(benches, bench_kinematics, bench_checks);
criterion_main!(benches);
