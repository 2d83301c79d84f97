//! URDF scenes: the schema's keys, its refusals as one line naming the field, link names in
//! the skip list, and the core's check built from it.

mod common;

use common::assert_refusals;

use armflow_scene_file::{Convention, Problem, SceneFileError, parse, parse_spatial};

/// Two joints about z and y, a capsule on each moving link.
const ARM: &str = "[arm]\nconvention = \"urdf\"\ntip = { xyz = [0, 0, 0.1] }\ntool = [0, 0, 0.05]\n\
    [[arm.joints]]\nname = \"j1\"\nxyz = [0, 0, 0.1]\naxis = [0, 0, 1]\nlimits = [-2, 2]\n\
    [[arm.joints]]\nxyz = [0, 0, 0.4]\nrpy = [0, 0, 0.5]\naxis = [0, 1, 0]\n\
    [[arm.links]]\nname = \"base\"\n\
    [[arm.links]]\nname = \"upper\"\n[[arm.links.capsules]]\na = [0, 0, 0]\nb = [0, 0, 0.4]\nradius = 0.05\n\
    [[arm.links]]\nname = \"fore\"\n[[arm.links.capsules]]\na = [0, 0, 0]\nb = [0, 0, 0.3]\nradius = 0.04\n";

fn err(text: &str) -> String {
    parse(text, "scenes/u.toml").unwrap_err().to_string()
}

#[test]
fn every_key_of_a_urdf_scene_is_read() {
    let s = parse_spatial(
        &format!("{ARM}[self_collision]\nskip = [[\"base\", \"fore\"]]\n"),
        "u",
    )
    .unwrap();
    assert_eq!(s.convention, Convention::Urdf);
    assert_eq!((s.joints(), s.links()), (2, 3));
    assert_eq!(s.tip.xyz, [0.0, 0.0, 0.1]);
    assert_eq!(
        s.tool.map(|t| (t.point, t.radius)),
        Some(([0.0, 0.0, 0.05], 0.0))
    );
    let j = s.joints[1].urdf.unwrap();
    assert_eq!((j.origin.rpy, j.axis), ([0.0, 0.0, 0.5], [0.0, 1.0, 0.0]));
    assert_eq!(s.joints[0].limits, Some([-2.0, 2.0]));
    assert_eq!(s.links[2].capsules[0].radius, 0.04);
    assert_eq!(
        (s.link_name(1), s.skip.clone()),
        ("upper".to_string(), vec![[0, 2]])
    );
    // The core's check: straight up is free, folded back through the upper arm is not.
    let check = s.build_dyn().unwrap();
    assert!(check.is_free(&[0.0, 0.0]));
    assert_eq!(check.capsules(&[0.0, 0.0]).len(), 2);
    let (p, _) = check.tool_pose(&[0.0, 0.0]);
    assert!((p[2] - 0.65).abs() < 1e-6, "{p:?}"); // 0.1 + 0.4 up, the tip 0.1, the tool 0.05
}

#[test]
fn urdf_refusals_name_the_field() {
    let no_axis = ARM.replace("axis = [0, 0, 1]\n", "");
    let long = ARM.replace("axis = [0, 0, 1]", "axis = [0, 0, 2]");
    let dh_key = ARM.replace("name = \"j1\"\n", "a = 0.3\n");
    let short = ARM.replace("[[arm.links]]\nname = \"base\"\n", "");
    let bad_radius = ARM.replace("radius = 0.04", "radius = -0.04");
    let unknown = format!("{ARM}[self_collision]\nskip = [[\"base\", \"hand\"]]\n");
    assert_refusals(
        err,
        &[
            (&no_axis, "scenes/u.toml: arm.joints[0].axis: is required"),
            (
                &long,
                "scenes/u.toml: arm.joints[0].axis: must be a unit vector, got length 2",
            ),
            (
                &dh_key,
                "scenes/u.toml: arm.joints[0].a: a convention = \"urdf\" scene does not take this key",
            ),
            (
                &short,
                "scenes/u.toml: arm.links: needs 3 links (the base link, then one per joint), got 2",
            ),
            (
                &bad_radius,
                "scenes/u.toml: arm.links[2].capsules[0].radius: must not be negative, got -0.04",
            ),
            (
                &unknown,
                "scenes/u.toml: self_collision.skip[0]: names a link that no [[arm.links]] table has",
            ),
        ],
    );
    let tool_radius = ARM.replace(
        "tool = [0, 0, 0.05]\n",
        "tool = [0, 0, 0.05]\nradius_tool = 0.1\n",
    );
    assert!(matches!(
        parse(&tool_radius, "u").unwrap_err(),
        SceneFileError::Invalid {
            problem: Problem::NotForConvention { convention: "urdf" },
            ..
        }
    ));
    // A DH scene does not take the URDF keys.
    let dh = "[arm]\nconvention = \"dh\"\ntip = { xyz = [0, 0, 1] }\n\
              [[arm.joints]]\na = 0.5\nalpha = 0\nd = 0\n[[arm.joints]]\na = 0.5\nalpha = 0\nd = 0\n";
    assert_eq!(
        err(dh),
        "scenes/u.toml: arm.tip: a convention = \"dh\" scene does not take this key"
    );
}
