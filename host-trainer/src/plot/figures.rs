//! The figures drawn from a model's samples: workspace and C-space, transport, the velocity
//! field, collisions and the free-rate bars.

use super::Figures;
use super::canvas::*;
use crate::metrics::{Z95, wilson};
use crate::published;
use anyhow::Result;
use armflow_core::Solver;
use armflow_core::rng::{Prng, SeedableRng};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::f64::consts::PI;
use std::path::Path;

/// Times of the transport snapshots.
pub const SNAPSHOT_TIMES: [f32; 6] = [0.0, 0.1, 0.25, 0.5, 0.75, 1.0];
/// Times of the velocity-field panels.
pub const FIELD_TIMES: [f32; 4] = [0.0, 0.25, 0.5, 0.75];

/// The index of the observation (`(t, samples)` along the ODE) nearest each wanted time: the
/// snapshot the transport figure shows for each of [`SNAPSHOT_TIMES`]. Ties go to the later
/// one, so t = 1 is the end.
pub fn nearest_snapshots(obs: &[(f32, Vec<f32>)], wanted: &[f32]) -> Vec<usize> {
    wanted
        .iter()
        .map(|&w| {
            let mut best = 0;
            for (k, (t, _)) in obs.iter().enumerate() {
                if (t - w).abs() <= (obs[best].0 - w).abs() {
                    best = k;
                }
            }
            best
        })
        .collect()
}

pub(crate) fn workspace_and_cspace(
    inp: &Figures<'_>,
    bg: &Background<'_>,
    path: &Path,
) -> Result<()> {
    let d = inp.scene.joints();
    render_png(path, (1400, 700), |root| {
        let (left, right) = root.split_horizontally(700);
        let mut ws = workspace_chart(&left, inp.scene, &format!("workspace: {}", inp.scene.name))?;
        let free: Vec<&[f32]> = inp
            .samples
            .chunks_exact(d)
            .filter(|q| inp.scene.check.is_free(q))
            .collect();
        for q in free.iter().take(8) {
            draw_pose(&mut ws, inp.scene, q, SAMPLE)?;
        }
        let mut cs = cspace_chart(
            &right,
            &format!("C-space: {} model samples", inp.samples.len() / d),
            d,
        )?;
        draw_cspace_background(&mut cs, bg.grid, bg.res)?;
        draw_points(&mut cs, inp.samples, d, SAMPLE, 2)?;
        Ok(())
    })
}

pub(crate) fn transport(inp: &Figures<'_>, bg: &Background<'_>, path: &Path) -> Result<()> {
    let d = inp.scene.joints();
    let n = (inp.samples.len() / d).min(2000);
    let mut rng = Prng::seed_from_u64(inp.seed);
    let mut snaps: Vec<Vec<f32>> = vec![Vec::with_capacity(n * d); SNAPSHOT_TIMES.len()];
    let mut times = [0.0f32; 6];
    // The finest Euler grid the model can run (a baked table limits it) shows the transport at
    // times near the wanted ones; the model's own sampler may take fewer, longer steps.
    let sampler = [100u32, 40, 20, 16, 8]
        .into_iter()
        .find_map(|k| inp.weights.sampler(Some(Solver::Euler), Some(k)).ok())
        .unwrap_or(*inp.sampler);
    let mut labels: Vec<Option<usize>> = Vec::with_capacity(n);
    let mut x0 = vec![0.0f32; d];
    let mut end = vec![0.0f32; d];
    for _ in 0..n {
        let component = inp.weights.field.start(&mut rng, &mut x0);
        labels.push(component);
        let mut obs: Vec<(f32, Vec<f32>)> = Vec::new();
        inp.weights.field.integrate_start(
            &sampler,
            (&x0, component),
            inp.cond,
            &mut |t, x| obs.push((t, x.to_vec())),
            &mut end,
        )?;
        for (k, idx) in nearest_snapshots(&obs, &SNAPSHOT_TIMES)
            .into_iter()
            .enumerate()
        {
            times[k] = obs[idx].0;
            let mut q = obs[idx].1.clone();
            armflow_core::angle::wrap_all(&mut q);
            snaps[k].extend(q);
        }
    }
    let components = inp.weights.field.components().map_or(0, |t| t.len());
    render_png(path, (1500, 1000), |root| {
        let panels = root.split_evenly((2, 3));
        for (k, area) in panels.iter().enumerate() {
            let caption = if components > 0 {
                format!(
                    "t = {} (Euler, {} steps), colour = component of {components}",
                    times[k],
                    sampler.steps()
                )
            } else {
                format!("t = {} (Euler, {} steps)", times[k], sampler.steps())
            };
            let mut c = cspace_chart(area, &caption, d)?;
            draw_cspace_background(&mut c, bg.grid, bg.res)?;
            if components > 0 {
                let pts = snaps[k].chunks_exact(d).zip(&labels).map(|(q, l)| {
                    let colour = component_colour(l.unwrap_or(0));
                    Circle::new((q[0] as f64, q[1] as f64), 1, colour.mix(0.8).filled())
                });
                c.draw_series(pts).map_err(pe)?;
            } else {
                draw_points(&mut c, &snaps[k], d, SAMPLE, 1)?;
            }
        }
        Ok(())
    })
}

