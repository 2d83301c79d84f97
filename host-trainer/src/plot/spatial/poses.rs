//! The pose figure: up to eight arm poses among the obstacles, from an oblique view chosen to
//! hide the fewest joints and from the top.

#![allow(clippy::wildcard_imports)]
use super::render::*;
use super::text::*;
use super::{Pose, Solid, Target};
use crate::plot::canvas::{Area, COLLIDING, OBSTACLE, pe, render_png};
use anyhow::Result;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// `path`: the arm drawn in 3-D among the obstacles, up to 8 of `poses` (at most 2 colliding
/// ones, in red; free ones in shades of blue), from two views side by side: an oblique view
/// at 25 degrees elevation and the top view. The oblique view's azimuth is the one of eight
/// (30 degrees off each axis, -60 preferred) that hides the fewest joints behind obstacles, so a
/// wall in front of the arm does not stand between it and the reader.
///
/// Links are drawn as their capsules (several to a link where the scene has them), joints
/// (the frame origins) as dots, spheres as shaded discs, boxes as translucent faces with their
/// edges; the oblique view shows the poses' shadows on a ground grid at the lowest height
/// anything reaches (or 0). Axes are in metres with equal aspect ratio.
///
/// With a `target`, its point is marked and, for a pose, its frame's axes drawn (x red, y
/// green, z blue), over everything else.
///
/// Errors on a drawing failure.
pub fn arm_poses(
    path: &Path,
    title: &str,
    poses: &[Pose],
    solids: &[Solid],
    target: Option<&Target>,
) -> Result<()> {
    let shown = choose_poses(poses);
    let mut world = World::new(&shown, solids);
    if let Some(t) = target {
        world.mark(t);
    }
    let (w, h) = (1600u32, 820u32);
    let (top, bottom) = (48u32, 44u32);
    render_png(path, (w, h), |root| {
        root.draw(&Text::new(
            title.to_string(),
            (w as i32 / 2, 12),
            text_style(24, BLACK, HPos::Center, VPos::Top),
        ))
        .map_err(pe)?;
        let body = root.margin(top, bottom, 0, 0);
        let (left, right) = body.split_horizontally(w / 2);
        let az = least_occluded_azimuth(&shown, solids);
        let views = [
            (
                &left,
                Camera::orbit(az, ELEVATION),
                format!("oblique view (azimuth {az}°, elevation {ELEVATION}°)"),
                false,
            ),
            (
                &right,
                Camera::orbit(-90.0, 90.0),
                "top view (looking down z)".to_string(),
                true,
            ),
        ];
        for (area, cam, caption, is_top) in views {
            area.draw(&Text::new(
                caption,
                (w as i32 / 4, 4),
                text_style(18, RGBColor(60, 60, 60), HPos::Center, VPos::Top),
            ))
            .map_err(pe)?;
            let panel = area.margin(30, 6, 8, 8);
            world.draw_view(&panel, cam, is_top)?;
        }
        let legend = root.margin(h - bottom, 0, 0, 0);
        world.draw_legend(&legend, poses)
    })
}

/// Elevation of the oblique view, degrees.
pub const ELEVATION: f64 = 25.0;
/// Azimuths the oblique view is chosen from, degrees, the preferred first: from the front
/// right of an arm facing +x, then round; each 30 degrees off an axis, so no wall or ground edge
/// is seen edge-on.
pub const AZIMUTHS: [f64; 8] = [-60.0, -30.0, -120.0, -150.0, 150.0, 120.0, 60.0, 30.0];

/// The azimuth of [`AZIMUTHS`] (at [`ELEVATION`]) from which the fewest of the poses' joints
/// and link midpoints are behind an obstacle; the first on ties.
pub fn least_occluded_azimuth(poses: &[(&Pose, RGBColor)], solids: &[Solid]) -> f64 {
    let probes: Vec<V3> = poses
        .iter()
        .flat_map(|(p, _)| {
            let pts: Vec<V3> = p.joints.iter().map(|&q| v3(q)).collect();
            let mids: Vec<V3> = p
                .capsules
                .iter()
                .map(|(a, b, _)| std::array::from_fn(|i| 0.5 * f64::from(a[i] + b[i])))
                .collect();
            pts.into_iter().chain(mids)
        })
        .collect();
    let hidden = |az: f64| {
        let toward = Camera::orbit(az, ELEVATION).toward;
        probes
            .iter()
            .filter(|&&p| solids.iter().any(|o| ray_hits(o, p, toward)))
            .count()
    };
    let mut best = (AZIMUTHS[0], hidden(AZIMUTHS[0]));
    for &az in &AZIMUTHS[1..] {
        let h = hidden(az);
        if h < best.1 {
            best = (az, h);
        }
    }
    best.0
}

