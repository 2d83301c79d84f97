//! The spatial check: distances against parry3d, kinematics against published poses, the
//! planar scenes through `from_planar`, self-collision, limits, boxes, errors and `uniform`.

mod chains;

use armflow_core::rng::{Prng, SeedableRng, uniform, uniform_config};
use armflow_core::spatial::{
    Aabb, Chain, Contact, Convention, DhJoint, MAX_POINTS, Obstacle, SpatialScene, Sphere,
    segment_aabb_sq, segment_point_sq, segment_segment_sq,
};
use armflow_core::{Arm, Circle, Scene, SceneError};
use core::f32::consts::{FRAC_PI_2, PI, TAU};
use parry3d::math::{Pose, Vector};
use parry3d::query::{PointQuery, distance};
use parry3d::shape::{Cuboid, Segment};

use chains::{PANDA_READY, panda, panda_scene, row};

/// Cases per distance function in the parry3d cross-checks.
const CASES: usize = 20_000;

/// How close the segment-segment and segment-box distances come to an `f64` minimisation of
/// the same `f32` inputs (absolute, or relative past 1): a few `f32` roundings of coordinates
/// of size 3, where parry3d's tolerance is 1e-4.
const TIGHT: f64 = 2e-6;

fn v(p: [f32; 3]) -> Vector {
    Vector::new(p[0], p[1], p[2])
}

fn point(rng: &mut Prng, r: f32) -> [f32; 3] {
    [
        uniform(rng, -r, r),
        uniform(rng, -r, r),
        uniform(rng, -r, r),
    ]
}

