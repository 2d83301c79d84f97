//! Reading a scene from text or from a file.
//!
//! [`parse`] reads either schema, told apart by the keys of `[arm]`: `links` makes a planar
//! scene, `convention` or `[[arm.joints]]` a spatial one, both is refused. A spatial scene is
//! also refused when not one of [`FREE_CHECK_DRAWS`](crate::FREE_CHECK_DRAWS) uniform draws is
//! collision-free ([`SpatialSpec::check_free`]).

use crate::error::{Problem, SceneFileError};
use crate::raw::{Probe, RawScene, RawSpatialScene};
use crate::spec::{PlanarSpec, SceneSpec, SpatialSpec};
use crate::validate;
use serde::de::DeserializeOwned;
use std::path::Path;

/// Parses and checks scene text; `name` (the file, as the user gave it) starts every error
/// message.
///
/// ```
/// use armflow_scene_file::{parse, SceneSpec};
/// let spec = parse("[arm]\nlinks = [1.5, 1.0]\n", "seed.toml")?;
/// assert!(matches!(spec, SceneSpec::Planar(ref s) if s.links == [1.5, 1.0]));
/// let err = parse("[arm]\nlinks = [1.5, 1.0]\ncolour = 3\n", "bad.toml").unwrap_err();
/// assert!(err.to_string().starts_with("bad.toml: line 3: unknown field `colour`"));
/// # Ok::<(), armflow_scene_file::SceneFileError>(())
/// ```
pub fn parse(text: &str, name: &str) -> Result<SceneSpec, SceneFileError> {
    match schema(text, name)? {
        Schema::Spatial => spatial(text, name).map(SceneSpec::Spatial),
        Schema::Planar | Schema::Unknown => planar(text, name).map(SceneSpec::Planar),
    }
}

/// As [`parse`], for a tool that drives the planar arm: the scene's [`PlanarSpec`]. A spatial
/// scene is refused with a line naming `arm`.
///
/// ```
/// let s = armflow_scene_file::parse_planar("[arm]\nlinks = [1.5, 1.0]\n", "seed.toml")?;
/// assert_eq!(s.links, [1.5, 1.0]);
/// let e = armflow_scene_file::parse_planar("[arm]\nconvention = \"dh\"\n", "arm.toml");
/// assert!(e.unwrap_err().to_string().starts_with("arm.toml: arm: is a spatial arm"));
/// # Ok::<(), armflow_scene_file::SceneFileError>(())
/// ```
pub fn parse_planar(text: &str, name: &str) -> Result<PlanarSpec, SceneFileError> {
    match schema(text, name)? {
        Schema::Spatial => Err(wrong_arm(name, Problem::NotPlanar)),
        Schema::Planar | Schema::Unknown => planar(text, name),
    }
}

/// As [`parse`], for a tool that drives a spatial arm: the scene's [`SpatialSpec`], checked to
/// have free configurations. A planar scene is refused with a line naming `arm`.
///
/// ```
/// let text = "[arm]\nconvention = \"mdh\"\n\
///             [[arm.joints]]\na = 0.0\nalpha = 0.0\nd = 0.3\n\
///             [[arm.joints]]\na = 0.0\nalpha = 1.5707964\nd = 0.0\n";
/// let s = armflow_scene_file::parse_spatial(text, "two.toml")?;
/// assert_eq!(s.joints[0].d, 0.3);
/// let e = armflow_scene_file::parse_spatial("[arm]\nlinks = [1, 1]\n", "flat.toml");
/// assert!(e.unwrap_err().to_string().starts_with("flat.toml: arm: is a planar arm"));
/// # Ok::<(), armflow_scene_file::SceneFileError>(())
/// ```
pub fn parse_spatial(text: &str, name: &str) -> Result<SpatialSpec, SceneFileError> {
    match schema(text, name)? {
        Schema::Planar => Err(wrong_arm(name, Problem::NotSpatial)),
        Schema::Spatial | Schema::Unknown => spatial(text, name),
    }
}

