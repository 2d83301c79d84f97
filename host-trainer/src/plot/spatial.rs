//! Figures for spatial arms: poses drawn in 3-D among the obstacles from two orthographic views,
//! and the joint-pair marginals of the model's samples against the reference's.
//!
//! The inputs are plain data ([`Solid`], [`Pose`]) so the figures do not depend on how the core
//! represents a spatial scene. The 3-D drawing is orthographic with painter's order (far to
//! near), rendered at twice the resolution and averaged down so edges are smooth; text is drawn
//! afterwards at full resolution.

use super::canvas::{Area, COLLIDING, FONT, OBSTACLE, SAMPLE, pe, render_png};
use crate::pairs::{PAIR_BINS, PairHistograms, Range, pair_index, pair_label, summarize};
use anyhow::{Result, anyhow, ensure};
use plotters::element::BitMapElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// An obstacle of a spatial scene, in metres.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Solid {
    /// A ball.
    Sphere {
        /// Centre.
        center: [f32; 3],
        /// Radius.
        radius: f32,
    },
    /// An axis-aligned box.
    Box {
        /// Centre.
        center: [f32; 3],
        /// Half the side along each axis.
        half_extents: [f32; 3],
    },
}

/// One arm pose: the capsule chain's points (base, frame origins..., tool) and whether it
/// collides.
pub(crate) struct Pose {
    /// The chain's points, in metres; link `i` runs from `points[i]` to `points[i + 1]`.
    pub points: Vec<[f32; 3]>,
    /// Whether the pose collides (drawn in red).
    pub colliding: bool,
}

/// Most poses [`arm_poses`] draws, and most of them colliding ones.
const MAX_POSES: usize = 8;
const MAX_COLLIDING: usize = 2;

/// Supersampling factor of the 3-D layer.
const SS: u32 = 2;

/// Shades of the free poses, so overlapping arms can be told apart.
const FREE_SHADES: [RGBColor; 6] = [
    SAMPLE,
    RGBColor(90, 160, 235),
    RGBColor(20, 55, 130),
    RGBColor(40, 140, 190),
    RGBColor(120, 120, 225),
    RGBColor(60, 105, 165),
];
const COLLIDING_SHADES: [RGBColor; 2] = [COLLIDING, RGBColor(160, 20, 70)];

const GROUND: RGBColor = RGBColor(246, 246, 248);
const GRID_LINE: RGBColor = RGBColor(218, 218, 224);
const SHADOW: RGBColor = RGBColor(150, 150, 160);
const AXIS: RGBColor = RGBColor(110, 110, 118);

