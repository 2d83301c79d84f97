//! Serial chains in space: Denavit-Hartenberg tables or URDF joints, and forward kinematics.

use super::frame::{self, IDENTITY, M3, Origin};
use super::urdf::{Fixed, Prepared, UrdfJoint};
use super::vec3::{V3, axpy, finite, lin};
use crate::error::SceneError;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// The most links a spatial arm has: one per joint, plus the tool link of a DH chain or the
/// base link of a URDF chain.
///
/// # Example
/// ```
/// use armflow_core::spatial::MAX_LINKS;
/// assert_eq!(MAX_LINKS, armflow_core::arch::MAX_JOINTS as usize + 1);
/// ```
pub const MAX_LINKS: usize = crate::arch::MAX_JOINTS as usize + 1;

/// The most points [`Chain::points`] returns: the base, one frame origin per joint, the tool.
///
/// # Example
/// ```
/// use armflow_core::spatial::{MAX_LINKS, MAX_POINTS};
/// assert_eq!(MAX_POINTS, MAX_LINKS + 1);
/// ```
pub const MAX_POINTS: usize = MAX_LINKS + 1;

/// How a chain's joints are written.
///
/// With `theta_i = q_i + offset_i`, the transform from frame `i - 1` to frame `i` is
/// - [`Dh`](Self::Dh) (standard): `Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`;
/// - [`Mdh`](Self::Mdh) (modified, Craig's): `Rx(alpha_i) Tx(a_i) Rz(theta_i) Tz(d_i)`;
/// - [`Urdf`](Self::Urdf): `T_origin_i Rot(axis_i, q_i)` (see [`UrdfJoint`]).
///
/// # Example
/// ```
/// use armflow_core::spatial::Convention;
/// assert_ne!(Convention::Dh, Convention::Mdh);
/// assert!(Convention::Mdh.is_dh() && !Convention::Urdf.is_dh());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Standard DH: `Rz(theta) Tz(d) Tx(a) Rx(alpha)`.
    Dh,
    /// Modified DH (Craig): `Rx(alpha) Tx(a) Rz(theta) Tz(d)`.
    Mdh,
    /// URDF: a fixed origin (`xyz`, `rpy`), then a turn about a unit axis.
    Urdf,
}

impl Convention {
    /// Whether this is one of the two Denavit-Hartenberg conventions.
    ///
    /// # Example
    /// ```
    /// assert!(armflow_core::spatial::Convention::Dh.is_dh());
    /// ```
    pub const fn is_dh(self) -> bool {
        matches!(self, Self::Dh | Self::Mdh)
    }
}

/// One row of a Denavit-Hartenberg table (lengths in the scene's unit, angles in radians).
///
/// # Example
/// ```
/// use armflow_core::spatial::DhJoint;
/// let elbow = DhJoint { a: 0.425, ..DhJoint::default() };
/// assert_eq!((elbow.alpha, elbow.d, elbow.offset), (0.0, 0.0, 0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DhJoint {
    /// Link length: the translation along x.
    pub a: f32,
    /// Link twist: the rotation about x.
    pub alpha: f32,
    /// Link offset: the translation along z.
    pub d: f32,
    /// Added to the joint angle before it turns the frame about z.
    pub offset: f32,
}

/// The world positions of a chain's frame origins and tool point, at most [`MAX_POINTS`].
///
/// # Example
/// ```
/// use armflow_core::spatial::{Chain, Convention, DhJoint};
/// let chain = Chain::new(Convention::Dh, [DhJoint { a: 1.0, ..DhJoint::default() }], [0.0; 3], None)?;
/// let points = chain.points(&[0.0]);
/// assert_eq!(points.as_slice(), &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
/// assert_eq!((points.len(), points.is_empty()), (2, false));
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Points {
    points: [V3; MAX_POINTS],
    len: usize,
}

impl Points {
    const EMPTY: Self = Self {
        points: [[0.0; 3]; MAX_POINTS],
        len: 0,
    };

