//! Spatial scenes: the schema's defaults, and every refusal as one line naming the file, the
//! field and the problem.

mod common;

use common::assert_refusals;

use armflow_scene_file::{
    Convention, Joint, MAX_OBSTACLES, Obstacle, Problem, SceneFileError, SceneSpec, SpatialSpec,
    Tool, parse, parse_planar, parse_spatial,
};

/// A two-joint arm reaching 0.8 from a base 0.1 above the origin; nothing near it.
const ARM: &str = "[arm]\nconvention = \"dh\"\n";
const J0: &str = "[[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.1\nradius = 0.05\n";
const J1: &str = "[[arm.joints]]\na = 0.3\nalpha = 0.0\nd = 0.0\nradius = 0.04\n";

fn two(extra_arm: &str, rest: &str) -> String {
    format!("{ARM}{extra_arm}{J0}{J1}{rest}")
}

fn err(text: &str) -> String {
    parse(text, "scenes/x.toml").unwrap_err().to_string()
}

/// The message for `text` whose one joint table is `joint` followed by a good one.
fn joint_err(joint: &str) -> String {
    err(&format!("{ARM}[[arm.joints]]\n{joint}{J1}"))
}

fn obstacle_err(obstacle: &str) -> String {
    err(&two("", &format!("[[obstacles]]\n{obstacle}")))
}

#[test]
fn a_spatial_scene_with_defaults() {
    let s = parse_spatial(&two("", ""), "x").unwrap();
    assert_eq!(s.convention, Convention::Dh);
    assert_eq!(s.base, [0.0; 3]);
    assert_eq!(s.tool, None);
    assert_eq!(
        s.joints[0],
        Joint {
            a: 0.5,
            alpha: 0.0,
            d: 0.1,
            offset: 0.0,
            radius: 0.05,
            limits: None,
            urdf: None,
        }
    );
    assert!(s.obstacles.is_empty() && s.skip.is_empty());
    assert_eq!((s.joints(), s.links()), (2, 2));
    // The same text through the entry point every tool shares.
    assert_eq!(parse(&two("", ""), "x").unwrap(), SceneSpec::Spatial(s));
}

#[test]
fn every_key_of_the_schema_is_read() {
    let text = format!(
        "[arm]\nconvention = \"mdh\"\nbase = [0.1, -0.2, 0.3]\ntool = [0, 0, 0.107]\n\
         {J0}[[arm.joints]]\na = 0.3\nalpha = 1.5\nd = 0.2\noffset = -0.25\nradius = 0.04\n\
         limits = [-2.8973, 2.8973]\n\
         [[obstacles]]\ntype = \"sphere\"\ncenter = [1, 1, 1]\nradius = 0.2\n\
         [[obstacles]]\ntype = \"box\"\ncenter = [0, 0, -0.5]\nhalf_extents = [1, 1, 0]\n\
         [self_collision]\nskip = [[0, 2], [2, 0]]\n"
    );
    let s = parse_spatial(&text, "x").unwrap();
    assert_eq!(s.convention, Convention::Mdh);
    assert_eq!(s.base, [0.1, -0.2, 0.3]);
    // The tool's radius defaults to the last joint's.
    assert_eq!(
        s.tool,
        Some(Tool {
            point: [0.0, 0.0, 0.107],
            radius: 0.04
        })
    );
    assert_eq!(s.joints[1].offset, -0.25);
    assert_eq!(s.joints[1].limits, Some([-2.8973, 2.8973]));
    assert_eq!(
        s.joints[1].limits.unwrap()[0].to_bits(),
        (-2.8973f64 as f32).to_bits()
    );
    assert_eq!(
        s.obstacles,
        [
            Obstacle::Sphere {
                center: [1.0; 3],
                radius: 0.2
            },
            Obstacle::Box {
                center: [0.0, 0.0, -0.5],
                half_extents: [1.0, 1.0, 0.0]
            }
        ]
    );
    // With a tool there are three links; pairs are kept as written.
    assert_eq!(s.links(), 3);
    assert_eq!(s.skip, [[0, 2], [2, 0]]);
    let with_radius = text.replace(
        "tool = [0, 0, 0.107]\n",
        "tool = [0, 0, 0.1]\nradius_tool = 0.03\n",
    );
    assert_eq!(
        parse_spatial(&with_radius, "x")
            .unwrap()
            .tool
            .unwrap()
            .radius,
        0.03
    );
}