fn add(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: [f32; 3], s: f32) -> [f32; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Whether `ours` (a squared distance) matches parry3d's distance to 1e-4, absolute or
/// relative.
fn agrees(ours_sq: f32, reference: f32) -> bool {
    let ours = ours_sq.sqrt();
    (ours - reference).abs() <= 1e-4 * reference.max(1.0)
}

#[test]
fn segment_point_matches_parry() {
    let mut rng = Prng::seed_from_u64(1);
    let mut worst = 0.0f32;
    for case in 0..CASES {
        let a = point(&mut rng, 2.0);
        let b = match case % 4 {
            0 => a, // a point
            1 => add(a, scale(point(&mut rng, 1.0), 1e-4)),
            _ => point(&mut rng, 2.0),
        };
        // Every fifth point on the segment's line, some inside the segment.
        let p = if case % 5 == 0 {
            let t = uniform(&mut rng, -0.5, 1.5);
            add(a, scale([b[0] - a[0], b[1] - a[1], b[2] - a[2]], t))
        } else {
            point(&mut rng, 3.0)
        };
        let ours = segment_point_sq(a, b, p);
        let reference = if a == b {
            // parry3d's segment wants a direction; a point's distance is plain.
            (v(p) - v(a)).length()
        } else {
            Segment::new(v(a), v(b)).distance_to_local_point(v(p), true)
        };
        assert!(
            agrees(ours, reference),
            "case {case}: {a:?} {b:?} {p:?}: {} vs {reference}",
            ours.sqrt()
        );
        worst = worst.max((ours.sqrt() - reference).abs());
    }
    println!("segment-point: {CASES} cases, worst |diff| {worst:e}");
}

/// Where parry3d misses the minimum: how often, and by how much at most.
#[derive(Default)]
struct Misses {
    count: usize,
    worst: f64,
}

impl Misses {
    /// The reference for `ours` (squared): parry3d's distance where the two agree; otherwise
    /// the `f64` minimum `exact`, counted as a miss, asserting that parry3d reported more.
    fn reference(&mut self, case: usize, ours: f32, parry: f32, exact: f64) -> f32 {
        if agrees(ours, parry) {
            return parry;
        }
        assert!(
            f64::from(parry) > exact,
            "case {case}: parry below the f64 minimum"
        );
        self.count += 1;
        self.worst = self.worst.max(f64::from(parry) - exact);
        exact as f32
    }
}

/// Asserts that `ours` (squared) comes within [`TIGHT`] of the `f64` minimum `exact`; returns
/// the difference.
fn tight(case: usize, ours: f32, exact: f64) -> f64 {
    assert!(
        (f64::from(ours.sqrt()) - exact).abs() <= TIGHT * exact.max(1.0),
        "case {case}: {} vs f64 {exact}",
        ours.sqrt()
    );
    (f64::from(ours.sqrt()) - exact).abs()
}

/// The minimum of `f` over [0, 1], `f` convex there: 200 golden-section steps, then the
/// smaller of the bracket's midpoint and the two ends.
fn golden_min(f: impl Fn(f64) -> f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..200 {
        let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if f(a) <= f(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    f(0.5 * (lo + hi)).min(f(0.0)).min(f(1.0))
}

/// The distance between two segments in `f64`, independently of both implementations: the
/// distance from a point of the first segment to the second is convex along the first, so a
/// golden-section search on it converges to the minimum.
fn segment_segment_f64(p0: [f32; 3], p1: [f32; 3], q0: [f32; 3], q1: [f32; 3]) -> f64 {
    let f = |x: [f32; 3]| x.map(f64::from);
    let (p0, p1, q0, q1) = (f(p0), f(p1), f(q0), f(q1));
    let at = |a: [f64; 3], b: [f64; 3], s: f64| [0, 1, 2].map(|k| a[k] + s * (b[k] - a[k]));
    let to_q = |s: f64| {
        let p = at(p0, p1, s);
        let v = [0, 1, 2].map(|k| q1[k] - q0[k]);
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let t = if vv > 0.0 {
            ((0..3).map(|k| (p[k] - q0[k]) * v[k]).sum::<f64>() / vv).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = at(q0, q1, t);
        (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt()
    };
    golden_min(to_q)
}

#[test]
fn segment_point_in_the_plane_is_the_planar_distance() {
    use armflow_core::{Point, scene::segment_distance_sq};
    let mut rng = Prng::seed_from_u64(12);
    for case in 0..CASES {
        let [ax, ay, _] = point(&mut rng, 2.0);
        let [bx, by, _] = if case % 7 == 0 {
            [ax, ay, 0.0]
        } else {
            point(&mut rng, 2.0)
        };
        let [px, py, _] = point(&mut rng, 3.0);
        let planar =
            segment_distance_sq(Point::new(ax, ay), Point::new(bx, by), Point::new(px, py));
        let spatial = segment_point_sq([ax, ay, 0.0], [bx, by, 0.0], [px, py, 0.0]);
        assert_eq!(planar.to_bits(), spatial.to_bits(), "case {case}");
    }
}

#[test]
fn segment_segment_matches_parry() {
    let mut rng = Prng::seed_from_u64(2);
    let id = Pose::IDENTITY;
    let (mut worst, mut worst_exact) = (0.0f32, 0.0f64);
    let mut misses = Misses::default();
    for case in 0..CASES {
        let p0 = point(&mut rng, 2.0);
        let p1 = point(&mut rng, 2.0);
        let u = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
        let (q0, q1) = match case % 8 {
            // Parallel, offset, overlapping or not.
            0 => {
                let q0 = add(p0, point(&mut rng, 1.0));
                (q0, add(q0, scale(u, uniform(&mut rng, -2.0, 2.0))))
            }
            // Collinear.
            1 => {
                let (s, t) = (uniform(&mut rng, -1.5, 2.5), uniform(&mut rng, -1.5, 2.5));
                (add(p0, scale(u, s)), add(p0, scale(u, t)))
            }
            // Nearly parallel (within about 1e-3 rad), often crossing.
            2 => {
                let q0 = add(
                    add(p0, scale(u, uniform(&mut rng, -0.5, 0.5))),
                    point(&mut rng, 0.01),
                );
                let q1 = add(add(q0, u), scale(point(&mut rng, 1.0), 1e-3));
                (q0, q1)
            }
            // One end of one segment on the other.
            3 => {
                let q0 = add(p0, scale(u, uniform(&mut rng, 0.0, 1.0)));
                (q0, point(&mut rng, 2.0))
            }
            // A point.
            4 => {
                let q = point(&mut rng, 2.0);
                (q, q)
            }
            _ => (point(&mut rng, 2.0), point(&mut rng, 2.0)),
        };
        // Some cases with the first segment a point as well.
        let (p0, p1) = if case % 16 == 4 { (p0, p0) } else { (p0, p1) };
        let ours = segment_segment_sq(p0, p1, q0, q1);
        let reference = distance(
            &id,
            &Segment::new(v(p0), v(p1)),
            &id,
            &Segment::new(v(q0), v(q1)),
        )
        .unwrap()
        .distance;
        // parry3d treats nearly parallel segments as parallel (with a tolerance) and can then
        // miss the minimum; there, and only where it reports more than the true distance, the
        // f64 search is the reference.
        let exact = segment_segment_f64(p0, p1, q0, q1);
        let reference = misses.reference(case, ours, reference, exact);
        assert!(
            agrees(ours, reference) && agrees(ours, exact as f32),
            "case {case}: {p0:?} {p1:?} / {q0:?} {q1:?}: {} vs {reference} (f64 {exact})",
            ours.sqrt()
        );
        // Symmetric, both ways round.
        let swapped = segment_segment_sq(q1, q0, p1, p0);
        assert!(agrees(swapped, reference), "case {case} swapped");
        worst = worst.max((ours.sqrt() - reference).abs());
        worst_exact = worst_exact.max(tight(case, ours, exact));
    }
    println!(
        "segment-segment: {CASES} cases, worst |diff| {worst:e} (to f64: {worst_exact:e}); \
         parry3d above the f64 minimum in {} nearly parallel cases, by up to {:e}",
        misses.count, misses.worst
    );
    assert!(misses.count < CASES / 10);
}

/// The distance from a segment to a box in `f64`, independently: golden-section search on the
/// point-box distance along the segment (convex).
fn segment_box_f64(a: [f32; 3], b: [f32; 3], aabb: &Aabb) -> f64 {
    let to_box = |t: f64| {
        (0..3)
            .map(|k| {
                let x = f64::from(a[k]) + t * (f64::from(b[k]) - f64::from(a[k]));
                let out = (x - f64::from(aabb.center[k])).abs() - f64::from(aabb.half_extents[k]);
                out.max(0.0).powi(2)
            })
            .sum::<f64>()
            .sqrt()
    };
    golden_min(to_box)
}

#[test]
fn segment_box_matches_parry() {
    let mut rng = Prng::seed_from_u64(3);
    let id = Pose::IDENTITY;
    let (mut worst, mut worst_exact, mut inside) = (0.0f32, 0.0f64, 0);
    let mut misses = Misses::default();
    for case in 0..CASES {
        let center = point(&mut rng, 1.0);
        let half = [
            uniform(&mut rng, 0.01, 1.0),
            uniform(&mut rng, 0.01, 1.0),
            uniform(&mut rng, 0.01, 1.0),
        ];
        let in_box = |rng: &mut Prng| {
            [
                center[0] + uniform(rng, -half[0], half[0]),
                center[1] + uniform(rng, -half[1], half[1]),
                center[2] + uniform(rng, -half[2], half[2]),
            ]
        };
        let (a, b) = match case % 5 {
            // Entirely inside.
            0 => (in_box(&mut rng), in_box(&mut rng)),
            // Crossing: through a point inside, both ends far out.
            1 => {
                let m = in_box(&mut rng);
                let d = point(&mut rng, 3.0);
                (add(m, d), add(m, scale(d, -uniform(&mut rng, 0.2, 2.0))))
            }
            // Entering and stopping inside.
            2 => (in_box(&mut rng), point(&mut rng, 3.0)),
            // A point.
            3 => {
                let p = point(&mut rng, 3.0);
                (p, p)
            }
            _ => (point(&mut rng, 3.0), point(&mut rng, 3.0)),
        };
        let aabb = Aabb::new(center, half);
        let ours = segment_aabb_sq(a, b, &aabb);
        if case % 5 <= 2 {
            assert_eq!(ours, 0.0, "case {case}: a segment through the box");
            inside += 1;
        }
        let reference = distance(
            &id,
            &Segment::new(v(a), v(b)),
            &Pose::from_translation(v(center)),
            &Cuboid::new(v(half)),
        )
        .unwrap()
        .distance;
        // parry3d measures a segment against a box by GJK, to a tolerance; where it misses,
        // and only where it reports more than the true distance, the f64 search is the
        // reference.
        let exact = segment_box_f64(a, b, &aabb);
        let reference = misses.reference(case, ours, reference, exact);
        assert!(
            agrees(ours, reference) && agrees(ours, exact as f32),
            "case {case}: {a:?} {b:?} in {aabb:?}: {} vs {reference} (f64 {exact})",
            ours.sqrt()
        );
        worst = worst.max((ours.sqrt() - reference).abs());
        worst_exact = worst_exact.max(tight(case, ours, exact));
    }
    println!(
        "segment-box: {CASES} cases ({inside} through the box), worst |diff| {worst:e} \
         (to f64: {worst_exact:e}); parry3d above the f64 minimum in {} cases, by up \
         to {:e}",
        misses.count, misses.worst
    );
    assert!(misses.count < CASES / 10);
}

fn ur5() -> Chain<6> {
    let a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    let d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    Chain::new(
        Convention::Dh,
        core::array::from_fn(|i| row(a[i], alpha[i], d[i])),
        [0.0; 3],
        None,
    )
    .unwrap()
}

fn close(a: [f32; 3], b: [f32; 3], tol: f32) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= tol)
}

/// With the UR5 table as given, from first principles at q = 0: frame 1 is turned up by
/// alpha_1 = pi/2 (its y is the world z, its z the world -y); a2 and a3 run along x, so the
/// wrist is at x = a2 + a3 = -0.81725; d4 runs along frame 3's z (-y), d5 along frame 4's z
/// (-z after alpha_4 = pi/2), d6 along frame 5's z (-y after alpha_5 = -pi/2). The flange is at
/// (-0.81725, -0.19145, -0.005491): the published (0.81725, -0.19145, -0.005491) has the
/// opposite x, which no rotation of the base about z gives (UR's `base` frame, turned by pi,
/// would flip y too). Same distance from the base; the sign is the table's.
#[test]
fn ur5_flange_from_first_principles() {
    let chain = ur5();
    let p = chain.points(&[0.0; 6]);
    assert_eq!(p.len(), 7);
    let flange = p.as_slice()[6];
    assert!(
        close(flange, [-0.81725, -0.19145, -0.005491], 1e-5),
        "{flange:?}"
    );
    // The shoulder straight up (q2 = -pi/2): the arm stands at d1 + |a2| + |a3| = 0.906409, with
    // the wrist offsets d5 along -x and d4 + d6 along -y.
    let up = chain.points(&[0.0, -FRAC_PI_2, 0.0, 0.0, 0.0, 0.0]);
    assert!(
        close(up.as_slice()[6], [-0.09465, -0.19145, 0.906409], 1e-5),
        "{:?}",
        up.as_slice()[6]
    );
    // Turning the base by pi/2 turns the zero pose about z: (x, y) -> (-y, x).
    let turned = chain
        .points(&[FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0])
        .as_slice()[6];
    assert!(
        close(turned, [0.19145, -0.81725, -0.005491], 1e-5),
        "{turned:?}"
    );
}

#[test]
fn panda_flange_at_zero() {
    let p = panda().points(&[0.0; 7]);
    assert_eq!(p.len(), 9);
    let s = p.as_slice();
    // 0.333 + 0.316 + 0.384 - 0.107 = 0.926 (the flange points down at q = 0).
    assert!(close(s[8], [0.088, 0.0, 0.926], 1e-5), "{:?}", s[8]);
    // Hand-worked: o1 = o2 at the shoulder, o3 after d3, o4 out by a4, o5 back over the axis.
    assert!(close(s[1], [0.0, 0.0, 0.333], 1e-6) && s[1] == s[2]);
    assert!(close(s[3], [0.0, 0.0, 0.649], 1e-6));
    assert!(close(s[4], [0.0825, 0.0, 0.649], 1e-6));
    assert!(close(s[5], [0.0, 0.0, 1.033], 1e-6) && close(s[6], s[5], 1e-7));
    assert!(close(s[7], [0.088, 0.0, 1.033], 1e-6));
    // Franka's "ready" pose: the flange at the published (0.307, 0, 0.590) (0.487 with the
    // hand's 0.1034 on top).
    let ready = panda().points(&PANDA_READY).as_slice()[8];
    assert!(close(ready, [0.307, 0.0, 0.590], 1e-3), "{ready:?}");
}

#[test]
fn hand_loop_agrees_with_nalgebra() {
    let mut rng = Prng::seed_from_u64(4);
    let mut worst = 0.0f32;
    for case in 0..2_000 {
        let convention = if case % 2 == 0 {
            Convention::Dh
        } else {
            Convention::Mdh
        };
        let joints: [DhJoint; 8] = core::array::from_fn(|_| DhJoint {
            a: uniform(&mut rng, -0.5, 0.5),
            alpha: uniform(&mut rng, -PI, PI),
            d: uniform(&mut rng, -0.5, 0.5),
            offset: uniform(&mut rng, -PI, PI),
        });
        let tool = (case % 3 != 0).then(|| point(&mut rng, 0.2));
        let chain = Chain::new(convention, joints, point(&mut rng, 1.0), tool).unwrap();
        let q: [f32; 8] = uniform_config(&mut rng);
        let (hand, reference) = (chain.points(&q), chain.points_nalgebra(&q));
        assert_eq!(hand.len(), reference.len());
        assert!(hand.len() <= MAX_POINTS);
        for (a, b) in hand.as_slice().iter().zip(reference.as_slice()) {
            for (x, y) in a.iter().zip(b) {
                worst = worst.max((x - y).abs());
            }
        }
        for (f, p) in chain.frames(&q).iter().zip(&hand.as_slice()[1..]) {
            assert!(close(f.translation.vector.into(), *p, 1e-5));
        }
    }
    assert!(worst <= 1e-5, "worst {worst}");
    println!("hand loop vs nalgebra: worst {worst:e}");
    for (ours, reference) in [
        (ur5().points(&[0.0; 6]), ur5().points_nalgebra(&[0.0; 6])),
        (
            Chain::new(Convention::Dh, [row(1.0, 0.0, 0.0); 2], [0.0; 3], None)
                .unwrap()
                .points(&[0.5, 0.5]),
            Chain::new(Convention::Dh, [row(1.0, 0.0, 0.0); 2], [0.0; 3], None)
                .unwrap()
                .points_nalgebra(&[0.5, 0.5]),
        ),
    ] {
        for (a, b) in ours.as_slice().iter().zip(reference.as_slice()) {
            assert!(close(*a, *b, 1e-5));
        }
    }
}

fn three_link_scene() -> Scene<3, 8> {
    Scene::new(
        Arm::new([1.0, 0.8, 0.6]).unwrap(),
        &[
            Circle::new(1.2, 0.9, 0.35),
            Circle::new(-1.0, 1.1, 0.4),
            Circle::new(0.3, -1.3, 0.35),
            Circle::new(-1.5, -0.6, 0.3),
        ],
    )
    .unwrap()
}

/// 200,000 uniform draws: the same answer, except within 1e-6 of a threshold. Returns the
/// number of disagreements.
fn planar_agreement<const N: usize>(scene: &Scene<N, 8>, seed: u64) -> usize {
    let spatial = SpatialScene::from_planar(scene);
    assert_eq!(spatial.links(), N);
    assert!((0..N).all(|a| (0..N).all(|b| spatial.is_skipped(a, b))));
    let mut rng = Prng::seed_from_u64(seed);
    let (mut disagree, mut free) = (0, 0);
    for _ in 0..200_000 {
        let q: [f32; N] = uniform_config(&mut rng);
        let planar = scene.is_free(&q);
        free += usize::from(planar);
        let (ca, cb) = (scene.clearance(&q), spatial.clearance(&q));
        assert!((ca - cb).abs() < 1e-5, "{q:?}: clearance {ca} vs {cb}");
        if spatial.is_free(&q) != planar {
            disagree += 1;
            assert!(ca.abs() <= 1e-6, "{q:?}: disagree at clearance {ca}");
        }
    }
    println!("{N} links: {disagree} disagreements in 200000, {free} free");
    disagree
}

#[test]
fn from_planar_agrees_on_the_seed_scene() {
    assert!(planar_agreement(&Scene::two_link().unwrap(), 5) <= 5);
}

#[test]
fn from_planar_agrees_on_a_three_link_scene() {
    assert!(planar_agreement(&three_link_scene(), 6) <= 5);
}

/// Three unit links in the plane with capsules of 0.05.
fn planar3(skip: &[[usize; 2]]) -> SpatialScene<3, 2> {
    let chain = Chain::new(Convention::Dh, [row(1.0, 0.0, 0.0); 3], [0.0; 3], None).unwrap();
    SpatialScene::new(chain, [0.05; 3], None, [None; 3], &[], skip).unwrap()
}

#[test]
fn self_collision() {
    // Link 1 folds back, link 2 comes down across link 0 at x = 0.376.
    let q = [0.0, 2.5, 2.5];
    let scene = planar3(&[]);
    assert_eq!(
        scene.first_contact(&q),
        Some(Contact::SelfPair { a: 0, b: 2 })
    );
    assert!(scene.clearance(&q) < -0.09);
    // Skipped (in either order), the same pose is free.
    let skipped = planar3(&[[2, 0]]);
    assert!(skipped.is_skipped(0, 2) && skipped.is_free(&q));
    assert_eq!(skipped.clearance(&q), f32::INFINITY);
    // Adjacent links never collide: folded right back onto each other.
    assert!(scene.is_skipped(0, 1) && scene.is_skipped(2, 1) && !scene.is_skipped(0, 2));
    let chain = Chain::new(Convention::Dh, [row(1.0, 0.0, 0.0); 2], [0.0; 3], None).unwrap();
    let two = SpatialScene::<2, 0>::new(chain, [0.3; 2], None, [None; 2], &[], &[]).unwrap();
    assert!(two.is_free(&[0.0, PI]));
    // Folded into a U: link 2 runs back parallel to link 0, 1 above it.
    let u = [0.0, FRAC_PI_2, FRAC_PI_2];
    let chain = Chain::new(Convention::Dh, [row(1.0, 0.0, 0.0); 3], [0.0; 3], None).unwrap();
    let fat = |r: f32| SpatialScene::<3, 0>::new(chain, [r; 3], None, [None; 3], &[], &[]).unwrap();
    assert!(fat(0.45).is_free(&u));
    assert!((fat(0.45).clearance(&u) - 0.1).abs() < 1e-6);
    assert_eq!(
        fat(0.55).first_contact(&u),
        Some(Contact::SelfPair { a: 0, b: 2 })
    );
}

#[test]
fn a_pose_touching_exactly_is_free() {
    // A link of radius 0.25 passing 0.75 from a sphere of 0.5: the threshold exactly.
    let chain = Chain::new(Convention::Dh, [row(2.0, 0.0, 0.0)], [0.0; 3], None).unwrap();
    let ball = Obstacle::Sphere(Sphere::new([1.0, 0.75, 0.0], 0.5));
    let scene = SpatialScene::<1, 1>::new(chain, [0.25], None, [None], &[ball], &[]).unwrap();
    assert!(scene.is_free(&[0.0]));
    assert_eq!(scene.clearance(&[0.0]), 0.0);
    assert!(!scene.is_free(&[0.01]));
}

#[test]
fn limits() {
    let chain = Chain::new(Convention::Dh, [row(1.0, 0.0, 0.0); 3], [0.0; 3], None).unwrap();
    let lim = [Some([-1.0, 1.0]), None, Some([0.25, 2.0])];
    let scene = SpatialScene::<3, 0>::new(chain, [0.01; 3], None, lim, &[], &[]).unwrap();
    // At exactly the limits: free.
    assert!(scene.is_free(&[-1.0, 3.0, 0.25]) && scene.is_free(&[1.0, -3.0, 2.0]));
    // A hair outside: a limit contact, and no clearance.
    let out = [1.0, 0.0, 0.25f32.next_down()];
    assert_eq!(scene.first_contact(&out), Some(Contact::Limit { joint: 2 }));
    assert_eq!(scene.clearance(&out), f32::NEG_INFINITY);
    // A periodic joint takes any finite angle, but not NaN.
    assert!(scene.is_free(&[0.0, 100.0, 1.0]));
    assert_eq!(
        scene.first_contact(&[0.0, f32::NAN, 1.0]),
        Some(Contact::Limit { joint: 1 })
    );
    // Every contact, in order: both limits, then the self pair they cause.
    let mut all = Vec::new();
    scene.for_each_contact(&[1.5, 2.5, 2.5], |c| all.push(c));
    assert_eq!(
        all,
        [
            Contact::Limit { joint: 0 },
            Contact::Limit { joint: 2 },
            Contact::SelfPair { a: 0, b: 2 }
        ]
    );
}

#[test]
fn boxes() {
    let chain = Chain::new(Convention::Dh, [row(1.0, 0.0, 0.0); 2], [0.0; 3], None).unwrap();
    let wall = Obstacle::Box(Aabb::new([1.5, 0.0, 0.0], [0.25, 1.0, 1.0]));
    let plate = Obstacle::Box(Aabb::new([0.0, 1.5, 0.0], [1.0, 0.0, 1.0]));
    let thin =
        SpatialScene::<2, 2>::new(chain, [0.0; 2], None, [None; 2], &[wall, plate], &[]).unwrap();
    // Straight along x: link 1 enters the wall, distance 0.
    assert_eq!(
        segment_aabb_sq(
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            &Aabb::new([1.5, 0.0, 0.0], [0.25, 1.0, 1.0])
        ),
        0.0
    );
    assert_eq!(
        thin.first_contact(&[0.0, 0.0]),
        Some(Contact::Obstacle {
            link: 1,
            obstacle: 0
        })
    );
    // Zero-radius links are stopped by a zero-thickness plate too.
    assert_eq!(
        thin.first_contact(&[FRAC_PI_2, 0.0]),
        Some(Contact::Obstacle {
            link: 1,
            obstacle: 1
        })
    );
    assert!(thin.clearance(&[FRAC_PI_2, 0.0]) <= 0.0);
    // Deeper in, the clearance keeps falling: by the depth past the wall's face.
    let chain = Chain::new(Convention::Dh, [row(1.0, 0.0, 0.0); 2], [0.0; 3], None).unwrap();
    let fat = SpatialScene::<2, 2>::new(chain, [0.1; 2], None, [None; 2], &[wall], &[]).unwrap();
    assert!((fat.clearance(&[0.0, 0.0]) + 0.25 + 0.1).abs() < 1e-6);
    assert!((fat.clearance(&[0.0, FRAC_PI_2]) - (0.25 - 0.1)).abs() < 1e-6);
}

#[test]
fn panda_scene_checks() {
    let scene = panda_scene();
    assert_eq!(scene.links(), 8);
    let checked = (0..8)
        .flat_map(|a| (a + 1..8).map(move |b| (a, b)))
        .filter(|&(a, b)| !scene.is_skipped(a, b))
        .count();
    assert_eq!(checked, 21 - 4);
    assert!(
        scene.is_free(&PANDA_READY),
        "{:?}",
        scene.first_contact(&PANDA_READY)
    );
    assert!(scene.clearance(&PANDA_READY) > 0.0);
    // q = 0 is outside joint 4's range, which ends at -0.0698.
    assert_eq!(
        scene.first_contact(&[0.0; 7]),
        Some(Contact::Limit { joint: 3 })
    );
    // Leaning forward with the elbow bent: the forearm (link 4) goes through the table.
    let down = [0.0, 1.5, 0.0, -1.5, 0.0, 1.0, 0.0];
    assert_eq!(
        scene.first_contact(&down),
        Some(Contact::Obstacle {
            link: 4,
            obstacle: 0
        })
    );
    // The clearance's sign follows the test, except at rounding distance from 0.
    let mut rng = Prng::seed_from_u64(8);
    let (mut free, mut kinds, mut hit) = (0, [0usize; 3], [false; 6]);
    for _ in 0..20_000 {
        let q = scene.uniform(&mut rng);
        let c = scene.clearance(&q);
        let f = scene.is_free(&q);
        free += usize::from(f);
        if c.abs() > 1e-5 {
            assert_eq!(f, c >= 0.0, "{q:?}: clearance {c}");
        }
        scene.for_each_contact(&q, |c| {
            if let Contact::Obstacle { obstacle, .. } = c {
                hit[obstacle] = true;
            }
        });
        match scene.first_contact(&q) {
            Some(Contact::Limit { .. }) => panic!("uniform left the limits"),
            Some(Contact::Obstacle { .. }) => kinds[0] += 1,
            Some(Contact::SelfPair { .. }) => kinds[1] += 1,
            None => kinds[2] += 1,
        }
    }
    println!(
        "panda scene: {free} of 20000 uniform draws free; contacts (obstacle, self, none) {kinds:?}"
    );
    assert_eq!(free, kinds[2]);
    assert!(kinds.iter().all(|&k| k > 0));
    assert_eq!(hit, [true; 6], "every obstacle is in reach");
}

#[test]
fn uniform_stays_inside_limits() {
    let chain = Chain::new(Convention::Dh, [row(1.0, 0.0, 0.0); 5], [0.0; 3], None).unwrap();
    let tiny = [1.0f32, 1.0f32.next_up()];
    let lim = [
        Some([-TAU, TAU]),
        Some(tiny),
        Some([-1e-3, 1e-3]),
        None,
        Some([-0.1, 6.0]),
    ];
    let scene = SpatialScene::<5, 0>::new(chain, [0.0; 5], None, lim, &[], &[]).unwrap();
    let mut rng = Prng::seed_from_u64(9);
    let (mut lo_hit, mut hi_near) = (false, false);
    for _ in 0..200_000 {
        let q = scene.uniform(&mut rng);
        for (a, l) in q.iter().zip(&lim) {
            match l {
                Some([lo, hi]) => assert!(*lo <= *a && *a <= *hi, "{a} outside [{lo}, {hi}]"),
                None => assert!((-PI..PI).contains(a)),
            }
        }
        lo_hit |= q[1] == tiny[0];
        hi_near |= q[0] > TAU - 1e-3;
    }
    assert!(lo_hit && hi_near);
    // Without limits, exactly uniform_config's draws.
    let chain = Chain::new(Convention::Mdh, [row(1.0, 0.0, 0.0); 4], [0.0; 3], None).unwrap();
    let free = SpatialScene::<4, 0>::new(chain, [0.0; 4], None, [None; 4], &[], &[]).unwrap();
    let (mut a, mut b) = (Prng::seed_from_u64(10), Prng::seed_from_u64(10));
    for _ in 0..1_000 {
        assert_eq!(free.uniform(&mut a), uniform_config::<_, 4>(&mut b));
    }
}

#[test]
fn bad_inputs() {
    let ok = row(1.0, 0.0, 0.0);
    let nan = f32::NAN;
    let chain = |joints: [DhJoint; 2], base, tool| Chain::new(Convention::Dh, joints, base, tool);
    for (i, bad) in [
        DhJoint { a: nan, ..ok },
        DhJoint {
            alpha: f32::INFINITY,
            ..ok
        },
        DhJoint { d: nan, ..ok },
        DhJoint {
            offset: f32::NEG_INFINITY,
            ..ok
        },
    ]
    .into_iter()
    .enumerate()
    {
        let index = i % 2;
        let mut joints = [ok; 2];
        joints[index] = bad;
        assert_eq!(
            chain(joints, [0.0; 3], None),
            Err(SceneError::BadJoint { index })
        );
    }
    assert_eq!(
        chain([ok; 2], [0.0, nan, 0.0], None),
        Err(SceneError::BadPoint { what: "base" })
    );
    assert_eq!(
        chain([ok; 2], [0.0; 3], Some([0.0, 0.0, f32::INFINITY])),
        Err(SceneError::BadPoint { what: "tool" })
    );

    let c = chain([ok; 2], [0.0; 3], Some([0.1, 0.0, 0.0])).unwrap();
    let new = |radii, tool: Option<f32>, lim, obstacles: &[Obstacle], skip: &[[usize; 2]]| {
        SpatialScene::<2, 2>::new(c, radii, tool, lim, obstacles, skip)
    };
    let none = [None; 2];
    assert_eq!(
        new([0.1, -0.1], None, none, &[], &[]),
        Err(SceneError::BadRadius { link: 1 })
    );
    assert_eq!(
        new([nan, 0.1], None, none, &[], &[]),
        Err(SceneError::BadRadius { link: 0 })
    );
    assert_eq!(
        new([0.1, 0.1], Some(f32::INFINITY), none, &[], &[]),
        Err(SceneError::BadRadius { link: 2 })
    );
    for bad in [
        [1.0, 1.0],
        [1.0, 0.5],
        [nan, 1.0],
        [-13.0, 0.0],
        [0.0, 12.6],
        [0.0, f32::INFINITY],
    ] {
        assert_eq!(
            new([0.1; 2], None, [None, Some(bad)], &[], &[]),
            Err(SceneError::BadLimits { joint: 1 }),
            "{bad:?}"
        );
    }
    // The limits' one rule is the weight format's (`Limits::new`): two turns either way.
    assert!(new([0.1; 2], None, [Some([-TAU, TAU]), None], &[], &[]).is_ok());
    assert!(
        new(
            [0.1; 2],
            None,
            [Some([-2.0 * TAU, 2.0 * TAU]), None],
            &[],
            &[]
        )
        .is_ok()
    );
    let ball = Obstacle::Sphere(Sphere::new([1.0; 3], 0.1));
    for (bad, err) in [
        (
            Obstacle::Sphere(Sphere::new([1.0; 3], 0.0)),
            SceneError::BadObstacle { index: 1 },
        ),
        (
            Obstacle::Sphere(Sphere::new([nan, 0.0, 0.0], 1.0)),
            SceneError::BadObstacle { index: 1 },
        ),
        (
            Obstacle::Box(Aabb::new([0.0; 3], [1.0, -0.1, 1.0])),
            SceneError::BadBox { index: 1 },
        ),
        (
            Obstacle::Box(Aabb::new([0.0, 0.0, f32::INFINITY], [1.0; 3])),
            SceneError::BadBox { index: 1 },
        ),
        (
            Obstacle::Box(Aabb::new([0.0; 3], [1.0, nan, 1.0])),
            SceneError::BadBox { index: 1 },
        ),
    ] {
        assert_eq!(new([0.1; 2], None, none, &[ball, bad], &[]), Err(err));
    }
    assert!(
        new(
            [0.1; 2],
            None,
            none,
            &[ball, Obstacle::Box(Aabb::new([0.0; 3], [0.0; 3]))],
            &[]
        )
        .is_ok()
    );
    assert_eq!(
        new([0.1; 2], None, none, &[ball; 3], &[]),
        Err(SceneError::TooManyObstacles { capacity: 2 })
    );
    // Links 0 to 2 exist with the tool; 3 does not.
    assert!(new([0.1; 2], None, none, &[], &[[0, 2], [2, 0]]).is_ok());
    assert_eq!(
        new([0.1; 2], None, none, &[], &[[0, 2], [3, 0]]),
        Err(SceneError::BadSkip { index: 1 })
    );
    let no_tool = chain([ok; 2], [0.0; 3], None).unwrap();
    assert_eq!(
        SpatialScene::<2, 0>::new(no_tool, [0.1; 2], None, none, &[], &[[0, 2]]),
        Err(SceneError::BadSkip { index: 0 })
    );
    // Every message names what to fix.
    for e in [
        SceneError::BadJoint { index: 3 },
        SceneError::BadPoint { what: "tool" },
        SceneError::BadRadius { link: 7 },
        SceneError::BadLimits { joint: 2 },
        SceneError::BadBox { index: 4 },
        SceneError::BadSkip { index: 1 },
    ] {
        let text = e.to_string();
        assert!(
            text.chars().any(|c| c.is_ascii_digit()) || text.contains("tool"),
            "{text}"
        );
    }
}

#[test]
fn tool_radius_defaults_to_the_last_link() {
    let c = Chain::new(
        Convention::Dh,
        [row(1.0, 0.0, 0.0); 2],
        [0.0; 3],
        Some([0.5, 0.0, 0.0]),
    )
    .unwrap();
    let s = SpatialScene::<2, 0>::new(c, [0.2, 0.1], None, [None; 2], &[], &[]).unwrap();
    assert_eq!((s.links(), s.radius(2)), (3, 0.1));
    let s = SpatialScene::<2, 0>::new(c, [0.2, 0.1], Some(0.05), [None; 2], &[], &[]).unwrap();
    assert_eq!(s.radius(2), 0.05);
    // The tool link is checked: folded back over link 0 it collides with it.
    let pts = c.points(&[0.0, PI]);
    // The elbow folds link 1 back to the base; the tool then points along -x.
    assert!(close(pts.as_slice()[3], [-0.5, 0.0, 0.0], 1e-6));
    assert_eq!(
        s.first_contact(&[0.0, PI]),
        Some(Contact::SelfPair { a: 0, b: 2 })
    );
}