/// Reads and checks the scene at `path`, of either schema; its display form names the file in
/// errors.
///
/// ```
/// let err = armflow_scene_file::read("missing.toml".as_ref()).unwrap_err();
/// assert!(err.to_string().starts_with("missing.toml: cannot read: "));
/// ```
pub fn read(path: &Path) -> Result<SceneSpec, SceneFileError> {
    read_with(path, parse)
}

/// Reads and checks the planar scene at `path`; its display form names the file in errors.
///
/// ```
/// let err = armflow_scene_file::read_planar("missing.toml".as_ref()).unwrap_err();
/// assert!(err.to_string().starts_with("missing.toml: cannot read: "));
/// ```
pub fn read_planar(path: &Path) -> Result<PlanarSpec, SceneFileError> {
    read_with(path, parse_planar)
}

/// Reads and checks the spatial scene at `path`; its display form names the file in errors.
///
/// ```
/// let err = armflow_scene_file::read_spatial("missing.toml".as_ref()).unwrap_err();
/// assert!(err.to_string().starts_with("missing.toml: cannot read: "));
/// ```
pub fn read_spatial(path: &Path) -> Result<SpatialSpec, SceneFileError> {
    read_with(path, parse_spatial)
}

/// `parse` applied to the text at `path`, named by its display form.
fn read_with<T>(
    path: &Path,
    parse: fn(&str, &str) -> Result<T, SceneFileError>,
) -> Result<T, SceneFileError> {
    let name = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => parse(&text, &name),
        Err(e) => Err(SceneFileError::Read {
            file: name,
            reason: e.to_string(),
        }),
    }
}

/// Which schema a file's `[arm]` keys choose.
enum Schema {
    /// `arm.links`.
    Planar,
    /// `arm.convention` or `arm.joints`.
    Spatial,
    /// Neither (or no `[arm]`, or text that is not TOML): the schema the caller expects
    /// reports what is missing.
    Unknown,
}

/// The schema of `text`, refusing a file with keys of both.
fn schema(text: &str, name: &str) -> Result<Schema, SceneFileError> {
    let Ok(Probe { arm: Some(arm) }) = toml::from_str::<Probe>(text) else {
        return Ok(Schema::Unknown);
    };
    let spatial_key = if arm.convention.is_some() {
        Some("arm.convention")
    } else if arm.joints.is_some() {
        Some("arm.joints")
    } else {
        None
    };
    // In a URDF scene `arm.links` holds the link tables, not the planar lengths.
    let urdf = arm.convention.as_ref().and_then(|c| c.as_str()) == Some("urdf");
    match (arm.links.is_some() && !urdf, spatial_key) {
        (true, Some(key)) => Err(SceneFileError::Invalid {
            file: name.to_string(),
            field: key.to_string(),
            problem: Problem::MixedSchema,
        }),
        (true, None) => Ok(Schema::Planar),
        (false, Some(_)) => Ok(Schema::Spatial),
        (false, None) => Ok(Schema::Unknown),
    }
}

/// The refusal of an arm of the other schema.
fn wrong_arm(name: &str, problem: Problem) -> SceneFileError {
    SceneFileError::Invalid {
        file: name.to_string(),
        field: "arm".to_string(),
        problem,
    }
}

/// Planar text, read and checked.
fn planar(text: &str, name: &str) -> Result<PlanarSpec, SceneFileError> {
    validate::planar(&from_toml::<RawScene>(text, name)?, name)
}

/// Spatial text, read, checked, and checked to have a free configuration.
fn spatial(text: &str, name: &str) -> Result<SpatialSpec, SceneFileError> {
    let spec = validate::spatial(&from_toml::<RawSpatialScene>(text, name)?, name)?;
    spec.check_free(name)?;
    Ok(spec)
}

/// `text` read by serde as `T`, a syntax or schema error as one line.
fn from_toml<T: DeserializeOwned>(text: &str, name: &str) -> Result<T, SceneFileError> {
    toml::from_str(text).map_err(|e| SceneFileError::Syntax {
        file: name.to_string(),
        line: e.span().map(|s| line_of(text, s.start)),
        message: e.message().trim().replace('\n', " "),
    })
}

/// 1-based line of byte offset `at` in `text`.
fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}
