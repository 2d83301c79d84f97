//! The PNG figures of `armflow plot`, drawn with plotters' bitmap backend and a `DejaVu` Sans font
//! shipped in the `dejavu` crate (no system fonts needed).
//!
//! | file | shows |
//! |---|---|
//! | `1-workspace-cspace.png` | the arm among its obstacles with sample poses, beside the C-space |
//! | `2-transport.png` | samples along the ODE at t = 0, 0.1, 0.25, 0.5, 0.75, 1 |
//! | `3-velocity.png` | the learned velocity field at t = 0, 0.25, 0.5, 0.75 (or the nearest table times) |
//! | `4-loss.png` | the training loss (when a loss CSV is found) |
//! | `5-collisions.png` | free and colliding samples in C-space, colliding poses in the workspace |
//! | `6-free-rate.png` | uniform versus model free rate, beside the seed's published figures |
//!
//! For arms of more than two joints the C-space panels show joints 1 and 2; the free/obstacle
//! background is the slice with every other joint at 0.

use crate::cli::PlotArgs;
use crate::data::uniform_free_share;
use crate::error::input;
use crate::metrics::{Z95, wilson};
use crate::scene::LoadedScene;
use crate::seeds::{Stream, derive};
use crate::weights::LoadedWeights;
use anyhow::{Context, Result, anyhow};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Sampler, Solver};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// The seed's published collision-free rate of uniform sampling on the seed scene.
pub const SEED_UNIFORM_FREE_RATE: f64 = 0.656;
/// The seed's published collision-free rate of its flow-matching model on the seed scene.
pub const SEED_MODEL_FREE_RATE: f64 = 0.962;
/// Times of the transport snapshots.
pub const SNAPSHOT_TIMES: [f32; 6] = [0.0, 0.1, 0.25, 0.5, 0.75, 1.0];
/// Times of the velocity-field panels.
pub const FIELD_TIMES: [f32; 4] = [0.0, 0.25, 0.5, 0.75];

