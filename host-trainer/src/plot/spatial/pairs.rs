//! The pair-marginal figure: every joint pair's histogram, model above the diagonal and
//! reference below, the 1-D marginals on it.

#![allow(clippy::wildcard_imports)]
use super::render::{mix, text_style};
use super::text::thousands;
use crate::pairs::{PAIR_BINS, PairHistograms, Range, pair_index, pair_label, summarize};
use crate::plot::canvas::{Area, COLLIDING, SAMPLE, pe, render_png};
use anyhow::{Result, ensure};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::path::Path;

/// The viridis colour map at `t` in [0, 1] (nine anchors, linear between).
pub fn viridis(t: f64) -> RGBColor {
    const A: [RGBColor; 9] = [
        RGBColor(68, 1, 84),
        RGBColor(71, 44, 122),
        RGBColor(59, 81, 139),
        RGBColor(44, 113, 142),
        RGBColor(33, 144, 141),
        RGBColor(39, 173, 129),
        RGBColor(92, 200, 99),
        RGBColor(170, 220, 50),
        RGBColor(253, 231, 37),
    ];
    let x = t.clamp(0.0, 1.0) * (A.len() - 1) as f64;
    let i = (x.floor() as usize).min(A.len() - 2);
    mix(A[i], A[i + 1], x - i as f64)
}

/// Shares of `flat`'s configurations per [`PAIR_BINS`] bin of each joint over its range.
pub(crate) fn marginals(flat: &[f32], d: usize, ranges: &[Range]) -> Vec<Vec<f64>> {
    let mut out = vec![vec![0.0; PAIR_BINS]; d];
    let n = flat.len() / d;
    for q in flat.chunks_exact(d) {
        for (k, (&a, r)) in q.iter().zip(ranges).enumerate() {
            out[k][r.bin(a)] += 1.0;
        }
    }
    for m in &mut out {
        for v in m.iter_mut() {
            *v /= n.max(1) as f64;
        }
    }
    out
}

pub(crate) fn range_label(r: &Range, hi: bool) -> String {
    let periodic =
        (r.lo + std::f32::consts::PI).abs() < 1e-4 && (r.hi - std::f32::consts::PI).abs() < 1e-4;
    match (periodic, hi) {
        (true, false) => "-π".to_string(),
        (true, true) => "π".to_string(),
        (false, false) => format!("{:.2}", r.lo),
        (false, true) => format!("{:.2}", r.hi),
    }
}

