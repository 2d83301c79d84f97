//! Three-vectors as plain arrays: the few operations the distances and the hand-written
//! kinematics need, kept outside nalgebra so the hot loops stay easy to read and to measure.

/// A point or direction in space.
pub(crate) type V3 = [f32; 3];

#[inline]
pub(crate) fn sub([ax, ay, az]: V3, [bx, by, bz]: V3) -> V3 {
    [ax - bx, ay - by, az - bz]
}

#[inline]
pub(crate) fn dot([ax, ay, az]: V3, [bx, by, bz]: V3) -> f32 {
    ax * bx + ay * by + az * bz
}

#[inline]
pub(crate) fn cross([ax, ay, az]: V3, [bx, by, bz]: V3) -> V3 {
    [ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx]
}

/// `p + s * d`.
#[inline]
pub(crate) fn axpy([px, py, pz]: V3, s: f32, [dx, dy, dz]: V3) -> V3 {
    [px + s * dx, py + s * dy, pz + s * dz]
}

/// `s * u + t * v`.
#[inline]
pub(crate) fn lin(s: f32, [ux, uy, uz]: V3, t: f32, [vx, vy, vz]: V3) -> V3 {
    [s * ux + t * vx, s * uy + t * vy, s * uz + t * vz]
}

/// Squared distance between two points.
#[inline]
pub(crate) fn dist_sq(a: V3, b: V3) -> f32 {
    let d = sub(a, b);
    dot(d, d)
}

/// Whether every coordinate is finite.
#[inline]
pub(crate) fn finite(v: V3) -> bool {
    v.iter().all(|c| c.is_finite())
}
