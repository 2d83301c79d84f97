//! The URDF parts of a spatial scene: each joint's origin and axis, the links and their
//! capsules, the tip.

use super::Found;
use super::spatial::{limits, not_for, not_negative, point};
use crate::error::Problem;
use crate::raw::{RawCapsule, RawJoint, RawLink, RawOrigin};
use crate::spec::{Convention, Joint, Link, LinkCapsule};
use armflow_core::spatial::{AXIS_TOLERANCE, MAX_CAPSULES, Origin, UrdfJoint};

/// `arm.joints[i]` of a URDF scene: `xyz` and `rpy` (default zero), `axis` (required, unit),
/// `limits`; no DH keys.
pub(super) fn joint(i: usize, raw: &RawJoint) -> Result<Joint, Found> {
    let field = |key: &str| format!("arm.joints[{i}].{key}");
    let dh_keys = [
        ("a", raw.a.is_some()),
        ("alpha", raw.alpha.is_some()),
        ("d", raw.d.is_some()),
        ("offset", raw.offset.is_some()),
        ("radius", raw.radius.is_some()),
    ];
    if let Some((key, _)) = dh_keys.iter().find(|(_, present)| *present) {
        return Err((field(key), not_for(Convention::Urdf)));
    }
    let origin = Origin {
        xyz: optional_point(raw.xyz.as_deref(), &field("xyz"))?,
        rpy: optional_point(raw.rpy.as_deref(), &field("rpy"))?,
    };
    let axis = raw
        .axis
        .as_deref()
        .ok_or_else(|| (field("axis"), Problem::Missing))?;
    let axis = unit(axis, &field("axis"))?;
    let limits = limits(raw.limits.as_deref(), &field("limits"))?;
    Ok(Joint {
        a: 0.0,
        alpha: 0.0,
        d: 0.0,
        offset: 0.0,
        radius: 0.0,
        limits,
        urdf: Some(UrdfJoint { origin, axis }),
    })
}

/// `arm.tip` (or any origin table): `xyz` and `rpy`, each zero when absent.
pub(super) fn origin(raw: &RawOrigin, field: &str) -> Result<Origin, Found> {
    Ok(Origin {
        xyz: optional_point(raw.xyz.as_deref(), &format!("{field}.xyz"))?,
        rpy: optional_point(raw.rpy.as_deref(), &format!("{field}.rpy"))?,
    })
}

/// `[[arm.links]]`: exactly `joints + 1` links, each with its capsules, at most
/// [`MAX_CAPSULES`] in all.
pub(super) fn links(raw: &[RawLink], joints: usize) -> Result<Vec<Link>, Found> {
    if raw.len() != joints + 1 {
        let problem = Problem::LinkTableCount {
            expected: joints + 1,
            found: raw.len(),
        };
        return Err(("arm.links".into(), problem));
    }
    let found: usize = raw.iter().map(|l| l.capsules.len()).sum();
    if found > MAX_CAPSULES {
        return Err(("arm.links".into(), Problem::TooManyCapsules { found }));
    }
    raw.iter()
        .enumerate()
        .map(|(i, l)| {
            let capsules = l
                .capsules
                .iter()
                .enumerate()
                .map(|(k, c)| capsule(c, &format!("arm.links[{i}].capsules[{k}]")))
                .collect::<Result<_, _>>()?;
            Ok(Link {
                name: l.name.clone(),
                capsules,
            })
        })
        .collect()
}

/// One capsule: `a`, `b` (required points), `radius` (required, not negative).
fn capsule(raw: &RawCapsule, field: &str) -> Result<LinkCapsule, Found> {
    let key = |k: &str| format!("{field}.{k}");
    let end = |v: &Option<Vec<f64>>, k: &str| {
        let v = v.as_deref().ok_or_else(|| (key(k), Problem::Missing))?;
        point(v, &key(k))
    };
    let a = end(&raw.a, "a")?;
    let b = end(&raw.b, "b")?;
    let radius = raw
        .radius
        .ok_or_else(|| (key("radius"), Problem::Missing))?;
    let radius = not_negative(radius).map_err(|p| (key("radius"), p))?;
    Ok(LinkCapsule { a, b, radius })
}

/// A point that is zero when absent.
fn optional_point(raw: Option<&[f64]>, field: &str) -> Result<[f32; 3], Found> {
    raw.map_or(Ok([0.0; 3]), |v| point(v, field))
}

/// A unit axis: finite, and of length 1 within [`AXIS_TOLERANCE`] once rounded to `f32` (the
/// core's test).
fn unit(raw: &[f64], field: &str) -> Result<[f32; 3], Found> {
    let axis = point(raw, field)?;
    let length = length_f32(axis);
    if (length - 1.0).abs() > AXIS_TOLERANCE {
        let written = raw.iter().map(|v| v * v).sum::<f64>().sqrt();
        return Err((field.into(), Problem::NotUnit { length: written }));
    }
    Ok(axis)
}

/// The length of `v`, computed as the core computes it.
fn length_f32(v: [f32; 3]) -> f32 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}
