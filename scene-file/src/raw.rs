//! The TOML schema, as serde reads it: numbers still `f64`, nothing checked but the shape.
//!
//! Private, so that a later schema changes these structs and [`validate`](crate::validate)
//! and nothing outside the crate. The serde messages for unknown and missing keys name these
//! fields, so renaming one changes a message.
//!
//! A file is read twice: first as a [`Probe`] that only looks at which `[arm]` keys are present,
//! then as the one schema those keys choose ([`RawScene`] for a planar arm, [`RawSpatialScene`]
//! for a spatial one), so each schema keeps its own `deny_unknown_fields` messages.

use serde::Deserialize;
use serde::de::IgnoredAny;

/// Which `[arm]` keys a file has; everything else is ignored.
#[derive(Deserialize)]
pub(crate) struct Probe {
    /// `[arm]`, if it is there.
    pub(crate) arm: Option<ProbeArm>,
}

/// The keys of `[arm]` that tell the schemas apart.
#[derive(Deserialize)]
pub(crate) struct ProbeArm {
    /// Planar: `links`.
    pub(crate) links: Option<IgnoredAny>,
    /// Spatial: `convention`.
    pub(crate) convention: Option<IgnoredAny>,
    /// Spatial: `[[arm.joints]]`.
    pub(crate) joints: Option<IgnoredAny>,
}

/// A whole file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScene {
    /// `[arm]`.
    pub(crate) arm: RawArm,
    /// `[[obstacles]]`, none when absent.
    #[serde(default)]
    pub(crate) obstacles: Vec<RawObstacle>,
}

/// `[arm]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawArm {
    /// `links = [...]`, base first.
    pub(crate) links: Vec<f64>,
}

/// One `[[obstacles]]` table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    /// `center = [x, y]`.
    pub(crate) center: [f64; 2],
    /// `radius = r`.
    pub(crate) radius: f64,
}

/// A whole spatial scene.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSpatialScene {
    /// `[arm]`.
    pub(crate) arm: RawSpatialArm,
    /// `[[obstacles]]`, none when absent.
    #[serde(default)]
    pub(crate) obstacles: Vec<RawShape>,
    /// `[self_collision]`, nothing skipped when absent.
    pub(crate) self_collision: Option<RawSelfCollision>,
}

/// `[arm]` of a spatial scene. Keys the validation must name when absent are `Option`s, so the
/// message can say `arm.joints[2].a: is required` instead of serde's bare `missing field`, and
/// fixed-length arrays are `Vec`s, so a wrong length is refused naming the field (serde's
/// fixed-size arrays would silently drop extra values).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSpatialArm {
    /// `convention = "dh" | "mdh"`.
    pub(crate) convention: Option<String>,
    /// `base = [x, y, z]`.
    pub(crate) base: Option<Vec<f64>>,
    /// `tool = [x, y, z]`, in the last frame.
    pub(crate) tool: Option<Vec<f64>>,
    /// `radius_tool = r`.
    pub(crate) radius_tool: Option<f64>,
    /// `[[arm.joints]]`, base first.
    #[serde(default)]
    pub(crate) joints: Vec<RawJoint>,
}

/// One `[[arm.joints]]` table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawJoint {
    /// `a`: link length along the x axis.
    pub(crate) a: Option<f64>,
    /// `alpha`: link twist about the x axis.
    pub(crate) alpha: Option<f64>,
    /// `d`: link offset along the z axis.
    pub(crate) d: Option<f64>,
    /// `offset`: added to the joint angle.
    pub(crate) offset: Option<f64>,
    /// `radius`: of the link's capsule.
    pub(crate) radius: Option<f64>,
    /// `limits = [lo, hi]`.
    pub(crate) limits: Option<Vec<f64>>,
}

/// One `[[obstacles]]` table of a spatial scene: a sphere or a box, by `type`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawShape {
    /// `type = "sphere" | "box"`.
    #[serde(rename = "type")]
    pub(crate) kind: Option<String>,
    /// `center = [x, y, z]`.
    pub(crate) center: Option<Vec<f64>>,
    /// A sphere's `radius`.
    pub(crate) radius: Option<f64>,
    /// A box's `half_extents = [hx, hy, hz]`.
    pub(crate) half_extents: Option<Vec<f64>>,
}

/// `[self_collision]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSelfCollision {
    /// `skip = [[i, j], ...]`: link pairs not checked. Signed, so a negative index is refused
    /// with a message naming the pair rather than by serde.
    #[serde(default)]
    pub(crate) skip: Vec<Vec<i64>>,
}
