//! Tests of `armflow_trainer::scene`.

use armflow_trainer::error::{exit_code, one_line};
use armflow_trainer::scene::{LoadedScene, SEED_SCENE};
use std::path::Path;

fn err(text: &str) -> String {
    let e = LoadedScene::from_text(text, "scenes/bad.toml")
        .err()
        .unwrap();
    assert_eq!(exit_code(&e), 2);
    one_line(&e)
}

const ARM: &str = "[arm]\nlinks = [1.0, 1.0]\n";

#[test]
fn loads_the_seed_scene() {
    let s = LoadedScene::from_text(SEED_SCENE, "seed").unwrap();
    let spec = s.planar().unwrap();
    assert_eq!(spec.links, vec![1.5, 1.0]);
    assert_eq!(spec.obstacles.len(), 3);
    assert_eq!(s.joints(), 2);
    assert!(s.check.is_free(&[core::f32::consts::FRAC_PI_2, 0.0]));
    assert!(!s.check.is_free(&[0.0, core::f32::consts::FRAC_PI_2]));
    let no_obstacles = LoadedScene::from_text(ARM, "x").unwrap();
    assert!(no_obstacles.planar().unwrap().obstacles.is_empty());
}

/// The messages are the scene-file crate's (tested there); here they are input errors.
#[test]
fn refusals_are_input_errors_with_the_scene_file_message() {
    for text in [
        format!("{ARM}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = -1.0\n"),
        "[arm]\nlinks = [1.0]\n".to_string(),
        "[arm]\nlinks = [1.0, 1.0]\ncolour = 3\n".to_string(),
    ] {
        let want = armflow_scene_file::parse_planar(&text, "scenes/bad.toml")
            .unwrap_err()
            .to_string();
        assert_eq!(err(&text), want);
    }
    assert_eq!(
        err(&format!(
            "{ARM}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = -1.0\n"
        )),
        "scenes/bad.toml: obstacles[0].radius: must be positive, got -1"
    );
    let e = LoadedScene::load(Some(Path::new("/no/such/scene.toml")))
        .err()
        .unwrap();
    assert_eq!(exit_code(&e), 2);
    assert!(
        one_line(&e).starts_with("/no/such/scene.toml: cannot read: "),
        "{e}"
    );
}
