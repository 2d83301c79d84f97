//! The shipped scenes parse, and every refusal is one line naming the file, the field and the
//! problem: the messages the trainer and the firmware's host runner both print.

mod common;

use common::assert_refusals;

use armflow_scene_file::{
    Circle, MAX_OBSTACLES, PlanarSpec, Problem, SceneFileError, SceneSpec, parse_planar, read,
    read_planar, read_spatial,
};
use std::path::Path;

fn err(text: &str) -> String {
    parse_planar(text, "scenes/bad.toml")
        .unwrap_err()
        .to_string()
}

const ARM: &str = "[arm]\nlinks = [1.0, 1.0]\n";

fn scenes() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes")
}

#[test]
fn parses_the_seed_scene_rounding_once_to_f32() {
    let s = read_planar(&scenes().join("seed.toml")).unwrap();
    assert_eq!(s.links, [1.5, 1.0]);
    assert_eq!(
        s.obstacles,
        [
            Circle {
                center: [-0.8, 1.6],
                radius: 0.45
            },
            Circle {
                center: [1.5, 1.0],
                radius: 0.5
            },
            Circle {
                center: [0.6, -1.4],
                radius: 0.4
            },
        ]
    );
    // f64 rounded to f32, not f64 -> f32 through some other path.
    assert_eq!(
        s.obstacles[0].center[0].to_bits(),
        (-0.8f64 as f32).to_bits()
    );
    assert!(parse_planar(ARM, "x").unwrap().obstacles.is_empty());
}

#[test]
fn every_shipped_scene_parses() {
    let (mut planar, mut spatial) = (0, 0);
    for entry in std::fs::read_dir(scenes()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            match read(&path).unwrap_or_else(|e| panic!("{e}")) {
                SceneSpec::Planar(_) => {
                    let s: PlanarSpec = read_planar(&path).unwrap_or_else(|e| panic!("{e}"));
                    assert!(s.joints() >= 2, "{}", path.display());
                    planar += 1;
                }
                SceneSpec::Spatial(s) => {
                    assert_eq!(read_spatial(&path), Ok(s), "{}", path.display());
                    spatial += 1;
                }
                other => panic!("{}: {other:?}", path.display()),
            }
        }
    }
    assert!(planar >= 5, "{planar} planar scenes");
    assert!(spatial >= 3, "{spatial} spatial scenes");
}

#[test]
fn each_error_names_file_field_and_problem() {
    let obstacles = "[[obstacles]]\ncenter = [0.0, 1.0]\nradius = 0.5\n".repeat(2);
    let neg = format!("{ARM}{obstacles}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = -1.0\n");
    let zero = format!("{ARM}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = 0.0\n");
    let inf = format!("{ARM}[[obstacles]]\ncenter = [1.0, inf]\nradius = 1.0\n");
    let huge = format!("{ARM}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = 1e300\n");
    let tiny = format!("{ARM}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = 1e-50\n");
    let many = format!(
        "{ARM}{}",
        "[[obstacles]]\ncenter = [3.0, 3.0]\nradius = 0.1\n".repeat(MAX_OBSTACLES + 1)
    );
    assert_refusals(
        err,
        &[
            (
                &neg,
                "scenes/bad.toml: obstacles[2].radius: must be positive, got -1",
            ),
            (
                &zero,
                "scenes/bad.toml: obstacles[0].radius: must be positive, got 0",
            ),
            (
                &inf,
                "scenes/bad.toml: obstacles[0].center[1]: must be finite, got inf",
            ),
            (
                &huge,
                "scenes/bad.toml: obstacles[0].radius: must be finite, got 1e300",
            ),
            (
                &tiny,
                "scenes/bad.toml: obstacles[0].radius: must be positive, got 1e-50",
            ),
            (
                "[arm]\nlinks = [1.0, -0.5]\n",
                "scenes/bad.toml: arm.links[1]: must be positive, got -0.5",
            ),
            (
                "[arm]\nlinks = [1.0, nan]\n",
                "scenes/bad.toml: arm.links[1]: must be finite, got NaN",
            ),
            (
                "[arm]\nlinks = [1.0]\n",
                "scenes/bad.toml: arm.links: needs 2 to 8 links, got 1",
            ),
            (
                &format!("[arm]\nlinks = [{}]\n", ["1.0"; 9].join(", ")),
                "scenes/bad.toml: arm.links: needs 2 to 8 links, got 9",
            ),
            (
                &many,
                "scenes/bad.toml: obstacles: at most 32 obstacles are supported, got 33",
            ),
        ],
    );
}

#[test]
fn the_first_bad_value_in_file_order_is_reported() {
    let both = "[arm]\nlinks = [-1.0, 1.0]\n[[obstacles]]\ncenter = [nan, 0.0]\nradius = -1\n";
    assert_eq!(
        parse_planar(both, "f.toml"),
        Err(SceneFileError::Invalid {
            file: "f.toml".into(),
            field: "arm.links[0]".into(),
            problem: Problem::NotPositive { value: -1.0 },
        })
    );
    let centre_then_radius =
        "[arm]\nlinks = [1, 1]\n[[obstacles]]\ncenter = [0, inf]\nradius = -1\n";
    assert_eq!(
        err(centre_then_radius),
        "scenes/bad.toml: obstacles[0].center[1]: must be finite, got inf"
    );
}

#[test]
fn syntax_and_schema_errors_are_one_line_with_a_line_number() {
    let e = err("[arm]\nlinks = [1.0, 1.0]\ncolour = 3\n");
    assert!(e.starts_with("scenes/bad.toml: line 3: "), "{e}");
    assert!(e.contains("colour"), "{e}");
    let e = err("[arm]\nlinks = [1.0, 1.0\n");
    assert!(e.starts_with("scenes/bad.toml: line 2"), "{e}");
    let e = err("[[obstacles]]\ncenter = [1.0, 1.0]\nradius = 1.0\n");
    assert!(e.contains("missing field `arm`"), "{e}");
    let e = err(&format!(
        "{ARM}[[obstacles]]\ncenter = [1.0]\nradius = 1.0\n"
    ));
    assert!(e.starts_with("scenes/bad.toml: line 4"), "{e}");
    let e = err(&format!(
        "{ARM}[[obstacles]]\ncentre = [1.0, 2.0]\nradius = 1.0\n"
    ));
    assert!(e.contains("centre"), "{e}");
    for text in ["[arm]\nlinks = [1.0, 1.0\n", "[arm\n", "x = \"\n"] {
        let e = err(text);
        assert!(!e.contains('\n') && e == e.trim(), "{e:?}");
    }
    // Integers are accepted where lengths are expected.
    assert_eq!(
        parse_planar("[arm]\nlinks = [1, 2]\n", "x").unwrap().links,
        [1.0, 2.0]
    );
}

#[test]
fn an_unreadable_file_is_named() {
    let e = read_planar(Path::new("/no/such/scene.toml")).unwrap_err();
    assert!(matches!(e, SceneFileError::Read { ref file, .. } if file == "/no/such/scene.toml"));
    assert!(
        e.to_string()
            .starts_with("/no/such/scene.toml: cannot read: "),
        "{e}"
    );
}