/// `path`: the arm drawn in 3-D among the obstacles, up to 8 of `poses` (at most 2 colliding
/// ones, in red; free ones in shades of blue), from two views side by side: an oblique view
/// at 25 degrees elevation and the top view. The oblique view's azimuth is the one of eight
/// (30 degrees off each axis, -60 preferred) that hides the fewest joints behind obstacles, so a
/// wall in front of the arm does not stand between it and the reader.
///
/// Links are drawn as their capsules (link `i`, from `points[i]` to `points[i + 1]`, of radius
/// `radii[i]`), joints as dots, spheres as shaded discs, boxes as translucent faces with their
/// edges; the oblique view shows the poses' shadows on a ground grid at the lowest height
/// anything reaches (or 0). Axes are in metres with equal aspect ratio.
///
/// Errors when a pose's point count is not `radii.len() + 1`, or on a drawing failure.
pub(crate) fn arm_poses(
    path: &Path,
    title: &str,
    poses: &[Pose],
    radii: &[f32],
    solids: &[Solid],
) -> Result<()> {
    if let Some(p) = poses.iter().find(|p| p.points.len() != radii.len() + 1) {
        return Err(anyhow!(
            "a pose has {} points for {} link radii (want one more point than links)",
            p.points.len(),
            radii.len()
        ));
    }
    let shown = choose_poses(poses);
    let world = World::new(&shown, radii, solids);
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
const ELEVATION: f64 = 25.0;
/// Azimuths the oblique view is chosen from, degrees, the preferred first: from the front
/// right of an arm facing +x, then round; each 30 degrees off an axis, so no wall or ground edge
/// is seen edge-on.
const AZIMUTHS: [f64; 8] = [-60.0, -30.0, -120.0, -150.0, 150.0, 120.0, 60.0, 30.0];

/// The azimuth of [`AZIMUTHS`] (at [`ELEVATION`]) from which the fewest of the poses' joints
/// and link midpoints are behind an obstacle; the first on ties.
fn least_occluded_azimuth(poses: &[(&Pose, RGBColor)], solids: &[Solid]) -> f64 {
    let probes: Vec<V3> = poses
        .iter()
        .flat_map(|(p, _)| {
            let pts: Vec<V3> = p.points.iter().map(|&q| v3(q)).collect();
            let mids: Vec<V3> = pts
                .windows(2)
                .map(|s| std::array::from_fn(|i| 0.5 * (s[0][i] + s[1][i])))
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
fn ray_hits(o: &Solid, p: V3, d: V3) -> bool {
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
fn choose_poses(poses: &[Pose]) -> Vec<(&Pose, RGBColor)> {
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

type V3 = [f64; 3];

fn v3(p: [f32; 3]) -> V3 {
    [p[0] as f64, p[1] as f64, p[2] as f64]
}

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// An orthographic camera: the screen's right and up directions and the direction towards the
/// viewer (larger depth is nearer).
#[derive(Clone, Copy, Debug)]
struct Camera {
    right: V3,
    up: V3,
    toward: V3,
}

impl Camera {
    /// Looking at the scene from azimuth `az` (from +x towards +y) and elevation `el`, degrees.
    fn orbit(az: f64, el: f64) -> Self {
        let (a, e) = (az.to_radians(), el.to_radians());
        let toward = [e.cos() * a.cos(), e.cos() * a.sin(), e.sin()];
        let right = [-a.sin(), a.cos(), 0.0];
        Self {
            right,
            up: cross(toward, right),
            toward,
        }
    }

    fn depth(&self, p: V3) -> f64 {
        dot(p, self.toward)
    }
}

/// World to pixel: `x = ox + u * scale`, `y = oy - v * scale` for the screen coordinates
/// `(u, v)` of a point.
#[derive(Clone, Copy, Debug)]
struct Screen {
    cam: Camera,
    scale: f64,
    ox: f64,
    oy: f64,
}

impl Screen {
    /// The screen that fits every `(point, radius)` into the pixel rectangle `rect`
    /// (`x0, y0, x1, y1`), centred.
    fn fit(cam: Camera, extent: &[(V3, f64)], rect: [f64; 4]) -> Self {
        let (mut u0, mut u1, mut v0, mut v1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(p, r) in extent {
            let (u, v) = (dot(p, cam.right), dot(p, cam.up));
            u0 = u0.min(u - r);
            u1 = u1.max(u + r);
            v0 = v0.min(v - r);
            v1 = v1.max(v + r);
        }
        let (w, h) = (rect[2] - rect[0], rect[3] - rect[1]);
        let scale = (w / (u1 - u0).max(1e-9)).min(h / (v1 - v0).max(1e-9));
        let (cx, cy) = (0.5 * (rect[0] + rect[2]), 0.5 * (rect[1] + rect[3]));
        Self {
            cam,
            scale,
            ox: cx - 0.5 * (u0 + u1) * scale,
            oy: cy + 0.5 * (v0 + v1) * scale,
        }
    }

    fn px(&self, p: V3) -> (f64, f64) {
        (
            self.ox + dot(p, self.cam.right) * self.scale,
            self.oy - dot(p, self.cam.up) * self.scale,
        )
    }

    /// The same screen `k` times larger (for the supersampled layer).
    fn times(&self, k: f64) -> Self {
        Self {
            scale: self.scale * k,
            ox: self.ox * k,
            oy: self.oy * k,
            ..*self
        }
    }
}

fn ip((x, y): (f64, f64)) -> (i32, i32) {
    (x.round() as i32, y.round() as i32)
}

/// The colour `t` of the way from `a` to `b`.
fn mix(a: RGBColor, b: RGBColor, t: f64) -> RGBColor {
    let m = |x: u8, y: u8| {
        (x as f64 + (y as f64 - x as f64) * t)
            .round()
            .clamp(0.0, 255.0) as u8
    };
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

fn text_style(size: u32, colour: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle {
        font: (FONT, size).into_font(),
        color: colour.to_backend_color(),
        pos: Pos::new(h, v),
    }
}

/// One thing drawn in the 3-D layer, in painter's order by `depth`.
enum Prim {
    Link {
        a: V3,
        b: V3,
        r: f64,
        colour: RGBColor,
    },
    Joint {
        p: V3,
        r: f64,
    },
    Ball {
        c: V3,
        r: f64,
    },
    Face {
        corners: [V3; 4],
        normal: V3,
    },
}

/// The ground grid: `x` and `y` ranges (multiples of `step`), its height and the top of the
/// z axis.
struct Ground {
    x: (f64, f64),
    y: (f64, f64),
    z: f64,
    top: f64,
    step: f64,
}

impl Ground {
    fn corners(&self) -> [V3; 4] {
        let z = self.z;
        [
            [self.x.0, self.y.0, z],
            [self.x.1, self.y.0, z],
            [self.x.1, self.y.1, z],
            [self.x.0, self.y.1, z],
        ]
    }
}

/// A tick step of 1, 2, 2.5 or 5 times a power of ten giving about `n` intervals over `span`.
fn nice_step(span: f64, n: f64) -> f64 {
    let raw = (span / n).max(1e-9);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= raw * 0.999)
        .unwrap_or(10.0 * p)
}

/// Multiples of `step` in `[lo, hi]`.
fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn tick_label(x: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else if (step * 10.0 - (step * 10.0).round()).abs() < 1e-9 {
        1
    } else {
        2
    };
    // Avoid "-0.0".
    let x = if x.abs() < step * 1e-6 { 0.0 } else { x };
    format!("{x:.decimals$}")
}

/// Everything drawn in the pose figure, in world coordinates.
struct World {
    /// Links, joints and obstacles.
    prims: Vec<Prim>,
    /// Shadows of the links on the ground: `(a, b, radius, colour)`.
    shadows: Vec<(V3, V3, f64, RGBColor)>,
    /// Shadows of the obstacles on the ground, as polygons.
    footprints: Vec<Vec<V3>>,
    /// Points with the radius around them that must be in view.
    extent: Vec<(V3, f64)>,
    ground: Ground,
    /// The arm's base and the radius of the plate drawn round it.
    base: Option<(V3, f64)>,
    /// Counts for the legend.
    free_shown: usize,
    colliding_shown: usize,
    spheres: usize,
    boxes: usize,
}

impl World {
    fn new(poses: &[(&Pose, RGBColor)], radii: &[f32], solids: &[Solid]) -> Self {
        let mut prims = Vec::new();
        let mut extent: Vec<(V3, f64)> = vec![([0.0; 3], 0.0)];
        // The ground is at the lowest point or obstacle bottom, or 0 (capsules around the base
        // may poke through it).
        let mut floor = 0.0f64;
        for (pose, colour) in poses {
            let pts: Vec<V3> = pose.points.iter().map(|&p| v3(p)).collect();
            for (k, seg) in pts.windows(2).enumerate() {
                let r = radii[k] as f64;
                prims.push(Prim::Link {
                    a: seg[0],
                    b: seg[1],
                    r,
                    colour: *colour,
                });
            }
            for (k, &p) in pts.iter().enumerate() {
                let r = radii[k.min(radii.len().saturating_sub(1))] as f64;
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
        let shadows = poses
            .iter()
            .flat_map(|(pose, colour)| {
                pose.points
                    .windows(2)
                    .zip(radii)
                    .map(|(s, &r)| {
                        let flat = |p: [f32; 3]| [p[0] as f64, p[1] as f64, z0];
                        (flat(s[0]), flat(s[1]), r as f64, *colour)
                    })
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
            base: poses.first().map(|(p, _)| {
                (
                    v3(p.points[0]),
                    1.8 * radii.first().copied().unwrap_or(0.05) as f64,
                )
            }),
            free_shown: poses.len() - colliding_shown,
            colliding_shown,
            spheres,
            boxes,
        }
    }

    /// Draws one view filling `panel`: the ground, shadows (oblique only), the solids and poses
    /// far to near, then the axes' ticks and labels.
    fn draw_view(&self, panel: &Area, cam: Camera, top_view: bool) -> Result<()> {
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

    fn draw_geometry(&self, area: &Area, s: &Screen, shadows: bool) -> Result<()> {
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

    fn draw_axes(&self, panel: &Area, s: &Screen, top_view: bool) -> Result<()> {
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
    fn draw_legend(&self, area: &Area, poses: &[Pose]) -> Result<()> {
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

fn plural(n: usize, what: &str) -> String {
    match (n, what) {
        (1, _) => format!("1 {what}"),
        (_, "box") => format!("{n} boxes"),
        _ => format!("{n} {what}s"),
    }
}

/// The shadow of an obstacle straight down on the ground at height `z`.
fn footprint(o: &Solid, z: f64) -> Vec<V3> {
    match *o {
        Solid::Sphere { center, radius } => {
            let (c, r) = (v3(center), radius as f64);
            (0..48)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / 48.0;
                    [c[0] + r * a.cos(), c[1] + r * a.sin(), z]
                })
                .collect()
        }
        Solid::Box {
            center,
            half_extents,
        } => {
            let (c, h) = (v3(center), v3(half_extents));
            [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .into_iter()
                .map(|(sx, sy)| [c[0] + sx * h[0], c[1] + sy * h[1], z])
                .collect()
        }
    }
}

/// The ground corner the z axis stands on: the leftmost one on screen.
fn z_corner(cam: &Camera, g: &Ground) -> V3 {
    g.corners()
        .into_iter()
        .min_by(|&a, &b| dot(a, cam.right).total_cmp(&dot(b, cam.right)))
        .unwrap_or([0.0; 3])
}

/// The unit screen direction of the world direction `dir` at `at`.
fn screen_dir(s: &Screen, at: V3, dir: V3) -> (f64, f64) {
    let a = s.px(at);
    let b = s.px(add(at, dir));
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let n = dx.hypot(dy).max(1e-12);
    (dx / n, dy / n)
}

/// A text anchor on the side of the text facing `-dir`, so text at `point + offset * dir`
/// stays clear of the point.
fn anchor(dir: (f64, f64)) -> Pos {
    if dir.0.abs() > 2.0 * dir.1.abs() {
        let h = if dir.0 < 0.0 { HPos::Right } else { HPos::Left };
        Pos::new(h, VPos::Center)
    } else {
        let h = if dir.0 < -0.3 {
            HPos::Right
        } else if dir.0 > 0.3 {
            HPos::Left
        } else {
            HPos::Center
        };
        let v = if dir.1 < 0.0 { VPos::Bottom } else { VPos::Top };
        Pos::new(h, v)
    }
}

/// The six faces of the box at `c` with half extents `h`: corners in order round the face, and
/// its outward normal.
fn box_faces(c: V3, h: V3) -> Vec<([V3; 4], V3)> {
    let mut out = Vec::with_capacity(6);
    for axis in 0..3 {
        let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
        for sign in [-1.0, 1.0] {
            let corner = |sa: f64, sb: f64| {
                let mut p = c;
                p[axis] += sign * h[axis];
                p[a] += sa * h[a];
                p[b] += sb * h[b];
                p
            };
            let mut normal = [0.0; 3];
            normal[axis] = sign;
            out.push((
                [
                    corner(-1.0, -1.0),
                    corner(1.0, -1.0),
                    corner(1.0, 1.0),
                    corner(-1.0, 1.0),
                ],
                normal,
            ));
        }
    }
    out
}

fn prim_depth(p: &Prim, cam: &Camera) -> f64 {
    match *p {
        Prim::Link { a, b, .. } => cam.depth([
            0.5 * (a[0] + b[0]),
            0.5 * (a[1] + b[1]),
            0.5 * (a[2] + b[2]),
        ]),
        // A joint after the links meeting at it.
        Prim::Joint { p, r } => cam.depth(p) + r,
        Prim::Ball { c, .. } => cam.depth(c),
        Prim::Face { corners, .. } => corners.iter().map(|&q| cam.depth(q)).sum::<f64>() / 4.0,
    }
}

/// Direction of the light, screen coordinates (up and to the left, towards the viewer).
const LIGHT: V3 = [-0.4, 0.55, 0.73];

fn draw_prim(area: &Area, s: &Screen, p: &Prim, k: f64) -> Result<()> {
    match *p {
        Prim::Link { a, b, r, colour } => {
            let (pa, pb) = (s.px(a), s.px(b));
            let rp = r * s.scale;
            let edge = mix(colour, BLACK, 0.45);
            capsule(area, pa, pb, rp + 1.2 * k, edge.filled())?;
            capsule(area, pa, pb, rp, colour.filled())?;
            // A highlight along the lit side of the tube.
            let (dx, dy) = (pb.0 - pa.0, pb.1 - pa.1);
            let len = dx.hypot(dy);
            let (nx, ny) = if len > 1e-9 {
                (-dy / len, dx / len)
            } else {
                (0.0, -1.0)
            };
            let sign = if nx * LIGHT[0] - ny * LIGHT[1] >= 0.0 {
                1.0
            } else {
                -1.0
            };
            let o = (sign * nx * 0.4 * rp, sign * ny * 0.4 * rp);
            let light = mix(colour, WHITE, 0.45);
            capsule(
                area,
                (pa.0 + o.0, pa.1 + o.1),
                (pb.0 + o.0, pb.1 + o.1),
                0.3 * rp,
                light.mix(0.8).filled(),
            )
        }
        Prim::Joint { p, r } => {
            let c = ip(s.px(p));
            let rp = (0.45 * r * s.scale).max(2.5 * k);
            disc(area, c, rp + k, WHITE.filled())?;
            disc(area, c, rp, RGBColor(35, 35, 40).filled())
        }
        Prim::Ball { c, r } => {
            let centre = s.px(c);
            let rp = r * s.scale;
            let dark = mix(OBSTACLE, BLACK, 0.35);
            disc(area, ip(centre), rp + 1.2 * k, dark.filled())?;
            // Concentric discs drifting towards the light: a shaded ball.
            let steps = 12;
            for i in 0..steps {
                let t = i as f64 / steps as f64;
                let shrink = 1.0 - 0.8 * t;
                let off = (LIGHT[0] * rp * 0.45 * t, -LIGHT[1] * rp * 0.45 * t);
                let colour = mix(mix(OBSTACLE, BLACK, 0.15), WHITE, 0.6 * t * t);
                disc(
                    area,
                    ip((centre.0 + off.0, centre.1 + off.1)),
                    rp * shrink,
                    colour.filled(),
                )?;
            }
            Ok(())
        }
        Prim::Face { corners, normal } => {
            let pts: Vec<(i32, i32)> = corners.iter().map(|&q| ip(s.px(q))).collect();
            let facing = dot(normal, s.cam.toward);
            // Lambert shading against a light from above, front-left.
            let lit = 0.55
                + 0.45
                    * dot(
                        normal,
                        [
                            LIGHT[0] * s.cam.right[0] + LIGHT[1] * s.cam.up[0],
                            LIGHT[0] * s.cam.right[1] + LIGHT[1] * s.cam.up[1],
                            LIGHT[0] * s.cam.right[2] + LIGHT[1] * s.cam.up[2],
                        ],
                    )
                    .max(0.0);
            let fill = mix(mix(OBSTACLE, WHITE, 0.35), BLACK, 0.25 * (1.0 - lit));
            let (alpha, edge, width) = if facing > 1e-9 {
                (0.3, mix(OBSTACLE, BLACK, 0.4), 2.0)
            } else {
                (0.15, mix(OBSTACLE, WHITE, 0.3), 1.0)
            };
            area.draw(&Polygon::new(pts.clone(), fill.mix(alpha).filled()))
                .map_err(pe)?;
            let mut ring = pts.clone();
            ring.push(pts[0]);
            area.draw(&PathElement::new(
                ring,
                edge.stroke_width((width * k).round() as u32),
            ))
            .map_err(pe)
        }
    }
}

fn disc(area: &Area, c: (i32, i32), r: f64, style: ShapeStyle) -> Result<()> {
    area.draw(&Circle::new(c, r.round().max(1.0) as u32, style))
        .map_err(pe)
}

/// The 2-D capsule from `a` to `b` of radius `r`, pixels.
fn capsule(area: &Area, a: (f64, f64), b: (f64, f64), r: f64, style: ShapeStyle) -> Result<()> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = dx.hypot(dy);
    if len > 0.5 {
        let (nx, ny) = (-dy / len * r, dx / len * r);
        let quad = vec![
            ip((a.0 + nx, a.1 + ny)),
            ip((b.0 + nx, b.1 + ny)),
            ip((b.0 - nx, b.1 - ny)),
            ip((a.0 - nx, a.1 - ny)),
        ];
        area.draw(&Polygon::new(quad, style)).map_err(pe)?;
        disc(area, ip(b), r, style)?;
    }
    disc(area, ip(a), r, style)
}

/// Draws through `draw` at [`SS`] times the resolution of `area` (`size` pixels), white
/// background, then averages it down onto `area`.
fn supersampled(
    area: &Area,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> Result<()>,
) -> Result<()> {
    let (w, h) = size;
    let (bw, bh) = (w * SS, h * SS);
    let mut big = vec![255u8; (bw * bh * 3) as usize];
    {
        let layer = BitMapBackend::with_buffer(&mut big, (bw, bh)).into_drawing_area();
        draw(&layer)?;
        layer.present().map_err(pe)?;
    }
    let (ss, bw) = (SS as usize, bw as usize);
    let mut small = vec![0u8; (w * h * 3) as usize];
    for y in 0..h as usize {
        for x in 0..w as usize {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..ss {
                    for dx in 0..ss {
                        sum += big[((y * ss + dy) * bw + x * ss + dx) * 3 + c] as u32;
                    }
                }
                small[(y * w as usize + x) * 3 + c] = (sum / (ss * ss) as u32) as u8;
            }
        }
    }
    let element = BitMapElement::with_owned_buffer((0, 0), (w, h), small)
        .ok_or_else(|| anyhow!("drawing failed: layer buffer of the wrong size"))?;
    area.draw(&element).map_err(pe)
}

/// What a legend entry's swatch shows.
enum Swatch {
    Link(RGBColor),
    Joint,
    Ball,
    Box,
    Shadow,
    None,
}

impl Swatch {
    /// Draws the swatch in the 26 x 20 pixels right of `(x, y)` (`y` the middle).
    fn draw(&self, area: &Area, (x, y): (i32, i32)) -> Result<()> {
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
            Self::None => Ok(()),
        }
    }
}

/// The viridis colour map at `t` in [0, 1] (nine anchors, linear between).
fn viridis(t: f64) -> RGBColor {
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
fn marginals(flat: &[f32], d: usize, ranges: &[Range]) -> Vec<Vec<f64>> {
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

fn range_label(r: &Range, hi: bool) -> String {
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
pub(crate) fn pair_marginals(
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
    let hm = PairHistograms::of(samples, d, ranges);
    let hr = PairHistograms::of(reference, d, ranges);
    let tv = hm.tv_per_pair(&hr);
    let summary = summarize(&hm, &hr);
    let (m1, r1) = (
        marginals(samples, d, ranges),
        marginals(reference, d, ranges),
    );

    let side = 1400u32.max(175 * d as u32 + 200);
    let (left, right, top, bottom) = (78i32, 120i32, 112i32, 70i32);
    let grid = (side as i32 - left - right).min(side as i32 - top - bottom);
    let cell = grid / d as i32;
    let gap = 8;
    let strip = if cell >= 120 { 20 } else { 16 };
    let font = if cell >= 120 { 14 } else { 12 };
    render_png(path, (side, side), |root| {
        let t = |s: &str, at: (i32, i32), size: u32, colour: RGBColor, h: HPos, v: VPos| {
            root.draw(&Text::new(
                s.to_string(),
                at,
                text_style(size, colour, h, v),
            ))
            .map_err(pe)
        };
        let grey = RGBColor(70, 70, 70);
        t(
            title,
            (side as i32 / 2, 12),
            24,
            BLACK,
            HPos::Center,
            VPos::Top,
        )?;
        t(
            &format!(
                "above the diagonal: model ({} samples); below: reference ({} rejection samples); \
                 diagonal: 1-D marginals",
                thousands(hm.total()),
                thousands(hr.total()),
            ),
            (side as i32 / 2, 46),
            15,
            grey,
            HPos::Center,
            VPos::Top,
        )?;
        t(
            &format!(
                "{PAIR_BINS} x {PAIR_BINS} bins, each joint over its range; titles: the pair's TV \
                 (mean {:.3}, worst {:.3} at {}, in red); pooled coverage {:.1}%",
                summary.mean_tv,
                summary.worst_tv,
                pair_label(summary.worst_pair),
                100.0 * summary.coverage,
            ),
            (side as i32 / 2, 68),
            15,
            grey,
            HPos::Center,
            VPos::Top,
        )?;
        for r in 0..d {
            for c in 0..d {
                let x0 = left + c as i32 * cell + gap / 2;
                let y0 = top + r as i32 * cell + gap / 2;
                let (x1, y1) = (x0 + cell - gap, y0 + cell - gap);
                let img = [x0, y0 + strip, x1, y1];
                let frame = RGBColor(160, 160, 165);
                if r == c {
                    diagonal_cell(root, img, &m1[r], &r1[r])?;
                    let tv1 = 0.5
                        * m1[r]
                            .iter()
                            .zip(&r1[r])
                            .map(|(a, b)| (a - b).abs())
                            .sum::<f64>();
                    t(
                        &format!("q{}: 1-D TV {tv1:.3}", r + 1),
                        (x0 + 2, y0 + strip / 2),
                        font,
                        BLACK,
                        HPos::Left,
                        VPos::Center,
                    )?;
                    root.draw(&Rectangle::new(
                        [(img[0], img[1]), (img[2], img[3])],
                        frame.stroke_width(1),
                    ))
                    .map_err(pe)?;
                    continue;
                }
                let (i, j) = (r.min(c), r.max(c));
                let p = pair_index(d, i, j);
                let (counts, total) = if r < c {
                    (hm.counts(p), hm.total())
                } else {
                    (hr.counts(p), hr.total())
                };
                let peak = |h: &PairHistograms| {
                    h.counts(p).iter().copied().max().unwrap_or(0) as f64 / h.total().max(1) as f64
                };
                // The reference's peak: a small model sample's noisy highs clip instead of
                // dimming both cells.
                let vmax = if peak(&hr) > 0.0 {
                    peak(&hr)
                } else {
                    peak(&hm).max(1e-12)
                };
                // Cell (a, b) of the pair: a bins joint i, b joint j. Across is joint c.
                let (bw, bh) = (
                    (img[2] - img[0]) as f64 / PAIR_BINS as f64,
                    (img[3] - img[1]) as f64 / PAIR_BINS as f64,
                );
                let rects = (0..PAIR_BINS * PAIR_BINS).filter_map(|k| {
                    let (a, b) = (k / PAIR_BINS, k % PAIR_BINS);
                    let n = counts[k];
                    if n == 0 {
                        return None;
                    }
                    let (col, row) = if r < c { (b, a) } else { (a, b) };
                    let colour = viridis(n as f64 / total.max(1) as f64 / vmax);
                    let px0 = img[0] + (col as f64 * bw).round() as i32;
                    let px1 = img[0] + ((col + 1) as f64 * bw).round() as i32;
                    let py1 = img[3] - (row as f64 * bh).round() as i32;
                    let py0 = img[3] - ((row + 1) as f64 * bh).round() as i32;
                    Some(Rectangle::new([(px0, py0), (px1, py1)], colour.filled()))
                });
                root.draw(&Rectangle::new(
                    [(img[0], img[1]), (img[2], img[3])],
                    WHITE.filled(),
                ))
                .map_err(pe)?;
                for rect in rects {
                    root.draw(&rect).map_err(pe)?;
                }
                let worst = [i, j] == summary.worst_pair;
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
                t(
                    &format!("{who}  TV {:.3}", tv[p]),
                    (x0 + 2, y0 + strip / 2),
                    font,
                    colour,
                    HPos::Left,
                    VPos::Center,
                )?;
            }
        }
        // Axis names and range ends: across under the last row, up left of the first column.
        let gy = top + d as i32 * cell;
        for (k, rg) in ranges.iter().enumerate() {
            let x0 = left + k as i32 * cell + gap / 2;
            let x1 = x0 + cell - gap;
            t(
                &range_label(rg, false),
                (x0, gy + 2),
                13,
                grey,
                HPos::Left,
                VPos::Top,
            )?;
            t(
                &range_label(rg, true),
                (x1, gy + 2),
                13,
                grey,
                HPos::Right,
                VPos::Top,
            )?;
            t(
                &format!("q{}", k + 1),
                ((x0 + x1) / 2, gy + 24),
                18,
                BLACK,
                HPos::Center,
                VPos::Top,
            )?;
            let y0 = top + k as i32 * cell + gap / 2 + strip;
            let y1 = top + (k as i32 + 1) * cell - gap / 2;
            t(
                &range_label(rg, true),
                (left - 4, y0),
                13,
                grey,
                HPos::Right,
                VPos::Top,
            )?;
            t(
                &range_label(rg, false),
                (left - 4, y1),
                13,
                grey,
                HPos::Right,
                VPos::Bottom,
            )?;
            t(
                &format!("q{}", k + 1),
                (left - 46, (y0 + y1) / 2),
                18,
                BLACK,
                HPos::Right,
                VPos::Center,
            )?;
        }
        colour_bar(root, (left + grid + 34, top + strip + gap / 2), 220)
    })
}

/// The diagonal cell: the reference's 1-D marginal as grey bars, the model's as a blue step
/// line, on one scale.
fn diagonal_cell(root: &Area, img: [i32; 4], model: &[f64], reference: &[f64]) -> Result<()> {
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
fn colour_bar(root: &Area, (x, y): (i32, i32), height: i32) -> Result<()> {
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

/// `12345` as `"12,345"`.
fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::with_capacity(s.len() + s.len() / 3);
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use armflow_core::rng::{Prng, SeedableRng, normal_pair, uniform};
    use std::f32::consts::PI;

    /// A made-up 6-joint arm: yaw, pitch, pitch, roll, pitch, roll, with capsule links.
    const OFFSETS: [[f32; 3]; 6] = [
        [0.0, 0.0, 0.16],
        [0.0, 0.0, 0.42],
        [0.0, 0.0, 0.38],
        [0.0, 0.0, 0.10],
        [0.0, 0.0, 0.10],
        [0.0, 0.0, 0.08],
    ];
    const AXES: [usize; 6] = [2, 1, 1, 2, 1, 2];
    const RADII: [f32; 6] = [0.07, 0.055, 0.045, 0.04, 0.035, 0.03];

    fn rot(axis: usize, a: f32) -> [[f32; 3]; 3] {
        let (s, c) = a.sin_cos();
        match axis {
            0 => [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
            1 => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
            _ => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
        }
    }

    fn matmul(a: [[f32; 3]; 3], b: [[f32; 3]; 3]) -> [[f32; 3]; 3] {
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        m
    }

    fn forward(q: &[f32]) -> Vec<[f32; 3]> {
        let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut p = [0.0f32; 3];
        let mut out = vec![p];
        for k in 0..6 {
            r = matmul(r, rot(AXES[k], q[k]));
            for i in 0..3 {
                p[i] += (0..3).map(|j| r[i][j] * OFFSETS[k][j]).sum::<f32>();
            }
            out.push(p);
        }
        out
    }

    fn scene() -> Vec<Solid> {
        vec![
            Solid::Sphere {
                center: [0.45, 0.3, 0.55],
                radius: 0.13,
            },
            Solid::Box {
                center: [0.55, -0.3, 0.18],
                half_extents: [0.16, 0.12, 0.18],
            },
            Solid::Box {
                center: [-0.35, 0.45, 0.4],
                half_extents: [0.3, 0.03, 0.4],
            },
        ]
    }

    /// Whether the capsule chain touches a solid (sampled along each link: enough for a test).
    fn collides(points: &[[f32; 3]], solids: &[Solid]) -> bool {
        points.windows(2).zip(RADII).any(|(s, r)| {
            (0..=20).any(|t| {
                let t = t as f32 / 20.0;
                let p: [f32; 3] = std::array::from_fn(|i| s[0][i] + t * (s[1][i] - s[0][i]));
                p[2] < r
                    || solids.iter().any(|o| match *o {
                        Solid::Sphere { center, radius } => {
                            (0..3)
                                .map(|i| (p[i] - center[i]).powi(2))
                                .sum::<f32>()
                                .sqrt()
                                < radius + r
                        }
                        Solid::Box {
                            center,
                            half_extents,
                        } => {
                            (0..3)
                                .map(|i| {
                                    ((p[i] - center[i]).abs() - half_extents[i])
                                        .max(0.0)
                                        .powi(2)
                                })
                                .sum::<f32>()
                                .sqrt()
                                < r
                        }
                    })
            })
        })
    }

    fn poses(solids: &[Solid]) -> Vec<Pose> {
        let mut rng = Prng::seed_from_u64(11);
        let (mut free, mut hit) = (Vec::new(), Vec::new());
        while free.len() < 6 || hit.len() < 2 {
            let q = [
                uniform(&mut rng, -PI, PI),
                uniform(&mut rng, -1.3, 1.3),
                uniform(&mut rng, -1.8, 1.8),
                uniform(&mut rng, -PI, PI),
                uniform(&mut rng, -1.5, 1.5),
                uniform(&mut rng, -PI, PI),
            ];
            let points = forward(&q);
            // Only poses standing clear of the floor on their first two joints read well.
            if points[1..].iter().any(|p| p[2] < 0.05) {
                continue;
            }
            let colliding = collides(&points[1..], solids);
            let pose = Pose { points, colliding };
            match (colliding, free.len() < 6, hit.len() < 2) {
                (false, true, _) => free.push(pose),
                (true, _, true) => hit.push(pose),
                _ => {}
            }
        }
        free.extend(hit);
        free
    }

    fn check_png(path: &Path) {
        let bytes = std::fs::read(path).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{}",
            path.display()
        );
        assert!(
            bytes.len() > 30_000,
            "{}: {} bytes",
            path.display(),
            bytes.len()
        );
    }

    fn out_dir(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("armflow-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Copies a figure into `$ARMFLOW_KEEP_FIGS` when set, to look at.
    fn keep(path: &Path) {
        if let Some(dir) = std::env::var_os("ARMFLOW_KEEP_FIGS") {
            let dir = Path::new(&dir);
            std::fs::create_dir_all(dir).unwrap();
            std::fs::copy(path, dir.join(path.file_name().unwrap())).unwrap();
        }
    }

    #[test]
    fn renders_arm_poses_among_obstacles() {
        let solids = scene();
        let poses = poses(&solids);
        let dir = out_dir("spatial-poses");
        let path = dir.join("arm-poses.png");
        arm_poses(
            &path,
            "made-up 6-joint arm: 6 free and 2 colliding poses",
            &poses,
            &RADII,
            &solids,
        )
        .unwrap();
        check_png(&path);
        keep(&path);
        // A pose of the wrong length is refused; no poses at all still draws the scene.
        let short = [Pose {
            points: vec![[0.0; 3]; 3],
            colliding: false,
        }];
        assert!(arm_poses(&path, "bad", &short, &RADII, &solids).is_err());
        let empty = dir.join("arm-poses-empty.png");
        arm_poses(&empty, "no poses", &[], &RADII, &solids).unwrap();
        check_png(&empty);
        keep(&empty);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn renders_pair_marginals() {
        let d = 6;
        let ranges = [
            Range::PERIODIC,
            Range::new(-0.0698, 3.7525),
            Range::new(-2.6, 2.6),
            Range::PERIODIC,
            Range::new(-2.0, 2.0),
            Range::PERIODIC,
        ];
        let mut rng = Prng::seed_from_u64(5);
        // Correlated joints, the model a little narrower than the reference.
        let mut draw = |n: usize, spread: f32| -> Vec<f32> {
            let mut out = Vec::with_capacity(n * d);
            for _ in 0..n {
                let (a, b) = normal_pair(&mut rng);
                let (c, e) = normal_pair(&mut rng);
                let q1 = uniform(&mut rng, -PI, PI);
                let q2 = (1.8 + 0.8 * spread * a).clamp(-0.0698, 3.7525);
                let q3 = (-0.6 * (q2 - 1.8) + 0.7 * spread * b).clamp(-2.6, 2.6);
                let q4 = uniform(&mut rng, -PI, PI);
                let q5 = (0.5 * q3 + 0.6 * spread * c).clamp(-2.0, 2.0);
                let q6 = armflow_core::angle::wrap(q4 + 1.2 * e);
                out.extend([q1, q2, q3, q4, q5, q6]);
            }
            out
        };
        let samples = draw(10_000, 0.85);
        let reference = draw(100_000, 1.0);
        let dir = out_dir("spatial-pairs");
        let path = dir.join("pair-marginals.png");
        pair_marginals(
            &path,
            "pair marginals: made-up 6-joint arm",
            &samples,
            &reference,
            d,
            &ranges,
        )
        .unwrap();
        check_png(&path);
        keep(&path);
        // Two joints: one pair, one cell on each side of the diagonal.
        let two =
            |flat: &[f32]| -> Vec<f32> { flat.chunks(d).flat_map(|q| [q[1], q[2]]).collect() };
        let small = dir.join("two-joints.png");
        pair_marginals(
            &small,
            "two joints",
            &two(&samples),
            &two(&reference),
            2,
            &ranges[1..3],
        )
        .unwrap();
        check_png(&small);
        assert!(pair_marginals(&path, "bad", &samples, &reference, d, &ranges[..5]).is_err());
        let empty = [Range::new(1.0, 1.0); 6];
        assert!(pair_marginals(&path, "bad", &samples, &reference, d, &empty).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn helpers_by_hand() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(200_000), "200,000");
        assert_eq!(thousands(1_234_567), "1,234,567");
        assert_eq!(nice_step(1.0, 5.0), 0.2);
        assert_eq!(nice_step(2.3, 5.0), 0.5);
        assert_eq!(nice_step(1.1, 5.0), 0.25);
        assert_eq!(ticks(-0.5, 1.0, 0.5), vec![-0.5, 0.0, 0.5, 1.0]);
        assert_eq!(tick_label(-0.0, 0.5), "0.0");
        assert_eq!(tick_label(0.25, 0.25), "0.25");
        assert_eq!(tick_label(2.0, 1.0), "2");
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        // The top view maps x right and y up; the oblique view keeps z up.
        let top = Camera::orbit(-90.0, 90.0);
        assert!((top.right[0] - 1.0).abs() < 1e-9 && (top.up[1] - 1.0).abs() < 1e-9);
        let oblique = Camera::orbit(-60.0, 25.0);
        assert!(oblique.up[2] > 0.9 && oblique.toward[1] < 0.0);
        assert_eq!(box_faces([0.0; 3], [1.0, 2.0, 3.0]).len(), 6);
        let fitted = Screen::fit(
            top,
            &[([-1.0, -1.0, 0.0], 0.0), ([1.0, 1.0, 0.0], 0.0)],
            [0.0, 0.0, 200.0, 100.0],
        );
        assert_eq!(ip(fitted.px([0.0, 0.0, 0.0])), (100, 50));
        assert_eq!(ip(fitted.px([1.0, 1.0, 0.0])), (150, 0));
    }

    #[test]
    fn rays_meet_solids_and_the_view_avoids_a_wall() {
        let ball = Solid::Sphere {
            center: [1.0, 0.0, 0.0],
            radius: 0.5,
        };
        assert!(ray_hits(&ball, [0.0; 3], [1.0, 0.0, 0.0]));
        assert!(!ray_hits(&ball, [0.0; 3], [-1.0, 0.0, 0.0]));
        assert!(!ray_hits(&ball, [0.0; 3], [0.0, 1.0, 0.0]));
        assert!(ray_hits(&ball, [1.2, 0.0, 0.0], [0.0, 1.0, 0.0])); // from inside
        let wall = Solid::Box {
            center: [0.0, -1.0, 0.5],
            half_extents: [2.0, 0.05, 2.0],
        };
        assert!(ray_hits(&wall, [0.0, 0.0, 0.5], [0.0, -1.0, 0.0]));
        assert!(!ray_hits(&wall, [0.0, 0.0, 0.5], [0.0, 1.0, 0.0]));
        assert!(!ray_hits(&wall, [0.0, 0.0, 0.5], [1.0, 0.0, 0.0]));
        // A wall on the -y side hides the arm from the preferred view (azimuth -60, camera on
        // the -y side); the chosen one looks from +y.
        let pose = Pose {
            points: vec![[0.0, 0.0, 0.0], [0.0, 0.0, 0.5], [0.3, 0.0, 0.8]],
            colliding: false,
        };
        let shown = [(&pose, SAMPLE)];
        assert_eq!(least_occluded_azimuth(&shown, &[]), -60.0);
        let az = least_occluded_azimuth(&shown, &[wall]);
        assert!(Camera::orbit(az, ELEVATION).toward[1] > 0.0, "{az}");
    }

    #[test]
    fn at_most_eight_poses_two_colliding_are_drawn() {
        let pose = |colliding| Pose {
            points: vec![[0.0; 3]; 2],
            colliding,
        };
        let poses: Vec<Pose> = (0..20).map(|k| pose(k % 3 == 0)).collect();
        let shown = choose_poses(&poses);
        assert_eq!(shown.len(), MAX_POSES);
        assert_eq!(
            shown.iter().filter(|(p, _)| p.colliding).count(),
            MAX_COLLIDING
        );
        let free_only: Vec<Pose> = (0..3).map(|_| pose(false)).collect();
        assert_eq!(choose_poses(&free_only).len(), 3);
    }
}
