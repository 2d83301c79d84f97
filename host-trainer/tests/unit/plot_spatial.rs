//! Tests of `armflow_trainer::plot::spatial`: its figures and its renderer's helpers.

use armflow_core::rng::{Prng, SeedableRng, normal_pair, uniform};
use std::f32::consts::PI;

use armflow_core::spatial::{
    Aabb, Capsule, Chain, Obstacle, Origin, SpatialScene, Sphere, UrdfJoint,
};
use armflow_trainer::pairs::Range;
use armflow_trainer::plot::spatial::pairs::{pair_marginals, viridis};
use armflow_trainer::plot::spatial::poses::{
    ELEVATION, arm_poses, choose_poses, least_occluded_azimuth, ray_hits,
};
use armflow_trainer::plot::spatial::render::{
    Camera, MAX_COLLIDING, MAX_POSES, Screen, box_faces, ip,
};
use armflow_trainer::plot::spatial::text::{nice_step, thousands, tick_label, ticks};
use armflow_trainer::plot::spatial::{Pose, Solid, Target};
use plotters::style::{BLUE, RGBColor};
use std::path::Path;

/// A made-up 6-joint arm: yaw, pitch, pitch, roll, pitch, roll, each link a capsule along
/// its z (the upper arm two), through the core's URDF chain.
const OFFSETS: [f32; 6] = [0.16, 0.42, 0.38, 0.10, 0.10, 0.08];
const AXES: [[f32; 3]; 6] = [
    [0.0, 0.0, 1.0],
    [0.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
];
const RADII: [f32; 6] = [0.07, 0.055, 0.045, 0.04, 0.035, 0.03];

/// The solids of the figure: a ball, two boxes and the floor, for the core's check too.
fn obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::Sphere(Sphere::new([0.45, 0.3, 0.55], 0.13)),
        Obstacle::Box(Aabb::new([0.55, -0.3, 0.18], [0.16, 0.12, 0.18])),
        Obstacle::Box(Aabb::new([-0.35, 0.45, 0.4], [0.3, 0.03, 0.4])),
        Obstacle::Box(Aabb::new([0.0, 0.0, -0.58], [2.0, 2.0, 0.5])),
    ]
}

fn arm() -> SpatialScene<6, 4> {
    let joints: [UrdfJoint; 6] = std::array::from_fn(|k| UrdfJoint {
        origin: Origin::translation([0.0, 0.0, if k == 0 { 0.0 } else { OFFSETS[k - 1] }]),
        axis: AXES[k],
    });
    let tip = Origin::translation([0.0, 0.0, OFFSETS[5]]);
    let chain = Chain::urdf(joints, tip, [0.0; 3], None).unwrap();
    let mut capsules: Vec<Capsule> = (0..6)
        .map(|k| Capsule {
            link: k as u8 + 1,
            a: [0.0; 3],
            b: [0.0, 0.0, if k == 5 { OFFSETS[5] } else { OFFSETS[k + 1] }],
            radius: RADII[k],
        })
        .collect();
    // The upper arm's elbow housing: a second, wider capsule on link 2.
    capsules.push(Capsule {
        link: 2,
        a: [0.0, 0.0, 0.3],
        b: [0.0, 0.0, 0.38],
        radius: 0.065,
    });
    let limits = [
        None,
        Some([-1.3, 1.3]),
        Some([-1.8, 1.8]),
        None,
        Some([-1.5, 1.5]),
        None,
    ];
    SpatialScene::with_capsules(chain, &capsules, limits, &obstacles(), &[[1, 3]]).unwrap()
}

fn scene() -> Vec<Solid> {
    obstacles()
        .iter()
        .map(|o| match *o {
            Obstacle::Sphere(s) => Solid::Sphere {
                center: s.center,
                radius: s.radius,
            },
            Obstacle::Box(b) => Solid::Box {
                center: b.center,
                half_extents: b.half_extents,
            },
        })
        .collect()
}

/// Six free and two colliding poses of the arm, as the core's check finds them.
fn poses() -> Vec<Pose> {
    let scene = arm();
    let mut rng = Prng::seed_from_u64(11);
    let (mut free, mut hit) = (Vec::new(), Vec::new());
    while free.len() < 6 || hit.len() < 2 {
        let q = scene.uniform(&mut rng);
        let world = scene.world_capsules(&q);
        let pose = Pose {
            joints: scene.chain().points(&q).as_slice().to_vec(),
            capsules: world
                .as_slice()
                .iter()
                .map(|c| (c.a, c.b, c.radius))
                .collect(),
            colliding: !scene.is_free(&q),
        };
        assert_eq!(pose.capsules.len(), 7);
        match (pose.colliding, free.len() < 6, hit.len() < 2) {
            (false, true, _) => free.push(pose),
            (true, _, true) => hit.push(pose),
            _ => {}
        }
    }
    free.extend(hit);
    free
}