/// Whether the ray from `p` along the unit direction `d` meets the solid (a point inside it
/// counts).
pub fn ray_hits(o: &Solid, p: V3, d: V3) -> bool {
    match *o {
        Solid::Sphere { center, radius } => {
            let (c, r) = (v3(center), radius as f64);
            let m: V3 = std::array::from_fn(|i| p[i] - c[i]);
            let (b, cc) = (dot(m, d), dot(m, m) - r * r);
            // Inside, or in front with the closest approach within the radius.
            cc <= 0.0 || (b < 0.0 && b * b - cc >= 0.0)
        }
        Solid::Box {
            center,
            half_extents,
        } => {
            // Slabs: the ray's parameter interval inside each axis' pair of planes.
            let (c, h) = (v3(center), v3(half_extents));
            let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
            for i in 0..3 {
                let (lo, hi) = (c[i] - h[i] - p[i], c[i] + h[i] - p[i]);
                if d[i].abs() < 1e-12 {
                    if lo > 0.0 || hi < 0.0 {
                        return false;
                    }
                } else {
                    let (a, b) = (lo / d[i], hi / d[i]);
                    t0 = t0.max(a.min(b));
                    t1 = t1.min(a.max(b));
                }
            }
            t0 <= t1
        }
    }
}

/// The poses drawn: up to [`MAX_COLLIDING`] colliding ones, then free ones up to
/// [`MAX_POSES`] in all, each with its colour.
pub fn choose_poses(poses: &[Pose]) -> Vec<(&Pose, RGBColor)> {
    let colliding = poses
        .iter()
        .filter(|p| p.colliding)
        .take(MAX_COLLIDING)
        .zip(COLLIDING_SHADES.iter().cycle());
    let n_hit = colliding.clone().count();
    let free = poses
        .iter()
        .filter(|p| !p.colliding)
        .take(MAX_POSES - n_hit)
        .zip(FREE_SHADES.iter().cycle());
    // Free poses first, so the colliding ones are not buried under them at equal depth.
    free.chain(colliding).map(|(p, &c)| (p, c)).collect()
}

/// Everything drawn in the pose figure, in world coordinates.
pub(crate) struct World {
    /// Links, joints and obstacles.
    pub(crate) prims: Vec<Prim>,
    /// Shadows of the links on the ground: `(a, b, radius, colour)`.
    pub(crate) shadows: Vec<(V3, V3, f64, RGBColor)>,
    /// Shadows of the obstacles on the ground, as polygons.
    pub(crate) footprints: Vec<Vec<V3>>,
    /// Points with the radius around them that must be in view.
    pub(crate) extent: Vec<(V3, f64)>,
    pub(crate) ground: Ground,
    /// The arm's base and the radius of the plate drawn round it.
    pub(crate) base: Option<(V3, f64)>,
    /// Counts for the legend.
    pub(crate) free_shown: usize,
    pub(crate) colliding_shown: usize,
    pub(crate) spheres: usize,
    pub(crate) boxes: usize,
}