pub(crate) fn velocity(inp: &Figures<'_>, bg: &Background<'_>, path: &Path) -> Result<()> {
    let d = inp.scene.joints();
    let times: Vec<(f32, f32)> = match inp.weights.table_times() {
        None => FIELD_TIMES.iter().map(|&t| (t, t)).collect(),
        Some(table) => FIELD_TIMES
            .iter()
            .map(|&w| {
                let best = table.iter().copied().fold(table[0], |b, t| {
                    if (t - w).abs() < (b - w).abs() { t } else { b }
                });
                (w, best)
            })
            .collect(),
    };
    let g = 21;
    let cell = 2.0 * PI / g as f64;
    render_png(path, (1100, 1100), |root| {
        let panels = root.split_evenly((2, 2));
        for (area, &(wanted, t)) in panels.iter().zip(&times) {
            let mut arrows = Vec::with_capacity(g * g);
            let mut q = vec![0.0f32; d];
            for i in 0..g {
                for j in 0..g {
                    let x = -PI + (i as f64 + 0.5) * cell;
                    let y = -PI + (j as f64 + 0.5) * cell;
                    q[0] = x as f32;
                    q[1] = y as f32;
                    let code = inp.weights.component_code(&q, None);
                    let v = inp.weights.field.velocity(&q, &code, t)?;
                    arrows.push((x, y, v[0] as f64, v[1] as f64));
                }
            }
            let vmax = arrows
                .iter()
                .map(|a| a.2.hypot(a.3))
                .fold(0.0, f64::max)
                .max(1e-12);
            let scale = 0.9 * cell / vmax;
            let caption = if wanted == t {
                format!("v(x, t = {t}), longest |v| = {vmax:.3}")
            } else {
                format!("v(x, t = {t}: table time nearest {wanted}), longest |v| = {vmax:.3}")
            };
            let mut c = cspace_chart(area, &caption, d)?;
            draw_cspace_background(&mut c, bg.grid, bg.res)?;
            for &(x, y, vx, vy) in &arrows {
                let (ex, ey) = (x + vx * scale, y + vy * scale);
                let len = (vx * scale).hypot(vy * scale);
                let mut lines = vec![vec![(x, y), (ex, ey)]];
                if len > 1e-9 {
                    let (ux, uy) = ((vx * scale) / len, (vy * scale) / len);
                    let h = 0.35 * len;
                    for s in [-1.0, 1.0] {
                        let (px, py) = (-uy * s, ux * s);
                        lines.push(vec![
                            (ex, ey),
                            (ex - h * (ux - 0.5 * px), ey - h * (uy - 0.5 * py)),
                        ]);
                    }
                }
                c.draw_series(
                    lines
                        .into_iter()
                        .map(|l| PathElement::new(l, SAMPLE.stroke_width(1))),
                )
                .map_err(pe)?;
            }
        }
        Ok(())
    })
}

