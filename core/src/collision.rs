//! The exact collision check as a controller sees it: is a configuration free, and where does a
//! uniform fallback draw from.
//!
//! [`CollisionCheck`] is implemented for the planar [`Scene`], the spatial [`SpatialScene`] and
//! [`ArmScene`] (either, chosen at run time), so a firmware loop written against the trait
//! validates any arm with the same code. The
//! trait is small on purpose: a loop needs the verdict, a uniform draw over the arm's
//! configuration space (for a fallback search that does not trust the model), and the joint
//! limits that space has (to refuse weights trained for other limits before sampling).
//!
//! # Example
//! ```
//! use armflow_core::{collision::CollisionCheck, rng::{Prng, SeedableRng}, Arm, Circle, Scene};
//! /// Uniform rejection sampling against any check: the fallback a controller runs.
//! fn rejection<C: CollisionCheck<N>, const N: usize>(check: &C, draws: u32) -> Option<[f32; N]> {
//!     let mut rng = Prng::seed_from_u64(3);
//!     (0..draws).map(|_| check.uniform(&mut rng)).find(|q| check.is_free(q))
//! }
//! let scene: Scene<2, 4> = Scene::new(Arm::new([1.5, 1.0])?, &[Circle::new(2.0, 0.0, 0.3)])?;
//! let q = rejection(&scene, 100).expect("two thirds of the seed-like scene is free");
//! assert!(scene.is_free(&q));
//! assert!(scene.joint_limits().is_none()); // planar joints are periodic
//! # Ok::<(), armflow_core::SceneError>(())
//! ```

use crate::limits::Limits;
use crate::rng::uniform_config;
use crate::scene::Scene;
use crate::spatial::SpatialScene;
use rand_core::Rng;

/// An exact collision check over the configurations of an `N`-joint arm.
///
/// Implementations are deterministic: the same configuration gets the same verdict, and the
/// same generator state the same [`uniform`](Self::uniform) draw, on every target.
pub trait CollisionCheck<const N: usize> {
    /// Whether configuration `q` is collision-free (and, for an arm with joint limits, inside
    /// them).
    fn is_free(&self, q: &[f32; N]) -> bool;

    /// A configuration drawn uniformly from the arm's configuration space: `[-pi, pi)` for a
    /// periodic joint, its interval for a limited one.
    fn uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> [f32; N];

    /// The joint limits [`uniform`](Self::uniform) draws within ([`Limits::NONE`], the
    /// default, when every joint is periodic). A model for this arm must name the same limits.
    fn joint_limits(&self) -> Limits {
        Limits::NONE
    }
}

/// The planar arm among circles: [`Scene::is_free`], and [`uniform_config`] over the torus
/// (every planar joint is periodic).
impl<const N: usize, const M: usize> CollisionCheck<N> for Scene<N, M> {
    #[inline]
    fn is_free(&self, q: &[f32; N]) -> bool {
        Self::is_free(self, q)
    }

    #[inline]
    fn uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> [f32; N] {
        uniform_config(rng)
    }
}

/// The spatial arm among spheres and boxes: [`SpatialScene::is_free`] (which also refuses a
/// configuration outside the joint limits) and [`SpatialScene::uniform`], uniform over each
/// limited joint's interval and over `[-pi, pi)` for a periodic one.
impl<const N: usize, const M: usize> CollisionCheck<N> for SpatialScene<N, M> {
    #[inline]
    fn is_free(&self, q: &[f32; N]) -> bool {
        Self::is_free(self, q)
    }

    #[inline]
    fn uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> [f32; N] {
        Self::uniform(self, rng)
    }

    /// The scene's limits: the [`Limits`] it was built with and checks against (a scene
    /// whose limits [`Limits::new`] refuses is never built).
    fn joint_limits(&self) -> Limits {
        self.limits()
    }
}

/// A planar or a spatial arm among its obstacles, chosen at run time: what a scene file
/// describes, as one value a controller validates with.
///
/// A firmware image, whose scene is fixed when it is built, holds the one type its scene needs
/// instead ([`Scene`] or [`SpatialScene`]), so it carries one check's code.
///
/// # Example
/// ```
/// use armflow_core::{collision::{ArmScene, CollisionCheck}, Arm, Circle, Scene};
/// let planar: Scene<2, 4> = Scene::new(Arm::new([1.5, 1.0])?, &[Circle::new(2.0, 0.0, 0.3)])?;
/// let scene = ArmScene::from(planar);
/// assert_eq!(scene.kind(), "planar");
/// assert!(scene.is_free(&[1.0, 0.0]) && !scene.is_free(&[0.0, 0.0]));
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[allow(
    clippy::large_enum_variant,
    reason = "the core has no heap to box the larger variant in; an image that knows its arm holds that type alone"
)]
pub enum ArmScene<const N: usize, const M: usize> {
    /// A planar arm among circles.
    Planar(Scene<N, M>),
    /// A spatial arm among spheres and boxes.
    Spatial(SpatialScene<N, M>),
}