fn check_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}",
        path.display()
    );
    assert!(
        bytes.len() > 30_000,
        "{}: {} bytes",
        path.display(),
        bytes.len()
    );
}

fn out_dir(name: &str) -> crate::common::Scratch {
    crate::common::scratch("plot", name)
}

/// Copies a figure into `$ARMFLOW_KEEP_FIGS` when set, to look at.
fn keep(path: &Path) {
    if let Some(dir) = std::env::var_os("ARMFLOW_KEEP_FIGS") {
        let dir = Path::new(&dir);
        std::fs::create_dir_all(dir).unwrap();
        std::fs::copy(path, dir.join(path.file_name().unwrap())).unwrap();
    }
}

/// Draws a figure into `path` with `draw`, checks it is a PNG of some size and keeps it.
fn render(path: &Path, draw: impl FnOnce(&Path) -> anyhow::Result<()>) {
    draw(path).unwrap();
    check_png(path);
    keep(path);
}

#[test]
fn renders_arm_poses_among_obstacles() {
    let solids = scene();
    let poses = poses();
    let dir = out_dir("spatial-poses");
    let title = "made-up 6-joint arm: 6 free and 2 colliding poses";
    render(&dir.join("arm-poses.png"), |p| {
        arm_poses(p, title, &poses, &solids, None)
    });
    // No poses at all still draws the scene.
    render(&dir.join("arm-poses-empty.png"), |p| {
        arm_poses(p, "no poses", &[], &solids, None)
    });
    // A pose target and a position target, marked over the free poses.
    let free: Vec<Pose> = poses.into_iter().filter(|p| !p.colliding).collect();
    let tip = *free[0].joints.last().unwrap();
    let turn = armflow_core::reach::Goal::pose(tip, [0.0, 0.0, 0.38268343, 0.9238795]).unwrap();
    for (name, goal) in [
        ("arm-poses-pose-target.png", turn),
        (
            "arm-poses-point-target.png",
            armflow_core::reach::Goal::position(tip).unwrap(),
        ),
    ] {
        let target = Target::of(&goal);
        render(&dir.join(name), |p| {
            arm_poses(p, "free poses and a target", &free, &solids, Some(&target))
        });
    }
}

#[test]
fn renders_pair_marginals() {
    let d = 6;
    let ranges = [
        Range::PERIODIC,
        Range::new(-0.0698, 3.7525),
        Range::new(-2.6, 2.6),
        Range::PERIODIC,
        Range::new(-2.0, 2.0),
        Range::PERIODIC,
    ];
    let mut rng = Prng::seed_from_u64(5);
    // Correlated joints, the model a little narrower than the reference.
    let mut draw = |n: usize, spread: f32| -> Vec<f32> {
        let mut out = Vec::with_capacity(n * d);
        for _ in 0..n {
            let (a, b) = normal_pair(&mut rng);
            let (c, e) = normal_pair(&mut rng);
            let q1 = uniform(&mut rng, -PI, PI);
            let q2 = (1.8 + 0.8 * spread * a).clamp(-0.0698, 3.7525);
            let q3 = (-0.6 * (q2 - 1.8) + 0.7 * spread * b).clamp(-2.6, 2.6);
            let q4 = uniform(&mut rng, -PI, PI);
            let q5 = (0.5 * q3 + 0.6 * spread * c).clamp(-2.0, 2.0);
            let q6 = armflow_core::angle::wrap(q4 + 1.2 * e);
            out.extend([q1, q2, q3, q4, q5, q6]);
        }
        out
    };
    let samples = draw(10_000, 0.85);
    let reference = draw(100_000, 1.0);
    let dir = out_dir("spatial-pairs");
    let path = dir.join("pair-marginals.png");
    let title = "pair marginals: made-up 6-joint arm";
    render(&path, |p| {
        pair_marginals(p, title, &samples, &reference, d, &ranges)
    });
    // Two joints: one pair, one cell on each side of the diagonal.
    let two = |flat: &[f32]| -> Vec<f32> { flat.chunks(d).flat_map(|q| [q[1], q[2]]).collect() };
    let (s2, r2) = (two(&samples), two(&reference));
    render(&dir.join("two-joints.png"), |p| {
        pair_marginals(p, "two joints", &s2, &r2, 2, &ranges[1..3])
    });
    assert!(pair_marginals(&path, "bad", &samples, &reference, d, &ranges[..5]).is_err());
    let empty = [Range::new(1.0, 1.0); 6];
    assert!(pair_marginals(&path, "bad", &samples, &reference, d, &empty).is_err());
}