/// `path`: the pair marginals in one `d x d` grid: above the diagonal the model's
/// [`PAIR_BINS`] x [`PAIR_BINS`] histogram of each joint pair, below it the reference's
/// (rejection samples') of the same pair, mirrored (cell at row `r`, column `c` has joint `c`
/// across and joint `r` up, each over its own range); on the diagonal the two 1-D marginals
/// overlaid. Each pair's two cells share one colour scale (share per cell, 0 to the reference's
/// highest share, the model's higher shares clipped to the top colour; empty cells white) and
/// are titled with the pair's TV distance, the worst in red.
///
/// `samples` and `reference` are flat (`n * d`). Errors when `d < 2`, `ranges.len() != d`, a
/// range is empty, or on a drawing failure.
pub fn pair_marginals(
    path: &Path,
    title: &str,
    samples: &[f32],
    reference: &[f32],
    d: usize,
    ranges: &[Range],
) -> Result<()> {
    ensure!(d >= 2, "pair marginals need at least two joints, got {d}");
    ensure!(
        ranges.len() == d,
        "{} joint ranges for {d} joints",
        ranges.len()
    );
    ensure!(
        ranges
            .iter()
            .all(|r| r.lo.is_finite() && r.hi.is_finite() && r.hi > r.lo),
        "every joint range needs finite lo < hi: {ranges:?}"
    );
    let data = PairData {
        hm: PairHistograms::of(samples, d, ranges),
        hr: PairHistograms::of(reference, d, ranges),
        m1: marginals(samples, d, ranges),
        r1: marginals(reference, d, ranges),
    };
    let tv = data.hm.tv_per_pair(&data.hr);
    let summary = summarize(&data.hm, &data.hr);
    let side = 1400u32.max(175 * d as u32 + 200);
    let (left, right, top, bottom) = (78i32, 120i32, 112i32, 70i32);
    let grid = (side as i32 - left - right).min(side as i32 - top - bottom);
    let cell = grid / d as i32;
    let layout = Layout {
        left,
        top,
        cell,
        gap: 8,
        strip: if cell >= 120 { 20 } else { 16 },
        font: if cell >= 120 { 14 } else { 12 },
    };
    render_png(path, (side, side), |root| {
        let grey = RGBColor(70, 70, 70);
        let mid = side as i32 / 2;
        label(root, title, (mid, 12), 24, BLACK, HPos::Center, VPos::Top)?;
        let counts = format!(
            "above the diagonal: model ({} samples); below: reference ({} rejection samples); \
             diagonal: 1-D marginals",
            thousands(data.hm.total()),
            thousands(data.hr.total()),
        );
        label(root, &counts, (mid, 46), 15, grey, HPos::Center, VPos::Top)?;
        let key = format!(
            "{PAIR_BINS} x {PAIR_BINS} bins, each joint over its range; titles: the pair's TV \
             (mean {:.3}, worst {:.3} at {}, in red); pooled coverage {:.1}%",
            summary.mean_tv,
            summary.worst_tv,
            pair_label(summary.worst_pair),
            100.0 * summary.coverage,
        );
        label(root, &key, (mid, 68), 15, grey, HPos::Center, VPos::Top)?;
        for r in 0..d {
            for c in 0..d {
                let worst = [r.min(c), r.max(c)] == summary.worst_pair;
                pair_cell(root, &layout, &data, (r, c), &tv, worst)?;
            }
        }
        range_labels(root, &layout, ranges)?;
        colour_bar(
            root,
            (left + grid + 34, top + layout.strip + layout.gap / 2),
            220,
        )
    })
}

/// Where the figure's cells are: the grid's corner, a cell's side, the gap between cells, the
/// title strip over each, its font size.
struct Layout {
    left: i32,
    top: i32,
    cell: i32,
    gap: i32,
    strip: i32,
    font: u32,
}

/// The histograms the figure shows.
struct PairData {
    hm: PairHistograms,
    hr: PairHistograms,
    m1: Vec<Vec<f64>>,
    r1: Vec<Vec<f64>>,
}

/// Text on `root`.
fn label(
    root: &Area,
    s: &str,
    at: (i32, i32),
    size: u32,
    colour: RGBColor,
    h: HPos,
    v: VPos,
) -> Result<()> {
    root.draw(&Text::new(
        s.to_string(),
        at,
        text_style(size, colour, h, v),
    ))
    .map_err(pe)
}

/// The cell at row `r`, column `c`: the 1-D marginals on the diagonal, the model's pair
/// histogram above it, the reference's below, titled with the pair's TV (`worst`: in red).
fn pair_cell(
    root: &Area,
    l: &Layout,
    data: &PairData,
    (r, c): (usize, usize),
    tv: &[f64],
    worst: bool,
) -> Result<()> {
    let x0 = l.left + c as i32 * l.cell + l.gap / 2;
    let y0 = l.top + r as i32 * l.cell + l.gap / 2;
    let (x1, y1) = (x0 + l.cell - l.gap, y0 + l.cell - l.gap);
    let img = [x0, y0 + l.strip, x1, y1];
    let frame = RGBColor(160, 160, 165);
    let title_at = (x0 + 2, y0 + l.strip / 2);
    if r == c {
        diagonal_cell(root, img, &data.m1[r], &data.r1[r])?;
        let tv1 = 0.5
            * data.m1[r]
                .iter()
                .zip(&data.r1[r])
                .map(|(a, b)| (a - b).abs())
                .sum::<f64>();
        let title = format!("q{}: 1-D TV {tv1:.3}", r + 1);
        label(
            root,
            &title,
            title_at,
            l.font,
            BLACK,
            HPos::Left,
            VPos::Center,
        )?;
        return root
            .draw(&Rectangle::new(
                [(img[0], img[1]), (img[2], img[3])],
                frame.stroke_width(1),
            ))
            .map_err(pe);
    }
    let d = data.m1.len();
    let p = pair_index(d, r.min(c), r.max(c));
    let (counts, total) = if r < c {
        (data.hm.counts(p), data.hm.total())
    } else {
        (data.hr.counts(p), data.hr.total())
    };
    let peak = |h: &PairHistograms| {
        h.counts(p).iter().copied().max().unwrap_or(0) as f64 / h.total().max(1) as f64
    };
    // The reference's peak: a small model sample's noisy highs clip instead of dimming both
    // cells.
    let vmax = if peak(&data.hr) > 0.0 {
        peak(&data.hr)
    } else {
        peak(&data.hm).max(1e-12)
    };
    heat_map(root, img, counts, total, vmax, r < c)?;
    let (border, width, colour) = if worst {
        (COLLIDING, 3, COLLIDING)
    } else {
        (frame, 1, BLACK)
    };
    root.draw(&Rectangle::new(
        [(img[0], img[1]), (img[2], img[3])],
        border.stroke_width(width),
    ))
    .map_err(pe)?;
    let who = if r < c { "model" } else { "ref." };
    let title = format!("{who}  TV {:.3}", tv[p]);
    label(
        root,
        &title,
        title_at,
        l.font,
        colour,
        HPos::Left,
        VPos::Center,
    )
}