const FONT: &str = "sans-serif";
const FREE_BG: RGBColor = RGBColor(238, 244, 238);
const OBSTACLE_BG: RGBColor = RGBColor(150, 150, 158);
const OBSTACLE: RGBColor = RGBColor(200, 90, 80);
const SAMPLE: RGBColor = RGBColor(30, 90, 200);
const COLLIDING: RGBColor = RGBColor(220, 40, 30);

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Turns a plotters error into an `anyhow` error.
fn pe<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e}")
}

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is a valid TrueType file; a failure would only leave text undrawn.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// Draws a PNG at `path` through `draw`, atomically: a temporary `.png` beside it, then a rename.
fn render_png(path: &Path, size: (u32, u32), draw: impl FnOnce(&Area) -> Result<()>) -> Result<()> {
    register_font();
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp.png", std::process::id()));
    let result = (|| -> Result<()> {
        {
            let root = BitMapBackend::new(&tmp, size).into_drawing_area();
            root.fill(&WHITE).map_err(pe)?;
            draw(&root)?;
            root.present().map_err(pe)?;
        }
        std::fs::rename(&tmp, path)
            .with_context(|| format!("cannot rename {} to {}", tmp.display(), path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The C-space background: whether each cell centre of a `res x res` grid over joints 1-2 is
/// free (other joints at 0), row `i` for joint 1.
fn cspace_grid(scene: &LoadedScene, res: usize) -> Vec<bool> {
    let d = scene.joints();
    let mut q = vec![0.0f32; d];
    let mut out = Vec::with_capacity(res * res);
    for i in 0..res {
        for j in 0..res {
            q[0] = (-PI + (i as f64 + 0.5) * 2.0 * PI / res as f64) as f32;
            q[1] = (-PI + (j as f64 + 0.5) * 2.0 * PI / res as f64) as f32;
            out.push(scene.check.is_free(&q));
        }
    }
    out
}

type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn cspace_chart<'a, 'b>(area: &'a Area<'b>, caption: &str, d: usize) -> Result<Chart<'a, 'b>> {
    let (caption, size) = if d > 2 {
        (format!("{caption} [background: joints 3-{d} at 0]"), 17)
    } else {
        (caption.to_string(), 20)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, size))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(-PI..PI, -PI..PI)
        .map_err(pe)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("theta1 (rad)")
        .y_desc("theta2 (rad)")
        .label_style((FONT, 14))
        .draw()
        .map_err(pe)?;
    Ok(chart)
}

fn draw_cspace_background(chart: &mut Chart, grid: &[bool], res: usize) -> Result<()> {
    let step = 2.0 * PI / res as f64;
    let cells = (0..res * res).map(|k| {
        let (i, j) = (k / res, k % res);
        let (x, y) = (-PI + i as f64 * step, -PI + j as f64 * step);
        let color = if grid[k] { FREE_BG } else { OBSTACLE_BG };
        Rectangle::new([(x, y), (x + step, y + step)], color.filled())
    });
    chart.draw_series(cells).map_err(pe)?;
    Ok(())
}

fn draw_points(
    chart: &mut Chart,
    flat: &[f32],
    d: usize,
    color: RGBColor,
    size: u32,
) -> Result<()> {
    let pts = flat
        .chunks_exact(d)
        .map(|q| Circle::new((q[0] as f64, q[1] as f64), size, color.mix(0.7).filled()));
    chart.draw_series(pts).map_err(pe)?;
    Ok(())
}

fn workspace_chart<'a, 'b>(
    area: &'a Area<'b>,
    scene: &LoadedScene,
    caption: &str,
) -> Result<Chart<'a, 'b>> {
    let r = scene
        .spec
        .obstacles
        .iter()
        .fold(scene.spec.reach() as f64, |m, o| {
            m.max(((o.center.x as f64).hypot(o.center.y as f64)) + o.radius as f64)
        })
        * 1.08;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(-r..r, -r..r)
        .map_err(pe)?;
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(225, 225, 225))
        .x_desc("x")
        .y_desc("y")
        .label_style((FONT, 14))
        .draw()
        .map_err(pe)?;
    // The reachable disc, then the obstacles as true circles in data units.
    let reach = scene.spec.reach() as f64;
    let ring: Vec<(f64, f64)> = (0..=180)
        .map(|k| {
            let a = k as f64 * 2.0 * PI / 180.0;
            (reach * a.cos(), reach * a.sin())
        })
        .collect();
    chart
        .draw_series(std::iter::once(PathElement::new(
            ring,
            RGBColor(180, 180, 180),
        )))
        .map_err(pe)?;
    for o in &scene.spec.obstacles {
        let (cx, cy, rr) = (o.center.x as f64, o.center.y as f64, o.radius as f64);
        let poly: Vec<(f64, f64)> = (0..96)
            .map(|k| {
                let a = k as f64 * 2.0 * PI / 96.0;
                (cx + rr * a.cos(), cy + rr * a.sin())
            })
            .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(
                poly,
                OBSTACLE.mix(0.85).filled(),
            )))
            .map_err(pe)?;
    }
    Ok(chart)
}

fn draw_pose(chart: &mut Chart, scene: &LoadedScene, q: &[f32], color: RGBColor) -> Result<()> {
    let mut pts = vec![(0.0, 0.0)];
    pts.extend(
        scene
            .check
            .forward(q)
            .iter()
            .map(|p| (p.x as f64, p.y as f64)),
    );
    chart
        .draw_series(std::iter::once(PathElement::new(
            pts.clone(),
            color.mix(0.8).stroke_width(3),
        )))
        .map_err(pe)?;
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
        .map_err(pe)?;
    Ok(())
}

/// Reads a `step,loss` CSV (an optional header line first).
pub fn read_loss(path: &Path) -> Result<Vec<(f64, f64)>> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| input(format!("{name}: cannot read: {e}")))?;
    parse_loss(&text, &name)
}

/// Parses `step,loss` CSV text (an optional header line first); `name` labels errors.
pub fn parse_loss(text: &str, name: &str) -> Result<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed = match f.as_slice() {
            [s, l] => s.parse::<f64>().ok().zip(l.parse::<f64>().ok()),
            _ => None,
        };
        match parsed {
            Some((s, l)) if s.is_finite() && l.is_finite() => out.push((s, l)),
            _ if i == 0 => {}
            _ => {
                return Err(input(format!(
                    "{name}: line {}: expected `step,loss` with two finite numbers",
                    i + 1
                )));
            }
        }
    }
    if out.is_empty() {
        return Err(input(format!("{name}: no `step,loss` rows")));
    }
    Ok(out)
}