impl World {
    pub(crate) fn new(poses: &[(&Pose, RGBColor)], solids: &[Solid]) -> Self {
        let mut prims = Vec::new();
        let mut extent: Vec<(V3, f64)> = vec![([0.0; 3], 0.0)];
        // The ground is at the lowest point or obstacle bottom, or 0 (capsules around the base
        // may poke through it).
        let mut floor = 0.0f64;
        for (pose, colour) in poses {
            for &(a, b, r) in &pose.capsules {
                let (a, b, r) = (v3(a), v3(b), f64::from(r));
                prims.push(Prim::Link {
                    a,
                    b,
                    r,
                    colour: *colour,
                });
                extent.push((a, r));
                extent.push((b, r));
                floor = floor.min(a[2]).min(b[2]);
            }
            let r = f64::from(pose.joint_radius());
            for &p in &pose.joints {
                let p = v3(p);
                prims.push(Prim::Joint { p, r });
                extent.push((p, r));
                floor = floor.min(p[2]);
            }
        }
        let (mut spheres, mut boxes) = (0, 0);
        for s in solids {
            match *s {
                Solid::Sphere { center, radius } => {
                    spheres += 1;
                    let (c, r) = (v3(center), radius as f64);
                    prims.push(Prim::Ball { c, r });
                    extent.push((c, r));
                    floor = floor.min(c[2] - r);
                }
                Solid::Box {
                    center,
                    half_extents,
                } => {
                    boxes += 1;
                    let (c, h) = (v3(center), v3(half_extents));
                    floor = floor.min(c[2] - h[2]);
                    for (corners, normal) in box_faces(c, h) {
                        prims.push(Prim::Face { corners, normal });
                    }
                    for sx in [-1.0, 1.0] {
                        for sy in [-1.0, 1.0] {
                            for sz in [-1.0, 1.0] {
                                let p = [c[0] + sx * h[0], c[1] + sy * h[1], c[2] + sz * h[2]];
                                extent.push((p, 0.0));
                            }
                        }
                    }
                }
            }
        }
        // The ground: every point's footprint, padded, on a grid of round numbers.
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let (z0, mut z1) = (floor, 0.0f64);
        for &(p, r) in &extent {
            x0 = x0.min(p[0] - r);
            x1 = x1.max(p[0] + r);
            y0 = y0.min(p[1] - r);
            y1 = y1.max(p[1] + r);
            z1 = z1.max(p[2] + r);
        }
        let span = (x1 - x0).max(y1 - y0).max(z1 - z0).max(0.1);
        let step = nice_step(span, 5.0);
        let pad = 0.04 * span;
        let ground = Ground {
            x: (
                ((x0 - pad) / step).floor() * step,
                ((x1 + pad) / step).ceil() * step,
            ),
            y: (
                ((y0 - pad) / step).floor() * step,
                ((y1 + pad) / step).ceil() * step,
            ),
            z: z0,
            top: (z1 / step).ceil().max(1.0) * step,
            step,
        };
        let flat = |p: [f32; 3]| [f64::from(p[0]), f64::from(p[1]), z0];
        let shadows = poses
            .iter()
            .flat_map(|(pose, colour)| {
                pose.capsules
                    .iter()
                    .map(|&(a, b, r)| (flat(a), flat(b), f64::from(r), *colour))
                    .collect::<Vec<_>>()
            })
            .collect();
        let colliding_shown = poses.iter().filter(|(p, _)| p.colliding).count();
        Self {
            prims,
            shadows,
            footprints: solids.iter().map(|o| footprint(o, z0)).collect(),
            extent,
            ground,
            base: poses.first().and_then(|(p, _)| {
                let r = p.capsules.first().map_or(0.05, |c| c.2);
                Some((v3(*p.joints.first()?), 1.8 * f64::from(r)))
            }),
            free_shown: poses.len() - colliding_shown,
            colliding_shown,
            spheres,
            boxes,
        }
    }

    /// Adds `target`'s marker, its axes a tenth of the ground's larger side long.
    pub(crate) fn mark(&mut self, target: &Target) {
        let g = &self.ground;
        let len = 0.1 * (g.x.1 - g.x.0).max(g.y.1 - g.y.0);
        let p = v3(target.point);
        self.prims.push(Prim::Target {
            p,
            axes: target.axes.map(|a| a.map(v3)),
            len,
        });
        self.extent.push((p, len));
    }

    /// Draws one view filling `panel`: the ground, shadows (oblique only), the solids and poses
    /// far to near, then the axes' ticks and labels.
    pub(crate) fn draw_view(&self, panel: &Area, cam: Camera, top_view: bool) -> Result<()> {
        let (w, h) = panel.dim_in_pixel();
        // Room for the tick labels: below and left of the top view's frame; all round the
        // oblique view's ground grid and z axis.
        let rect = if top_view {
            [70.0, 12.0, w as f64 - 12.0, h as f64 - 52.0]
        } else {
            [60.0, 30.0, w as f64 - 40.0, h as f64 - 50.0]
        };
        let g = &self.ground;
        let mut extent = self.extent.clone();
        extent.extend(g.corners().map(|p| (p, 0.0)));
        let c = z_corner(&cam, g);
        extent.push(([c[0], c[1], g.top], 0.0));
        let screen = Screen::fit(cam, &extent, rect);
        let big = screen.times(SS as f64);
        supersampled(panel, (w, h), |area| {
            self.draw_geometry(area, &big, !top_view)
        })?;
        self.draw_axes(panel, &screen, top_view)
    }

