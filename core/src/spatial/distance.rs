//! Exact squared distances between segments, points and boxes, in `f32`.
//!
//! "Exact" means each result is the true minimum over the segments, computed with a handful of
//! rounded operations and no iteration or tolerance: no GJK, no bisection. Zero-length segments
//! are points and need no special care from the caller.

use super::obstacle::Aabb;
use super::vec3::{V3, axpy, cross, dist_sq, dot, sub};

/// Squared distance from point `p` to the segment from `a` to `b`.
///
/// The same operations as the planar [`segment_distance_sq`](crate::scene::segment_distance_sq),
/// so a segment in the plane z = 0 gives bit for bit the planar answer.
///
/// # Example
/// ```
/// use armflow_core::spatial::segment_point_sq;
/// assert_eq!(segment_point_sq([0.0; 3], [2.0, 0.0, 0.0], [1.0, 3.0, 4.0]), 25.0);
/// assert_eq!(segment_point_sq([1.0; 3], [1.0; 3], [1.0, 1.0, 3.0]), 4.0); // a point
/// ```
#[inline]
pub fn segment_point_sq(a: [f32; 3], b: [f32; 3], p: [f32; 3]) -> f32 {
    let d = sub(b, a);
    let e = sub(p, a);
    let along = dot(e, d);
    let len_sq = dot(d, d);
    // Each branch returns a number, not a point: choosing between arrays made the compiler
    // spill them, and reloading the spill cost more than the arithmetic.
    if along <= 0.0 || len_sq <= 0.0 {
        dot(e, e)
    } else if along >= len_sq {
        dist_sq(p, b)
    } else {
        dist_sq(p, axpy(a, along / len_sq, d))
    }
}

/// A lower bound on the squared distance between anything inside the box `lo0..hi0` and
/// anything inside `lo1..hi1`: the gaps between them along each axis, squared and summed.
#[inline]
pub(crate) fn box_gap_sq(lo0: V3, hi0: V3, lo1: V3, hi1: V3) -> f32 {
    let mut sum = 0.0;
    for ((&l0, &h0), (&l1, &h1)) in lo0.iter().zip(&hi0).zip(lo1.iter().zip(&hi1)) {
        let gap = (l0 - h1).max(l1 - h0);
        if gap > 0.0 {
            sum += gap * gap;
        }
    }
    sum
}

/// The corners of the smallest axis-aligned box around the segment `a -> b`.
#[inline]
pub(crate) fn bounds(a: V3, b: V3) -> (V3, V3) {
    let ([ax, ay, az], [bx, by, bz]) = (a, b);
    (
        [ax.min(bx), ay.min(by), az.min(bz)],
        [ax.max(bx), ay.max(by), az.max(bz)],
    )
}

/// Squared distance between the segment `p0 -> p1` and the segment `q0 -> q1`.
///
/// The squared distance between `p0 + s (p1 - p0)` and `q0 + t (q1 - q0)` is convex in
/// `(s, t)`: its minimum over the unit square is either the unconstrained one, when that lies
/// inside, or on an edge of the square, which is a segment-point distance. The unconstrained
/// minimum comes from the cross product of the directions (Lagrange's identity), not from
/// `|u|^2 |v|^2 - (u.v)^2`, whose cancellation would lose the nearly parallel cases, and the
/// second point is then projected again from the first, so that rounding cannot pull the two
/// apart along the segments. For directions within about 1e-3 rad of parallel (and exactly
/// parallel ones, where the minimum is not unique) the four edges are compared as well.
///
/// # Example
/// ```
/// use armflow_core::spatial::segment_segment_sq;
/// // Two skew segments crossing 1 apart in z.
/// let d2 = segment_segment_sq([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 1.0], [0.0, 1.0, 1.0]);
/// assert_eq!(d2, 1.0);
/// // Parallel, overlapping, 2 apart.
/// assert_eq!(segment_segment_sq([0.0; 3], [3.0, 0.0, 0.0], [1.0, 2.0, 0.0], [5.0, 2.0, 0.0]), 4.0);
/// ```
#[inline]
pub fn segment_segment_sq(p0: [f32; 3], p1: [f32; 3], q0: [f32; 3], q1: [f32; 3]) -> f32 {
    let u = sub(p1, p0);
    let v = sub(q1, q0);
    let (uu, vv) = (dot(u, u), dot(v, v));
    if uu <= 0.0 {
        return segment_point_sq(q0, q1, p0);
    }
    if vv <= 0.0 {
        return segment_point_sq(p0, p1, q0);
    }
    let n = cross(u, v);
    let nn = dot(n, n);
    let w = sub(q0, p0);
    let mut best = f32::INFINITY;
    if nn > 0.0 {
        // p0 + s u - (q0 + t v) is parallel to n at the minimum of the lines.
        let s = dot(cross(w, v), n) / nn;
        let t = dot(cross(w, u), n) / nn;
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
            // Rounding in s and t moves the two points apart along the (nearly) common
            // direction, which adds to a small distance in quadrature: the second point is
            // taken again as the projection of the first onto its line.
            let p = axpy(p0, s, u);
            let t = dot(sub(p, q0), v) / vv;
            if (0.0..=1.0).contains(&t) {
                best = dist_sq(p, axpy(q0, t, v));
                // sin^2 of the angle between the directions above 1e-6: s is accurate.
                if nn > 1e-6 * uu * vv {
                    return best;
                }
            }
        }
    }
    best.min(segment_point_sq(q0, q1, p0))
        .min(segment_point_sq(q0, q1, p1))
        .min(segment_point_sq(p0, p1, q0))
        .min(segment_point_sq(p0, p1, q1))
}