#[test]
fn arm_refusals_name_the_field() {
    assert_refusals(
        err,
        &[
            (
                &two("", "").replace("\"dh\"", "\"craig\""),
                "scenes/x.toml: arm.convention: must be \"dh\", \"mdh\" or \"urdf\"",
            ),
            (
                &format!("[arm]\n{J0}{J1}"),
                "scenes/x.toml: arm.convention: is required",
            ),
            (ARM, "scenes/x.toml: arm.joints: needs 2 to 8 joints, got 0"),
            (
                &format!("{ARM}{J0}"),
                "scenes/x.toml: arm.joints: needs 2 to 8 joints, got 1",
            ),
            (
                &format!("{ARM}{}", J1.repeat(9)),
                "scenes/x.toml: arm.joints: needs 2 to 8 joints, got 9",
            ),
        ],
    );
    // A key of [arm] (given first) and the message it gets.
    assert_refusals(
        |extra| err(&two(extra, "")),
        &[
            (
                "base = [0, inf, 0]\n",
                "scenes/x.toml: arm.base[1]: must be finite, got inf",
            ),
            (
                "tool = [0, 0, 1e300]\n",
                "scenes/x.toml: arm.tool[2]: must be finite, got 1e300",
            ),
            (
                "base = [0, 0]\n",
                "scenes/x.toml: arm.base: needs 3 values, got 2",
            ),
            (
                "tool = [0, 0, 0.1, 1]\n",
                "scenes/x.toml: arm.tool: needs 3 values, got 4",
            ),
            (
                "tool = [0, 0, 0.1]\nradius_tool = -0.01\n",
                "scenes/x.toml: arm.radius_tool: must not be negative, got -0.01",
            ),
            (
                "radius_tool = 0.01\n",
                "scenes/x.toml: arm.radius_tool: needs arm.tool, the point whose link it sizes",
            ),
        ],
    );
    assert!(parse(&format!("{ARM}{}", J1.repeat(8)), "x").is_ok());
}

#[test]
fn joint_refusals_name_the_joint_and_key() {
    for key in ["a", "alpha", "d"] {
        let joint: String = ["a = 0.5\n", "alpha = 0.0\n", "d = 0.1\n"]
            .into_iter()
            .filter(|line| !line.starts_with(&format!("{key} ")))
            .collect();
        assert_eq!(
            joint_err(&joint),
            format!("scenes/x.toml: arm.joints[0].{key}: is required")
        );
    }
    let base = "a = 0.5\nalpha = 0.0\nd = 0.1\n";
    assert_eq!(
        joint_err("a = nan\nalpha = 0.0\nd = 0.1\n"),
        "scenes/x.toml: arm.joints[0].a: must be finite, got NaN"
    );
    for (extra, want) in [
        (
            "offset = -inf\n",
            "scenes/x.toml: arm.joints[0].offset: must be finite, got -inf",
        ),
        (
            "radius = -0.1\n",
            "scenes/x.toml: arm.joints[0].radius: must not be negative, got -0.1",
        ),
        (
            "limits = [1, 0.5]\n",
            "scenes/x.toml: arm.joints[0].limits: lower bound must be below the upper, got [1, 0.5]",
        ),
        (
            "limits = [0.5, 0.5]\n",
            "scenes/x.toml: arm.joints[0].limits: lower bound must be below the upper, got [0.5, 0.5]",
        ),
        (
            "limits = [-13, 1]\n",
            "scenes/x.toml: arm.joints[0].limits: must lie within [-4pi, 4pi], got [-13, 1]",
        ),
        (
            "limits = [0, 12.6]\n",
            "scenes/x.toml: arm.joints[0].limits: must lie within [-4pi, 4pi], got [0, 12.6]",
        ),
        (
            "limits = [0, inf]\n",
            "scenes/x.toml: arm.joints[0].limits[1]: must be finite, got inf",
        ),
    ] {
        assert_eq!(joint_err(&format!("{base}{extra}")), want, "{extra}");
    }
    // Two full turns, exactly, are allowed.
    let tau = std::f64::consts::TAU;
    assert!(
        parse(
            &format!("{ARM}[[arm.joints]]\n{base}limits = [-{tau}, {tau}]\n{J1}"),
            "x"
        )
        .is_ok()
    );
    // The second joint is named by its index.
    assert_eq!(
        err(&format!(
            "{ARM}{J0}[[arm.joints]]\na = 0.3\nalpha = 0.0\nlimits = [1, 0.5]\n"
        )),
        "scenes/x.toml: arm.joints[1].d: is required"
    );
    let e = joint_err(&format!("{base}twist = 1.0\n"));
    assert!(
        e.starts_with("scenes/x.toml: line 7: unknown field `twist`"),
        "{e}"
    );
    assert_eq!(
        joint_err(&format!("{base}limits = [-1, 0, 1]\n")),
        "scenes/x.toml: arm.joints[0].limits: needs 2 values, got 3"
    );
}