pub(crate) fn collisions(inp: &Figures<'_>, bg: &Background<'_>, path: &Path) -> Result<()> {
    let d = inp.scene.joints();
    let (mut free, mut hit) = (Vec::new(), Vec::new());
    for q in inp.samples.chunks_exact(d) {
        if inp.scene.check.is_free(q) {
            free.extend_from_slice(q)
        } else {
            hit.extend_from_slice(q)
        }
    }
    let n = inp.samples.len() / d;
    let n_hit = hit.len() / d;
    render_png(path, (1400, 700), |root| {
        let (left, right) = root.split_horizontally(700);
        let caption = format!(
            "{} free (blue), {} colliding (red) of {n}",
            n - n_hit,
            n_hit
        );
        let mut cs = cspace_chart(&left, &caption, d)?;
        draw_cspace_background(&mut cs, bg.grid, bg.res)?;
        draw_points(&mut cs, &free, d, SAMPLE, 2)?;
        draw_points(&mut cs, &hit, d, COLLIDING, 3)?;
        let shown = n_hit.min(20);
        let mut ws = workspace_chart(
            &right,
            inp.scene,
            &format!("{shown} of {n_hit} colliding poses"),
        )?;
        for q in hit.chunks_exact(d).take(shown) {
            draw_pose(&mut ws, inp.scene, q, COLLIDING)?;
        }
        if n_hit == 0 {
            ws.draw_series(std::iter::once(Text::new(
                "no colliding sample",
                (0.0, 0.0),
                (FONT, 20),
            )))
            .map_err(pe)?;
        }
        Ok(())
    })
}

pub(crate) fn free_rate_bars(inp: &Figures<'_>, path: &Path) -> Result<()> {
    let d = inp.scene.joints();
    let n = inp.samples.len() / d;
    let k = inp
        .samples
        .chunks_exact(d)
        .filter(|q| inp.scene.check.is_free(q))
        .count();
    let model = k as f64 / n as f64;
    let (lo, hi) = wilson(k as u64, n as u64, Z95);
    let bars = [
        ("uniform", inp.uniform_free_rate, RGBColor(150, 150, 158)),
        ("model", model, SAMPLE),
        (
            "seed: uniform",
            published::UNIFORM_FREE_RATE,
            RGBColor(200, 200, 205),
        ),
        ("seed: model", published::FREE_RATE, RGBColor(140, 170, 225)),
    ];
    render_png(path, (900, 600), |root| {
        let caption = format!(
            "collision-free rate on {} (seed figures: its published 2-link scene)",
            inp.scene.name
        );
        let mut c = ChartBuilder::on(root)
            .caption(caption, (FONT, 18))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5f64..3.5f64, 0.0f64..105.0f64)
            .map_err(pe)?;
        c.configure_mesh()
            .disable_x_mesh()
            .x_labels(4)
            .x_label_formatter(&|x| {
                let i = x.round() as i64;
                if (x - i as f64).abs() < 1e-6 && (0..4).contains(&i) {
                    bars[i as usize].0.to_string()
                } else {
                    String::new()
                }
            })
            .light_line_style(TRANSPARENT)
            .y_label_formatter(&|y| format!("{y:.0}"))
            .y_desc("collision-free (%)")
            .label_style((FONT, 15))
            .draw()
            .map_err(pe)?;
        for (i, (_, v, color)) in bars.iter().enumerate() {
            let x = i as f64;
            c.draw_series(std::iter::once(Rectangle::new(
                [(x - 0.3, 0.0), (x + 0.3, 100.0 * v)],
                color.filled(),
            )))
            .map_err(pe)?;
            let top = if i == 1 { hi.max(*v) } else { *v };
            let style = TextStyle::from((FONT, 16)).pos(Pos::new(HPos::Center, VPos::Bottom));
            c.draw_series(std::iter::once(Text::new(
                format!("{:.1}%", 100.0 * v),
                (x, 100.0 * top + 1.5),
                style,
            )))
            .map_err(pe)?;
        }
        // The model's 95% Wilson interval.
        c.draw_series(std::iter::once(PathElement::new(
            vec![(1.0, 100.0 * lo), (1.0, 100.0 * hi)],
            BLACK.stroke_width(2),
        )))
        .map_err(pe)?;
        for y in [lo, hi] {
            c.draw_series(std::iter::once(PathElement::new(
                vec![(0.92, 100.0 * y), (1.08, 100.0 * y)],
                BLACK.stroke_width(2),
            )))
            .map_err(pe)?;
        }
        Ok(())
    })
}
