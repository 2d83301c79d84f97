//! A body's collision geometry in its own frame: mesh and box vertices (to fit capsules to),
//! and the primitives that map onto capsules exactly (a sphere, a cylinder, a capsule).

use crate::chain::{Body, finite};
use crate::error::ImportError;
use crate::pose::{Pose, V3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use urdf_rs::{Geometry, Robot};

/// A capsule that encloses a primitive exactly: the segment `a -> b` and a radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    /// One end, in the body's frame.
    pub a: V3,
    /// The other end.
    pub b: V3,
    /// The radius.
    pub radius: f64,
    /// The primitive's own volume (a cylinder's, not its capsule's).
    pub volume: f64,
}

/// One point set of a body: a mesh's or a box's vertices in the body's frame, and where they
/// came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Points {
    /// What it is: `mesh collision/link1.stl (link panda_link1)`.
    pub source: String,
    /// The vertices.
    pub vertices: Vec<V3>,
}

/// A body's collision geometry.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Geometry3 {
    /// Mesh and box vertices.
    pub points: Vec<Points>,
    /// Spheres, cylinders and capsules, each as the capsule that encloses it, with where it
    /// came from.
    pub primitives: Vec<(String, Primitive)>,
}

/// Where meshes are found: `package://NAME/...` through `packages`, other relative paths
/// against the URDF's folder.
pub struct Resolver<'a> {
    /// The URDF file, as given.
    pub urdf: &'a Path,
    /// `NAME -> DIR`.
    pub packages: &'a HashMap<String, PathBuf>,
}

impl Resolver<'_> {
    /// The file a mesh `filename` names.
    fn resolve(&self, filename: &str, element: &str) -> Result<PathBuf, ImportError> {
        let file = self.urdf.display().to_string();
        if let Some(rest) = filename.strip_prefix("package://") {
            let (name, tail) = rest.split_once('/').unwrap_or((rest, ""));
            return match self.packages.get(name) {
                Some(dir) => Ok(dir.join(tail)),
                None => Err(ImportError::new(
                    file,
                    element,
                    format!(
                        "mesh `{filename}`: package `{name}` is unknown: give --package {name}=DIR"
                    ),
                )),
            };
        }
        let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
        if path.is_absolute() {
            return Ok(path.to_path_buf());
        }
        let dir = self.urdf.parent().unwrap_or(Path::new("."));
        Ok(dir.join(path))
    }
}

/// The geometry of `body`, in its frame.
///
/// # Errors
/// A mesh that cannot be read, is in a format mesh-loader does not read, or has no vertices;
/// a non-finite number in an origin, a scale, a size or a vertex.
pub fn body_geometry(
    robot: &Robot,
    body: &Body,
    resolver: &Resolver<'_>,
) -> Result<Geometry3, ImportError> {
    let file = resolver.urdf.display().to_string();
    let mut out = Geometry3::default();
    for (name, pose) in &body.links {
        let Some(link) = robot.links.iter().find(|l| &l.name == name) else {
            continue;
        };
        for (i, c) in link.collision.iter().enumerate() {
            let element = format!("link `{name}` collision {i}");
            let (xyz, rpy) = (*c.origin.xyz, *c.origin.rpy);
            finite(&[&xyz, &rpy], &file, &element, "origin")?;
            let at = pose.then(&Pose::from_xyz_rpy(xyz, rpy));
            element_geometry(&c.geometry, &at, name, &element, resolver, &mut out)?;
        }
    }
    Ok(out)
}

/// One collision element's geometry, placed by `at`, added to `out`.
fn element_geometry(
    g: &Geometry,
    at: &Pose,
    link: &str,
    element: &str,
    resolver: &Resolver<'_>,
    out: &mut Geometry3,
) -> Result<(), ImportError> {
    let file = resolver.urdf.display().to_string();
    let positive = |v: f64, what: &str| {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(ImportError::new(
                &file,
                element,
                format!("{what} must be finite and not negative, got {v}"),
            ))
        }
    };
    use std::f64::consts::PI;
    match g {
        Geometry::Box { size } => {
            let [x, y, z] = [0, 1, 2].map(|k| positive(size[k], "box size").map(|v| v / 2.0));
            let (x, y, z) = (x?, y?, z?);
            let mut vertices = Vec::new();
            for sx in [-x, x] {
                for sy in [-y, y] {
                    for sz in [-z, z] {
                        vertices.push(at.apply([sx, sy, sz]));
                    }
                }
            }
            let source = format!("box {:?} (link {link})", size.0);
            out.points.push(Points { source, vertices });
        }
        Geometry::Sphere { radius } => {
            let r = positive(*radius, "sphere radius")?;
            let c = at.apply([0.0; 3]);
            let p = Primitive {
                a: c,
                b: c,
                radius: r,
                volume: 4.0 / 3.0 * PI * r * r * r,
            };
            out.primitives
                .push((format!("sphere r {r} (link {link})"), p));
        }
        Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
            let r = positive(*radius, "radius")?;
            let l = positive(*length, "length")?;
            let cylinder = matches!(g, Geometry::Cylinder { .. });
            let volume = PI * r * r * l
                + if cylinder {
                    0.0
                } else {
                    4.0 / 3.0 * PI * r * r * r
                };
            let p = Primitive {
                a: at.apply([0.0, 0.0, -l / 2.0]),
                b: at.apply([0.0, 0.0, l / 2.0]),
                radius: r,
                volume,
            };
            let what = if cylinder { "cylinder" } else { "capsule" };
            out.primitives
                .push((format!("{what} r {r} length {l} (link {link})"), p));
        }
        Geometry::Mesh { filename, scale } => {
            let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
            finite(&[&scale], &file, element, "mesh scale")?;
            let path = resolver.resolve(filename, element)?;
            let vertices = read_mesh(&path)?
                .into_iter()
                .map(|v| at.apply([v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]]))
                .collect();
            let source = format!("mesh {} (link {link})", path.display());
            out.points.push(Points { source, vertices });
        }
    }
    Ok(())
}

/// The vertices of the mesh file at `path` (STL, OBJ or COLLADA), in `f64`.
///
/// # Errors
/// A file that cannot be read, is in another format, does not parse, has no vertices or holds
/// a non-finite one; the error names the file.
pub fn read_mesh(path: &Path) -> Result<Vec<V3>, ImportError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| ImportError::new(&file, "mesh", format!("cannot read: {e}")))?;
    mesh_vertices(&bytes, path)
}

/// The vertices of mesh bytes, the format told by `path`'s extension (or the bytes).
///
/// # Errors
/// As [`read_mesh`].
pub fn mesh_vertices(bytes: &[u8], path: &Path) -> Result<Vec<V3>, ImportError> {
    let file = path.display().to_string();
    let scene = mesh_loader::Loader::default()
        .merge_meshes(true)
        .load_from_slice(bytes, path)
        .map_err(|e| ImportError::new(&file, "mesh", format!("cannot load: {e}")))?;
    let vertices: Vec<V3> = scene
        .meshes
        .iter()
        .flat_map(|m| m.vertices.iter())
        .map(|v| v.map(f64::from))
        .collect();
    if vertices.is_empty() {
        return Err(ImportError::new(&file, "mesh", "has no vertices"));
    }
    if vertices.iter().flatten().any(|c| !c.is_finite()) {
        return Err(ImportError::new(&file, "mesh", "holds a non-finite vertex"));
    }
    Ok(vertices)
}