#[test]
fn obstacle_refusals_name_the_obstacle_and_key() {
    assert_refusals(
        obstacle_err,
        &[
            (
                "type = \"cone\"\ncenter = [0, 0, 0]\nradius = 1\n",
                "scenes/x.toml: obstacles[0].type: must be \"sphere\" or \"box\"",
            ),
            (
                "center = [0, 0, 0]\nradius = 1\n",
                "scenes/x.toml: obstacles[0].type: is required",
            ),
            (
                "type = \"sphere\"\nradius = 1\n",
                "scenes/x.toml: obstacles[0].center: is required",
            ),
            (
                "type = \"sphere\"\ncenter = [0, 0, nan]\nradius = 1\n",
                "scenes/x.toml: obstacles[0].center[2]: must be finite, got NaN",
            ),
            (
                "type = \"sphere\"\ncenter = [2, 0]\nradius = 1\n",
                "scenes/x.toml: obstacles[0].center: needs 3 values, got 2",
            ),
            (
                "type = \"box\"\ncenter = [2, 0, 0]\nhalf_extents = [1, 1, 1, 1]\n",
                "scenes/x.toml: obstacles[0].half_extents: needs 3 values, got 4",
            ),
            (
                "type = \"sphere\"\ncenter = [2, 0, 0]\n",
                "scenes/x.toml: obstacles[0].radius: is required",
            ),
            (
                "type = \"sphere\"\ncenter = [2, 0, 0]\nradius = 0\n",
                "scenes/x.toml: obstacles[0].radius: must be positive, got 0",
            ),
            (
                "type = \"sphere\"\ncenter = [2, 0, 0]\nradius = -0.5\n",
                "scenes/x.toml: obstacles[0].radius: must be positive, got -0.5",
            ),
            (
                "type = \"sphere\"\ncenter = [2, 0, 0]\nradius = 1\nhalf_extents = [1, 1, 1]\n",
                "scenes/x.toml: obstacles[0].half_extents: a sphere does not take this key",
            ),
            (
                "type = \"box\"\ncenter = [2, 0, 0]\nradius = 1\n",
                "scenes/x.toml: obstacles[0].radius: a box does not take this key",
            ),
            (
                "type = \"box\"\ncenter = [2, 0, 0]\n",
                "scenes/x.toml: obstacles[0].half_extents: is required",
            ),
            (
                "type = \"box\"\ncenter = [2, 0, 0]\nhalf_extents = [0.1, 0.1, -0.1]\n",
                "scenes/x.toml: obstacles[0].half_extents[2]: must not be negative, got -0.1",
            ),
        ],
    );
    let sphere = "[[obstacles]]\ntype = \"sphere\"\ncenter = [3, 3, 3]\nradius = 0.1\n";
    assert_eq!(
        err(&two("", &sphere.repeat(MAX_OBSTACLES + 1))),
        "scenes/x.toml: obstacles: at most 32 obstacles are supported, got 33"
    );
    assert!(parse(&two("", &sphere.repeat(MAX_OBSTACLES)), "x").is_ok());
    // The second obstacle is named by its index.
    assert_eq!(
        err(&two(
            "",
            &format!("{sphere}[[obstacles]]\ntype = \"box\"\ncenter = [2, 0, 0]\n")
        )),
        "scenes/x.toml: obstacles[1].half_extents: is required"
    );
}

