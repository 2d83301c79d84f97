//! The capacity figure: free rate and TV above its floor against parameters, from the results
//! `bench/capacity.sh` writes (one directory per point, `train.json` and one `eval --json`
//! object per precision, evaluation count and seed).

use super::canvas::*;
use super::sweep::{complete_points, not_a_point, read_json, seed_results};
use crate::error::input;
use anyhow::Result;
use plotters::prelude::*;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// One point of the sweep, its figures averaged over the sampling seeds.
#[derive(Clone, Debug)]
pub struct CurvePoint {
    /// The scene's name.
    pub scene: String,
    /// Hidden width, blocks, training configurations and optimiser steps.
    pub shape: [u64; 4],
    /// Parameters of the f32 model.
    pub params: u64,
    /// Per evaluation count (1, 2, 4, 8) and precision (`f32`, `int8`): mean, lowest and
    /// highest free rate over the seeds, and the mean TV above its floor.
    pub figures: BTreeMap<(u32, String), Figures>,
}

/// A point's figures at one evaluation count and precision, over the seeds.
#[derive(Clone, Copy, Debug)]
pub struct Figures {
    /// Mean free rate.
    pub free: f64,
    /// Lowest free rate.
    pub free_lo: f64,
    /// Highest free rate.
    pub free_hi: f64,
    /// Mean TV (the mean pair TV on arms of more than two joints) minus its floor.
    pub tv_excess: f64,
    /// Mean coverage floor minus coverage.
    pub coverage_deficit: f64,
    /// Seeds averaged.
    pub seeds: usize,
}

/// Reads every complete point under `dir` (a directory with a `done` file).
pub fn read_points(dir: &Path) -> Result<Vec<CurvePoint>> {
    let mut points = Vec::new();
    for (p, f) in complete_points(dir)? {
        let [scene, c, l, d, s] = f.as_slice() else {
            return Err(not_a_point(&p));
        };
        let num = |v: &str| {
            v.parse::<u64>()
                .map_err(|_| input(format!("{}: `{v}` is not a count", p.display())))
        };
        let train = read_json(&p.join("train.json"))?;
        let mut figures = BTreeMap::new();
        for k in [1u32, 2, 4, 8] {
            for prec in ["f32", "int8"] {
                let runs = seed_results(&p, &format!("{prec}-euler-{k}"))?;
                if let Some(fig) = summarise(&runs) {
                    figures.insert((k, prec.to_string()), fig);
                }
            }
        }
        points.push(CurvePoint {
            scene: scene.clone(),
            shape: [num(c)?, num(l)?, num(d)?, num(s)?],
            params: train["params"].as_u64().unwrap_or(0),
            figures,
        });
    }
    points.sort_by(|a, b| (&a.scene, a.shape).cmp(&(&b.scene, b.shape)));
    Ok(points)
}

/// The figures of `eval --json` objects of one point, precision and evaluation count.
fn summarise(runs: &[Value]) -> Option<Figures> {
    if runs.is_empty() {
        return None;
    }
    let n = runs.len() as f64;
    let get = |v: &Value, flat: &str, pair: &str, side: &str| -> f64 {
        match v.get("pairs").filter(|p| !p.is_null()) {
            Some(p) => p[side][pair].as_f64().unwrap_or(f64::NAN),
            None => v[if side == "floor" {
                format!("{flat}_floor")
            } else {
                flat.to_string()
            }]
            .as_f64()
            .unwrap_or(f64::NAN),
        }
    };
    let free: Vec<f64> = runs
        .iter()
        .map(|v| v["free_rate"].as_f64().unwrap_or(f64::NAN))
        .collect();
    let mean = |f: &dyn Fn(&Value) -> f64| runs.iter().map(f).sum::<f64>() / n;
    Some(Figures {
        free: free.iter().sum::<f64>() / n,
        free_lo: free.iter().copied().fold(f64::INFINITY, f64::min),
        free_hi: free.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        tv_excess: mean(&|v| get(v, "tv", "mean_tv", "model") - get(v, "tv", "mean_tv", "floor")),
        coverage_deficit: mean(&|v| {
            get(v, "coverage", "coverage", "floor") - get(v, "coverage", "coverage", "model")
        }),
        seeds: runs.len(),
    })
}

