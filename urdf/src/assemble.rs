//! The import from end to end: parse, chain, geometry, capsules, pairs, text, and the scene
//! read back by the scene-file crate as every tool will read it.

use crate::capsules::{self, BodyCapsules};
use crate::chain::{self, Chain};
use crate::error::ImportError;
use crate::geometry::{self, Resolver};
use crate::pairs::{self, DRAWS, Disabled};
use crate::write::{self, SkipReason, Written};
use armflow_core::spatial::{MAX_CAPSULES, Origin, UrdfJoint};
use armflow_scene_file::{Convention, Joint, Link, LinkCapsule, SpatialSpec, Tool};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// What to import.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The URDF file.
    pub urdf: PathBuf,
    /// The link the chain starts at (the scene's world frame).
    pub base_link: String,
    /// The link it ends at.
    pub tip_link: String,
    /// `package://NAME/...` resolves to `DIR/...`.
    pub packages: HashMap<String, PathBuf>,
    /// The SRDF, for its `<disable_collisions>`.
    pub srdf: Option<PathBuf>,
    /// A tool point in the tip link's frame.
    pub tool: Option<[f64; 3]>,
    /// Capsules per link for meshes and boxes: 1, or 2 where two are much tighter.
    pub capsules_per_link: usize,
}

impl Options {
    /// An import of `urdf` from `base_link` to `tip_link`, no packages, no SRDF, no tool, up to
    /// two capsules a link.
    pub fn new(urdf: &Path, base_link: &str, tip_link: &str) -> Self {
        Self {
            urdf: urdf.to_path_buf(),
            base_link: base_link.into(),
            tip_link: tip_link.into(),
            packages: HashMap::new(),
            srdf: None,
            tool: None,
            capsules_per_link: 2,
        }
    }
}

/// An imported robot: the scene text and what it says.
#[derive(Clone, Debug)]
pub struct Import {
    /// The `SCENE.toml` text.
    pub scene: String,
    /// The scene as the scene-file crate reads the text back.
    pub spec: SpatialSpec,
    /// The chain.
    pub chain: Chain,
    /// Each link's capsules and what they enclose.
    pub bodies: Vec<BodyCapsules>,
    /// Each link's mesh and box vertices in its frame (for checking the enclosure).
    pub vertices: Vec<Vec<[f64; 3]>>,
}

/// Imports `opts.urdf` as a scene.
///
/// # Errors
/// One [`ImportError`] line for anything malformed: an unreadable file, a link or chain that
/// is not there, a joint armflow does not take, a mesh that cannot be read or is empty, a
/// non-finite number, more capsules than the core holds, or a scene the scene-file crate
/// refuses.
pub fn import(opts: &Options) -> Result<Import, ImportError> {
    let file = opts.urdf.display().to_string();
    let text = std::fs::read_to_string(&opts.urdf)
        .map_err(|e| ImportError::new(&file, "urdf", format!("cannot read: {e}")))?;
    import_text(&text, opts)
}

/// Imports URDF `text` as if read from `opts.urdf` (mesh paths resolve against its folder).
///
/// # Errors
/// As [`import`].
pub fn import_text(text: &str, opts: &Options) -> Result<Import, ImportError> {
    let file = opts.urdf.display().to_string();
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| ImportError::new(&file, "urdf", e.to_string()))?;
    let chain = chain::chain(&robot, &opts.base_link, &opts.tip_link, &file)?;
    let resolver = Resolver {
        urdf: &opts.urdf,
        packages: &opts.packages,
    };
    let mut bodies = Vec::new();
    let mut vertices = Vec::new();
    for body in &chain.bodies {
        let g = geometry::body_geometry(&robot, body, &resolver)?;
        vertices.push(
            g.points
                .iter()
                .flat_map(|p| p.vertices.iter().copied())
                .collect(),
        );
        bodies.push(capsules::body_capsules(&g, opts.capsules_per_link.max(1)));
    }
    within_budget(&mut bodies, &file)?;
    let mut spec = spec_of(&chain, &bodies, opts.tool);
    let srdf = match &opts.srdf {
        Some(p) => pairs::read_srdf(p)?,
        None => Vec::new(),
    };
    let (skip, foreign) = skipped(&spec, &chain, &srdf)?;
    spec.skip = skip.iter().map(|&((a, b), _)| [a, b]).collect();
    let srdf_name = opts.srdf.as_ref().map(|p| p.display().to_string());
    let scene = write::scene(&Written {
        urdf: &file,
        srdf: srdf_name.as_deref(),
        base: &opts.base_link,
        tip: &opts.tip_link,
        chain: &chain,
        bodies: &bodies,
        tool: opts.tool,
        skip: &skip,
        foreign: &foreign,
    });
    let spec = armflow_scene_file::parse_spatial(&scene, "the imported scene")
        .map_err(|e| ImportError::new(&file, "scene", e.to_string()))?;
    Ok(Import {
        scene,
        spec,
        chain,
        bodies,
        vertices,
    })
}

