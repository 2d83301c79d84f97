//! The chain from the base link to the tip link: its revolute joints with fixed joints folded
//! into the next origin, the links each joint's body carries, and the tip.

use crate::error::ImportError;
use crate::pose::{Pose, V3, norm};
use std::collections::HashMap;
use urdf_rs::{JointType, Robot};

/// One revolute joint of the chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Its URDF name.
    pub name: String,
    /// Its origin in the previous body's frame (fixed joints before it folded in).
    pub origin: Pose,
    /// Whether `origin` is the URDF's own (no fixed joint folded in), so its numbers are copied.
    pub verbatim: Option<(V3, V3)>,
    /// The unit axis.
    pub axis: V3,
    /// `Some([lower, upper])` for a revolute joint, `None` for a continuous one.
    pub limits: Option<[f64; 2]>,
}

/// A body: the link a joint turns (or the base link), and the links fixed to it.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Each link and its pose in the body's frame (the first is the body's own link, at the
    /// identity).
    pub links: Vec<(String, Pose)>,
}

impl Body {
    /// The body's name: its first link's.
    pub fn name(&self) -> &str {
        self.links.first().map_or("", |(n, _)| n.as_str())
    }
}

/// The chain from the base link to the tip link.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The revolute joints, base first.
    pub joints: Vec<Joint>,
    /// The bodies: the base link's, then one per joint.
    pub bodies: Vec<Body>,
    /// The fixed transform from the last joint's frame to the tip link's frame, and its URDF
    /// numbers when it is one joint's origin or none.
    pub tip: Pose,
    /// `tip` as URDF numbers, when it is copied verbatim.
    pub tip_verbatim: Option<(V3, V3)>,
}

/// The chain of `robot` from link `base` to link `tip`; `file` names the URDF in errors.
///
/// # Errors
/// A link that is not in the file, a chain that does not connect them, a joint that is not
/// revolute, continuous or fixed, a non-finite number, a zero axis, revolute limits that are
/// not `lower < upper`.
pub fn chain(robot: &Robot, base: &str, tip: &str, file: &str) -> Result<Chain, ImportError> {
    for (flag, name) in [("--base-link", base), ("--tip-link", tip)] {
        if !robot.links.iter().any(|l| l.name == name) {
            let problem = format!("no link named `{name}` in the file");
            return Err(ImportError::new(file, flag, problem));
        }
    }
    let parent_joint: HashMap<&str, &urdf_rs::Joint> = robot
        .joints
        .iter()
        .map(|j| (j.child.link.as_str(), j))
        .collect();
    let mut path = Vec::new();
    let mut at = tip;
    while at != base {
        let Some(j) = parent_joint.get(at) else {
            let problem = format!("no chain of joints leads from link `{base}` to link `{tip}`");
            return Err(ImportError::new(file, "--tip-link", problem));
        };
        if path.len() > robot.joints.len() {
            return Err(ImportError::new(file, "joints", "the joints form a loop"));
        }
        path.push(*j);
        at = j.parent.link.as_str();
    }
    path.reverse();
    fold(&path, base, file)
}