/// A pair's histogram in the pixel rectangle `img`: bin `(a, b)` of the pair (joints `i < j`)
/// at column `b`, row `a` above the diagonal (`upper`), mirrored below it.
fn heat_map(
    root: &Area,
    img: [i32; 4],
    counts: &[u64],
    total: u64,
    vmax: f64,
    upper: bool,
) -> Result<()> {
    let (bw, bh) = (
        (img[2] - img[0]) as f64 / PAIR_BINS as f64,
        (img[3] - img[1]) as f64 / PAIR_BINS as f64,
    );
    root.draw(&Rectangle::new(
        [(img[0], img[1]), (img[2], img[3])],
        WHITE.filled(),
    ))
    .map_err(pe)?;
    for (k, &n) in counts.iter().enumerate().take(PAIR_BINS * PAIR_BINS) {
        if n == 0 {
            continue;
        }
        let (a, b) = (k / PAIR_BINS, k % PAIR_BINS);
        let (col, row) = if upper { (b, a) } else { (a, b) };
        let colour = viridis(n as f64 / total.max(1) as f64 / vmax);
        let px0 = img[0] + (col as f64 * bw).round() as i32;
        let px1 = img[0] + ((col + 1) as f64 * bw).round() as i32;
        let py1 = img[3] - (row as f64 * bh).round() as i32;
        let py0 = img[3] - ((row + 1) as f64 * bh).round() as i32;
        root.draw(&Rectangle::new([(px0, py0), (px1, py1)], colour.filled()))
            .map_err(pe)?;
    }
    Ok(())
}

/// Axis names and range ends: across under the last row, up left of the first column.
fn range_labels(root: &Area, l: &Layout, ranges: &[Range]) -> Result<()> {
    let grey = RGBColor(70, 70, 70);
    let d = ranges.len() as i32;
    let gy = l.top + d * l.cell;
    for (k, rg) in ranges.iter().enumerate() {
        let k = k as i32;
        let x0 = l.left + k * l.cell + l.gap / 2;
        let x1 = x0 + l.cell - l.gap;
        let (lo, hi) = (range_label(rg, false), range_label(rg, true));
        let name = format!("q{}", k + 1);
        label(root, &lo, (x0, gy + 2), 13, grey, HPos::Left, VPos::Top)?;
        label(root, &hi, (x1, gy + 2), 13, grey, HPos::Right, VPos::Top)?;
        label(
            root,
            &name,
            ((x0 + x1) / 2, gy + 24),
            18,
            BLACK,
            HPos::Center,
            VPos::Top,
        )?;
        let y0 = l.top + k * l.cell + l.gap / 2 + l.strip;
        let y1 = l.top + (k + 1) * l.cell - l.gap / 2;
        label(
            root,
            &hi,
            (l.left - 4, y0),
            13,
            grey,
            HPos::Right,
            VPos::Top,
        )?;
        label(
            root,
            &lo,
            (l.left - 4, y1),
            13,
            grey,
            HPos::Right,
            VPos::Bottom,
        )?;
        let at = (l.left - 46, (y0 + y1) / 2);
        label(root, &name, at, 18, BLACK, HPos::Right, VPos::Center)?;
    }
    Ok(())
}

