//! Tests of `armflow_trainer::plot::pose_loss`.

use armflow_trainer::plot::pose_loss::{read_loss_points, render_pose_loss};
use std::path::Path;

/// A `reach --json` object with the figures the sweep reads.
fn reach(valid: f64, spread: f64, raw: Option<(f64, f64)>) -> String {
    let raw = raw.map_or(String::new(), |(p, r)| {
        format!(r#""raw_position_error_median_m": {p}, "raw_rotation_error_median_rad": {r},"#)
    });
    format!(
        r#"{{"goals": 1000, "solved": 990, "valid_per_draw": {valid}, {raw} "mean_pairwise_distance_rad": {spread}}}"#
    )
}

/// A point directory as `bench/pose-loss.sh` leaves it, its three seeds' valid rates given.
fn point(dir: &Path, spec: &str, valid: [f64; 3], spread: f64, raw: (f64, f64)) {
    let d = dir.join(spec.replace(':', "-"));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("train.json"), r#"{"wall_seconds": 93.5}"#).unwrap();
    for (seed, v) in valid.iter().enumerate() {
        std::fs::write(
            d.join(format!("reach-seed-{seed}.json")),
            reach(*v, spread, Some(raw)),
        )
        .unwrap();
    }
    std::fs::write(d.join("done"), format!("point={spec}\n")).unwrap();
}

/// The sweep's points are read with their figures averaged over the seeds (the spread over
/// random restarts' on the same scene), sorted by scene, rotation weight and weight; an
/// unfinished point is skipped; the figure is a PNG; no points, or a scene without random
/// restarts, is a one-line error.
#[test]
fn the_sweep_is_read_averaged_and_drawn() {
    let d = crate::common::scratch("plot_pose_loss", "sweep");
    for seed in 0..3 {
        std::fs::write(
            d.join(format!("panda-shelf-baseline-seed-{seed}.json")),
            reach(0.33, 4.0, None),
        )
        .unwrap();
    }
    point(
        &d,
        "panda-shelf:0.3:0.05",
        [0.82, 0.83, 0.84],
        3.2,
        (0.155, 0.85),
    );
    point(
        &d,
        "panda-shelf:0:0.05",
        [0.80, 0.81, 0.79],
        3.4,
        (0.26, 1.3),
    );
    point(
        &d,
        "panda-shelf:1:0.25",
        [0.83, 0.83, 0.83],
        2.0,
        (0.17, 0.4),
    );
    std::fs::create_dir_all(d.join("panda-shelf-w3-r0.05")).unwrap();
    let points = read_loss_points(&d).unwrap();
    let weights: Vec<[f64; 2]> = points.iter().map(|p| p.weights).collect();
    assert_eq!(weights, [[0.0, 0.05], [0.3, 0.05], [1.0, 0.25]]);
    let p = &points[1];
    assert!((p.valid[0] - 0.83).abs() < 1e-12 && p.valid[1] == 0.82 && p.valid[2] == 0.84);
    assert!((p.spread_ratio - 0.8).abs() < 1e-12);
    assert!((p.drawn[0] - 155.0).abs() < 1e-9);
    assert!((p.drawn[1] - 0.85f64.to_degrees()).abs() < 1e-9);
    assert!((p.solved - 0.99).abs() < 1e-12 && p.train_seconds == 93.5);
    let png = d.join("pose-loss.png");
    render_pose_loss(&points, 0.05, &png).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.len() > 20_000);

    let e = render_pose_loss(&[], 0.05, &png).unwrap_err();
    assert_eq!(e.to_string(), "no complete pose-loss points to draw");
    point(&d, "ur5-cell:0.3:0.05", [0.7; 3], 4.2, (0.25, 2.2));
    let e = read_loss_points(&d).unwrap_err().to_string();
    assert!(
        e.contains("ur5-cell-0.3-0.05") && e.contains("random restarts"),
        "{e}"
    );
}