/// Squared distance from point `p` to the box (0 inside it).
///
/// # Example
/// ```
/// use armflow_core::spatial::{point_aabb_sq, Aabb};
/// let unit = Aabb { center: [0.0; 3], half_extents: [1.0; 3] };
/// assert_eq!(point_aabb_sq([3.0, 0.5, -3.0], &unit), 8.0);
/// assert_eq!(point_aabb_sq([0.2, 0.5, -1.0], &unit), 0.0);
/// ```
pub fn point_aabb_sq(p: [f32; 3], aabb: &Aabb) -> f32 {
    let mut sum = 0.0;
    for ((x, c), h) in p.iter().zip(&aabb.center).zip(&aabb.half_extents) {
        let out = (x - c).abs() - h;
        if out > 0.0 {
            sum += out * out;
        }
    }
    sum
}

/// Squared distance from the segment `a -> b` to the box: 0 when the segment touches or enters
/// it.
///
/// Along the segment, the squared distance to the box is a convex function of the segment's
/// parameter that is one quadratic between the (at most six) parameters where the segment
/// crosses a face's plane. Each piece's minimum is found in closed form and the smallest is
/// kept.
///
/// # Example
/// ```
/// use armflow_core::spatial::{segment_aabb_sq, Aabb};
/// let unit = Aabb { center: [0.0; 3], half_extents: [1.0; 3] };
/// // Passing over the top face at height 2.
/// assert_eq!(segment_aabb_sq([-3.0, 0.0, 2.0], [3.0, 0.0, 2.0], &unit), 1.0);
/// // Crossing the box.
/// assert_eq!(segment_aabb_sq([-3.0, 0.5, 0.0], [3.0, 0.5, 0.0], &unit), 0.0);
/// ```
pub fn segment_aabb_sq(a: [f32; 3], b: [f32; 3], aabb: &Aabb) -> f32 {
    let d = sub(b, a);
    let (lo, hi) = corners(aabb);
    // The parameters where the segment crosses a face plane, inside (0, 1), plus both ends.
    let mut cuts = [1.0f32; 8];
    let mut count = 1;
    cuts[0] = 0.0;
    for ((&dk, &ak), (&l, &h)) in d.iter().zip(&a).zip(lo.iter().zip(&hi)) {
        if dk != 0.0 {
            for plane in [l, h] {
                let t = (plane - ak) / dk;
                if t > 0.0 && t < 1.0 {
                    if let Some(slot) = cuts.get_mut(count) {
                        *slot = t;
                    }
                    count += 1;
                }
            }
        }
    }
    let cuts = cuts.get_mut(..count + 1).unwrap_or(&mut []);
    cuts.sort_unstable_by(f32::total_cmp);
    let mut best = f32::INFINITY;
    for piece in cuts.windows(2) {
        let &[t0, t1] = piece else { continue };
        // On this piece every axis is either inside its slab or beyond one fixed face.
        let mid = axpy(a, 0.5 * (t0 + t1), d);
        let (mut num, mut den) = (0.0f32, 0.0f32);
        for ((&m, (&ak, &dk)), (&l, &h)) in mid.iter().zip(a.iter().zip(&d)).zip(lo.iter().zip(&hi))
        {
            let face = if m > h {
                h
            } else if m < l {
                l
            } else {
                continue;
            };
            num += (ak - face) * dk;
            den += dk * dk;
        }
        // Flat pieces (inside the box, or beside it with no motion across the faces) are
        // taken at their midpoint, which is strictly inside the piece.
        let t = if den > 0.0 {
            (-num / den).max(t0).min(t1)
        } else {
            0.5 * (t0 + t1)
        };
        best = best.min(point_aabb_sq(axpy(a, t, d), aabb));
        if best <= 0.0 {
            break;
        }
    }
    best
}

