//! A body's capsules: fitted to its mesh and box vertices, exact for its primitives, then
//! rounded to the `f32` a scene holds without letting any enclosed point out.

use crate::fit::{self, Fit, Fitted};
use crate::geometry::Geometry3;
use crate::hull::Hull;
use crate::pose::{V3, segment_distance};

/// What is added to every radius after rounding: more than the core's `f32` kinematics can
/// move a point (about 1e-7 m on a 1 m arm), less than anything a collision check cares for.
pub const MARGIN: f64 = 1e-6;

/// A capsule as the scene writes it, with the numbers behind it.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkCapsule {
    /// One end, in the body's frame.
    pub a: [f32; 3],
    /// The other end.
    pub b: [f32; 3],
    /// The radius.
    pub radius: f32,
    /// What it encloses: `2 of 2 fitted to ...`, `sphere r 0.09 (link ...)`.
    pub source: String,
}

impl LinkCapsule {
    /// Its volume, from its written numbers.
    pub fn volume(&self) -> f64 {
        let (a, b) = (self.a.map(f64::from), self.b.map(f64::from));
        fit::capsule_volume(
            crate::pose::norm(crate::pose::sub(b, a)),
            f64::from(self.radius),
        )
    }
}

/// The capsules of one body and how they compare with what they enclose.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BodyCapsules {
    /// The capsules.
    pub capsules: Vec<LinkCapsule>,
    /// The mesh and box vertices' fit, kept so the importer can merge a split back into one.
    pub fit: Option<Fit>,
    /// The convex hull volume of the mesh and box vertices (0 without any).
    pub hull_volume: f64,
    /// The primitives' own volume.
    pub primitive_volume: f64,
    /// Mesh and box vertices enclosed.
    pub vertices: usize,
    /// Where the geometry came from.
    pub sources: Vec<String>,
}

impl BodyCapsules {
    /// The summed volume of the capsules.
    pub fn volume(&self) -> f64 {
        self.capsules.iter().map(LinkCapsule::volume).sum()
    }
}

/// The capsules of a body with geometry `g`, at most `max` for its meshes and boxes.
pub fn body_capsules(g: &Geometry3, max: usize) -> BodyCapsules {
    let mut out = BodyCapsules::default();
    let points: Vec<V3> = g
        .points
        .iter()
        .flat_map(|p| p.vertices.iter().copied())
        .collect();
    out.sources = g.points.iter().map(|p| p.source.clone()).collect();
    out.vertices = points.len();
    if !points.is_empty() {
        let hull = Hull::of(&points);
        out.hull_volume = hull.volume();
        let fit = fit::fit(&points, &hull, max);
        out.capsules = written(&fit);
        out.fit = Some(fit);
    }
    // A primitive inside another (the sphere at a MoveIt capsule's end) adds nothing.
    let prims = &g.primitives;
    let contains = |q: &crate::geometry::Primitive, p: &crate::geometry::Primitive| {
        segment_distance(q.a, q.b, p.a) + p.radius <= q.radius + 1e-12
            && segment_distance(q.a, q.b, p.b) + p.radius <= q.radius + 1e-12
    };
    for (i, (source, p)) in prims.iter().enumerate() {
        out.sources.push(source.clone());
        out.primitive_volume += p.volume;
        // Dropped when another holds it; of two equal ones, the later.
        let held = prims
            .iter()
            .enumerate()
            .any(|(j, (_, q))| j != i && contains(q, p) && !(contains(p, q) && j > i));
        if held {
            continue;
        }
        out.capsules.push(rounded(
            Fitted {
                a: p.a,
                b: p.b,
                radius: p.radius,
            },
            &[],
            source.clone(),
        ));
    }
    out
}

/// The capsules of `fit` as a scene writes them.
pub fn written(fit: &Fit) -> Vec<LinkCapsule> {
    let n = fit.capsules.len();
    fit.capsules
        .iter()
        .enumerate()
        .map(|(k, (c, pts))| rounded(*c, pts, format!("{} of {n}", k + 1)))
        .collect()
}

/// `c` with its ends rounded to `f32` and its radius grown to enclose, around the rounded
/// segment, every point of `points` and the capsule `c` itself, plus [`MARGIN`], rounded up.
fn rounded(c: Fitted, points: &[V3], source: String) -> LinkCapsule {
    let (a, b) = (c.a.map(|v| v as f32), c.b.map(|v| v as f32));
    let (a64, b64) = (a.map(f64::from), b.map(f64::from));
    let ends = segment_distance(a64, b64, c.a).max(segment_distance(a64, b64, c.b)) + c.radius;
    let need = points
        .iter()
        .map(|&p| segment_distance(a64, b64, p))
        .fold(ends, f64::max)
        + MARGIN;
    let mut radius = need as f32;
    if f64::from(radius) < need {
        radius = radius.next_up();
    }
    LinkCapsule {
        a,
        b,
        radius,
        source,
    }
}
