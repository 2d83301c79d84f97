//! Reading a scene from text or from a file.

use crate::error::SceneError;
use crate::raw::RawScene;
use crate::spec::{PlanarSpec, SceneSpec};
use crate::validate;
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
/// # Ok::<(), armflow_scene_file::SceneError>(())
/// ```
pub fn parse(text: &str, name: &str) -> Result<SceneSpec, SceneError> {
    let raw: RawScene = toml::from_str(text).map_err(|e| SceneError::Syntax {
        file: name.to_string(),
        line: e.span().map(|s| line_of(text, s.start)),
        message: e.message().trim().replace('\n', " "),
    })?;
    validate::scene(&raw, name)
}

/// As [`parse`], for a tool that drives the planar arm: the scene's [`PlanarSpec`].
///
/// ```
/// let s = armflow_scene_file::parse_planar("[arm]\nlinks = [1.5, 1.0]\n", "seed.toml")?;
/// assert_eq!(s.links, [1.5, 1.0]);
/// # Ok::<(), armflow_scene_file::SceneError>(())
/// ```
pub fn parse_planar(text: &str, name: &str) -> Result<PlanarSpec, SceneError> {
    // Irrefutable while the planar arm is the only schema; a new one makes this a compile
    // error, to be answered with an error naming `[arm]`.
    let SceneSpec::Planar(spec) = parse(text, name)?;
    Ok(spec)
}

/// Reads and checks the planar scene at `path`; its display form names the file in errors.
///
/// ```
/// let err = armflow_scene_file::read_planar("missing.toml".as_ref()).unwrap_err();
/// assert!(err.to_string().starts_with("missing.toml: cannot read: "));
/// ```
pub fn read_planar(path: &Path) -> Result<PlanarSpec, SceneError> {
    let name = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => parse_planar(&text, &name),
        Err(e) => Err(SceneError::Read {
            file: name,
            reason: e.to_string(),
        }),
    }
}

/// 1-based line of byte offset `at` in `text`.
fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}