/// Merges split links back into one capsule, least gain first, until the scene holds at most
/// [`MAX_CAPSULES`].
fn within_budget(bodies: &mut [BodyCapsules], file: &str) -> Result<(), ImportError> {
    loop {
        let total: usize = bodies.iter().map(|b| b.capsules.len()).sum();
        if total <= MAX_CAPSULES {
            return Ok(());
        }
        let cheapest = bodies
            .iter()
            .enumerate()
            .filter_map(|(i, b)| {
                let fit = b.fit.as_ref().filter(|f| f.capsules.len() > 1)?;
                Some((i, fit.single_volume - fit.volume()))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let Some((i, _)) = cheapest else {
            let problem = format!(
                "{total} capsules for the chain's collision geometry; the core holds {MAX_CAPSULES}"
            );
            return Err(ImportError::new(file, "collision", problem));
        };
        if let Some(b) = bodies.get_mut(i) {
            let Some(fit) = b.fit.as_mut() else { continue };
            let points: Vec<_> = fit
                .capsules
                .iter()
                .flat_map(|(_, p)| p.iter().copied())
                .collect();
            let one = crate::fit::fit_one(&points, 3, 160);
            fit.capsules = vec![(crate::fit::Fitted::enclosing(one.a, one.b, &points), points)];
            let primitives = b.capsules.len() - 2;
            let tail: Vec<_> = b.capsules.split_off(2);
            debug_assert_eq!(tail.len(), primitives);
            b.capsules = capsules::written(fit);
            b.capsules.extend(tail);
        }
    }
}

/// The scene (no obstacles, nothing skipped) as the scene-file crate holds it.
fn spec_of(chain: &Chain, bodies: &[BodyCapsules], tool: Option<[f64; 3]>) -> SpatialSpec {
    let f = |v: [f64; 3]| v.map(|c| c as f32);
    let joints = chain
        .joints
        .iter()
        .map(|j| {
            let (xyz, rpy) = j.verbatim.unwrap_or((j.origin.t, j.origin.rpy()));
            Joint {
                a: 0.0,
                alpha: 0.0,
                d: 0.0,
                offset: 0.0,
                radius: 0.0,
                limits: j.limits.map(chain::inward),
                urdf: Some(UrdfJoint {
                    origin: Origin {
                        xyz: f(xyz),
                        rpy: f(rpy),
                    },
                    axis: f(j.axis),
                }),
            }
        })
        .collect();
    let links = chain
        .bodies
        .iter()
        .zip(bodies)
        .map(|(b, c)| Link {
            name: Some(b.name().to_string()),
            capsules: c
                .capsules
                .iter()
                .map(|c| LinkCapsule {
                    a: c.a,
                    b: c.b,
                    radius: c.radius,
                })
                .collect(),
        })
        .collect();
    let (xyz, rpy) = chain.tip_verbatim.unwrap_or((chain.tip.t, chain.tip.rpy()));
    SpatialSpec {
        convention: Convention::Urdf,
        base: [0.0; 3],
        tool: tool.map(|t| Tool {
            point: f(t),
            radius: 0.0,
        }),
        joints,
        links,
        tip: Origin {
            xyz: f(xyz),
            rpy: f(rpy),
        },
        obstacles: Vec::new(),
        skip: Vec::new(),
    }
}

/// The pairs to skip and why: the SRDF's disabled pairs between two non-adjacent links of the
/// chain, then the pairs touching in every one of [`DRAWS`] draws; and the SRDF pairs naming a
/// link outside the chain.
type Skipped = (Vec<((usize, usize), SkipReason)>, Vec<Disabled>);

fn skipped(spec: &SpatialSpec, chain: &Chain, srdf: &[Disabled]) -> Result<Skipped, ImportError> {
    let body_of = |name: &str| {
        chain
            .bodies
            .iter()
            .position(|b| b.links.iter().any(|(n, _)| n == name))
    };
    let mut skip: Vec<((usize, usize), SkipReason)> = Vec::new();
    let mut foreign = Vec::new();
    for d in srdf {
        match (body_of(&d.links[0]), body_of(&d.links[1])) {
            (Some(a), Some(b)) => {
                let pair = (a.min(b), a.max(b));
                if pair.1 >= pair.0 + 2 && !skip.iter().any(|(p, _)| *p == pair) {
                    skip.push((pair, SkipReason::Srdf(d.reason.clone())));
                }
            }
            _ => foreign.push(d.clone()),
        }
    }
    for ((a, b), n) in pairs::contact_counts(spec)? {
        if n == DRAWS && !skip.iter().any(|(p, _)| *p == (a, b)) {
            skip.push(((a, b), SkipReason::AlwaysTouching));
        }
    }
    skip.sort_by_key(|(p, _)| *p);
    Ok((skip, foreign))
}
