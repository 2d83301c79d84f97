//! The scene file an import writes: the chain, the links' capsules and the skipped pairs, each
//! with a comment saying where its numbers came from.

use crate::capsules::BodyCapsules;
use crate::chain::Chain;
use crate::pairs::{DRAWS, Disabled};
use crate::pose::{Pose, V3};
use std::fmt::Write as _;

/// Why a link pair is not checked.
#[derive(Clone, Debug, PartialEq)]
pub enum SkipReason {
    /// The SRDF disables it (with its reason, if given).
    Srdf(Option<String>),
    /// The fitted capsules touch in every one of the draws.
    AlwaysTouching,
}

/// Everything the scene file says.
pub struct Written<'a> {
    /// The URDF, as given.
    pub urdf: &'a str,
    /// The SRDF, as given.
    pub srdf: Option<&'a str>,
    /// The base and tip links.
    pub base: &'a str,
    /// The tip link.
    pub tip: &'a str,
    /// The chain.
    pub chain: &'a Chain,
    /// Each body's capsules.
    pub bodies: &'a [BodyCapsules],
    /// The tool point.
    pub tool: Option<V3>,
    /// Skipped pairs and why.
    pub skip: &'a [((usize, usize), SkipReason)],
    /// SRDF pairs that name links outside the chain.
    pub foreign: &'a [Disabled],
}

