//! From the raw spatial schema to a [`SpatialSpec`], in file order: `[arm]` (convention, base,
//! tool, each joint), then `[[obstacles]]`, then `[self_collision]`.

use super::urdf;
use super::{Found, finite, positive};
use crate::error::Problem;
use crate::limits::{MAX_JOINTS, MAX_OBSTACLES, MIN_JOINTS};
use crate::raw::{
    RawJoint, RawLinkRef, RawSelfCollision, RawShape, RawSpatialArm, RawSpatialScene,
};
use crate::spec::{Convention, Joint, Link, Obstacle, SpatialSpec, Tool};
use armflow_core::limits::{IntervalError, check_interval};
use armflow_core::spatial::Origin;

/// The names `arm.convention` takes, in the order messages list them.
const CONVENTIONS: &[&str] = &["dh", "mdh", "urdf"];

/// The names an obstacle's `type` takes.
const SHAPES: &[&str] = &["sphere", "box"];

/// Checks a spatial scene read by serde; the error is the first bad value and its field.
pub(crate) fn scene(raw: &RawSpatialScene) -> Result<SpatialSpec, Found> {
    let arm = &raw.arm;
    let convention = convention(arm.convention.as_deref())?;
    let base = match &arm.base {
        Some(b) => point(b, "arm.base")?,
        None => [0.0; 3],
    };
    let tool_point = arm
        .tool
        .as_deref()
        .map(|t| point(t, "arm.tool"))
        .transpose()?;
    let urdf = convention == Convention::Urdf;
    let tool_radius = arm
        .radius_tool
        .map(|r| {
            if urdf {
                return Err(("arm.radius_tool".into(), not_for(convention)));
            }
            if tool_point.is_none() {
                return Err(("arm.radius_tool".into(), Problem::NeedsTool));
            }
            not_negative(r).map_err(|p| ("arm.radius_tool".into(), p))
        })
        .transpose()?;
    let tip = match (&arm.tip, urdf) {
        (Some(_), false) => return Err(("arm.tip".into(), not_for(convention))),
        (Some(t), true) => urdf::origin(t, "arm.tip")?,
        (None, _) => Origin::IDENTITY,
    };
    let joints = joints(arm, convention)?;
    let links: Vec<Link> = match (&arm.links, urdf) {
        (Some(_), false) => return Err(("arm.links".into(), not_for(convention))),
        (Some(l), true) => urdf::links(l, joints.len())?,
        (None, true) => {
            let problem = Problem::LinkTableCount {
                expected: joints.len() + 1,
                found: 0,
            };
            return Err(("arm.links".into(), problem));
        }
        (None, false) => Vec::new(),
    };
    let tool = tool_point.map(|point| Tool {
        point,
        radius: match (urdf, tool_radius) {
            (true, _) => 0.0,
            (false, Some(r)) => r,
            (false, None) => joints.last().map_or(0.0, |j| j.radius),
        },
    });
    let obstacles = obstacles(&raw.obstacles)?;
    let link_count = if urdf {
        joints.len() + 1
    } else {
        joints.len() + usize::from(tool.is_some())
    };
    let skip = skip(raw.self_collision.as_ref(), link_count, &links)?;
    Ok(SpatialSpec {
        convention,
        base,
        tool,
        joints,
        links,
        tip,
        obstacles,
        skip,
    })
}

/// The refusal of a key `convention` does not take.
pub(super) fn not_for(convention: Convention) -> Problem {
    Problem::NotForConvention {
        convention: match convention {
            Convention::Dh => "dh",
            Convention::Mdh => "mdh",
            Convention::Urdf => "urdf",
        },
    }
}

/// `arm.convention`.
fn convention(raw: Option<&str>) -> Result<Convention, Found> {
    let field = || "arm.convention".to_string();
    match raw {
        Some("dh") => Ok(Convention::Dh),
        Some("mdh") => Ok(Convention::Mdh),
        Some("urdf") => Ok(Convention::Urdf),
        Some(_) => Err((
            field(),
            Problem::UnknownName {
                expected: CONVENTIONS,
            },
        )),
        None => Err((field(), Problem::Missing)),
    }
}