    /// The points, base first.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 2], [0.0, 0.0, 1.0], None)?;
    /// assert!(chain.points(&[0.3, 0.4]).as_slice().iter().all(|p| *p == [0.0, 0.0, 1.0]));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn as_slice(&self) -> &[[f32; 3]] {
        self.points.get(..self.len).unwrap_or(&[])
    }

    /// How many points there are: joints + 1, and one more with a tool.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 3], [0.0; 3], Some([0.0; 3]))?;
    /// assert_eq!(chain.points(&[0.0; 3]).len(), 5);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no points (never the case for points a chain returns: the base is
    /// always there).
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention};
    /// let chain = Chain::<0>::new(Convention::Mdh, [], [0.0; 3], None)?;
    /// assert!(!chain.points(&[]).is_empty());
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn push(&mut self, p: V3) {
        if let Some(slot) = self.points.get_mut(self.len) {
            *slot = p;
            self.len += 1;
        }
    }
}

/// A serial chain of `N` revolute joints: a Denavit-Hartenberg table or URDF joints, a base
/// position and an optional tool point.
///
/// Frame 0 is the base frame: the world axes, moved to `base`. Frame `i` (1 to `N`) is frame
/// `i - 1` carried by joint `i - 1`'s transform (see [`Convention`]). The tool point is given in
/// the tip frame: frame `N` for a DH chain, frame `N` carried by the chain's fixed tip origin
/// for a URDF one ([`Chain::urdf`]). `N` is at most [`MAX_JOINTS`](crate::arch::MAX_JOINTS); a
/// larger `N` does not compile.
///
/// # Example
/// ```
/// use armflow_core::spatial::{Chain, Convention, DhJoint};
/// use core::f32::consts::FRAC_PI_2;
/// // Two unit links in the xy plane.
/// let link = DhJoint { a: 1.0, ..DhJoint::default() };
/// let chain = Chain::new(Convention::Dh, [link; 2], [0.0; 3], None)?;
/// let tip = chain.points(&[FRAC_PI_2, -FRAC_PI_2]).as_slice()[2];
/// assert!((tip[0] - 1.0).abs() < 1e-6 && (tip[1] - 1.0).abs() < 1e-6 && tip[2] == 0.0);
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
///
/// More joints than [`MAX_JOINTS`](crate::arch::MAX_JOINTS) is a build error, not a runtime one:
/// ```compile_fail
/// use armflow_core::spatial::{Chain, Convention, DhJoint};
/// let nine = Chain::new(Convention::Dh, [DhJoint::default(); 9], [0.0; 3], None);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chain<const N: usize> {
    joints: Joints<N>,
    base: V3,
    tool: Option<V3>,
}

/// The joints of a chain in their convention, with what each needs at run time.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Joints<const N: usize> {
    /// A Denavit-Hartenberg table.
    Dh {
        /// [`Convention::Dh`] or [`Convention::Mdh`].
        convention: Convention,
        /// The rows, base joint first.
        rows: [DhJoint; N],
        /// `[sin alpha, cos alpha]` per joint, for the hand-written kinematics.
        twist_trig: [[f32; 2]; N],
        /// `Rx(alpha)` per joint, for the nalgebra kinematics.
        twist: [UnitQuaternion<f32>; N],
    },
    /// URDF joints.
    Urdf {
        /// The joints, base joint first.
        rows: [UrdfJoint; N],
        /// Their run-time form.
        prepared: [Prepared; N],
        /// The fixed transform from frame `N` to the tip frame.
        tip: Origin,
        /// Its run-time form.
        tip_fixed: Fixed,
    },
}

/// The world frames of a URDF chain's bodies: frame 0 (the base) to frame `N`.
pub(crate) type BodyFrames = [(M3, V3); MAX_LINKS];

impl<const N: usize> Chain<N> {
    /// A Denavit-Hartenberg chain from its convention, its table (base joint first), the base
    /// position and the tool point in the last frame; every number must be finite.
    ///
    /// # Errors
    /// [`SceneError::BadJoint`] for a row with a non-finite entry (or with
    /// [`Convention::Urdf`], which takes [`Chain::urdf`]), [`SceneError::BadPoint`] for a
    /// non-finite base or tool coordinate.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{spatial::{Chain, Convention, DhJoint}, SceneError};
    /// let bad = DhJoint { d: f32::NAN, ..DhJoint::default() };
    /// let err = Chain::new(Convention::Dh, [DhJoint::default(), bad], [0.0; 3], None);
    /// assert_eq!(err, Err(SceneError::BadJoint { index: 1 }));
    /// ```
    pub fn new(
        convention: Convention,
        joints: [DhJoint; N],
        base: [f32; 3],
        tool: Option<[f32; 3]>,
    ) -> Result<Self, SceneError> {
        if !convention.is_dh() {
            return Err(SceneError::BadJoint { index: 0 });
        }
        for (index, j) in joints.iter().enumerate() {
            if !finite([j.a, j.alpha, j.d]) || !j.offset.is_finite() {
                return Err(SceneError::BadJoint { index });
            }
        }
        check_points(base, tool)?;
        Ok(Self::build(convention, joints, base, tool))
    }