/// The diagonal cell: the reference's 1-D marginal as grey bars, the model's as a blue step
/// line, on one scale.
pub(crate) fn diagonal_cell(
    root: &Area,
    img: [i32; 4],
    model: &[f64],
    reference: &[f64],
) -> Result<()> {
    let vmax = model
        .iter()
        .chain(reference)
        .copied()
        .fold(0.0, f64::max)
        .max(1e-12)
        * 1.1;
    let bw = (img[2] - img[0]) as f64 / PAIR_BINS as f64;
    let h = (img[3] - img[1]) as f64;
    let x = |k: usize| img[0] + (k as f64 * bw).round() as i32;
    let y = |v: f64| img[3] - (v / vmax * h).round() as i32;
    root.draw(&Rectangle::new(
        [(img[0], img[1]), (img[2], img[3])],
        WHITE.filled(),
    ))
    .map_err(pe)?;
    for (k, &v) in reference.iter().enumerate() {
        root.draw(&Rectangle::new(
            [(x(k) + 1, y(v)), (x(k + 1) - 1, img[3])],
            RGBColor(190, 190, 196).filled(),
        ))
        .map_err(pe)?;
    }
    let mut step = Vec::with_capacity(2 * PAIR_BINS + 2);
    step.push((x(0), img[3]));
    for (k, &v) in model.iter().enumerate() {
        step.push((x(k), y(v)));
        step.push((x(k + 1), y(v)));
    }
    step.push((x(PAIR_BINS), img[3]));
    root.draw(&PathElement::new(step, SAMPLE.stroke_width(2)))
        .map_err(pe)
}

/// The shared colour key: viridis from 0 to the pair's highest share, and white for empty.
pub(crate) fn colour_bar(root: &Area, (x, y): (i32, i32), height: i32) -> Result<()> {
    let w = 22;
    for k in 0..height {
        let t = 1.0 - k as f64 / (height - 1) as f64;
        root.draw(&Rectangle::new(
            [(x, y + k), (x + w, y + k + 1)],
            viridis(t).filled(),
        ))
        .map_err(pe)?;
    }
    let frame = RGBColor(120, 120, 125);
    root.draw(&Rectangle::new(
        [(x, y), (x + w, y + height)],
        frame.stroke_width(1),
    ))
    .map_err(pe)?;
    let style = |v: VPos| text_style(13, RGBColor(50, 50, 50), HPos::Left, v);
    let label = |s: &str, at: (i32, i32), v: VPos| {
        root.draw(&Text::new(s.to_string(), at, style(v)))
            .map_err(pe)
    };
    label("share:", (x, y - 22), VPos::Bottom)?;
    label("ref.'s", (x + w + 5, y), VPos::Top)?;
    label("peak", (x + w + 5, y + 15), VPos::Top)?;
    label("(model", (x + w + 5, y + 36), VPos::Top)?;
    label("clips)", (x + w + 5, y + 51), VPos::Top)?;
    label("0", (x + w + 5, y + height), VPos::Bottom)?;
    let ey = y + height + 18;
    root.draw(&Rectangle::new([(x, ey), (x + w, ey + 16)], WHITE.filled()))
        .map_err(pe)?;
    root.draw(&Rectangle::new(
        [(x, ey), (x + w, ey + 16)],
        frame.stroke_width(1),
    ))
    .map_err(pe)?;
    label("empty", (x + w + 5, ey + 8), VPos::Center)?;
    // The diagonal's key.
    let dy = ey + 44;
    root.draw(&Rectangle::new(
        [(x, dy), (x + w, dy + 14)],
        RGBColor(190, 190, 196).filled(),
    ))
    .map_err(pe)?;
    label("ref.", (x + w + 5, dy + 7), VPos::Center)?;
    root.draw(&PathElement::new(
        vec![(x, dy + 34), (x + w, dy + 34)],
        SAMPLE.stroke_width(2),
    ))
    .map_err(pe)?;
    label("model", (x + w + 5, dy + 34), VPos::Center)
}