/// `[[arm.joints]]`: a count in range, then each joint's keys in schema order.
fn joints(arm: &RawSpatialArm, convention: Convention) -> Result<Vec<Joint>, Found> {
    let found = arm.joints.len();
    if !(MIN_JOINTS..=MAX_JOINTS).contains(&found) {
        return Err(("arm.joints".into(), Problem::JointCount { found }));
    }
    arm.joints
        .iter()
        .enumerate()
        .map(|(i, j)| match convention {
            Convention::Urdf => urdf::joint(i, j),
            Convention::Dh | Convention::Mdh => joint(i, j, convention),
        })
        .collect()
}

/// `arm.joints[i]` of a DH scene.
fn joint(i: usize, raw: &RawJoint, convention: Convention) -> Result<Joint, Found> {
    let field = |key: &str| format!("arm.joints[{i}].{key}");
    let urdf_keys = [
        ("name", raw.name.is_some()),
        ("xyz", raw.xyz.is_some()),
        ("rpy", raw.rpy.is_some()),
        ("axis", raw.axis.is_some()),
    ];
    if let Some((key, _)) = urdf_keys.iter().find(|(_, present)| *present) {
        return Err((field(key), not_for(convention)));
    }
    let required = |key: &str, v: Option<f64>| {
        let v = v.ok_or_else(|| (field(key), Problem::Missing))?;
        finite(v).map_err(|p| (field(key), p))
    };
    let a = required("a", raw.a)?;
    let alpha = required("alpha", raw.alpha)?;
    let d = required("d", raw.d)?;
    let offset = required("offset", raw.offset.or(Some(0.0)))?;
    let radius = raw
        .radius
        .map_or(Ok(0.0), not_negative)
        .map_err(|p| (field("radius"), p))?;
    let limits = limits(raw.limits.as_deref(), &field("limits"))?;
    Ok(Joint {
        a,
        alpha,
        d,
        offset,
        radius,
        limits,
        urdf: None,
    })
}

/// A joint's `limits`, `field` naming it: two finite bounds under the core's one rule.
pub(super) fn limits(raw: Option<&[f64]>, field: &str) -> Result<Option<[f32; 2]>, Found> {
    let Some(raw) = raw else {
        return Ok(None);
    };
    let [lo, hi] = sized(raw, field)?;
    let bound = |k: usize, v| finite(v).map_err(|p| (format!("{field}[{k}]"), p));
    let (l, h) = (bound(0, lo)?, bound(1, hi)?);
    match check_interval(l, h) {
        Ok(()) => Ok(Some([l, h])),
        Err(IntervalError::Range) => Err((field.into(), Problem::LimitsRange { lo, hi })),
        Err(_) => Err((field.into(), Problem::LimitsOrder { lo, hi })),
    }
}

/// `[[obstacles]]`: at most [`MAX_OBSTACLES`], each a sphere or a box with only its own keys.
fn obstacles(raw: &[RawShape]) -> Result<Vec<Obstacle>, Found> {
    if raw.len() > MAX_OBSTACLES {
        let found = raw.len();
        return Err(("obstacles".into(), Problem::TooManyObstacles { found }));
    }
    raw.iter()
        .enumerate()
        .map(|(i, o)| obstacle(i, o))
        .collect()
}