/// The observation nearest each wanted time (ties go to the later one, so t = 1 is the end).
fn nearest_snapshots(obs: &[(f32, Vec<f32>)], wanted: &[f32]) -> Vec<usize> {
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

/// What the figures need, computed once.
struct Inputs {
    scene: LoadedScene,
    weights: LoadedWeights,
    sampler: Sampler,
    samples: Vec<f32>,
    grid: Vec<bool>,
    res: usize,
}

/// Renders every figure for the arguments into `--out-dir`; returns the files written.
pub fn render_all(args: &PlotArgs) -> Result<Vec<PathBuf>> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    let weights = LoadedWeights::load(args.model.weights.as_deref())?;
    crate::commands::check_joints(&scene, &weights)?;
    if args.n == 0 {
        return Err(input("--n must be at least 1"));
    }
    let sampler = weights.sampler(args.model.solver, args.model.steps)?;
    let loss = match (&args.loss, &args.model.weights) {
        (Some(p), _) => Some((read_loss(p)?, p.display().to_string())),
        (None, Some(w)) => {
            let p = crate::commands::train::loss_path(w);
            match p.exists() {
                true => Some((read_loss(&p)?, p.display().to_string())),
                false => None,
            }
        }
        (None, None) => {
            let name = "the shipped weights' training";
            Some((
                parse_loss(crate::weights::DEFAULT_LOSS, name)?,
                name.to_string(),
            ))
        }
    };
    std::fs::create_dir_all(&args.out_dir).map_err(|e| {
        input(format!(
            "{}: cannot create directory: {e}",
            args.out_dir.display()
        ))
    })?;

    let samples = crate::commands::sample::draw(&weights, &sampler, args.n, args.model.seed)?;
    let res = 256;
    let grid = cspace_grid(&scene, res);
    let inp = Inputs {
        scene,
        weights,
        sampler,
        samples,
        grid,
        res,
    };
    let dir = &args.out_dir;
    let mut written = Vec::new();
    let mut out = |name: &str| {
        let p = dir.join(name);
        written.push(p.clone());
        p
    };
    workspace_and_cspace(&inp, &out("1-workspace-cspace.png"))?;
    transport(&inp, args.model.seed, &out("2-transport.png"))?;
    velocity(&inp, &out("3-velocity.png"))?;
    match &loss {
        Some((l, source)) => loss_curve(l, source, &out("4-loss.png"))?,
        None => eprintln!(
            "note: no loss CSV (give --loss, or put <weights>.loss.csv beside --weights); 4-loss.png skipped"
        ),
    }
    collisions(&inp, &out("5-collisions.png"))?;
    let mut rng = Prng::seed_from_u64(derive(args.model.seed, Stream::Uniform));
    let uniform = uniform_free_share(
        &*inp.scene.check,
        crate::commands::eval::UNIFORM_DRAWS,
        &mut rng,
        |_| {},
    );
    free_rate_bars(&inp, uniform, &out("6-free-rate.png"))?;
    for p in &written {
        eprintln!("wrote {}", p.display());
    }
    Ok(written)
}

fn workspace_and_cspace(inp: &Inputs, path: &Path) -> Result<()> {
    let d = inp.scene.joints();
    render_png(path, (1400, 700), |root| {
        let (left, right) = root.split_horizontally(700);
        let mut ws = workspace_chart(&left, &inp.scene, &format!("workspace: {}", inp.scene.name))?;
        let free: Vec<&[f32]> = inp
            .samples
            .chunks_exact(d)
            .filter(|q| inp.scene.check.is_free(q))
            .collect();
        for q in free.iter().take(8) {
            draw_pose(&mut ws, &inp.scene, q, SAMPLE)?;
        }
        let mut cs = cspace_chart(
            &right,
            &format!("C-space: {} model samples", inp.samples.len() / d),
            d,
        )?;
        draw_cspace_background(&mut cs, &inp.grid, inp.res)?;
        draw_points(&mut cs, &inp.samples, d, SAMPLE, 2)?;
        Ok(())
    })
}