    pub(crate) fn draw_geometry(&self, area: &Area, s: &Screen, shadows: bool) -> Result<()> {
        let k = SS as f64;
        let g = &self.ground;
        let corners: Vec<(i32, i32)> = g.corners().iter().map(|&p| ip(s.px(p))).collect();
        area.draw(&Polygon::new(corners.clone(), GROUND.filled()))
            .map_err(pe)?;
        let line = |a: V3, b: V3, style: ShapeStyle| {
            area.draw(&PathElement::new(vec![ip(s.px(a)), ip(s.px(b))], style))
                .map_err(pe)
        };
        for x in ticks(g.x.0, g.x.1, g.step) {
            line([x, g.y.0, g.z], [x, g.y.1, g.z], GRID_LINE.stroke_width(SS))?;
        }
        for y in ticks(g.y.0, g.y.1, g.step) {
            line([g.x.0, y, g.z], [g.x.1, y, g.z], GRID_LINE.stroke_width(SS))?;
        }
        let mut frame = corners.clone();
        frame.push(corners[0]);
        area.draw(&PathElement::new(frame, AXIS.stroke_width(SS)))
            .map_err(pe)?;
        if let Some((c, r)) = self.base {
            let plate: Vec<(i32, i32)> = (0..48)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / 48.0;
                    ip(s.px([c[0] + r * a.cos(), c[1] + r * a.sin(), c[2]]))
                })
                .collect();
            area.draw(&Polygon::new(
                plate.clone(),
                RGBColor(150, 150, 158).filled(),
            ))
            .map_err(pe)?;
            let mut ring = plate.clone();
            ring.push(plate[0]);
            area.draw(&PathElement::new(
                ring,
                RGBColor(90, 90, 98).stroke_width(SS),
            ))
            .map_err(pe)?;
        }
        if shadows {
            // The z axis stands on the leftmost ground corner, behind everything.
            let c = z_corner(&s.cam, g);
            line(
                [c[0], c[1], g.z],
                [c[0], c[1], g.top],
                AXIS.stroke_width(SS),
            )?;
            for f in &self.footprints {
                let pts: Vec<(i32, i32)> = f.iter().map(|&p| ip(s.px(p))).collect();
                area.draw(&Polygon::new(pts, mix(SHADOW, WHITE, 0.55).filled()))
                    .map_err(pe)?;
            }
            for &(a, b, r, colour) in &self.shadows {
                let shade = mix(mix(SHADOW, colour, 0.1), WHITE, 0.55);
                let (pa, pb) = (s.px(a), s.px(b));
                capsule(area, pa, pb, 0.6 * r * s.scale, shade.filled())?;
            }
        }
        let mut order: Vec<(f64, &Prim)> = self
            .prims
            .iter()
            .map(|p| (prim_depth(p, &s.cam), p))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, p) in order {
            draw_prim(area, s, p, k)?;
        }
        Ok(())
    }

    pub(crate) fn draw_axes(&self, panel: &Area, s: &Screen, top_view: bool) -> Result<()> {
        let g = &self.ground;
        let z = g.z;
        let label = text_style(14, RGBColor(50, 50, 50), HPos::Left, VPos::Top);
        let title = text_style(16, BLACK, HPos::Left, VPos::Top);
        // Each horizontal axis is labelled along the ground edge nearer the bottom of the
        // picture (on a tie, the one further left), ticks pointing out of the ground.
        let mid_x = 0.5 * (g.x.0 + g.x.1);
        let mid_y = 0.5 * (g.y.0 + g.y.1);
        let y_edge = if s.px([mid_x, g.y.0, z]).1 >= s.px([mid_x, g.y.1, z]).1 - 1.0 {
            (g.y.0, -1.0)
        } else {
            (g.y.1, 1.0)
        };
        let (ax0, ax1) = (s.px([g.x.0, mid_y, z]), s.px([g.x.1, mid_y, z]));
        let x_edge = if (ax0.1 - ax1.1).abs() < 1.0 {
            if ax0.0 <= ax1.0 {
                (g.x.0, -1.0)
            } else {
                (g.x.1, 1.0)
            }
        } else if ax0.1 > ax1.1 {
            (g.x.0, -1.0)
        } else {
            (g.x.1, 1.0)
        };
        let axes = [
            (
                "x (m)",
                ticks(g.x.0, g.x.1, g.step)
                    .into_iter()
                    .map(|x| (x, [x, y_edge.0, z]))
                    .collect::<Vec<_>>(),
                [0.0, y_edge.1, 0.0],
                [mid_x, y_edge.0, z],
            ),
            (
                "y (m)",
                ticks(g.y.0, g.y.1, g.step)
                    .into_iter()
                    .map(|y| (y, [x_edge.0, y, z]))
                    .collect(),
                [x_edge.1, 0.0, 0.0],
                [x_edge.0, mid_y, z],
            ),
        ];
        for (name, marks, outward, middle) in axes {
            let dir = screen_dir(s, middle, outward);
            for (value, p) in marks {
                let at = s.px(p);
                let tip = (at.0 + 6.0 * dir.0, at.1 + 6.0 * dir.1);
                panel
                    .draw(&PathElement::new(
                        vec![ip(at), ip(tip)],
                        AXIS.stroke_width(1),
                    ))
                    .map_err(pe)?;
                let pos = (at.0 + 9.0 * dir.0, at.1 + 9.0 * dir.1);
                panel
                    .draw(&Text::new(
                        tick_label(value, g.step),
                        ip(pos),
                        label.pos(anchor(dir)),
                    ))
                    .map_err(pe)?;
            }
            let at = s.px(middle);
            let off = if dir.0.abs() > dir.1.abs() {
                52.0
            } else {
                30.0
            };
            let pos = (at.0 + off * dir.0, at.1 + off * dir.1);
            panel
                .draw(&Text::new(name, ip(pos), title.pos(anchor(dir))))
                .map_err(pe)?;
        }
        if !top_view {
            let c = z_corner(&s.cam, g);
            for zt in ticks(z, g.top, g.step) {
                let at = s.px([c[0], c[1], zt]);
                panel
                    .draw(&PathElement::new(
                        vec![ip(at), ip((at.0 - 6.0, at.1))],
                        AXIS.stroke_width(1),
                    ))
                    .map_err(pe)?;
                panel
                    .draw(&Text::new(
                        tick_label(zt, g.step),
                        ip((at.0 - 9.0, at.1)),
                        label.pos(Pos::new(HPos::Right, VPos::Center)),
                    ))
                    .map_err(pe)?;
            }
            let at = s.px([c[0], c[1], g.top]);
            panel
                .draw(&Text::new(
                    "z (m)",
                    ip((at.0, at.1 - 10.0)),
                    title.pos(Pos::new(HPos::Center, VPos::Bottom)),
                ))
                .map_err(pe)?;
        }
        Ok(())
    }

    /// The legend line: a swatch and a few words for each kind of thing drawn.
    pub(crate) fn draw_legend(&self, area: &Area, poses: &[Pose]) -> Result<()> {
        let (w, h) = area.dim_in_pixel();
        let y = h as i32 / 2;
        let style = text_style(15, RGBColor(40, 40, 40), HPos::Left, VPos::Center);
        let n_hit = poses.iter().filter(|p| p.colliding).count();
        let n_free = poses.len() - n_hit;
        let shown = |k: usize, n: usize, what: &str| {
            if k == n {
                format!("{n} {what} poses")
            } else {
                format!("{k} of {n} {what} poses")
            }
        };
        let mut items: Vec<(Swatch, String)> = Vec::new();
        if poses.is_empty() {
            items.push((Swatch::None, "no poses given".to_string()));
        }
        if n_free > 0 {
            items.push((
                Swatch::Link(FREE_SHADES[0]),
                shown(self.free_shown, n_free, "free"),
            ));
        }
        if n_hit > 0 {
            items.push((
                Swatch::Link(COLLIDING),
                shown(self.colliding_shown, n_hit, "colliding"),
            ));
        }
        if !poses.is_empty() {
            items.push((Swatch::Joint, "joints".to_string()));
        }
        // A marked target, and whether it has axes.
        let target = self.prims.iter().find_map(|p| match p {
            Prim::Target { axes, .. } => Some(axes.is_some()),
            _ => None,
        });
        match target {
            Some(true) => items.push((Swatch::Target, "target frame (x, y, z)".to_string())),
            Some(false) => items.push((Swatch::Target, "target point".to_string())),
            None => {}
        }
        if self.spheres > 0 {
            items.push((Swatch::Ball, plural(self.spheres, "sphere")));
        }
        if self.boxes > 0 {
            items.push((Swatch::Box, plural(self.boxes, "box")));
        }
        items.push((
            Swatch::Shadow,
            format!(
                "shadows on the ground (z = {} m)",
                tick_label(self.ground.z, self.ground.step / 10.0)
            ),
        ));
        if !poses.is_empty() {
            items.push((
                Swatch::None,
                "links drawn at their capsule radius".to_string(),
            ));
        }
        let widths: Vec<i32> = items
            .iter()
            .map(|(_, t)| {
                area.estimate_text_size(t, &style)
                    .map(|(tw, _)| tw as i32)
                    .unwrap_or(8 * t.len() as i32)
            })
            .collect();
        let gap = 28;
        let swatch = |kind: &Swatch| if matches!(kind, Swatch::None) { 0 } else { 34 };
        let total: i32 = items
            .iter()
            .zip(&widths)
            .map(|((kind, _), tw)| swatch(kind) + tw + gap)
            .sum::<i32>()
            - gap;
        let mut x = (w as i32 - total) / 2;
        for ((kind, text), tw) in items.iter().zip(widths) {
            kind.draw(area, (x, y))?;
            let sw = swatch(kind);
            area.draw(&Text::new(text.clone(), (x + sw, y), style.clone()))
                .map_err(pe)?;
            x += sw + tw + gap;
        }
        Ok(())
    }
}

