//! The pose-loss figure: what a one-step goal model's pose loss buys and costs, from the
//! results `bench/pose-loss.sh` writes (one directory per point with `train.json`, one
//! `reach --json` object per sampling seed and a `done` file naming the point; random
//! restarts' objects per scene beside them).

use super::canvas::*;
use super::sweep::{complete_points, not_a_point, read_json, seed_results};
use crate::error::input;
use anyhow::Result;
use plotters::prelude::*;
use serde_json::Value;
use std::path::Path;

/// One trained student of the sweep, its reach figures averaged over the sampling seeds.
#[derive(Clone, Debug, PartialEq)]
pub struct LossPoint {
    /// The scene's name.
    pub scene: String,
    /// The pose loss's weight (0: none) and its rotation weight.
    pub weights: [f64; 2],
    /// Valid draws per draw: mean, lowest and highest over the seeds.
    pub valid: [f64; 3],
    /// Share of goals solved, mean over the seeds.
    pub solved: f64,
    /// The kept solutions' mean pairwise distance over random restarts' on the same goals
    /// (each the mean over the seeds).
    pub spread_ratio: f64,
    /// The drawn candidates' median errors before refinement: millimetres and degrees.
    pub drawn: [f64; 2],
    /// Wall time of the training run, seconds.
    pub train_seconds: f64,
}