/// `obstacles[i]`.
fn obstacle(i: usize, raw: &RawShape) -> Result<Obstacle, Found> {
    let field = |key: &str| format!("obstacles[{i}].{key}");
    let shape: &'static str = match raw.kind.as_deref() {
        Some("sphere") => "sphere",
        Some("box") => "box",
        Some(_) => {
            return Err((field("type"), Problem::UnknownName { expected: SHAPES }));
        }
        None => return Err((field("type"), Problem::Missing)),
    };
    let center = raw
        .center
        .as_deref()
        .ok_or_else(|| (field("center"), Problem::Missing))?;
    let center = point(center, &field("center"))?;
    let foreign = |key: &str| (field(key), Problem::NotForShape { shape });
    if shape == "sphere" {
        if raw.half_extents.is_some() {
            return Err(foreign("half_extents"));
        }
        let radius = raw
            .radius
            .ok_or_else(|| (field("radius"), Problem::Missing))?;
        let radius = positive(radius).map_err(|p| (field("radius"), p))?;
        Ok(Obstacle::Sphere { center, radius })
    } else {
        if raw.radius.is_some() {
            return Err(foreign("radius"));
        }
        let raw_half = raw
            .half_extents
            .as_deref()
            .ok_or_else(|| (field("half_extents"), Problem::Missing))?;
        let raw_half: [f64; 3] = sized(raw_half, &field("half_extents"))?;
        let mut half_extents = [0.0; 3];
        for (k, (h, &v)) in half_extents.iter_mut().zip(&raw_half).enumerate() {
            *h = not_negative(v).map_err(|p| (format!("{}[{k}]", field("half_extents")), p))?;
        }
        Ok(Obstacle::Box {
            center,
            half_extents,
        })
    }
}

/// `self_collision.skip`: pairs of two different links below `links`, each an index or the
/// name of one of `tables` (a URDF scene's `[[arm.links]]`).
fn skip(
    raw: Option<&RawSelfCollision>,
    links: usize,
    tables: &[Link],
) -> Result<Vec<[usize; 2]>, Found> {
    let Some(raw) = raw else {
        return Ok(Vec::new());
    };
    raw.skip
        .iter()
        .enumerate()
        .map(|(i, pair)| {
            let field = || format!("self_collision.skip[{i}]");
            let pair: [RawLinkRef; 2] = sized(pair, &field())?;
            let mut out = [0usize; 2];
            for (o, found) in out.iter_mut().zip(pair) {
                *o = match found {
                    RawLinkRef::Index(found) => usize::try_from(found)
                        .ok()
                        .filter(|&k| k < links)
                        .ok_or((field(), Problem::LinkIndex { found, links }))?,
                    RawLinkRef::Name(name) => tables
                        .iter()
                        .position(|l| l.name.as_deref() == Some(name.as_str()))
                        .ok_or((field(), Problem::UnknownLink))?,
                };
            }
            if out[0] == out[1] {
                return Err((field(), Problem::SameLink { link: out[0] }));
            }
            Ok(out)
        })
        .collect()
}

/// `raw` as an array of exactly `K` values; `field` names it.
pub(super) fn sized<T: Clone, const K: usize>(raw: &[T], field: &str) -> Result<[T; K], Found> {
    <[T; K]>::try_from(raw.to_vec()).map_err(|_| {
        let problem = Problem::Length {
            expected: K,
            found: raw.len(),
        };
        (field.to_string(), problem)
    })
}

/// A point `[x, y, z]`, each coordinate finite as an `f32`; `field` names it.
pub(super) fn point(raw: &[f64], field: &str) -> Result<[f32; 3], Found> {
    let raw: [f64; 3] = sized(raw, field)?;
    let mut out = [0.0; 3];
    for (k, (o, &v)) in out.iter_mut().zip(&raw).enumerate() {
        *o = finite(v).map_err(|p| (format!("{field}[{k}]"), p))?;
    }
    Ok(out)
}

/// `v` rounded to `f32`, if that is finite and not negative (`-0` counts as zero).
pub(super) fn not_negative(v: f64) -> Result<f32, Problem> {
    let f = finite(v)?;
    if f >= 0.0 {
        Ok(f.abs())
    } else {
        Err(Problem::Negative { value: v })
    }
}
