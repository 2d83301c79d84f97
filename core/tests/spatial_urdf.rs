//! URDF chains and several capsules a link: the hand-written kinematics against nalgebra's,
//! contacts reported once per link, and the builder from plain data against the constructors.

use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_core::spatial::{
    Aabb, Capsule, Chain, Contact, Convention, DhJoint, JointParts, Obstacle, Origin, SpatialParts,
    SpatialScene, Sphere, UrdfJoint,
};
use armflow_core::{ArmScene, CollisionCheck, SceneError};

/// A six-joint chain with every kind of origin and a skewed axis.
fn chain() -> Chain<6> {
    let j = |xyz: [f32; 3], rpy: [f32; 3], axis: [f32; 3]| UrdfJoint {
        origin: Origin { xyz, rpy },
        axis,
    };
    let s = 0.6f32;
    Chain::urdf(
        [
            j([0.0, 0.0, 0.1], [0.0, 0.0, 0.3], [0.0, 0.0, 1.0]),
            j([0.02, 0.0, 0.16], [1.5707964, 0.0, 0.0], [1.0, 0.0, 0.0]),
            j([0.0, 0.01, 0.43], [-0.4, 0.3, 1.1], [0.0, 1.0, 0.0]),
            j([0.0, 0.0, 0.32], [0.0, 0.0, 0.7], [0.0, 0.0, 1.0]),
            j([0.0, 0.0, 0.06], [0.0, -1.5707964, 0.0], [s, 0.0, 0.8]),
            j([0.05, 0.0, 0.05], [0.5, -0.25, 2.0], [0.0, -1.0, 0.0]),
        ],
        Origin {
            xyz: [0.01, 0.0, 0.1],
            rpy: [3.1, 0.0, 0.785],
        },
        [0.1, -0.05, 0.02],
        Some([0.0, 0.01, 0.02]),
    )
    .unwrap()
}

#[test]
fn urdf_points_agree_with_nalgebra_and_frames() {
    let chain = chain();
    assert_eq!(chain.convention(), Convention::Urdf);
    let mut rng = Prng::seed_from_u64(3);
    for _ in 0..2000 {
        let q: [f32; 6] = core::array::from_fn(|_| uniform(&mut rng, -3.0, 3.0));
        let (a, b) = (chain.points(&q), chain.points_nalgebra(&q));
        assert_eq!(a.len(), 8);
        for (u, v) in a.as_slice().iter().zip(b.as_slice()) {
            assert!(
                u.iter().zip(v).all(|(x, y)| (x - y).abs() < 2e-6),
                "{u:?} {v:?}"
            );
        }
        for (f, p) in chain.frames(&q).iter().zip(&a.as_slice()[1..]) {
            let t = f.translation.vector;
            assert!(
                (t.x - p[0]).abs() < 2e-6 && (t.y - p[1]).abs() < 2e-6 && (t.z - p[2]).abs() < 2e-6
            );
        }
        let tool = chain.tool_frame(&q).translation.vector;
        let last = a.as_slice()[7];
        assert!((tool.x - last[0]).abs() < 2e-6 && (tool.z - last[2]).abs() < 2e-6);
    }
}

#[test]
fn several_capsules_a_link_touch_once_per_obstacle_and_pair() {
    let chain = chain();
    // Link 2 has two capsules, both through the ball at q = 0.
    // (link, the segment's ends on the link's z axis, radius)
    let capsules = [
        (1, 0.0, 0.16, 0.05),
        (2, 0.0, 0.2, 0.04),
        (2, 0.2, 0.43, 0.04),
        (4, 0.0, 0.06, 0.03),
    ]
    .map(|(link, from, to, radius)| Capsule {
        link,
        a: [0.0, 0.0, from],
        b: [0.0, 0.0, to],
        radius,
    });
    let world = {
        let s: SpatialScene<6, 1> =
            SpatialScene::with_capsules(chain, &capsules, [None; 6], &[], &[]).unwrap();
        s.world_capsules(&[0.0; 6])
    };
    let mid = world.as_slice()[1].b;
    let ball = Obstacle::Sphere(Sphere::new(mid, 0.1));
    let s: SpatialScene<6, 1> =
        SpatialScene::with_capsules(chain, &capsules, [None; 6], &[ball], &[]).unwrap();
    assert_eq!(s.links(), 7);
    assert_eq!(s.link_capsules(2).len(), 2);
    assert_eq!(s.radius(2), 0.04);
    let mut contacts = Vec::new();
    s.for_each_contact(&[0.0; 6], |c| contacts.push(c));
    assert_eq!(
        contacts
            .iter()
            .filter(|c| **c
                == Contact::Obstacle {
                    link: 2,
                    obstacle: 0
                })
            .count(),
        1,
        "{contacts:?}"
    );
    // A capsule naming a link the chain lacks, a bad radius, a DH chain: refused.
    let bad = Capsule {
        link: 7,
        ..capsules[0]
    };
    let err = SpatialScene::<6, 1>::with_capsules(chain, &[bad], [None; 6], &[], &[]);
    assert_eq!(err, Err(SceneError::BadCapsule { index: 0 }));
    let dh = Chain::new(Convention::Dh, [DhJoint::default(); 6], [0.0; 3], None).unwrap();
    let err = SpatialScene::<6, 1>::with_capsules(dh, &capsules, [None; 6], &[], &[]);
    assert_eq!(err, Err(SceneError::WrongConvention));
}

#[test]
fn the_builder_from_parts_is_the_constructors() {
    let rows = [DhJoint {
        a: 0.4,
        alpha: 0.3,
        d: 0.1,
        offset: 0.2,
    }; 3];
    let obstacles = [Obstacle::Box(Aabb::new([0.5, 0.0, 0.0], [0.1; 3]))];
    let limits = [Some([-1.0, 1.0]), None, Some([-2.0, 0.5])];
    let parts = SpatialParts {
        joints: JointParts::Dh {
            convention: Convention::Mdh,
            rows: &rows,
            radii: &[0.05, 0.04, 0.03],
            tool_radius: Some(0.02),
        },
        base: [0.0, 0.0, 0.1],
        tool: Some([0.0, 0.0, 0.1]),
        limits: &limits,
        obstacles: &obstacles,
        skip: &[[0, 3]],
    };
    let built: SpatialScene<3, 2> = SpatialScene::from_parts(&parts).unwrap();
    let chain = Chain::new(
        Convention::Mdh,
        rows,
        [0.0, 0.0, 0.1],
        Some([0.0, 0.0, 0.1]),
    )
    .unwrap();
    let direct = SpatialScene::new(
        chain,
        [0.05, 0.04, 0.03],
        Some(0.02),
        limits,
        &obstacles,
        &[[0, 3]],
    )
    .unwrap();
    assert_eq!(built, direct);
    assert_eq!(
        SpatialScene::<4, 2>::from_parts(&parts),
        Err(SceneError::JointCount {
            found: 3,
            expected: 4
        })
    );
    // The run-time choice gives the same verdicts and draws as the scene it holds.
    let any = ArmScene::from(direct.clone());
    let (mut a, mut b) = (Prng::seed_from_u64(1), Prng::seed_from_u64(1));
    for _ in 0..500 {
        let q = CollisionCheck::uniform(&any, &mut a);
        assert_eq!(q, direct.uniform(&mut b));
        assert_eq!(CollisionCheck::is_free(&any, &q), direct.is_free(&q));
    }
    assert_eq!(any.joint_limits(), direct.limits());
}