    /// A URDF chain: its revolute joints (base joint first; fixed joints folded into the next
    /// origin), the fixed `tip` transform from the last joint's frame to the tip frame, the
    /// base position and the tool point in the tip frame.
    ///
    /// # Errors
    /// [`SceneError::BadJoint`] for a joint with a non-finite number or an axis whose length
    /// is not 1 (within [`AXIS_TOLERANCE`](super::urdf::AXIS_TOLERANCE));
    /// [`SceneError::BadPoint`] for a non-finite base, tool or tip.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, Origin, UrdfJoint};
    /// // A vertical joint 0.3 up, then one 0.4 further about the y axis; the tip 0.1 beyond.
    /// let joints = [
    ///     UrdfJoint::z(Origin::translation([0.0, 0.0, 0.3])),
    ///     UrdfJoint { origin: Origin::translation([0.0, 0.0, 0.4]), axis: [0.0, 1.0, 0.0] },
    /// ];
    /// let chain = Chain::urdf(joints, Origin::translation([0.0, 0.0, 0.1]), [0.0; 3], None)?;
    /// assert_eq!(chain.convention(), Convention::Urdf);
    /// let tip = chain.tip(&[0.0, core::f32::consts::FRAC_PI_2]).translation.vector;
    /// assert!((tip.x - 0.1).abs() < 1e-6 && (tip.z - 0.7).abs() < 1e-6);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn urdf(
        joints: [UrdfJoint; N],
        tip: Origin,
        base: [f32; 3],
        tool: Option<[f32; 3]>,
    ) -> Result<Self, SceneError> {
        const { assert!(N <= crate::arch::MAX_JOINTS as usize) };
        if let Some(index) = joints.iter().position(|j| !j.is_valid()) {
            return Err(SceneError::BadJoint { index });
        }
        check_points(base, tool)?;
        if !tip.is_finite() {
            return Err(SceneError::BadPoint { what: "tip" });
        }
        let mut prepared = [Prepared::IDENTITY; N];
        for (p, j) in prepared.iter_mut().zip(&joints) {
            *p = Prepared::new(j);
        }
        Ok(Self {
            joints: Joints::Urdf {
                rows: joints,
                prepared,
                tip,
                tip_fixed: Fixed::new(&tip),
            },
            base,
            tool,
        })
    }

    /// A DH chain from checked parts: precomputes what does not depend on the joint angles.
    pub(crate) fn build(
        convention: Convention,
        rows: [DhJoint; N],
        base: V3,
        tool: Option<V3>,
    ) -> Self {
        const {
            assert!(
                N <= crate::arch::MAX_JOINTS as usize,
                "a spatial chain has at most MAX_JOINTS joints"
            )
        };
        let mut twist_trig = [[0.0, 1.0]; N];
        let mut twist = [UnitQuaternion::identity(); N];
        for ((trig, rx), j) in twist_trig.iter_mut().zip(&mut twist).zip(&rows) {
            let (s, c) = libm::sincosf(j.alpha);
            *trig = [s, c];
            *rx = turn(&Vector3::x_axis(), j.alpha);
        }
        Self {
            joints: Joints::Dh {
                convention,
                rows,
                twist_trig,
                twist,
            },
            base,
            tool,
        }
    }

    /// The convention the joints are written in.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// let chain = Chain::new(Convention::Mdh, [DhJoint::default()], [0.0; 3], None)?;
    /// assert_eq!(chain.convention(), Convention::Mdh);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn convention(&self) -> Convention {
        match &self.joints {
            Joints::Dh { convention, .. } => *convention,
            Joints::Urdf { .. } => Convention::Urdf,
        }
    }

    /// The Denavit-Hartenberg table, base joint first; `None` for a URDF chain.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// let row = DhJoint { a: 0.5, ..DhJoint::default() };
    /// assert_eq!(Chain::new(Convention::Dh, [row], [0.0; 3], None)?.dh_joints(), Some(&[row]));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn dh_joints(&self) -> Option<&[DhJoint; N]> {
        match &self.joints {
            Joints::Dh { rows, .. } => Some(rows),
            Joints::Urdf { .. } => None,
        }
    }

    /// The URDF joints and the tip origin; `None` for a DH chain.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Origin, UrdfJoint};
    /// let j = [UrdfJoint::z(Origin::IDENTITY)];
    /// let chain = Chain::urdf(j, Origin::IDENTITY, [0.0; 3], None)?;
    /// assert_eq!(chain.urdf_joints(), Some((&j, Origin::IDENTITY)));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn urdf_joints(&self) -> Option<(&[UrdfJoint; N], Origin)> {
        match &self.joints {
            Joints::Urdf { rows, tip, .. } => Some((rows, *tip)),
            Joints::Dh { .. } => None,
        }
    }

    /// Where the base frame's origin is in the world.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default()], [1.0, 2.0, 3.0], None)?;
    /// assert_eq!(chain.base(), [1.0, 2.0, 3.0]);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn base(&self) -> [f32; 3] {
        self.base
    }

    /// The tool point in the tip frame, if the chain has one.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default()], [0.0; 3], Some([0.0, 0.0, 0.1]))?;
    /// assert_eq!(chain.tool(), Some([0.0, 0.0, 0.1]));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn tool(&self) -> Option<[f32; 3]> {
        self.tool
    }

    /// Forward kinematics: the frame origins `o_0` (the base) to `o_N`, then the tool point
    /// mapped to the world, if the chain has one.
    ///
    /// For a DH chain this is the hand-written product: each step multiplies the running 3x4
    /// frame by the joint's transform written out with its zeros dropped (the rotation about z
    /// touches two axes, the twist about x the other two), with `sin alpha` and `cos alpha`
    /// computed once in [`Chain::new`]; `cargo bench -p armflow-core --bench spatial` compares
    /// it with [`Chain::points_nalgebra`], and the two agree to 1e-5 (`tests/spatial.rs`). A
    /// URDF chain multiplies its precomputed joint rotations (see [`UrdfJoint`]).
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// use core::f32::consts::FRAC_PI_2;
    /// // A vertical first joint, then a link turned up by the twist.
    /// let joints = [
    ///     DhJoint { d: 1.0, alpha: FRAC_PI_2, ..DhJoint::default() },
    ///     DhJoint { a: 2.0, ..DhJoint::default() },
    /// ];
    /// let chain = Chain::new(Convention::Dh, joints, [0.0; 3], None)?;
    /// let p = chain.points(&[0.0, FRAC_PI_2]);
    /// let tip = p.as_slice()[2]; // along frame 1's y axis, which is the world z axis
    /// assert!(tip[0].abs() < 1e-6 && tip[1].abs() < 1e-6 && (tip[2] - 3.0).abs() < 1e-6);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn points(&self, q: &[f32; N]) -> Points {
        match &self.joints {
            Joints::Dh {
                convention,
                rows,
                twist_trig,
                ..
            } => self.dh_points(*convention, rows, twist_trig, q),
            Joints::Urdf { .. } => {
                let mut frames = [(IDENTITY, [0.0; 3]); MAX_LINKS];
                self.urdf_frames(q, &mut frames);
                let mut out = Points::EMPTY;
                for (_, p) in frames.iter().take(N + 1) {
                    out.push(*p);
                }
                if let Some(t) = self.tool {
                    let (m, p) = self.tip_frame(&frames);
                    out.push(frame::place(p, &m, t));
                }
                out
            }
        }
    }

    /// The DH product of [`points`](Self::points).
    #[inline]
    fn dh_points(
        &self,
        convention: Convention,
        rows: &[DhJoint; N],
        twist_trig: &[[f32; 2]; N],
        q: &[f32; N],
    ) -> Points {
        let mut out = Points::EMPTY;
        out.push(self.base);
        // The running frame: its origin and its axes (the rotation's columns).
        let mut p = self.base;
        let [mut x, mut y, mut z] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        for ((joint, &[sa, ca]), &qi) in rows.iter().zip(twist_trig).zip(q) {
            let (st, ct) = crate::angle::sin_cos(qi + joint.offset);
            if convention == Convention::Mdh {
                // Rx(alpha), Tx(a) along the unchanged x, Rz(theta), Tz(d) along the z
                // that Rz leaves alone.
                let yt = lin(ca, y, sa, z);
                z = lin(-sa, y, ca, z);
                p = axpy(axpy(p, joint.a, x), joint.d, z);
                (x, y) = (lin(ct, x, st, yt), lin(-st, x, ct, yt));
            } else {
                // Rz(theta), then Tz(d) along the unchanged z and Tx(a) along the new x,
                // then Rx(alpha).
                let xr = lin(ct, x, st, y);
                let yr = lin(-st, x, ct, y);
                p = axpy(axpy(p, joint.d, z), joint.a, xr);
                x = xr;
                (y, z) = (lin(ca, yr, sa, z), lin(-sa, yr, ca, z));
            }
            out.push(p);
        }
        if let Some([tx, ty, tz]) = self.tool {
            out.push(axpy(axpy(axpy(p, tx, x), ty, y), tz, z));
        }
        out
    }

    /// The world frames of a URDF chain's bodies into `out[..=N]`: body 0 is the base frame
    /// (the world axes at [`base`](Self::base)), body `j + 1` the frame joint `j` turns. A DH
    /// chain leaves `out` alone.
    #[inline]
    pub(crate) fn urdf_frames(&self, q: &[f32; N], out: &mut BodyFrames) {
        let Joints::Urdf { prepared, .. } = &self.joints else {
            return;
        };
        let mut m = IDENTITY;
        let mut p = self.base;
        if let Some(slot) = out.first_mut() {
            *slot = (m, p);
        }
        for ((joint, &qi), slot) in prepared.iter().zip(q).zip(out.iter_mut().skip(1)) {
            (m, p) = joint.child(&m, p, qi);
            *slot = (m, p);
        }
    }

    /// The tip frame from the bodies' frames (a URDF chain's last frame carried by its tip).
    fn tip_frame(&self, frames: &BodyFrames) -> (M3, V3) {
        let (m, p) = frames.get(N).copied().unwrap_or((IDENTITY, self.base));
        match &self.joints {
            Joints::Urdf { tip_fixed, .. } => tip_fixed.after(&m, p),
            Joints::Dh { .. } => (m, p),
        }
    }

    /// The same points as [`Chain::points`], computed through nalgebra's isometry products (the
    /// reference the hand-written kinematics is tested and measured against).
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// let row = DhJoint { a: 0.3, alpha: 0.7, d: 0.2, offset: 0.1 };
    /// let chain = Chain::new(Convention::Mdh, [row; 3], [0.1, 0.0, 0.0], Some([0.0, 0.0, 0.1]))?;
    /// let q = [0.4, -1.0, 2.0];
    /// for (a, b) in chain.points(&q).as_slice().iter().zip(chain.points_nalgebra(&q).as_slice()) {
    ///     assert!(a.iter().zip(b).all(|(u, v)| (u - v).abs() < 1e-5));
    /// }
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn points_nalgebra(&self, q: &[f32; N]) -> Points {
        let mut out = Points::EMPTY;
        let mut world = self.base_isometry();
        out.push(self.base);
        for (i, &qi) in q.iter().enumerate() {
            world *= self.joint_isometry(i, qi);
            out.push(world.translation.vector.into());
        }
        if let Some(t) = self.tool {
            world *= self.tip_isometry();
            out.push(world.transform_point(&Point3::from(t)).coords.into());
        }
        out
    }

    /// The world pose of frames 1 to `N` (frame 0 is the base: the world axes at
    /// [`Chain::base`]), through nalgebra's isometry products.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// use core::f32::consts::FRAC_PI_2;
    /// let row = DhJoint { a: 1.0, ..DhJoint::default() };
    /// let chain = Chain::new(Convention::Dh, [row], [0.0; 3], None)?;
    /// let [frame] = chain.frames(&[FRAC_PI_2]);
    /// let t = frame.translation.vector;
    /// assert!(t.x.abs() < 1e-6 && (t.y - 1.0).abs() < 1e-6);
    /// assert!((frame.rotation.angle() - FRAC_PI_2).abs() < 1e-6);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn frames(&self, q: &[f32; N]) -> [Isometry3<f32>; N] {
        let mut out = [Isometry3::identity(); N];
        let mut world = self.base_isometry();
        for (i, (slot, &qi)) in out.iter_mut().zip(q).enumerate() {
            world *= self.joint_isometry(i, qi);
            *slot = world;
        }
        out
    }

    /// The world pose of the tip frame: frame `N` for a DH chain, frame `N` carried by the tip
    /// origin for a URDF one. The tool point is given in this frame.
    ///
    /// A URDF chain's pose comes from the same products as the collision check's (the
    /// rotation turned into a quaternion), a DH chain's from [`frames`](Self::frames).
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// let chain = Chain::new(Convention::Dh, [DhJoint { a: 1.0, ..DhJoint::default() }], [0.0; 3], None)?;
    /// assert!((chain.tip(&[0.0]).translation.vector.x - 1.0).abs() < 1e-6);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn tip(&self, q: &[f32; N]) -> Isometry3<f32> {
        match &self.joints {
            Joints::Dh { .. } => self
                .frames(q)
                .last()
                .copied()
                .unwrap_or(self.base_isometry()),
            Joints::Urdf { .. } => {
                let mut frames = [(IDENTITY, [0.0; 3]); MAX_LINKS];
                self.urdf_frames(q, &mut frames);
                let (m, p) = self.tip_frame(&frames);
                frame::isometry(&m, p)
            }
        }
    }

    /// The tool frame: the [`tip`](Self::tip) frame moved to the tool point (the tip frame
    /// itself without a tool), its axes the tip frame's.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint};
    /// use core::f32::consts::FRAC_PI_2;
    /// let row = DhJoint { a: 1.0, ..DhJoint::default() };
    /// let chain = Chain::new(Convention::Dh, [row], [0.0; 3], Some([0.5, 0.0, 0.0]))?;
    /// let t = chain.tool_frame(&[FRAC_PI_2]).translation.vector;
    /// assert!(t.x.abs() < 1e-6 && (t.y - 1.5).abs() < 1e-6);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn tool_frame(&self, q: &[f32; N]) -> Isometry3<f32> {
        self.at_tool(self.tip(q))
    }

    /// The [`tool_frame`](Self::tool_frame) of a configuration whose [`tip`](Self::tip) is `tip`.
    pub(crate) fn at_tool(&self, mut tip: Isometry3<f32>) -> Isometry3<f32> {
        if let Some(t) = self.tool {
            let p = tip.transform_point(&Point3::from(t));
            tip.translation = Translation3::from(p.coords);
        }
        tip
    }

    fn base_isometry(&self) -> Isometry3<f32> {
        let [x, y, z] = self.base;
        Isometry3::translation(x, y, z)
    }

    /// The fixed transform from frame `N` to the tip frame.
    fn tip_isometry(&self) -> Isometry3<f32> {
        match &self.joints {
            Joints::Urdf { tip, .. } => origin_isometry(tip),
            Joints::Dh { .. } => Isometry3::identity(),
        }
    }

    /// The transform from frame `i` to frame `i + 1` at joint angle `qi`.
    fn joint_isometry(&self, i: usize, qi: f32) -> Isometry3<f32> {
        match &self.joints {
            Joints::Dh {
                convention,
                rows,
                twist_trig,
                twist,
            } => {
                let (Some(joint), Some(&[sa, ca]), Some(twist)) =
                    (rows.get(i), twist_trig.get(i), twist.get(i))
                else {
                    return Isometry3::identity();
                };
                let theta = qi + joint.offset;
                let turn = turn(&Vector3::z_axis(), theta);
                if *convention == Convention::Mdh {
                    Isometry3::from_parts(
                        Translation3::new(joint.a, -sa * joint.d, ca * joint.d),
                        twist * turn,
                    )
                } else {
                    let (st, ct) = crate::angle::sin_cos(theta);
                    Isometry3::from_parts(
                        Translation3::new(joint.a * ct, joint.a * st, joint.d),
                        turn * twist,
                    )
                }
            }
            Joints::Urdf { rows, .. } => {
                let Some(joint) = rows.get(i) else {
                    return Isometry3::identity();
                };
                let [x, y, z] = joint.axis;
                let axis = nalgebra::Unit::new_normalize(Vector3::new(x, y, z));
                origin_isometry(&joint.origin)
                    * Isometry3::from_parts(Translation3::identity(), turn(&axis, qi))
            }
        }
    }
}