/// What a legend entry's swatch shows.
pub(crate) enum Swatch {
    Link(RGBColor),
    Joint,
    Ball,
    Box,
    Shadow,
    Target,
    None,
}

impl Swatch {
    /// Draws the swatch in the 26 x 20 pixels right of `(x, y)` (`y` the middle).
    pub(crate) fn draw(&self, area: &Area, (x, y): (i32, i32)) -> Result<()> {
        let line = |colour: RGBColor, width: u32| {
            area.draw(&PathElement::new(
                vec![(x + 2, y), (x + 24, y)],
                colour.stroke_width(width),
            ))
            .map_err(pe)
        };
        match self {
            Self::Link(c) => {
                line(mix(*c, BLACK, 0.45), 9)?;
                line(*c, 7)
            }
            Self::Joint => area
                .draw(&Circle::new((x + 13, y), 5, RGBColor(35, 35, 40).filled()))
                .map_err(pe),
            Self::Ball => area
                .draw(&Circle::new((x + 13, y), 9, OBSTACLE.filled()))
                .map_err(pe),
            Self::Box => {
                let fill = mix(OBSTACLE, WHITE, 0.45);
                area.draw(&Rectangle::new(
                    [(x + 4, y - 8), (x + 22, y + 8)],
                    fill.filled(),
                ))
                .map_err(pe)?;
                area.draw(&Rectangle::new(
                    [(x + 4, y - 8), (x + 22, y + 8)],
                    mix(OBSTACLE, BLACK, 0.4).stroke_width(2),
                ))
                .map_err(pe)
            }
            Self::Shadow => line(mix(SHADOW, WHITE, 0.5), 6),
            Self::Target => {
                for (i, colour) in AXIS_COLOURS.iter().enumerate() {
                    let dx = 7 * i as i32;
                    area.draw(&PathElement::new(
                        vec![(x + 4 + dx, y + 6), (x + 8 + dx, y - 7)],
                        colour.stroke_width(3),
                    ))
                    .map_err(pe)?;
                }
                area.draw(&Circle::new((x + 5, y + 6), 4, BLACK.filled()))
                    .map_err(pe)
            }
            Self::None => Ok(()),
        }
    }
}