/// How deep the segment `a -> b` reaches into the box: the largest distance from a point of the
/// segment to the box's surface, over the points inside the box; 0 when it does not enter.
///
/// Inside the box the distance to the surface is `min_k (h_k - |x_k - c_k|)`; its maximum along
/// the segment is that of a concave piecewise-linear function, found exactly at one of its
/// kinks (where a coordinate crosses the centre or two axes' terms are equal) or at an end.
///
/// # Example
/// ```
/// use armflow_core::spatial::{segment_aabb_depth, Aabb};
/// let unit = Aabb { center: [0.0; 3], half_extents: [1.0; 3] };
/// assert_eq!(segment_aabb_depth([-3.0, 0.5, 0.0], [3.0, 0.5, 0.0], &unit), 0.5);
/// assert_eq!(segment_aabb_depth([-3.0, 1.0, 0.0], [3.0, 1.0, 0.0], &unit), 0.0); // on a face
/// assert_eq!(segment_aabb_depth([-3.0, 2.0, 0.0], [3.0, 2.0, 0.0], &unit), 0.0);
/// ```
pub fn segment_aabb_depth(a: [f32; 3], b: [f32; 3], aabb: &Aabb) -> f32 {
    let d = sub(b, a);
    let w = sub(a, aabb.center);
    let h = aabb.half_extents;
    // The inside margin at parameter t (negative outside the box).
    let margin = |t: f32| -> f32 {
        let x = axpy(w, t, d);
        let mut m = f32::INFINITY;
        for (xk, hk) in x.iter().zip(&h) {
            m = m.min(hk - xk.abs());
        }
        m
    };
    let mut best = margin(0.0).max(margin(1.0));
    let mut consider = |t: f32| {
        if t > 0.0 && t < 1.0 {
            best = best.max(margin(t));
        }
    };
    for (k, ((&wk, &dk), &hk)) in w.iter().zip(&d).zip(&h).enumerate() {
        if dk != 0.0 {
            consider(-wk / dk);
        }
        // Where this axis's term equals a later one's, for each choice of signs.
        for ((&wj, &dj), &hj) in w.iter().zip(&d).zip(&h).skip(k + 1) {
            for (si, sj) in [(1.0f32, 1.0f32), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                let slope = si * dk - sj * dj;
                if slope != 0.0 {
                    consider((hk - hj - si * wk + sj * wj) / slope);
                }
            }
        }
    }
    best.max(0.0)
}