#[test]
fn skipped_pairs_must_be_links_the_arm_has() {
    let skip = |pairs: &str| two("", &format!("[self_collision]\nskip = {pairs}\n"));
    assert_refusals(
        err,
        &[
            (
                &skip("[[0, 1], [0, 2]]"),
                "scenes/x.toml: self_collision.skip[1]: link index must be 0 to 1 (the arm has 2 links), got 2",
            ),
            (
                &skip("[[-1, 1]]"),
                "scenes/x.toml: self_collision.skip[0]: link index must be 0 to 1 (the arm has 2 links), got -1",
            ),
            (
                &skip("[[1, 1]]"),
                "scenes/x.toml: self_collision.skip[0]: a pair needs two different links, got [1, 1]",
            ),
        ],
    );
    // A tool is one more link.
    let with_tool = two(
        "tool = [0.1, 0, 0]\n",
        "[self_collision]\nskip = [[0, 2]]\n",
    );
    assert_eq!(parse_spatial(&with_tool, "x").unwrap().skip, [[0, 2]]);
    assert_eq!(
        err(&skip("[[0, 1], [1, 0, 1]]")),
        "scenes/x.toml: self_collision.skip[1]: needs 2 values, got 3"
    );
    let e = err(&skip("[[0, 1.5]]"));
    assert!(e.starts_with("scenes/x.toml: line "), "{e}");
}

#[test]
fn a_file_is_planar_or_spatial_not_both() {
    assert_eq!(
        err("[arm]\nlinks = [1, 1]\nconvention = \"dh\"\n"),
        "scenes/x.toml: arm.convention: is a spatial-arm key beside arm.links; a scene is planar \
         (arm.links) or spatial (arm.convention and arm.joints), not both"
    );
    assert_eq!(
        err(&format!("[arm]\nlinks = [1, 1]\n{J0}")),
        "scenes/x.toml: arm.joints: is a spatial-arm key beside arm.links; a scene is planar \
         (arm.links) or spatial (arm.convention and arm.joints), not both"
    );
    assert_eq!(
        parse_planar(&two("", ""), "scenes/x.toml")
            .unwrap_err()
            .to_string(),
        "scenes/x.toml: arm: is a spatial arm (arm.convention and arm.joints); this tool drives \
         planar arms (arm.links)"
    );
    assert_eq!(
        parse_spatial("[arm]\nlinks = [1, 1]\n", "scenes/x.toml")
            .unwrap_err()
            .to_string(),
        "scenes/x.toml: arm: is a planar arm (arm.links); this tool drives spatial arms \
         (arm.convention and arm.joints)"
    );
    // Neither schema's keys: the expected schema says what is missing.
    let e = parse_spatial("[arm]\n", "x").unwrap_err().to_string();
    assert_eq!(e, "x: arm.convention: is required");
    let e = parse("[arm]\n", "x").unwrap_err().to_string();
    assert!(e.contains("missing field `links`"), "{e}");
    // Spatial keys outside [arm] are the spatial schema's, not the planar one's.
    let e = err("[arm]\nlinks = [1, 1]\n[self_collision]\nskip = []\n");
    assert!(e.contains("unknown field `self_collision`"), "{e}");
    assert_eq!(
        err(&two("", "[[obstacles]]\ncenter = [1, 1]\nradius = 1\n")),
        "scenes/x.toml: obstacles[0].type: is required"
    );
}

#[test]
fn refusals_are_invalid_errors_with_a_problem() {
    assert_eq!(
        parse(&format!("{ARM}{J0}"), "f.toml"),
        Err(SceneFileError::Invalid {
            file: "f.toml".into(),
            field: "arm.joints".into(),
            problem: Problem::JointCount { found: 1 },
        })
    );
}

