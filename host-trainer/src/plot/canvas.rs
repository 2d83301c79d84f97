//! The drawing kit every figure shares: the font, the colours, atomic PNG files, C-space and
//! workspace charts, and the arm drawn in a pose.

use crate::scene::LoadedScene;
use anyhow::{Context, Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::Path;

pub(crate) const FONT: &str = "sans-serif";
pub(crate) const FREE_BG: RGBColor = RGBColor(238, 244, 238);
pub(crate) const OBSTACLE_BG: RGBColor = RGBColor(150, 150, 158);
pub(crate) const OBSTACLE: RGBColor = RGBColor(200, 90, 80);
pub(crate) const SAMPLE: RGBColor = RGBColor(30, 90, 200);
pub(crate) const COLLIDING: RGBColor = RGBColor(220, 40, 30);

pub(crate) type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Turns a plotters error into an `anyhow` error.
pub(crate) fn pe<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e}")
}

pub(crate) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is a valid TrueType file; a failure would only leave text undrawn.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// Draws a PNG at `path` through `draw`, atomically: a temporary `.png` beside it, then a rename.
pub(crate) fn render_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> Result<()>,
) -> Result<()> {
    register_font();
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp.png", std::process::id()));
    let result = (|| -> Result<()> {
        let mut rgb = vec![0u8; 3 * size.0 as usize * size.1 as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            root.fill(&WHITE).map_err(pe)?;
            draw(&root)?;
            root.present().map_err(pe)?;
        }
        write_png(&tmp, size, &rgb)?;
        std::fs::rename(&tmp, path)
            .with_context(|| format!("cannot rename {} to {}", tmp.display(), path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Encodes an 8-bit RGB image (`size.0 x size.1` pixels, rows top to bottom) as a PNG file.
///
/// The `png` crate directly, not plotters' `bitmap_encoder`: that feature encodes through the
/// whole `image` crate (its JPEG decoder included), the largest dependency of the CLI's build
/// after the URDF importer's, for the one format armflow writes.
fn write_png(path: &Path, size: (u32, u32), rgb: &[u8]) -> Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), size.0, size.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let written = (|| {
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()
    })();
    written.with_context(|| format!("cannot write {}", path.display()))
}

/// The C-space background grid of a scene, computed once for every figure.
pub(crate) struct Background<'a> {
    /// Whether each cell centre is free, row `i` for joint 1.
    pub grid: &'a [bool],
    /// Cells per axis.
    pub res: usize,
}

/// The C-space background: whether each cell centre of a `res x res` grid over joints 1-2 is
/// free (other joints at 0), row `i` for joint 1.
pub(crate) fn cspace_grid(scene: &LoadedScene, res: usize) -> Vec<bool> {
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

pub(crate) type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

pub(crate) fn cspace_chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    d: usize,
) -> Result<Chart<'a, 'b>> {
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

pub(crate) fn draw_cspace_background(chart: &mut Chart, grid: &[bool], res: usize) -> Result<()> {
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

pub(crate) fn draw_points(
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

pub(crate) fn workspace_chart<'a, 'b>(
    area: &'a Area<'b>,
    scene: &LoadedScene,
    caption: &str,
) -> Result<Chart<'a, 'b>> {
    let Some(spec) = scene.planar() else {
        return Err(anyhow!(
            "{}: the workspace chart draws planar arms only",
            scene.name
        ));
    };
    let r = spec.obstacles.iter().fold(spec.reach() as f64, |m, o| {
        m.max(((o.center[0] as f64).hypot(o.center[1] as f64)) + o.radius as f64)
    }) * 1.08;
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
    let reach = spec.reach() as f64;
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
    for o in &spec.obstacles {
        let (cx, cy, rr) = (o.center[0] as f64, o.center[1] as f64, o.radius as f64);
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

pub(crate) fn draw_pose(
    chart: &mut Chart,
    scene: &LoadedScene,
    q: &[f32],
    color: RGBColor,
) -> Result<()> {
    let pts: Vec<(f64, f64)> = scene
        .check
        .points(q)
        .iter()
        .map(|p| (p[0] as f64, p[1] as f64))
        .collect();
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

/// A distinct colour for component `k`: hues spread round the wheel by the golden ratio (any
/// two neighbours in index far apart in hue), dark enough to show on the light background.
pub(crate) fn component_colour(k: usize) -> RGBColor {
    let h = (k as f64 * 0.618_033_988_75).fract() * 6.0;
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

/// Draws a chart's series legend at `position`: the boxed, lightly shaded legend of the sweep
/// figures.
pub(crate) fn draw_legend<'a, CT: plotters::coord::CoordTranslate>(
    c: &mut ChartContext<'a, BitMapBackend<'a>, CT>,
    position: SeriesLabelPosition,
) -> Result<()> {
    c.configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 14))
        .draw()
        .map_err(pe)
}