/// The turn by `angle` about the unit `axis`: nalgebra's `from_axis_angle` with the core's
/// [`sin_cos`](crate::angle::sin_cos), so that every target gets the same bits (nalgebra's
/// trigonometry is the platform's when its `std` feature is on, as it is on the host).
fn turn(axis: &nalgebra::Unit<Vector3<f32>>, angle: f32) -> UnitQuaternion<f32> {
    let (s, c) = crate::angle::sin_cos(angle * 0.5);
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::from_parts(c, axis.into_inner() * s))
}

/// `Rz(yaw) Ry(pitch) Rx(roll)`: nalgebra's `from_euler_angles` with `libm`'s `sincosf`.
fn rpy(roll: f32, pitch: f32, yaw: f32) -> UnitQuaternion<f32> {
    let (sr, cr) = libm::sincosf(roll * 0.5);
    let (sp, cp) = libm::sincosf(pitch * 0.5);
    let (sy, cy) = libm::sincosf(yaw * 0.5);
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ))
}

/// A URDF origin as an isometry: translate, then `Rz(yaw) Ry(pitch) Rx(roll)`.
fn origin_isometry(o: &Origin) -> Isometry3<f32> {
    let [r, p, y] = o.rpy;
    let [tx, ty, tz] = o.xyz;
    Isometry3::from_parts(Translation3::new(tx, ty, tz), rpy(r, p, y))
}