/// The chain of joints `path` (from `base`), fixed joints folded.
fn fold(path: &[&urdf_rs::Joint], base: &str, file: &str) -> Result<Chain, ImportError> {
    let mut joints = Vec::new();
    let mut bodies = vec![Body {
        links: vec![(base.to_string(), Pose::IDENTITY)],
    }];
    // The fixed transform since the current body's frame, and whether it is one URDF origin.
    let mut fixed = Pose::IDENTITY;
    let mut fixed_verbatim: Option<(V3, V3)> = Some(([0.0; 3], [0.0; 3]));
    for j in path {
        let element = format!("joint `{}`", j.name);
        let (xyz, rpy) = (*j.origin.xyz, *j.origin.rpy);
        finite(&[&xyz, &rpy], file, &element, "origin")?;
        let origin = Pose::from_xyz_rpy(xyz, rpy);
        let verbatim = fixed.is_identity().then_some((xyz, rpy));
        match j.joint_type {
            JointType::Fixed => {
                fixed = fixed.then(&origin);
                fixed_verbatim = verbatim;
                if let Some(body) = bodies.last_mut() {
                    body.links.push((j.child.link.clone(), fixed));
                }
            }
            JointType::Revolute | JointType::Continuous => {
                joints.push(revolute(j, fixed.then(&origin), verbatim, file)?);
                bodies.push(Body {
                    links: vec![(j.child.link.clone(), Pose::IDENTITY)],
                });
                fixed = Pose::IDENTITY;
                fixed_verbatim = Some(([0.0; 3], [0.0; 3]));
            }
            ref other => {
                let problem = format!(
                    "a {} joint inside the chain; armflow takes revolute, continuous and fixed \
                     joints only",
                    kind(other)
                );
                return Err(ImportError::new(file, element, problem));
            }
        }
    }
    let n = joints.len();
    if !(2..=8).contains(&n) {
        let problem = format!("the chain has {n} revolute joints; armflow takes 2 to 8");
        return Err(ImportError::new(file, "--base-link/--tip-link", problem));
    }
    Ok(Chain {
        joints,
        bodies,
        tip: fixed,
        tip_verbatim: fixed_verbatim,
    })
}

/// A revolute or continuous joint with its (folded) origin.
fn revolute(
    j: &urdf_rs::Joint,
    origin: Pose,
    verbatim: Option<(V3, V3)>,
    file: &str,
) -> Result<Joint, ImportError> {
    let element = format!("joint `{}`", j.name);
    let axis = *j.axis.xyz;
    finite(&[&axis], file, &element, "axis")?;
    let length = norm(axis);
    if length < 1e-9 {
        return Err(ImportError::new(file, element, "the axis is zero"));
    }
    let axis = axis.map(|c| c / length);
    let limits = match j.joint_type {
        JointType::Continuous => None,
        _ => {
            let [lo, hi] = [j.limit.lower, j.limit.upper];
            if !(lo.is_finite() && hi.is_finite()) {
                let problem = "limit lower or upper is not finite (a revolute joint needs both)";
                return Err(ImportError::new(file, element, problem));
            }
            if lo >= hi {
                let problem = format!("limit lower {lo} is not below upper {hi}");
                return Err(ImportError::new(file, element, problem));
            }
            Some([lo, hi])
        }
    };
    Ok(Joint {
        name: j.name.clone(),
        origin,
        verbatim,
        axis,
        limits,
    })
}

/// Limits `[lo, hi]` rounded inward to `f32`: no configuration inside them is outside the
/// URDF's.
///
/// ```
/// let [lo, hi] = armflow_urdf::chain::inward([-2.8973, 2.8973]);
/// assert!(f64::from(lo) >= -2.8973 && f64::from(hi) <= 2.8973);
/// assert_eq!(hi, 2.8972998);
/// ```
pub fn inward([lo, hi]: [f64; 2]) -> [f32; 2] {
    let (mut l, mut h) = (lo as f32, hi as f32);
    if f64::from(l) < lo {
        l = l.next_up();
    }
    if f64::from(h) > hi {
        h = h.next_down();
    }
    [l, h]
}

/// Refuses a non-finite number among `values`, naming `what` of `element`.
pub(crate) fn finite(
    values: &[&[f64]],
    file: &str,
    element: &str,
    what: &str,
) -> Result<(), ImportError> {
    if values.iter().all(|v| v.iter().all(|x| x.is_finite())) {
        return Ok(());
    }
    Err(ImportError::new(
        file,
        element,
        format!("{what} holds a non-finite number"),
    ))
}

/// A joint type as URDF spells it.
fn kind(t: &JointType) -> &'static str {
    match t {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}