fn transport(inp: &Inputs, seed: u64, path: &Path) -> Result<()> {
    let d = inp.scene.joints();
    let n = (inp.samples.len() / d).min(2000);
    let mut rng = Prng::seed_from_u64(seed);
    let mut snaps: Vec<Vec<f32>> = vec![Vec::with_capacity(n * d); SNAPSHOT_TIMES.len()];
    let mut times = [0.0f32; 6];
    // The finest Euler grid the model can run (a baked table limits it) shows the transport at
    // times near the wanted ones; the model's own sampler may take fewer, longer steps.
    let sampler = [100u32, 40, 20, 16, 8]
        .into_iter()
        .find_map(|k| inp.weights.sampler(Some(Solver::Euler), Some(k)).ok())
        .unwrap_or(inp.sampler);
    let mut labels: Vec<Option<usize>> = Vec::with_capacity(n);
    let mut x0 = vec![0.0f32; d];
    let mut end = vec![0.0f32; d];
    for _ in 0..n {
        let component = inp.weights.field.start(&mut rng, &mut x0);
        labels.push(component);
        let mut obs: Vec<(f32, Vec<f32>)> = Vec::new();
        inp.weights.field.integrate_start(
            &sampler,
            &x0,
            component,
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
            draw_cspace_background(&mut c, &inp.grid, inp.res)?;
            if components > 0 {
                let pts = snaps[k].chunks_exact(d).zip(&labels).map(|(q, l)| {
                    let colour = component_colour(l.unwrap_or(0), components);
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

/// A distinct colour for component `k` of `n`: hues spread round the wheel, dark enough to
/// show on the light free-space background.
fn component_colour(k: usize, n: usize) -> RGBColor {
    let h = (k as f64 * 0.618_033_988_75 * n as f64).fract() * 6.0;
    let (v, s) = (0.8, 0.85);
    let c = v * s;
    let x = c * (1.0 - ((h % 2.0) - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    let byte = |u: f64| ((u + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    RGBColor(byte(r), byte(g), byte(b))
}

fn velocity(inp: &Inputs, path: &Path) -> Result<()> {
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
            draw_cspace_background(&mut c, &inp.grid, inp.res)?;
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

fn loss_curve(loss: &[(f64, f64)], source: &str, path: &Path) -> Result<()> {
    let (x0, x1) = (loss[0].0, loss[loss.len() - 1].0.max(loss[0].0 + 1.0));
    let positive = loss.iter().all(|p| p.1 > 0.0);
    let lo = loss.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let hi = loss.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    render_png(path, (1000, 600), |root| {
        let caption = format!("training loss ({source})");
        let mut b = ChartBuilder::on(root);
        // The wider right margin leaves room for the last step's label (six digits).
        b.caption(caption, (FONT, 20))
            .margin(15)
            .margin_right(40)
            .x_label_area_size(40)
            .y_label_area_size(70);
        if positive && hi / lo > 10.0 {
            let mut c = b
                .build_cartesian_2d(x0..x1, (lo * 0.9..hi * 1.1).log_scale())
                .map_err(pe)?;
            c.configure_mesh()
                .light_line_style(TRANSPARENT)
                .x_desc("step")
                .y_desc("loss (log scale)")
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| format!("{y:.3}"))
                .y_labels(12)
                .label_style((FONT, 14))
                .draw()
                .map_err(pe)?;
            c.draw_series(LineSeries::new(
                loss.iter().copied(),
                SAMPLE.stroke_width(2),
            ))
            .map_err(pe)?;
        } else {
            let pad = (hi - lo).abs().max(1e-9) * 0.05;
            let mut c = b
                .build_cartesian_2d(x0..x1, lo - pad..hi + pad)
                .map_err(pe)?;
            c.configure_mesh()
                .light_line_style(TRANSPARENT)
                .x_desc("step")
                .y_desc("loss")
                .x_label_formatter(&|x| format!("{x:.0}"))
                .label_style((FONT, 14))
                .draw()
                .map_err(pe)?;
            c.draw_series(LineSeries::new(
                loss.iter().copied(),
                SAMPLE.stroke_width(2),
            ))
            .map_err(pe)?;
        }
        Ok(())
    })
}

fn collisions(inp: &Inputs, path: &Path) -> Result<()> {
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
        draw_cspace_background(&mut cs, &inp.grid, inp.res)?;
        draw_points(&mut cs, &free, d, SAMPLE, 2)?;
        draw_points(&mut cs, &hit, d, COLLIDING, 3)?;
        let shown = n_hit.min(20);
        let mut ws = workspace_chart(
            &right,
            &inp.scene,
            &format!("{shown} of {n_hit} colliding poses"),
        )?;
        for q in hit.chunks_exact(d).take(shown) {
            draw_pose(&mut ws, &inp.scene, q, COLLIDING)?;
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

fn free_rate_bars(inp: &Inputs, uniform: f64, path: &Path) -> Result<()> {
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
        ("uniform", uniform, RGBColor(150, 150, 158)),
        ("model", model, SAMPLE),
        (
            "seed: uniform",
            SEED_UNIFORM_FREE_RATE,
            RGBColor(200, 200, 205),
        ),
        ("seed: model", SEED_MODEL_FREE_RATE, RGBColor(140, 170, 225)),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshots_pick_the_nearest_time_and_the_end() {
        let obs: Vec<(f32, Vec<f32>)> = [0.0, 0.25, 0.5, 0.75, 1.0, 1.0]
            .iter()
            .map(|&t| (t, vec![t]))
            .collect();
        assert_eq!(
            nearest_snapshots(&obs, &[0.0, 0.1, 0.6, 1.0]),
            vec![0, 0, 2, 5]
        );
    }

    #[test]
    fn loss_csv_errors_name_the_line() {
        let d = std::env::temp_dir().join(format!("armflow-loss-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("l.csv");
        std::fs::write(&p, "step,loss\n0,1.5\n10,0.5\n").unwrap();
        assert_eq!(read_loss(&p).unwrap(), vec![(0.0, 1.5), (10.0, 0.5)]);
        std::fs::write(&p, "step,loss\n0,1.5\n10\n").unwrap();
        let e = read_loss(&p).unwrap_err().to_string();
        assert!(
            e.ends_with("line 3: expected `step,loss` with two finite numbers"),
            "{e}"
        );
    }
}
