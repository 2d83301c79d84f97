//! Imports of real and made-up robots: the chain, the limits, the skipped pairs, and every
//! collision vertex inside its link's capsules as the scene file writes them.

mod common;

use armflow_urdf::pose::segment_distance;

/// Every mesh and box vertex of every link lies inside one of that link's capsules, with the
/// capsules' numbers read back from the scene file (`f32`, as every tool uses them).
#[test]
fn every_vertex_is_inside_its_links_capsules() {
    for robot in common::all() {
        let imported = common::imported(&robot);
        let spec = &imported.spec;
        let mut total = 0;
        for (link, vertices) in spec.links.iter().zip(&imported.vertices) {
            for &v in vertices {
                let inside = link.capsules.iter().any(|c| {
                    let (a, b) = (c.a.map(f64::from), c.b.map(f64::from));
                    segment_distance(a, b, v) <= f64::from(c.radius)
                });
                assert!(
                    inside,
                    "{}: link {:?}: vertex {v:?} outside",
                    robot.name, link.name
                );
            }
            total += vertices.len();
        }
        let caps: usize = spec.links.iter().map(|l| l.capsules.len()).sum();
        println!(
            "{}: {total} vertices, 0 outside {caps} capsules",
            robot.name
        );
        assert!(caps <= armflow_core::spatial::MAX_CAPSULES);
    }
}

/// The capsules' volume against the convex hulls, per link and in total (printed for the
/// README); the goal is at most 2x on the Panda and 3x on any arm.
#[test]
fn capsule_volumes_against_the_hulls() {
    for robot in [common::panda(), common::ur5()] {
        let imported = common::imported(&robot);
        let (mut caps, mut hulls) = (0.0, 0.0);
        for (body, b) in imported.chain.bodies.iter().zip(&imported.bodies) {
            if b.hull_volume > 0.0 {
                println!(
                    "{} {}: {} capsules {:.6} m^3, hull {:.6} m^3, {:.2}x",
                    robot.name,
                    body.name(),
                    b.capsules.len(),
                    b.volume(),
                    b.hull_volume,
                    b.volume() / b.hull_volume
                );
            }
            caps += b.volume();
            hulls += b.hull_volume;
        }
        let ratio = caps / hulls;
        println!(
            "{}: total {caps:.6} m^3 against {hulls:.6} m^3: {ratio:.3}x",
            robot.name
        );
        assert!(ratio < 3.0, "{}: {ratio}", robot.name);
        if robot.name == "panda" {
            assert!(ratio <= 2.0, "{ratio}");
        }
    }
}

#[test]
fn the_panda_chain_limits_and_pairs() {
    let imported = common::imported(&common::panda());
    let s = &imported.spec;
    assert_eq!((s.joints(), s.links()), (7, 8));
    let names: Vec<String> = (0..8).map(|i| s.link_name(i)).collect();
    assert_eq!(names[0], "panda_link0");
    assert_eq!(names[7], "panda_link7");
    let [lo, hi] = s.joints[3].limits.unwrap();
    assert!(f64::from(lo) >= -3.0718 && f64::from(hi) <= -0.0698);
    assert!((lo + 3.0718).abs() < 1e-6 && (hi + 0.0698).abs() < 1e-6);
    // panda_link8 is 0.107 up the last joint's z axis: the tip.
    assert_eq!(s.tip.xyz, [0.0, 0.0, 0.107]);
    // The SRDF's pairs inside the chain, as link indices, are all skipped.
    for pair in [
        [0, 2],
        [0, 3],
        [0, 4],
        [1, 3],
        [1, 4],
        [2, 4],
        [3, 5],
        [3, 6],
        [3, 7],
        [4, 6],
        [4, 7],
        [5, 7],
    ] {
        assert!(s.skip.contains(&pair), "{pair:?} in {:?}", s.skip);
    }
    assert!(imported.scene.contains("names a link outside the chain"));
}

#[test]
fn the_ur5_chain_is_periodic_within_two_turns() {
    let imported = common::imported(&common::ur5());
    let s = &imported.spec;
    assert_eq!((s.joints(), s.links()), (6, 7));
    // The URDF's +-6.28318530718 and +-3.14159265359, rounded inward to f32.
    let tau = std::f32::consts::TAU.next_down();
    assert_eq!(s.joints[0].limits, Some([-tau, tau]));
    let pi = std::f32::consts::PI.next_down();
    assert_eq!(s.joints[2].limits, Some([-pi, pi]));
    assert!(s.tool.is_none());
    // tool0 is 0.0823 along wrist 3's y, turned by -90 deg about x.
    assert_eq!(s.tip.xyz, [0.0, 0.0823, 0.0]);
}

/// The made-up arm: fixed joints folded at the start, in the middle and at the end.
#[test]
fn fixed_joints_fold_into_the_next_origin_and_the_tip() {
    let imported = common::imported(&common::twist6());
    let s = &imported.spec;
    assert_eq!((s.joints(), s.links()), (6, 7));
    assert_eq!(s.link_name(0), "world");
    assert!(s.joints[3].limits.is_none(), "j4 is continuous");
    assert!(
        imported
            .scene
            .contains("the fixed joints before it folded into its origin")
    );
    assert!(imported.scene.contains("(with `base` fixed to it)"));
    // The upper arm's MoveIt capsule (a cylinder and two spheres) is one capsule.
    assert_eq!(
        s.links[2].capsules.len(),
        2,
        "the capsule and the elbow plate's sphere"
    );
    assert_eq!(s.tool.map(|t| t.point), Some([0.0, 0.01, 0.02]));
}

/// Without an SRDF, pairs in contact at every draw are skipped and listed.
#[test]
fn without_an_srdf_always_touching_pairs_are_skipped() {
    let imported = common::imported(&common::panda_primitives());
    assert!(!imported.spec.skip.is_empty());
    assert!(imported.scene.contains("touching in all 10000 draws"));
    // And the scene it wrote has free configurations (the scene-file crate read it back).
    let census = imported.spec.census(2_000, 1).unwrap();
    assert!(census.free > 0, "{census:?}");
}

/// The shipped scenes are the import's output with obstacles added: importing again gives the
/// very text they hold above their obstacles.
#[test]
fn the_shipped_scenes_are_what_the_import_writes() {
    for (robot, file) in [(common::panda(), "panda-urdf"), (common::ur5(), "ur5-urdf")] {
        let imported = common::imported(&robot);
        let path = common::data().join(format!("../../scenes/{file}.toml"));
        let shipped = std::fs::read_to_string(&path).unwrap();
        // The URDF paths in the comments are the repository's, as the README's command gives them.
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap();
        let text = imported.scene.replace(&format!("{}/", root.display()), "");
        assert!(
            shipped.contains(text.trim_end()),
            "{file}: the arm differs from a fresh import"
        );
    }
}