/// Refuses a non-finite base or tool point.
fn check_points(base: V3, tool: Option<V3>) -> Result<(), SceneError> {
    if !finite(base) {
        return Err(SceneError::BadPoint { what: "base" });
    }
    if tool.is_some_and(|t| !finite(t)) {
        return Err(SceneError::BadPoint { what: "tool" });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::FRAC_PI_2;

    fn close(a: V3, b: V3, tol: f32) -> bool {
        a.iter().zip(&b).all(|(u, v)| (u - v).abs() <= tol)
    }

    #[test]
    fn mdh_hand_worked() {
        // Craig's convention: the twist of row i acts before its joint turns.
        let joints = [
            DhJoint {
                d: 1.0,
                ..DhJoint::default()
            },
            DhJoint {
                alpha: FRAC_PI_2,
                a: 0.5,
                d: 2.0,
                offset: 0.0,
            },
        ];
        let chain = Chain::new(Convention::Mdh, joints, [0.0; 3], Some([1.0, 0.0, 0.0])).unwrap();
        // q = 0: o1 = (0, 0, 1); row 2 twists about x by 90 deg, so its z is the world -y:
        // o2 = o1 + 0.5 x + 2 (-y) = (0.5, -2, 1); the tool lies along the unchanged x.
        let p = chain.points(&[0.0, 0.0]);
        let want = [
            [0.0; 3],
            [0.0, 0.0, 1.0],
            [0.5, -2.0, 1.0],
            [1.5, -2.0, 1.0],
        ];
        assert_eq!(p.len(), 4);
        for (a, b) in p.as_slice().iter().zip(&want) {
            assert!(close(*a, *b, 1e-6), "{a:?} vs {b:?}");
        }
        // Turning joint 2 by 90 deg swings the tool from x to the twisted y (the world z).
        let p = chain.points(&[0.0, FRAC_PI_2]);
        assert!(close(p.as_slice()[3], [0.5, -2.0, 2.0], 1e-6));
    }

    #[test]
    fn frames_match_points() {
        let row = DhJoint {
            a: 0.3,
            alpha: -0.9,
            d: 0.25,
            offset: 0.2,
        };
        for conv in [Convention::Dh, Convention::Mdh] {
            let chain = Chain::new(conv, [row; 4], [0.5, -0.2, 0.1], None).unwrap();
            let q = [0.3, -2.0, 1.1, 2.9];
            let pts = chain.points(&q);
            for (f, p) in chain.frames(&q).iter().zip(&pts.as_slice()[1..]) {
                assert!(close(f.translation.vector.into(), *p, 1e-5));
            }
        }
    }
}