/// Reads every complete point under `dir`, sorted by scene, rotation weight and weight.
///
/// # Errors
/// An unreadable directory or result file, a `done` file that names no point, or a scene
/// without random restarts' results.
pub fn read_loss_points(dir: &Path) -> Result<Vec<LossPoint>> {
    let mut points = Vec::new();
    for (p, fields) in complete_points(dir)? {
        let [scene, w, r] = fields.as_slice() else {
            return Err(not_a_point(&p));
        };
        let num = |v: &str| {
            v.parse::<f64>()
                .map_err(|_| input(format!("{}: `{v}` is not a weight", p.display())))
        };
        let runs = seed_results(&p, "reach")?;
        let baseline = seed_results(dir, &format!("{scene}-baseline"))?;
        if runs.is_empty() || baseline.is_empty() {
            return Err(input(format!(
                "{}: no reach results for the point or for random restarts",
                p.display()
            )));
        }
        let train = read_json(&p.join("train.json"))?;
        let valid: Vec<f64> = runs.iter().map(|v| field(v, "valid_per_draw")).collect();
        let n = valid.len() as f64;
        let goals = mean(&runs, "goals");
        points.push(LossPoint {
            scene: scene.clone(),
            weights: [num(w)?, num(r)?],
            valid: [
                valid.iter().sum::<f64>() / n,
                valid.iter().copied().fold(f64::INFINITY, f64::min),
                valid.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ],
            solved: mean(&runs, "solved") / goals.max(1.0),
            spread_ratio: mean(&runs, "mean_pairwise_distance_rad")
                / mean(&baseline, "mean_pairwise_distance_rad"),
            drawn: [
                mean(&runs, "raw_position_error_median_m") * 1000.0,
                mean(&runs, "raw_rotation_error_median_rad").to_degrees(),
            ],
            train_seconds: field(&train, "wall_seconds"),
        });
    }
    points.sort_by(|a, b| {
        (&a.scene, a.weights[1], a.weights[0])
            .partial_cmp(&(&b.scene, b.weights[1], b.weights[0]))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(points)
}

/// A number of a result object (NaN when absent).
fn field(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or(f64::NAN)
}

/// The mean of `key` over `runs`.
fn mean(runs: &[Value], key: &str) -> f64 {
    runs.iter().map(|v| field(v, key)).sum::<f64>() / runs.len().max(1) as f64
}

/// Whether `p` is on the figure's line: of rotation weight `series`, or without a pose loss.
fn on_series(p: &LossPoint, series: f64) -> bool {
    p.weights[1] == series || p.weights[0] == 0.0
}

/// A point's label: its weight, and its rotation weight where that is not `series`'.
fn label(p: &LossPoint, series: f64) -> String {
    if p.weights[0] == 0.0 {
        "none".to_string()
    } else if on_series(p, series) {
        format!("{}", p.weights[0])
    } else {
        format!("{} (rot. {})", p.weights[0], p.weights[1])
    }
}

/// A panel's caption, axis names and ranges.
type Panel = (
    &'static str,
    &'static str,
    &'static str,
    (f64, f64),
    (f64, f64),
);

/// Draws the figure to `path`: valid draws per draw against the spread relative to random
/// restarts (left; the range over seeds as a bar) and the drawn candidates' median errors
/// (right), one colour per scene. A line joins the points of rotation weight `series` in order
/// of weight (circles); the other rotation weights are triangles; each point is labelled
/// with its weight.
///
/// # Errors
/// No points, or a drawing that cannot be written.
pub fn render_pose_loss(points: &[LossPoint], series: f64, path: &Path) -> Result<()> {
    if points.is_empty() {
        return Err(input("no complete pose-loss points to draw"));
    }
    let mut scenes: Vec<&str> = points.iter().map(|p| p.scene.as_str()).collect();
    scenes.dedup();
    let range = |f: &dyn Fn(&LossPoint) -> f64, pad: f64| {
        let (lo, hi) = points
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let m = (hi - lo).max(1e-9) * pad;
        (lo - m, hi + m)
    };
    // The reach issue's targets, inside the first panel: a spread of 0.8 of random restarts'
    // and 90% of draws valid.
    let (sx, vy) = (
        range(&|p| p.spread_ratio, 0.1),
        range(&|p| p.valid[0], 0.25),
    );
    let panels: [Panel; 2] = [
        (
            "valid draws against spread (mean, range over seeds; dashed: the targets)",
            "spread of the kept solutions / random restarts'",
            "valid per draw",
            (sx.0.min(0.75), sx.1.max(0.85)),
            (vy.0, vy.1.max(0.91)),
        ),
        (
            "drawn error before refinement (median)",
            "position error (mm)",
            "rotation error (degrees)",
            range(&|p| p.drawn[0], 0.12),
            range(&|p| p.drawn[1], 0.12),
        ),
    ];
    let xy = |panel: usize, p: &LossPoint| match panel {
        0 => (p.spread_ratio, p.valid[0]),
        _ => (p.drawn[0], p.drawn[1]),
    };
    render_png(path, (1400, 620), |root| {
        for (panel, area) in root.split_evenly((1, 2)).iter().enumerate() {
            let (caption, xd, yd, xr, yr) = panels[panel];
            let mut c = ChartBuilder::on(area)
                .caption(caption, (FONT, 18))
                .margin(14)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
                .map_err(pe)?;
            c.configure_mesh()
                .x_desc(xd)
                .y_desc(yd)
                .light_line_style(RGBColor(242, 242, 242))
                .label_style((FONT, 13))
                .draw()
                .map_err(pe)?;
            if panel == 0 {
                let grey = RGBColor(150, 150, 150).stroke_width(1);
                let (x, y) = (panels[0].3, panels[0].4);
                for line in [[(0.8, y.0), (0.8, y.1)], [(x.0, 0.9), (x.1, 0.9)]] {
                    c.draw_series(DashedLineSeries::new(line, 6, 4, grey))
                        .map_err(pe)?;
                }
            }
            for (si, scene) in scenes.iter().enumerate() {
                let colour = component_colour(si);
                let of = |p: &&LossPoint| p.scene == *scene;
                let line: Vec<(f64, f64)> = points
                    .iter()
                    .filter(of)
                    .filter(|p| on_series(p, series))
                    .map(|p| xy(panel, p))
                    .collect();
                // Segment by segment: a wide polyline's joins grow long spikes where the
                // series turns back on itself, as the UR5's points do.
                let segments = line
                    .windows(2)
                    .map(|w| PathElement::new(vec![w[0], w[1]], colour.stroke_width(2)));
                c.draw_series(segments)
                    .map_err(pe)?
                    .label(*scene)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                    });
                for p in points.iter().filter(of) {
                    let at = xy(panel, p);
                    if on_series(p, series) {
                        c.draw_series([Circle::new(at, 5, colour.filled())])
                            .map_err(pe)?;
                    } else {
                        c.draw_series([TriangleMarker::new(at, 7, colour.filled())])
                            .map_err(pe)?;
                    }
                    if panel == 0 {
                        c.draw_series([PathElement::new(
                            vec![(at.0, p.valid[1]), (at.0, p.valid[2])],
                            colour.stroke_width(1),
                        )])
                        .map_err(pe)?;
                    }
                    // The label beside its marker, a few pixels right and up.
                    let text = Text::new(
                        label(p, series),
                        (9, -14),
                        (FONT, 12).into_font().color(&colour),
                    );
                    c.draw_series([EmptyElement::at(at) + text]).map_err(pe)?;
                }
            }
            let legend = if panel == 0 {
                SeriesLabelPosition::UpperRight
            } else {
                SeriesLabelPosition::UpperLeft
            };
            draw_legend(&mut c, legend)?;
        }
        Ok(())
    })
}
