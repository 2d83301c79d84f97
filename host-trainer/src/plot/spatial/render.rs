//! The software renderer of the 3-D figures: an orthographic camera, primitives (capsule
//! links, joints, balls, box faces) drawn far to near, at twice the resolution and averaged
//! down.

#![allow(clippy::wildcard_imports)]
use super::Solid;
use crate::plot::canvas::{Area, COLLIDING, FONT, OBSTACLE, SAMPLE, pe};
use anyhow::{Result, anyhow};
use plotters::element::BitMapElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Most poses [`arm_poses`](super::poses::arm_poses) draws.
pub const MAX_POSES: usize = 8;
/// Most colliding poses [`arm_poses`](super::poses::arm_poses) draws.
pub const MAX_COLLIDING: usize = 2;

/// Supersampling factor of the 3-D layer.
pub(crate) const SS: u32 = 2;

/// Shades of the free poses, so overlapping arms can be told apart.
pub(crate) const FREE_SHADES: [RGBColor; 6] = [
    SAMPLE,
    RGBColor(90, 160, 235),
    RGBColor(20, 55, 130),
    RGBColor(40, 140, 190),
    RGBColor(120, 120, 225),
    RGBColor(60, 105, 165),
];
pub(crate) const COLLIDING_SHADES: [RGBColor; 2] = [COLLIDING, RGBColor(160, 20, 70)];

pub(crate) const GROUND: RGBColor = RGBColor(246, 246, 248);
pub(crate) const GRID_LINE: RGBColor = RGBColor(218, 218, 224);
pub(crate) const SHADOW: RGBColor = RGBColor(150, 150, 160);
pub(crate) const AXIS: RGBColor = RGBColor(110, 110, 118);

/// A point or direction in the world, metres.
pub type V3 = [f64; 3];

pub(crate) fn v3(p: [f32; 3]) -> V3 {
    [p[0] as f64, p[1] as f64, p[2] as f64]
}

pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// An orthographic camera: the screen's right and up directions and the direction towards the
/// viewer (larger depth is nearer).
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    /// The screen's right direction, a unit vector in the world.
    pub right: V3,
    /// The screen's up direction, a unit vector in the world.
    pub up: V3,
    /// The unit direction from the scene towards the viewer.
    pub toward: V3,
}

impl Camera {
    /// Looking at the scene from azimuth `az` (from +x towards +y) and elevation `el`, degrees.
    pub fn orbit(az: f64, el: f64) -> Self {
        let (a, e) = (az.to_radians(), el.to_radians());
        let toward = [e.cos() * a.cos(), e.cos() * a.sin(), e.sin()];
        let right = [-a.sin(), a.cos(), 0.0];
        Self {
            right,
            up: cross(toward, right),
            toward,
        }
    }

    pub(crate) fn depth(&self, p: V3) -> f64 {
        dot(p, self.toward)
    }
}

/// World to pixel: `x = ox + u * scale`, `y = oy - v * scale` for the screen coordinates
/// `(u, v)` of a point.
#[derive(Clone, Copy, Debug)]
pub struct Screen {
    pub(crate) cam: Camera,
    pub(crate) scale: f64,
    pub(crate) ox: f64,
    pub(crate) oy: f64,
}

