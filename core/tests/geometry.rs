//! Forward kinematics and the collision test against a brute-force check, and the seed scene's
//! uniform free share.

use armflow_core::{
    Arm, Circle, Scene,
    rng::{Prng, SeedableRng, uniform, uniform_config},
};

/// Collision by brute force: points every 1e-3 along each link, in f64.
fn brute_force_collides<const N: usize>(scene: &Scene<N, 8>, q: &[f32; N]) -> bool {
    let (mut x, mut y, mut phi) = (0.0f64, 0.0f64, 0.0f64);
    for (l, a) in scene.arm().links().iter().zip(q) {
        phi += *a as f64;
        let (dx, dy) = (phi.cos(), phi.sin());
        let l = *l as f64;
        let n = (l / 1e-3).ceil() as usize;
        for i in 0..=n {
            let s = l * i as f64 / n as f64;
            let (px, py) = (x + s * dx, y + s * dy);
            for o in scene.obstacles() {
                let (cx, cy) = (o.center.x as f64 - px, o.center.y as f64 - py);
                if (cx * cx + cy * cy).sqrt() < o.radius as f64 {
                    return true;
                }
            }
        }
        x += l * dx;
        y += l * dy;
    }
    false
}

fn agree_with_brute_force<const N: usize>(scene: &Scene<N, 8>, seed: u64) {
    let mut rng = Prng::seed_from_u64(seed);
    let mut disagreements = 0;
    for _ in 0..10_000 {
        let q: [f32; N] = uniform_config(&mut rng);
        let exact = !scene.is_free(&q);
        if exact != brute_force_collides(scene, &q) {
            let c = scene.clearance(&q);
            assert!(
                c.abs() < 1e-3,
                "{q:?}: exact says collides={exact}, clearance {c} is not within 1e-3 of a boundary"
            );
            disagreements += 1;
        }
        // The sign of the clearance is the collision test.
        let c = scene.clearance(&q);
        assert!(
            (c < 0.0) == exact || c.abs() < 1e-6,
            "{q:?}: clearance {c} vs collides {exact}"
        );
    }
    assert!(disagreements < 50, "{disagreements} disagreements");
}

#[test]
fn collision_matches_brute_force_on_the_seed_scene() {
    agree_with_brute_force(&Scene::two_link().unwrap(), 1);
}

#[test]
fn collision_matches_brute_force_on_a_three_link_scene() {
    let scene: Scene<3, 8> = Scene::new(
        Arm::new([1.0, 0.8, 0.6]).unwrap(),
        &[
            Circle::new(1.2, 0.9, 0.35),
            Circle::new(-1.0, 1.1, 0.4),
            Circle::new(0.3, -1.3, 0.35),
            Circle::new(-1.5, -0.6, 0.3),
        ],
    )
    .unwrap();
    agree_with_brute_force(&scene, 2);
}

#[test]
fn forward_kinematics_matches_f64() {
    let arm = Arm::new([1.0, 0.8, 0.6, 0.4]).unwrap();
    let mut rng = Prng::seed_from_u64(3);
    for _ in 0..10_000 {
        let q: [f32; 4] = uniform_config(&mut rng);
        let joints = arm.forward(&q);
        let (mut x, mut y, mut phi) = (0.0f64, 0.0f64, 0.0f64);
        for (i, l) in arm.links().iter().enumerate() {
            phi += q[i] as f64;
            x += *l as f64 * phi.cos();
            y += *l as f64 * phi.sin();
            assert!((joints[i].x as f64 - x).abs() < 1e-5);
            assert!((joints[i].y as f64 - y).abs() < 1e-5);
        }
    }
}

#[test]
fn seed_scene_uniform_free_share_is_65_5_percent() {
    let scene: Scene<2, 8> = Scene::two_link().unwrap();
    let mut rng = Prng::seed_from_u64(2024);
    let n = 1_000_000;
    let free = (0..n)
        .filter(|_| {
            let q = [
                uniform(&mut rng, -core::f32::consts::PI, core::f32::consts::PI),
                uniform(&mut rng, -core::f32::consts::PI, core::f32::consts::PI),
            ];
            scene.is_free(&q)
        })
        .count();
    let share = free as f64 / n as f64;
    assert!((share - 0.655).abs() <= 0.005, "free share {share}");
}
