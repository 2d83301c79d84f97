//! The TOML schema, as serde reads it: numbers still `f64`, nothing checked but the shape.
//!
//! Private, so that a later schema (optional keys beside `links`, obstacle shapes) changes
//! these structs and [`validate`](crate::validate) and nothing outside the crate. The serde
//! messages for unknown and missing keys name these fields, so renaming one changes a message.

use serde::Deserialize;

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