impl<const N: usize, const M: usize> ArmScene<N, M> {
    /// `"planar"` or `"spatial"`, as reports name the kind.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{collision::ArmScene, spatial::SpatialScene, Arm, Scene};
    /// let planar: Scene<2, 1> = Scene::new(Arm::new([1.0, 1.0])?, &[])?;
    /// assert_eq!(ArmScene::from(SpatialScene::from_planar(&planar)).kind(), "spatial");
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn kind(&self) -> &'static str {
        match self {
            Self::Planar(_) => "planar",
            Self::Spatial(_) => "spatial",
        }
    }

    /// The spatial scene, if this is one.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{collision::ArmScene, Arm, Scene};
    /// let planar: Scene<2, 1> = Scene::new(Arm::new([1.0, 1.0])?, &[])?;
    /// assert!(ArmScene::from(planar).spatial().is_none());
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn spatial(&self) -> Option<&SpatialScene<N, M>> {
        match self {
            Self::Spatial(s) => Some(s),
            Self::Planar(_) => None,
        }
    }
}

impl<const N: usize, const M: usize> From<Scene<N, M>> for ArmScene<N, M> {
    fn from(s: Scene<N, M>) -> Self {
        Self::Planar(s)
    }
}

impl<const N: usize, const M: usize> From<SpatialScene<N, M>> for ArmScene<N, M> {
    fn from(s: SpatialScene<N, M>) -> Self {
        Self::Spatial(s)
    }
}

/// The check of whichever arm it holds.
impl<const N: usize, const M: usize> CollisionCheck<N> for ArmScene<N, M> {
    fn is_free(&self, q: &[f32; N]) -> bool {
        match self {
            Self::Planar(s) => s.is_free(q),
            Self::Spatial(s) => s.is_free(q),
        }
    }

    fn uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> [f32; N] {
        match self {
            Self::Planar(s) => CollisionCheck::uniform(s, rng),
            Self::Spatial(s) => s.uniform(rng),
        }
    }

    fn joint_limits(&self) -> Limits {
        match self {
            Self::Planar(_) => Limits::NONE,
            Self::Spatial(s) => s.limits(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Prng, SeedableRng};

    /// The planar check's fallback draws are `uniform_config`'s, bit for bit: a firmware loop
    /// moved onto the trait hands on exactly what it did before.
    #[test]
    fn planar_uniform_is_uniform_config() {
        let scene: Scene<2, 4> = Scene::two_link().unwrap();
        let (mut a, mut b) = (Prng::seed_from_u64(9), Prng::seed_from_u64(9));
        for _ in 0..1000 {
            let q: [f32; 2] = CollisionCheck::uniform(&scene, &mut a);
            let r: [f32; 2] = uniform_config(&mut b);
            assert_eq!(q.map(f32::to_bits), r.map(f32::to_bits));
            assert_eq!(CollisionCheck::is_free(&scene, &q), scene.is_free(&q));
        }
        assert_eq!(CollisionCheck::<2>::joint_limits(&scene), Limits::NONE);
    }

    /// The spatial check's limits are the weight format's, and its draws stay inside them.
    #[test]
    fn spatial_limits_and_draws() {
        use crate::spatial::{Chain, Convention, DhJoint};
        let link = DhJoint {
            a: 0.5,
            ..DhJoint::default()
        };
        let chain = Chain::new(Convention::Dh, [link; 3], [0.0; 3], None).unwrap();
        let ranges = [Some([-2.0, 1.0]), None, Some([0.25, 0.5])];
        let scene: SpatialScene<3, 1> =
            SpatialScene::new(chain, [0.05; 3], None, ranges, &[], &[]).unwrap();
        let limits = CollisionCheck::joint_limits(&scene);
        assert_eq!(limits, Limits::new(&ranges).unwrap());
        let any = ArmScene::from(scene.clone());
        assert_eq!(CollisionCheck::joint_limits(&any), limits);
        let mut rng = Prng::seed_from_u64(4);
        for _ in 0..1000 {
            let q = CollisionCheck::uniform(&scene, &mut rng);
            assert!(limits.contains(&q), "{q:?}");
            assert_eq!(CollisionCheck::is_free(&scene, &q), scene.is_free(&q));
        }
    }
}
