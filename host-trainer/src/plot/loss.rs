//! The training loss: reading a `step,loss` CSV and its figure.

use super::canvas::*;
use crate::error::input;
use anyhow::Result;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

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

pub(crate) fn loss_curve(loss: &[(f64, f64)], source: &str, path: &Path) -> Result<()> {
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
            draw_loss(&mut c, loss, true)?;
        } else {
            let pad = (hi - lo).abs().max(1e-9) * 0.05;
            let mut c = b
                .build_cartesian_2d(x0..x1, lo - pad..hi + pad)
                .map_err(pe)?;
            draw_loss(&mut c, loss, false)?;
        }
        Ok(())
    })
}

/// Draws the axes and the curve into `c`: on a log-scale loss axis (`log`, with its own labels
/// and twelve ticks) or a linear one.
fn draw_loss<Y>(
    c: &mut ChartContext<'_, BitMapBackend<'_>, Cartesian2d<RangedCoordf64, Y>>,
    loss: &[(f64, f64)],
    log: bool,
) -> Result<()>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let step_label = |x: &f64| format!("{x:.0}");
    let loss_label = |y: &f64| format!("{y:.3}");
    let mut mesh = c.configure_mesh();
    mesh.light_line_style(TRANSPARENT)
        .x_desc("step")
        .y_desc(if log { "loss (log scale)" } else { "loss" })
        .x_label_formatter(&step_label);
    if log {
        mesh.y_label_formatter(&loss_label).y_labels(12);
    }
    mesh.label_style((FONT, 14)).draw().map_err(pe)?;
    c.draw_series(LineSeries::new(
        loss.iter().copied(),
        SAMPLE.stroke_width(2),
    ))
    .map_err(pe)?;
    Ok(())
}