#[test]
fn helpers_by_hand() {
    assert_eq!(thousands(0), "0");
    assert_eq!(thousands(200_000), "200,000");
    assert_eq!(thousands(1_234_567), "1,234,567");
    assert_eq!(nice_step(1.0, 5.0), 0.2);
    assert_eq!(nice_step(2.3, 5.0), 0.5);
    assert_eq!(nice_step(1.1, 5.0), 0.25);
    assert_eq!(ticks(-0.5, 1.0, 0.5), vec![-0.5, 0.0, 0.5, 1.0]);
    assert_eq!(tick_label(-0.0, 0.5), "0.0");
    assert_eq!(tick_label(0.25, 0.25), "0.25");
    assert_eq!(tick_label(2.0, 1.0), "2");
    assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
    assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
    // The top view maps x right and y up; the oblique view keeps z up.
    let top = Camera::orbit(-90.0, 90.0);
    assert!((top.right[0] - 1.0).abs() < 1e-9 && (top.up[1] - 1.0).abs() < 1e-9);
    let oblique = Camera::orbit(-60.0, 25.0);
    assert!(oblique.up[2] > 0.9 && oblique.toward[1] < 0.0);
    assert_eq!(box_faces([0.0; 3], [1.0, 2.0, 3.0]).len(), 6);
    let fitted = Screen::fit(
        top,
        &[([-1.0, -1.0, 0.0], 0.0), ([1.0, 1.0, 0.0], 0.0)],
        [0.0, 0.0, 200.0, 100.0],
    );
    assert_eq!(ip(fitted.px([0.0, 0.0, 0.0])), (100, 50));
    assert_eq!(ip(fitted.px([1.0, 1.0, 0.0])), (150, 0));
}

#[test]
fn rays_meet_solids_and_the_view_avoids_a_wall() {
    let ball = Solid::Sphere {
        center: [1.0, 0.0, 0.0],
        radius: 0.5,
    };
    assert!(ray_hits(&ball, [0.0; 3], [1.0, 0.0, 0.0]));
    assert!(!ray_hits(&ball, [0.0; 3], [-1.0, 0.0, 0.0]));
    assert!(!ray_hits(&ball, [0.0; 3], [0.0, 1.0, 0.0]));
    assert!(ray_hits(&ball, [1.2, 0.0, 0.0], [0.0, 1.0, 0.0])); // from inside
    let wall = Solid::Box {
        center: [0.0, -1.0, 0.5],
        half_extents: [2.0, 0.05, 2.0],
    };
    assert!(ray_hits(&wall, [0.0, 0.0, 0.5], [0.0, -1.0, 0.0]));
    assert!(!ray_hits(&wall, [0.0, 0.0, 0.5], [0.0, 1.0, 0.0]));
    assert!(!ray_hits(&wall, [0.0, 0.0, 0.5], [1.0, 0.0, 0.0]));
    // A wall on the -y side hides the arm from the preferred view (azimuth -60, camera on
    // the -y side); the chosen one looks from +y.
    let pose = Pose {
        joints: vec![[0.0, 0.0, 0.0], [0.0, 0.0, 0.5], [0.3, 0.0, 0.8]],
        capsules: vec![
            ([0.0, 0.0, 0.0], [0.0, 0.0, 0.5], 0.05),
            ([0.0, 0.0, 0.5], [0.3, 0.0, 0.8], 0.05),
        ],
        colliding: false,
    };
    // Any colour: the view's choice does not depend on it.
    let shown = [(&pose, BLUE)];
    assert_eq!(least_occluded_azimuth(&shown, &[]), -60.0);
    let az = least_occluded_azimuth(&shown, &[wall]);
    assert!(Camera::orbit(az, ELEVATION).toward[1] > 0.0, "{az}");
}

#[test]
fn at_most_eight_poses_two_colliding_are_drawn() {
    let pose = |colliding| Pose {
        joints: vec![[0.0; 3]; 2],
        capsules: vec![([0.0; 3], [0.0; 3], 0.05)],
        colliding,
    };
    let poses: Vec<Pose> = (0..20).map(|k| pose(k % 3 == 0)).collect();
    let shown = choose_poses(&poses);
    assert_eq!(shown.len(), MAX_POSES);
    assert_eq!(
        shown.iter().filter(|(p, _)| p.colliding).count(),
        MAX_COLLIDING
    );
    let free_only: Vec<Pose> = (0..3).map(|_| pose(false)).collect();
    assert_eq!(choose_poses(&free_only).len(), 3);
}