#[test]
fn a_planar_scene_maps_to_the_z0_plane() {
    let planar = parse_planar(
        "[arm]\nlinks = [1.0, 0.5, 0.25, 0.125]\n[[obstacles]]\ncenter = [-1, 2]\nradius = 0.5\n",
        "x",
    )
    .unwrap();
    let s = SpatialSpec::from_planar(&planar);
    assert_eq!(s.convention, Convention::Dh);
    assert_eq!((s.base, s.tool), ([0.0; 3], None));
    let a: Vec<f32> = s.joints.iter().map(|j| j.a).collect();
    assert_eq!(a, planar.links);
    assert!(
        s.joints.iter().all(|j| {
            (j.alpha, j.d, j.offset, j.radius, j.limits) == (0.0, 0.0, 0.0, 0.0, None)
        })
    );
    assert_eq!(
        s.obstacles,
        [Obstacle::Sphere {
            center: [-1.0, 2.0, 0.0],
            radius: 0.5
        }]
    );
    assert_eq!(s.skip, [[0, 2], [0, 3], [1, 3]]);
}

#[test]
fn a_scene_with_no_free_configuration_is_refused() {
    let boxed = two(
        "",
        "[[obstacles]]\ntype = \"box\"\ncenter = [0, 0, 0]\nhalf_extents = [0.01, 0.01, 0.01]\n",
    );
    assert_eq!(
        err(&boxed),
        "scenes/x.toml: obstacles[0]: no configuration is collision-free in 100000 uniform \
         draws; this collides in 100.0% of them"
    );
    // A pair that always collides is named even though an obstacle is the first contact in
    // half the draws: links 0 and 2 (the tool) share the elbow, a zero-length link 1 between.
    let folded = format!(
        "{ARM}tool = [0.3, 0, 0]\n{J0}[[arm.joints]]\na = 0\nalpha = 0\nd = 0\nradius = 0.04\n\
         [[obstacles]]\ntype = \"box\"\ncenter = [0, 0.8, 0]\nhalf_extents = [1, 0.5, 1]\n"
    );
    let e = err(&folded);
    assert_eq!(
        e,
        "scenes/x.toml: self_collision (links 0 and 2 (the tool)): no configuration is \
         collision-free in 100000 uniform draws; this collides in 100.0% of them"
    );
    let skipped = format!("{folded}[self_collision]\nskip = [[0, 2]]\n");
    assert!(parse_spatial(&skipped, "x").is_ok());
    let e = parse(&boxed, "f.toml").unwrap_err();
    assert!(matches!(
        e,
        SceneFileError::Invalid { problem: Problem::NoFreeConfiguration { draws: 100_000, share }, .. }
            if share == 1.0
    ));
}

#[test]
fn build_gives_the_cores_check() {
    let s = parse_spatial(
        &two(
            "",
            "[[obstacles]]\ntype = \"sphere\"\ncenter = [0.8, 0, 0.1]\nradius = 0.1\n",
        ),
        "x",
    )
    .unwrap();
    let scene = s.build::<2, 1>().unwrap();
    assert_eq!(scene.links(), 2);
    assert!(!scene.is_free(&[0.0, 0.0]) && scene.is_free(&[1.5, 0.0]));
    assert_eq!(
        s.build::<3, 1>().unwrap_err(),
        SceneFileError::JointMismatch {
            found: 2,
            expected: 3
        }
    );
    assert_eq!(
        s.build::<2, 0>().unwrap_err().to_string(),
        "the core refused the scene: the scene holds at most 0 obstacles"
    );
    let check = s.build_dyn().unwrap();
    assert_eq!((check.joints(), check.links()), (2, 2));
    assert_eq!(check.is_free(&[1.5, 0.0]), scene.is_free(&[1.5, 0.0]));
    assert_eq!(
        check.first_contact(&[0.0, 0.0]),
        scene.first_contact(&[0.0, 0.0])
    );
    assert_eq!(check.clearance(&[1.5, 0.0]), scene.clearance(&[1.5, 0.0]));
    // Every joint count a scene may have builds.
    for n in 2..=8 {
        let text = format!("{ARM}{}", J1.repeat(n));
        assert_eq!(
            parse_spatial(&text, "x")
                .unwrap()
                .build_dyn()
                .unwrap()
                .joints(),
            n
        );
    }
}
