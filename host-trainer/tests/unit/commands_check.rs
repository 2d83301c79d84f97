//! Tests of `armflow_trainer::commands::check`.

use armflow_trainer::commands::check::write_checks;
use armflow_trainer::scene::LoadedScene;

#[test]
fn checks_with_the_core() {
    use core::f32::consts::FRAC_PI_2;
    let scene = LoadedScene::load(None).unwrap();
    let q = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2];
    let text = crate::io::written(|out| write_checks(&scene, &q, out));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "free,clearance");
    let field = |l: &str| -> f32 { l.split(',').nth(1).unwrap().parse().unwrap() };
    assert!(lines[1].starts_with("1,") && (field(lines[1]) - 0.35).abs() < 1e-6);
    assert!(lines[2].starts_with("0,") && (field(lines[2]) + 0.5).abs() < 1e-6);
}
