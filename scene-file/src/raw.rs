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
    /// Spatial: `convention` (a string when well formed; `"urdf"` makes `links` its link
    /// tables rather than the planar lengths).
    pub(crate) convention: Option<toml::Value>,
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
    /// `convention = "dh" | "mdh" | "urdf"`.
    pub(crate) convention: Option<String>,
    /// `base = [x, y, z]`.
    pub(crate) base: Option<Vec<f64>>,
    /// `tool = [x, y, z]`, in the last frame.
    pub(crate) tool: Option<Vec<f64>>,
    /// `radius_tool = r`.
    pub(crate) radius_tool: Option<f64>,
    /// URDF: `tip = { xyz = [...], rpy = [...] }`, the fixed transform after the last joint.
    pub(crate) tip: Option<RawOrigin>,
    /// `[[arm.joints]]`, base first.
    #[serde(default)]
    pub(crate) joints: Vec<RawJoint>,
    /// URDF: `[[arm.links]]`, the base link first, then one per joint.
    pub(crate) links: Option<Vec<RawLink>>,
}

/// A URDF origin: `xyz`, `rpy`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawOrigin {
    /// `xyz = [x, y, z]`.
    pub(crate) xyz: Option<Vec<f64>>,
    /// `rpy = [roll, pitch, yaw]`.
    pub(crate) rpy: Option<Vec<f64>>,
}

/// One `[[arm.links]]` table of a URDF scene.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLink {
    /// `name`: the URDF link's name.
    pub(crate) name: Option<String>,
    /// `[[arm.links.capsules]]`.
    #[serde(default)]
    pub(crate) capsules: Vec<RawCapsule>,
}

/// One `[[arm.links.capsules]]` table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCapsule {
    /// `a = [x, y, z]`, in the link's frame.
    pub(crate) a: Option<Vec<f64>>,
    /// `b = [x, y, z]`.
    pub(crate) b: Option<Vec<f64>>,
    /// `radius`.
    pub(crate) radius: Option<f64>,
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
    /// URDF: `name`, the joint's name (for reading; not used by the check).
    pub(crate) name: Option<String>,
    /// URDF: `xyz`, the origin's translation in the parent link's frame.
    pub(crate) xyz: Option<Vec<f64>>,
    /// URDF: `rpy`, the origin's rotation.
    pub(crate) rpy: Option<Vec<f64>>,
    /// URDF: `axis`, the unit axis in the joint's frame.
    pub(crate) axis: Option<Vec<f64>>,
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
    /// `skip = [[i, j], ...]`: link pairs not checked, by index or (in a URDF scene) by link
    /// name. Signed, so a negative index is refused with a message naming the pair rather than
    /// by serde.
    #[serde(default)]
    pub(crate) skip: Vec<Vec<RawLinkRef>>,
}

/// A link in `self_collision.skip`: its index, or its name.
#[derive(Deserialize, Clone)]
#[serde(untagged)]
pub(crate) enum RawLinkRef {
    /// An index.
    Index(i64),
    /// A URDF link's name.
    Name(String),
}