/// A number as the shortest decimal that reads back to the same `f64`.
fn num(v: f64) -> String {
    let s = format!("{v}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// An `f32` as the shortest decimal that reads back to the same `f32`.
fn num32(v: f32) -> String {
    num(format!("{v}").parse::<f64>().unwrap_or(f64::from(v)))
}

fn vec3(v: V3) -> String {
    format!("[{}, {}, {}]", num(v[0]), num(v[1]), num(v[2]))
}

fn vec3_32(v: [f32; 3]) -> String {
    format!("[{}, {}, {}]", num32(v[0]), num32(v[1]), num32(v[2]))
}

/// An origin's numbers: the URDF's own when copied verbatim, else the composed ones.
fn origin(verbatim: Option<(V3, V3)>, pose: &Pose) -> (V3, V3) {
    verbatim.unwrap_or((pose.t, pose.rpy()))
}

/// The scene file's text.
pub fn scene(w: &Written<'_>) -> String {
    let mut s = String::new();
    header(&mut s, w);
    arm(&mut s, w);
    for (j, joint) in w.chain.joints.iter().enumerate() {
        let (xyz, rpy) = origin(joint.verbatim, &joint.origin);
        let from = if joint.verbatim.is_some() {
            "the URDF's origin"
        } else {
            "the fixed joints before it folded into its origin"
        };
        let _ = writeln!(s, "\n# joint {j}: `{}`, {from}", joint.name);
        let _ = writeln!(s, "[[arm.joints]]\nname = \"{}\"", joint.name);
        let _ = writeln!(
            s,
            "xyz = {}\nrpy = {}\naxis = {}",
            vec3(xyz),
            vec3(rpy),
            vec3(joint.axis)
        );
        match joint.limits {
            Some(limits) => {
                let [lo, hi] = crate::chain::inward(limits);
                let _ = writeln!(
                    s,
                    "limits = [{}, {}]  # the URDF's [{}, {}], rounded inward to f32",
                    num32(lo),
                    num32(hi),
                    num(limits[0]),
                    num(limits[1])
                );
            }
            None => s.push_str("# continuous: periodic\n"),
        }
    }
    for (k, (body, caps)) in w.chain.bodies.iter().zip(w.bodies).enumerate() {
        link(&mut s, k, body, caps);
    }
    self_collision(&mut s, w);
    s
}

/// The file's header: the source, the totals, what to add by hand.
fn header(s: &mut String, w: &Written<'_>) {
    let volume: f64 = w.bodies.iter().map(BodyCapsules::volume).sum();
    let hull: f64 = w
        .bodies
        .iter()
        .map(|b| b.hull_volume + b.primitive_volume)
        .sum();
    let capsules: usize = w.bodies.iter().map(|b| b.capsules.len()).sum();
    let _ = writeln!(
        s,
        "# Imported by `armflow import-urdf` from {} (base link `{}`, tip link `{}`{}).",
        w.urdf,
        w.base,
        w.tip,
        w.srdf.map(|f| format!(", SRDF {f}")).unwrap_or_default()
    );
    let _ = writeln!(
        s,
        "# {} revolute joints, {} links, {capsules} capsules enclosing every collision vertex:\n\
         # {:.6} m^3 of capsules against {:.6} m^3 of convex hulls and primitives ({:.2}x).",
        w.chain.joints.len(),
        w.chain.bodies.len(),
        volume,
        hull,
        volume / hull.max(f64::MIN_POSITIVE)
    );
    s.push_str(
        "# The world frame is the base link's. Add obstacles by hand ([[obstacles]], see\n\
         # scene-file/src/lib.rs); nothing else needs editing.\n",
    );
}

/// `[arm]`: the convention, the tip, the tool.
fn arm(s: &mut String, w: &Written<'_>) {
    s.push_str("\n[arm]\nconvention = \"urdf\"\n");
    let (xyz, rpy) = origin(w.chain.tip_verbatim, &w.chain.tip);
    if !w.chain.tip.is_identity() {
        let _ = writeln!(
            s,
            "# the tip link `{}` in the last joint's frame (the fixed joints after it)\n\
             tip = {{ xyz = {}, rpy = {} }}",
            w.tip,
            vec3(xyz),
            vec3(rpy)
        );
    }
    if let Some(t) = w.tool {
        let _ = writeln!(
            s,
            "# --tool: a point in the tip link's frame\ntool = {}",
            vec3(t)
        );
    }
}

/// One `[[arm.links]]` table and its capsules.
fn link(s: &mut String, k: usize, body: &crate::chain::Body, caps: &BodyCapsules) {
    let folded: Vec<&str> = body.links.iter().skip(1).map(|(n, _)| n.as_str()).collect();
    let _ = write!(s, "\n# link {k}: `{}`", body.name());
    if !folded.is_empty() {
        let _ = write!(s, " (with `{}` fixed to it)", folded.join("`, `"));
    }
    s.push('\n');
    for src in &caps.sources {
        let _ = writeln!(s, "#   {src}");
    }
    if caps.vertices > 0 {
        let _ = writeln!(
            s,
            "#   {} vertices; capsules {:.6} m^3, convex hull {:.6} m^3 ({:.2}x)",
            caps.vertices,
            caps.volume(),
            caps.hull_volume,
            caps.volume() / caps.hull_volume.max(f64::MIN_POSITIVE)
        );
    }
    if caps.capsules.is_empty() {
        s.push_str("#   no collision geometry\n");
    }
    let _ = writeln!(s, "[[arm.links]]\nname = \"{}\"", body.name());
    for c in &caps.capsules {
        let _ = writeln!(
            s,
            "[[arm.links.capsules]]  # {}, {:.6} m^3\na = {}\nb = {}\nradius = {}",
            c.source,
            c.volume(),
            vec3_32(c.a),
            vec3_32(c.b),
            num32(c.radius)
        );
    }
}

/// `[self_collision]`, with the reason for each pair.
fn self_collision(s: &mut String, w: &Written<'_>) {
    let name = |i: usize| w.chain.bodies.get(i).map_or("?", |b| b.name());
    let _ = writeln!(
        s,
        "\n# Adjacent links are never checked. Skipped: the SRDF's disabled pairs, and pairs whose\n\
         # capsules touch in every one of {DRAWS} uniform draws with nothing skipped."
    );
    for d in w.foreign {
        let _ = writeln!(
            s,
            "# (the SRDF's pair `{}`-`{}` names a link outside the chain)",
            d.links[0], d.links[1]
        );
    }
    s.push_str("[self_collision]\nskip = [\n");
    for ((a, b), why) in w.skip {
        let why = match why {
            SkipReason::Srdf(Some(r)) => format!("SRDF, {r}"),
            SkipReason::Srdf(None) => "SRDF".into(),
            SkipReason::AlwaysTouching => format!("touching in all {DRAWS} draws"),
        };
        let _ = writeln!(s, "    [\"{}\", \"{}\"],  # {why}", name(*a), name(*b));
    }
    s.push_str("]\n");
}
