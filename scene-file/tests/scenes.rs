//! The shipped spatial scenes: they parse, hold the arms their headers describe, and keep the
//! share of free uniform configurations their headers quote, in [0.30, 0.60].

use armflow_scene_file::spatial::Contact;
use armflow_scene_file::{Convention, SpatialSpec, read_spatial};
use std::path::{Path, PathBuf};

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .join(format!("{name}.toml"))
}

fn read(name: &str) -> SpatialSpec {
    read_spatial(&scene(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// The scene `name`, once its convention and its (joints, links, obstacles) are as given.
fn read_arm(name: &str, convention: Convention, counts: (usize, usize, usize)) -> SpatialSpec {
    let s = read(name);
    assert_eq!(s.convention, convention, "{name}");
    assert_eq!((s.joints(), s.links(), s.obstacles.len()), counts, "{name}");
    s
}

/// One value of each of the scene's joints.
fn per_joint(s: &SpatialSpec, value: impl Fn(&armflow_scene_file::Joint) -> f32) -> Vec<f32> {
    s.joints.iter().map(value).collect()
}

#[test]
fn the_ur5_cell_parses() {
    let s = read_arm("ur5-cell", Convention::Dh, (6, 6, 3));
    let d = per_joint(&s, |j| j.d);
    assert_eq!(d, [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823]);
    let a = per_joint(&s, |j| j.a);
    assert_eq!(a, [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0]);
    assert!(s.joints.iter().all(|j| j.limits.is_none()));
    assert!(s.skip.is_empty());
}

#[test]
fn the_panda_shelf_parses() {
    let s = read_arm("panda-shelf", Convention::Mdh, (7, 8, 9));
    assert_eq!(s.tool.unwrap().point, [0.0, 0.0, 0.107]);
    assert_eq!(s.joints[3].limits, Some([-3.0718, -0.0698]));
    assert_eq!(s.joints[5].limits, Some([-0.0175, 3.7525]));
    assert_eq!(s.skip, [[0, 2], [2, 4], [4, 6], [4, 7], [5, 7]]);
}

#[test]
fn the_iiwa_cell_parses() {
    let s = read_arm("iiwa-cell", Convention::Dh, (7, 8, 7));
    let d = per_joint(&s, |j| j.d);
    assert_eq!(d, [0.34, 0.0, 0.40, 0.0, 0.40, 0.0, 0.126]);
    let deg = per_joint(&s, |j| j.limits.unwrap()[1].to_degrees().round());
    assert_eq!(deg, [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0]);
    assert_eq!(s.skip, [[0, 2], [2, 4], [4, 6]]);
}

/// 20,000 seeded draws: the standard error of the share is under 0.0035, so a scene at its
/// quoted figure (0.345, 0.494, 0.461 over 100,000 draws) sits well inside the band.
#[test]
fn every_shipped_spatial_scene_is_30_to_60_percent_free() {
    for name in [
        "ur5-cell",
        "panda-shelf",
        "iiwa-cell",
        "panda-urdf",
        "ur5-urdf",
    ] {
        let census = read(name).census(20_000, 1).unwrap();
        let free = census.free_fraction();
        println!("{name}: {:.2}% free", 100.0 * free);
        assert!((0.30..=0.60).contains(&free), "{name}: {free}");
        // Uniform draws stay inside the limits.
        assert!(
            census
                .first_contacts
                .iter()
                .all(|(c, _)| !matches!(c, Contact::Limit { .. })),
            "{name}"
        );
    }
}

/// The pairs the files skip are the ones that touch everywhere: with them checked, not one
/// configuration is free, and the refusal names one of them.
#[test]
fn the_skipped_pairs_are_needed() {
    for name in ["panda-shelf", "iiwa-cell"] {
        let text = std::fs::read_to_string(scene(name)).unwrap();
        let start = text.find("skip = ").unwrap();
        let end = start + text[start..].find('\n').unwrap();
        let unskipped = format!("{}skip = []{}", &text[..start], &text[end..]);
        let e = armflow_scene_file::parse_spatial(&unskipped, name)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!("{name}: self_collision (links ")),
            "{e}"
        );
        assert!(e.ends_with("this collides in 100.0% of them"), "{e}");
    }
}

/// The imported scenes: URDF chains, named links with fitted capsules, the DH scenes' cells
/// (43.0% and 38.3% free over 100,000 draws, against 50.1% and 36.5% for the DH bodies).
#[test]
fn the_imported_scenes_parse() {
    let panda = read_arm("panda-urdf", Convention::Urdf, (7, 8, 9));
    assert_eq!(panda.link_name(7), "panda_link7");
    assert_eq!(panda.obstacles, read("panda-shelf").obstacles);
    let ur5 = read("ur5-urdf");
    assert_eq!((ur5.joints(), ur5.links(), ur5.obstacles.len()), (6, 7, 3));
    // The UR5's cell is the DH scene's turned by 180 degrees about z.
    for (a, b) in ur5.obstacles.iter().zip(&read("ur5-cell").obstacles) {
        let (
            armflow_scene_file::Obstacle::Box {
                center: ca,
                half_extents: ha,
            },
            armflow_scene_file::Obstacle::Box {
                center: cb,
                half_extents: hb,
            },
        ) = (a, b)
        else {
            panic!("boxes");
        };
        assert_eq!(
            (ca[0], ca[1], ca[2], ha),
            (-cb[0] + 0.0, -cb[1] + 0.0, cb[2], hb)
        );
    }
}