/// Draws the figure to `path`: free rate (left) and TV above its floor (right) at `nfe`
/// evaluations against parameters, one colour per scene. Lines join the width series (every
/// other setting at the sweep's base: `base` = blocks, data, steps); f32 points are filled,
/// int8 ones hollow, points off the width series are triangles.
pub fn render_capacity(points: &[CurvePoint], nfe: u32, base: [u64; 3], path: &Path) -> Result<()> {
    let mut scenes: Vec<&str> = points.iter().map(|p| p.scene.as_str()).collect();
    scenes.dedup();
    let at = |p: &CurvePoint, prec: &str| p.figures.get(&(nfe, prec.to_string())).copied();
    let (p0, p1) = points
        .iter()
        .map(|p| p.params as f64)
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if points.is_empty() || p1 <= 0.0 {
        return Err(input("no complete capacity points to draw"));
    }
    let (x0, x1) = (p0 / 1.5, p1 * 1.5);
    let lo_free = points
        .iter()
        .filter_map(|p| at(p, "f32").map(|f| f.free_lo))
        .fold(1.0f64, f64::min);
    let hi_tv = points
        .iter()
        .filter_map(|p| at(p, "f32").map(|f| f.tv_excess))
        .fold(0.01f64, f64::max);
    render_png(path, (1400, 600), |root| {
        let panels = root.split_evenly((1, 2));
        for (panel, area) in panels.iter().enumerate() {
            let (caption, y0, y1) = if panel == 0 {
                (
                    format!("free rate at {nfe} evaluations (mean, range over seeds)"),
                    (lo_free - 0.02).max(0.0),
                    1.0,
                )
            } else {
                (
                    format!("TV above its floor at {nfe} evaluations (pair TV beyond 2 joints)"),
                    0.0,
                    hi_tv * 1.15,
                )
            };
            let mut c = ChartBuilder::on(area)
                .caption(caption, (FONT, 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(pe)?;
            c.configure_mesh()
                .x_desc("parameters")
                .y_desc(if panel == 0 {
                    "free rate"
                } else {
                    "TV - floor"
                })
                .x_label_formatter(&|v| format!("{:.0}k", v / 1000.0))
                .x_labels(6)
                .light_line_style(RGBColor(242, 242, 242))
                .label_style((FONT, 13))
                .draw()
                .map_err(pe)?;
            for (si, scene) in scenes.iter().enumerate() {
                let colour = component_colour(si);
                let of = |p: &&CurvePoint| p.scene == *scene;
                let value = |f: Figures| if panel == 0 { f.free } else { f.tv_excess };
                let series: Vec<(f64, f64)> = points
                    .iter()
                    .filter(of)
                    .filter(|p| p.shape[1..] == base)
                    .filter_map(|p| at(p, "f32").map(|f| (p.params as f64, value(f))))
                    .collect();
                c.draw_series(LineSeries::new(series.clone(), colour.stroke_width(2)))
                    .map_err(pe)?
                    .label(*scene)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                    });
                for p in points.iter().filter(of) {
                    let x = p.params as f64;
                    let on_series = p.shape[1..] == base;
                    for (prec, filled) in [("f32", true), ("int8", false)] {
                        let Some(f) = at(p, prec) else { continue };
                        let style = if filled {
                            colour.filled()
                        } else {
                            colour.stroke_width(2)
                        };
                        if on_series {
                            c.draw_series([Circle::new((x, value(f)), 5, style)])
                                .map_err(pe)?;
                        } else {
                            c.draw_series([TriangleMarker::new((x, value(f)), 7, style)])
                                .map_err(pe)?;
                        }
                        if panel == 0 && filled {
                            c.draw_series([PathElement::new(
                                vec![(x, f.free_lo), (x, f.free_hi)],
                                colour.stroke_width(1),
                            )])
                            .map_err(pe)?;
                        }
                    }
                }
            }
            let legend = if panel == 0 {
                SeriesLabelPosition::UpperLeft
            } else {
                SeriesLabelPosition::UpperRight
            };
            draw_legend(&mut c, legend)?;
        }
        Ok(())
    })
}
