//! From the raw schema to a spec: every number rounded once to `f32`, then checked, in file
//! order, so the first bad value is the one reported. The planar schema is checked here, the
//! spatial one in [`spatial`].

mod spatial;
mod urdf;

use crate::error::{Problem, SceneFileError};
use crate::limits::{MAX_JOINTS, MAX_OBSTACLES, MIN_JOINTS};
use crate::raw::{RawObstacle, RawScene, RawSpatialScene};
use crate::spec::{Circle, PlanarSpec, SpatialSpec};

/// Checks a planar file read by serde; `file` starts every error message.
pub(crate) fn planar(raw: &RawScene, file: &str) -> Result<PlanarSpec, SceneFileError> {
    let links = links(&raw.arm.links).map_err(|found| invalid(file, found))?;
    let obstacles = circles(&raw.obstacles).map_err(|found| invalid(file, found))?;
    Ok(PlanarSpec { links, obstacles })
}

/// Checks a spatial file read by serde; `file` starts every error message.
pub(crate) fn spatial(raw: &RawSpatialScene, file: &str) -> Result<SpatialSpec, SceneFileError> {
    spatial::scene(raw).map_err(|found| invalid(file, found))
}

/// A problem and the field it is in.
type Found = (String, Problem);

/// The error for `found` in `file`.
pub(crate) fn invalid(file: &str, (field, problem): Found) -> SceneFileError {
    SceneFileError::Invalid {
        file: file.to_string(),
        field,
        problem,
    }
}

/// `[arm] links`: a count in range, each one positive and finite as an `f32`.
fn links(raw: &[f64]) -> Result<Vec<f32>, Found> {
    let found = raw.len();
    if !(MIN_JOINTS..=MAX_JOINTS).contains(&found) {
        return Err(("arm.links".into(), Problem::LinkCount { found }));
    }
    raw.iter()
        .enumerate()
        .map(|(i, &l)| positive(l).map_err(|p| (format!("arm.links[{i}]"), p)))
        .collect()
}

/// `[[obstacles]]`: at most [`MAX_OBSTACLES`], each centre finite and each radius positive and
/// finite as `f32`.
fn circles(raw: &[RawObstacle]) -> Result<Vec<Circle>, Found> {
    if raw.len() > MAX_OBSTACLES {
        let found = raw.len();
        return Err(("obstacles".into(), Problem::TooManyObstacles { found }));
    }
    raw.iter()
        .enumerate()
        .map(|(i, o)| {
            let [x, y] = o.center;
            let coordinate =
                |k: usize, c| finite(c).map_err(|p| (format!("obstacles[{i}].center[{k}]"), p));
            let center = [coordinate(0, x)?, coordinate(1, y)?];
            let radius = positive(o.radius).map_err(|p| (format!("obstacles[{i}].radius"), p))?;
            Ok(Circle { center, radius })
        })
        .collect()
}

/// `v` rounded to `f32`, if that is finite.
fn finite(v: f64) -> Result<f32, Problem> {
    let f = v as f32;
    if f.is_finite() {
        Ok(f)
    } else {
        Err(Problem::NotFinite { value: v })
    }
}

/// `v` rounded to `f32`, if that is finite and above zero.
fn positive(v: f64) -> Result<f32, Problem> {
    let f = finite(v)?;
    if f > 0.0 {
        Ok(f)
    } else {
        Err(Problem::NotPositive { value: v })
    }
}
