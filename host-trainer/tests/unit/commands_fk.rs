//! Tests of `armflow_trainer::commands::fk`.

use armflow_trainer::commands::fk::write_fk;
use armflow_trainer::scene::LoadedScene;

#[test]
fn the_seed_arm_stretched_out() {
    let scene = LoadedScene::load(None).unwrap();
    let q = [0.0, 0.0, core::f32::consts::FRAC_PI_2, 0.0];
    let text = crate::io::written(|out| write_fk(&scene, &q, false, out));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "x,y,z,qx,qy,qz,qw");
    assert!(lines[1].starts_with("2.5,0.0,0.0,"), "{}", lines[1]);
    let y: f32 = lines[2].split(',').nth(1).unwrap().parse().unwrap();
    assert!((y - 2.5).abs() < 1e-6, "{}", lines[2]);
    let text = crate::io::written(|out| write_fk(&scene, &[0.0, 0.0], true, out));
    assert_eq!(text.lines().nth(2), Some("0,1,1.5,0.0,0.0,2.5,0.0,0.0,0.0"));
}