impl Screen {
    /// The screen that fits every `(point, radius)` into the pixel rectangle `rect`
    /// (`x0, y0, x1, y1`), centred.
    pub fn fit(cam: Camera, extent: &[(V3, f64)], rect: [f64; 4]) -> Self {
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

    /// The pixel position of the point `p`.
    pub fn px(&self, p: V3) -> (f64, f64) {
        (
            self.ox + dot(p, self.cam.right) * self.scale,
            self.oy - dot(p, self.cam.up) * self.scale,
        )
    }

    /// The same screen `k` times larger (for the supersampled layer).
    pub(crate) fn times(&self, k: f64) -> Self {
        Self {
            scale: self.scale * k,
            ox: self.ox * k,
            oy: self.oy * k,
            ..*self
        }
    }
}

/// A pixel position rounded to the nearest whole pixel.
pub fn ip((x, y): (f64, f64)) -> (i32, i32) {
    (x.round() as i32, y.round() as i32)
}

/// The colour `t` of the way from `a` to `b`.
pub(crate) fn mix(a: RGBColor, b: RGBColor, t: f64) -> RGBColor {
    let m = |x: u8, y: u8| {
        (x as f64 + (y as f64 - x as f64) * t)
            .round()
            .clamp(0.0, 255.0) as u8
    };
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

pub(crate) fn text_style(size: u32, colour: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle {
        font: (FONT, size).into_font(),
        color: colour.to_backend_color(),
        pos: Pos::new(h, v),
    }
}

/// One thing drawn in the 3-D layer, in painter's order by `depth`.
pub(crate) enum Prim {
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
    /// A target: its point, and its frame's axes (x, y, z) when it has an orientation.
    Target {
        p: V3,
        axes: Option<[V3; 3]>,
        len: f64,
    },
}

/// The colours of a frame's x, y and z axes.
pub(crate) const AXIS_COLOURS: [RGBColor; 3] = [
    RGBColor(215, 40, 40),
    RGBColor(30, 160, 60),
    RGBColor(40, 80, 220),
];

/// The ground grid: `x` and `y` ranges (multiples of `step`), its height and the top of the
/// z axis.
pub(crate) struct Ground {
    pub(crate) x: (f64, f64),
    pub(crate) y: (f64, f64),
    pub(crate) z: f64,
    pub(crate) top: f64,
    pub(crate) step: f64,
}

impl Ground {
    pub(crate) fn corners(&self) -> [V3; 4] {
        let z = self.z;
        [
            [self.x.0, self.y.0, z],
            [self.x.1, self.y.0, z],
            [self.x.1, self.y.1, z],
            [self.x.0, self.y.1, z],
        ]
    }
}

/// The shadow of an obstacle straight down on the ground at height `z`.
pub(crate) fn footprint(o: &Solid, z: f64) -> Vec<V3> {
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
pub(crate) fn z_corner(cam: &Camera, g: &Ground) -> V3 {
    g.corners()
        .into_iter()
        .min_by(|&a, &b| dot(a, cam.right).total_cmp(&dot(b, cam.right)))
        .unwrap_or([0.0; 3])
}

/// The unit screen direction of the world direction `dir` at `at`.
pub(crate) fn screen_dir(s: &Screen, at: V3, dir: V3) -> (f64, f64) {
    let a = s.px(at);
    let b = s.px(add(at, dir));
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let n = dx.hypot(dy).max(1e-12);
    (dx / n, dy / n)
}

/// A text anchor on the side of the text facing `-dir`, so text at `point + offset * dir`
/// stays clear of the point.
pub(crate) fn anchor(dir: (f64, f64)) -> Pos {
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
pub fn box_faces(c: V3, h: V3) -> Vec<([V3; 4], V3)> {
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

pub(crate) fn prim_depth(p: &Prim, cam: &Camera) -> f64 {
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
        // Over everything: a marker no obstacle may hide.
        Prim::Target { .. } => f64::INFINITY,
    }
}

/// Direction of the light, screen coordinates (up and to the left, towards the viewer).
pub(crate) const LIGHT: V3 = [-0.4, 0.55, 0.73];

pub(crate) fn draw_prim(area: &Area, s: &Screen, p: &Prim, k: f64) -> Result<()> {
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
        Prim::Target { p, axes, len } => target(area, s, p, axes, len, k),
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

/// A target marker: a ringed dot at `p`, and its frame's axes as arrows of length `len` (in
/// [`AXIS_COLOURS`]) when it has an orientation.
fn target(area: &Area, s: &Screen, p: V3, axes: Option<[V3; 3]>, len: f64, k: f64) -> Result<()> {
    let c = ip(s.px(p));
    if let Some(axes) = axes {
        for (axis, colour) in axes.iter().zip(AXIS_COLOURS) {
            let tip = ip(s.px(add(p, axis.map(|v| v * len))));
            area.draw(&PathElement::new(
                vec![c, tip],
                WHITE.stroke_width((6.0 * k) as u32),
            ))
            .map_err(pe)?;
            area.draw(&PathElement::new(
                vec![c, tip],
                colour.stroke_width((3.0 * k) as u32),
            ))
            .map_err(pe)?;
            disc(area, tip, 3.5 * k, colour.filled())?;
        }
    }
    disc(area, c, 7.0 * k, WHITE.filled())?;
    disc(area, c, 5.5 * k, BLACK.filled())?;
    disc(area, c, 2.5 * k, RGBColor(250, 200, 40).filled())
}

pub(crate) fn disc(area: &Area, c: (i32, i32), r: f64, style: ShapeStyle) -> Result<()> {
    area.draw(&Circle::new(c, r.round().max(1.0) as u32, style))
        .map_err(pe)
}

/// The 2-D capsule from `a` to `b` of radius `r`, pixels.
pub(crate) fn capsule(
    area: &Area,
    a: (f64, f64),
    b: (f64, f64),
    r: f64,
    style: ShapeStyle,
) -> Result<()> {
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
pub(crate) fn supersampled(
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