/// The box's lowest and highest corners.
pub(crate) fn corners(aabb: &Aabb) -> (V3, V3) {
    let [cx, cy, cz] = aabb.center;
    let [hx, hy, hz] = aabb.half_extents;
    ([cx - hx, cy - hy, cz - hz], [cx + hx, cy + hy, cz + hz])
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNIT: Aabb = Aabb {
        center: [0.0; 3],
        half_extents: [1.0; 3],
    };

    #[test]
    fn segment_point_cases() {
        let (o, b) = ([0.0; 3], [2.0, 0.0, 0.0]);
        assert_eq!(segment_point_sq(o, b, [-1.0, 0.0, 0.0]), 1.0);
        assert_eq!(segment_point_sq(o, b, [3.0, 1.0, 0.0]), 2.0);
        assert_eq!(segment_point_sq(o, b, [1.0, -0.5, 0.5]), 0.5);
        assert_eq!(segment_point_sq(o, o, [3.0, 4.0, 0.0]), 25.0);
    }

    #[test]
    fn segment_segment_cases() {
        let x = ([0.0; 3], [1.0, 0.0, 0.0]);
        let p = [0.5, 2.0, 0.0];
        // (what, first segment, second segment, squared distance): a table, one case a line.
        #[rustfmt::skip]
        let cases = [
            ("both degenerate", ([0.0; 3], [0.0; 3]), ([0.0, 3.0, 4.0], [0.0, 3.0, 4.0]), 25.0),
            ("second degenerate", x, (p, p), 4.0),
            ("first degenerate", (p, p), x, 4.0),
            ("collinear, disjoint: the gap", x, ([3.0, 0.0, 0.0], [2.0, 0.0, 0.0]), 1.0),
            ("parallel, end to end", x, ([2.0, 1.0, 0.0], [4.0, 1.0, 0.0]), 2.0),
            ("crossing", x, ([0.5, -1.0, 0.0], [0.5, 1.0, 0.0]), 0.0),
            ("lines cross outside one", x, ([2.0, -1.0, 1.0], [2.0, 1.0, 1.0]), 2.0),
        ];
        for (what, (p0, p1), (q0, q1), want) in cases {
            assert_eq!(segment_segment_sq(p0, p1, q0, q1), want, "{what}");
        }
        // Nearly parallel and crossing: 1e-4 rad apart, meeting at x = 0.5.
        let e = 1e-4f32;
        let d2 = segment_segment_sq(x.0, x.1, [0.0, -0.5 * e, 0.0], [1.0, 0.5 * e, 0.0]);
        assert!(d2 < 1e-14, "{d2}");
    }

    #[test]
    fn segment_box_cases() {
        // A flat box (zero thickness in z) is still a box.
        let flat = Aabb {
            center: [0.0; 3],
            half_extents: [1.0, 1.0, 0.0],
        };
        // (what, segment, box, squared distance)
        #[rustfmt::skip]
        let cases = [
            ("above a face", [-3.0, 0.0, 2.0], [3.0, 0.0, 2.0], &UNIT, 1.0),
            ("past the edge x = y = 1", [3.0, 0.0, 0.0], [0.0, 3.0, 0.0], &UNIT, 0.5),
            ("along x + y = 2, touching it", [3.0, -1.0, 0.0], [-1.0, 3.0, 0.0], &UNIT, 0.0),
            ("entirely inside", [0.1; 3], [-0.2; 3], &UNIT, 0.0),
            ("a point inside", [0.5; 3], [0.5; 3], &UNIT, 0.0),
            ("a point outside", [2.0; 3], [2.0; 3], &UNIT, 3.0),
            ("in through a face", [0.0, 0.0, 5.0], [0.0, 0.0, 0.5], &UNIT, 0.0),
            ("through a flat box", [0.0, 0.0, 1.0], [0.0, 0.0, -1.0], &flat, 0.0),
            ("beside a flat box", [2.0, 0.0, 1.0], [2.0, 0.0, -1.0], &flat, 1.0),
        ];
        for (what, a, b, aabb, want) in cases {
            assert_eq!(segment_aabb_sq(a, b, aabb), want, "{what}");
        }
    }

    #[test]
    fn depth_cases() {
        // (what, segment, depth)
        #[rustfmt::skip]
        let cases = [
            ("through the centre, diagonally", [-2.0; 3], [2.0; 3], 1.0),
            ("stopping at x = 0.5 inside", [3.0, 0.0, 0.0], [0.5, 0.0, 0.0], 0.5),
            ("grazing an edge only", [3.0, -1.0, 0.0], [-1.0, 3.0, 0.0], 0.0),
        ];
        for (what, a, b, want) in cases {
            assert_eq!(segment_aabb_depth(a, b, &UNIT), want, "{what}");
        }
        // A skew path through: the deepest point balances two axes.
        // x = -2 + 4t, y = 0.8 (1 - t): 1 - |x| = 1 - |y| at t = 7/12, margin 2/3.
        let d = segment_aabb_depth([-2.0, 0.8, 0.0], [2.0, 0.0, 0.0], &UNIT);
        assert!((d - 2.0 / 3.0).abs() < 1e-6, "{d}");
    }
}
