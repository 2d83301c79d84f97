//! Figures for spatial arms: poses drawn in 3-D among the obstacles from two orthographic views,
//! and the joint-pair marginals of the model's samples against the reference's.
//!
//! The inputs are plain data ([`Solid`], [`Pose`]) so the figures do not depend on how the core
//! represents a spatial scene.
//!
//! | module | holds |
//! |---|---|
//! | [`render`] | the software 3-D renderer: camera, primitives, painter's order, supersampling |
//! | [`poses`] | the pose figure and its legend |
//! | [`pairs`] | the pair-marginal figure |
//! | [`text`] | tick steps and labels, counts |

pub mod pairs;
pub mod poses;
pub mod render;
pub mod text;

pub(crate) use pairs::pair_marginals;
pub(crate) use poses::arm_poses;

/// An obstacle of a spatial scene, in metres: the scene file's own sphere or box.
pub use armflow_scene_file::Obstacle as Solid;

/// A target the pose figure marks: a tool point, with the axes of the frame asked for (each a
/// unit vector in the world) for a pose goal.
pub struct Target {
    /// The point, metres.
    pub point: [f32; 3],
    /// The frame's x, y and z axes; `None` for a position goal.
    pub axes: Option<[[f32; 3]; 3]>,
}

impl Target {
    /// The target of `goal`.
    pub fn of(goal: &armflow_core::reach::Goal) -> Self {
        use armflow_core::reach::Goal;
        match goal {
            Goal::Pose { position, rotation } => {
                let m = rotation.to_rotation_matrix();
                let col = |j: usize| [m[(0, j)], m[(1, j)], m[(2, j)]];
                Self {
                    point: *position,
                    axes: Some([col(0), col(1), col(2)]),
                }
            }
            Goal::Position(p) => Self {
                point: *p,
                axes: None,
            },
        }
    }
}

/// One arm pose: its joints and capsules, and whether it collides.
pub struct Pose {
    /// The frame origins in metres, base first, drawn as joints.
    pub joints: Vec<[f32; 3]>,
    /// The links' capsules in the world: `(a, b, radius)`, several to a link where the scene
    /// has them.
    pub capsules: Vec<([f32; 3], [f32; 3], f32)>,
    /// Whether the pose collides (drawn in red).
    pub colliding: bool,
}

impl Pose {
    /// The pose of configuration `q` of `check`'s arm: its frame origins and capsules.
    pub(crate) fn of(check: &dyn armflow_scene_file::DynCheck, q: &[f32]) -> Self {
        Self {
            joints: check.points(q),
            capsules: check
                .capsules(q)
                .iter()
                .map(|c| (c.a, c.b, c.radius))
                .collect(),
            colliding: !check.is_free(q),
        }
    }

    /// The radius joints are drawn with: the mean capsule radius (0.05 without capsules).
    pub(crate) fn joint_radius(&self) -> f32 {
        if self.capsules.is_empty() {
            return 0.05;
        }
        self.capsules.iter().map(|c| c.2).sum::<f32>() / self.capsules.len() as f32
    }
}
