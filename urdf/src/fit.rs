//! Capsules fitted to point sets: each encloses every point it is given, at the smallest volume
//! the search finds; optionally two where one is much too loose.
//!
//! One capsule: for an axis (a direction `u` and a point `c` on it) and a radius `r` at least
//! the points' largest distance from the axis, the shortest covering segment is exact: a
//! point at height `t` along the axis and distance `rho` from it is covered by the segment
//! `[t0, t1]` when `t0 - h <= t <= t1 + h`, `h = sqrt(r^2 - rho^2)`, so `t0 = min(t + h)` and
//! `t1 = max(t - h)`. The radius is then searched on a line (a scan and a golden-section
//! refinement), and the axis by Nelder-Mead from each principal axis of the points. The
//! radius handed back is the points' largest distance from the final segment, so every
//! point is inside whatever the search's rounding.
//!
//! Two capsules split a convex hull by a plane across the first capsule's axis: each encloses
//! its side's hull vertices and the corners of the section, so the two enclose the whole hull
//! (each half of a convex body is the hull of its vertices there and of its section) and with
//! it every vertex and every face of the mesh.

use crate::hull::Hull;
use crate::pose::{V3, axpy, dot, norm, segment_distance, sub};
use std::f64::consts::PI;

/// A capsule: the points within `radius` of the segment `a -> b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fitted {
    /// One end.
    pub a: V3,
    /// The other end.
    pub b: V3,
    /// The radius.
    pub radius: f64,
}

impl Fitted {
    /// Its volume: a cylinder and a ball.
    pub fn volume(&self) -> f64 {
        capsule_volume(norm(sub(self.b, self.a)), self.radius)
    }

    /// The radius that encloses `points` around this segment: their largest distance from it.
    pub fn enclosing(a: V3, b: V3, points: &[V3]) -> Self {
        let radius = points
            .iter()
            .map(|&p| segment_distance(a, b, p))
            .fold(0.0, f64::max);
        Self { a, b, radius }
    }
}

/// The volume of a capsule of segment length `length` and radius `r`.
pub fn capsule_volume(length: f64, r: f64) -> f64 {
    PI * r * r * length + 4.0 / 3.0 * PI * r * r * r
}

/// A fit of a body's points: one or two capsules, each with the points it must enclose.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The capsules and, for each, the points it encloses (what its radius is recomputed
    /// from once its ends are rounded).
    pub capsules: Vec<(Fitted, Vec<V3>)>,
    /// The single capsule's volume (the fit's own, when it is one).
    pub single_volume: f64,
}

impl Fit {
    /// The summed volume of the capsules (their overlap counted twice).
    pub fn volume(&self) -> f64 {
        self.capsules.iter().map(|(c, _)| c.volume()).sum()
    }

    /// Whether every one of `points` lies inside one of the capsules, to within the 1 um the
    /// importer adds to every radius (the `f32` hull's vertices can miss a point by 2e-8).
    pub fn encloses(&self, points: &[V3]) -> bool {
        points.iter().all(|&p| {
            self.capsules
                .iter()
                .any(|(c, _)| segment_distance(c.a, c.b, p) <= c.radius + 1e-6)
        })
    }
}

/// The share of the single capsule's volume below which two capsules are used instead.
pub const SPLIT_GAIN: f64 = 0.85;

/// Two capsules are only tried when one holds more than this many times its hull's volume:
/// below it a split rarely wins by [`SPLIT_GAIN`] (no link of the Panda or the UR5 under 2x
/// does), and the search for one is most of an import's time.
pub const SPLIT_TRY: f64 = 2.0;

/// Capsules for `points` (every vertex of a body's meshes and boxes), `hull` their convex hull:
/// one, or two (`max` >= 2) when two enclose it in less than [`SPLIT_GAIN`] of one's volume.
pub fn fit(points: &[V3], hull: &Hull, max: usize) -> Fit {
    let candidates = if hull.vertices.len() >= 4 {
        &hull.vertices[..]
    } else {
        points
    };
    let single = fit_one(candidates, 3, 160);
    let single = Fitted::enclosing(single.a, single.b, points);
    let single_volume = single.volume();
    let one = Fit {
        capsules: vec![(single, points.to_vec())],
        single_volume,
    };
    if max < 2 || hull.faces.is_empty() || single_volume <= SPLIT_TRY * hull.volume() {
        return one;
    }
    let axis = unit(sub(single.b, single.a)).unwrap_or([0.0, 0.0, 1.0]);
    let t: Vec<f64> = hull.vertices.iter().map(|&p| dot(p, axis)).collect();
    let (lo, hi) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let mut best: Option<Fit> = None;
    for k in 1..8 {
        let s = lo + (hi - lo) * f64::from(k) / 8.0;
        let section = hull.section(axis, s);
        let side = |below: bool| -> Vec<V3> {
            hull.vertices
                .iter()
                .zip(&t)
                .filter(|&(_, &tv)| if below { tv <= s } else { tv >= s })
                .map(|(&p, _)| p)
                .chain(section.iter().copied())
                .collect()
        };
        let (below, above) = (side(true), side(false));
        if below.len() < 2 || above.len() < 2 {
            continue;
        }
        let fit_side = |pts: Vec<V3>| {
            let c = fit_one(&pts, 1, 100);
            (Fitted::enclosing(c.a, c.b, &pts), pts)
        };
        let two = Fit {
            capsules: vec![fit_side(below), fit_side(above)],
            single_volume,
        };
        if best.as_ref().is_none_or(|b| two.volume() < b.volume()) {
            best = Some(two);
        }
    }
    // The split encloses the hull's halves; on a degenerate hull (flat or nearly collinear
    // points, found by the `stl` fuzz target) the sections can miss points, so a split that
    // does not enclose every point is not taken: the one capsule always does.
    match best {
        Some(two) if two.volume() < SPLIT_GAIN * single_volume && two.encloses(points) => two,
        _ => one,
    }
}

/// The smallest capsule the search finds around `points`, from `starts` of their principal
/// axes (largest spread first), `iterations` Nelder-Mead steps from each.
pub fn fit_one(points: &[V3], starts: usize, iterations: usize) -> Fitted {
    let Some(&first) = points.first() else {
        return Fitted {
            a: [0.0; 3],
            b: [0.0; 3],
            radius: 0.0,
        };
    };
    let n = points.len() as f64;
    let centroid = points.iter().fold([0.0; 3], |s, p| axpy(s, 1.0 / n, *p));
    let extent = points
        .iter()
        .map(|&p| norm(sub(p, centroid)))
        .fold(0.0, f64::max);
    if extent == 0.0 {
        return Fitted {
            a: first,
            b: first,
            radius: 0.0,
        };
    }
    let mut best: Option<(f64, Fitted)> = None;
    for u0 in principal_axes(points, centroid).iter().take(starts.max(1)) {
        let (e1, e2) = basis(*u0);
        let shape = |x: &[f64; 4]| -> (V3, V3) {
            let u = unit(axpy(axpy(*u0, x[0], e1), x[1], e2)).unwrap_or(*u0);
            (
                u,
                axpy(axpy(centroid, x[2] * extent, e1), x[3] * extent, e2),
            )
        };
        let cost = |x: &[f64; 4]| {
            let (u, c) = shape(x);
            along_axis(points, u, c).0
        };
        let x = nelder_mead(cost, [0.0; 4], 0.15, iterations);
        let (u, c) = shape(&x);
        let (v, capsule) = along_axis(points, u, c);
        if best.as_ref().is_none_or(|(b, _)| v < *b) {
            best = Some((v, capsule));
        }
    }
    best.map_or(
        Fitted {
            a: first,
            b: first,
            radius: extent,
        },
        |(_, c)| c,
    )
}

/// The smallest capsule on the axis through `c` along the unit `u` that encloses `points`, and
/// its volume.
fn along_axis(points: &[V3], u: V3, c: V3) -> (f64, Fitted) {
    let mut tr: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    let (mut rho_max, mut t_lo, mut t_hi) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for &p in points {
        let d = sub(p, c);
        let t = dot(d, u);
        let rho_sq = (dot(d, d) - t * t).max(0.0);
        rho_max = rho_max.max(rho_sq.sqrt());
        t_lo = t_lo.min(t);
        t_hi = t_hi.max(t);
        tr.push((t, rho_sq));
    }
    let segment = |r: f64| {
        let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
        for &(t, rho_sq) in &tr {
            let h = (r * r - rho_sq).max(0.0).sqrt();
            t0 = t0.min(t + h);
            t1 = t1.max(t - h);
        }
        if t1 < t0 {
            let mid = 0.5 * (t0 + t1);
            (mid, mid)
        } else {
            (t0, t1)
        }
    };
    let volume = |r: f64| {
        let (t0, t1) = segment(r);
        capsule_volume(t1 - t0, r)
    };
    // r from rho_max (the thinnest) to where the segment vanishes (a ball); the volume is
    // scanned on a grid denser near the thin end, then refined by golden section.
    let span = (t_hi - t_lo).max(0.0) + 1e-12;
    let (r_lo, r_hi) = (rho_max, rho_max + span);
    const SCAN: usize = 16;
    let at = |k: usize| r_lo + (r_hi - r_lo) * ((k as f64) / (SCAN as f64)).powi(2);
    let mut k_best = 0;
    let mut v_best = f64::INFINITY;
    for k in 0..=SCAN {
        let v = volume(at(k));
        if v < v_best {
            (v_best, k_best) = (v, k);
        }
    }
    let (mut a, mut b) = (at(k_best.saturating_sub(1)), at((k_best + 1).min(SCAN)));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..18 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if volume(x1) < volume(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    let r = if volume(0.5 * (a + b)) < v_best {
        0.5 * (a + b)
    } else {
        at(k_best)
    };
    let (t0, t1) = segment(r);
    let capsule = Fitted {
        a: axpy(c, t0, u),
        b: axpy(c, t1, u),
        radius: r,
    };
    (capsule.volume(), capsule)
}

/// Minimises `f` by Nelder-Mead from `x0` with initial steps `step`, `iterations` times.
fn nelder_mead(
    f: impl Fn(&[f64; 4]) -> f64,
    x0: [f64; 4],
    step: f64,
    iterations: usize,
) -> [f64; 4] {
    let mut simplex: Vec<([f64; 4], f64)> = (0..5)
        .map(|i| {
            let mut x = x0;
            if i > 0 {
                x[i - 1] += step;
            }
            (x, f(&x))
        })
        .collect();
    let lerp = |a: &[f64; 4], b: &[f64; 4], w: f64| -> [f64; 4] {
        core::array::from_fn(|k| a[k] + w * (b[k] - a[k]))
    };
    for _ in 0..iterations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let centroid: [f64; 4] =
            core::array::from_fn(|k| simplex[..4].iter().map(|(x, _)| x[k]).sum::<f64>() / 4.0);
        let worst = simplex[4];
        let reflected = lerp(&centroid, &worst.0, -1.0);
        let fr = f(&reflected);
        if fr < simplex[0].1 {
            let expanded = lerp(&centroid, &worst.0, -2.0);
            let fe = f(&expanded);
            simplex[4] = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < simplex[3].1 {
            simplex[4] = (reflected, fr);
        } else {
            let contracted = lerp(&centroid, &worst.0, 0.5);
            let fc = f(&contracted);
            if fc < worst.1 {
                simplex[4] = (contracted, fc);
            } else {
                let best = simplex[0].0;
                for s in simplex.iter_mut().skip(1) {
                    s.0 = lerp(&best, &s.0, 0.5);
                    s.1 = f(&s.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex[0].0
}

/// The eigenvectors of the points' covariance, largest eigenvalue first (Jacobi rotations).
fn principal_axes(points: &[V3], c: V3) -> [V3; 3] {
    let mut m = [[0.0f64; 3]; 3];
    for &p in points {
        let d = sub(p, c);
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += d[i] * d[j];
            }
        }
    }
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if m[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = 0.5 * (2.0 * m[p][q]).atan2(m[q][q] - m[p][p]);
            let (s, co) = theta.sin_cos();
            for row in &mut m {
                let (mkp, mkq) = (row[p], row[q]);
                row[p] = co * mkp - s * mkq;
                row[q] = s * mkp + co * mkq;
            }
            let (mp, mq) = (m[p], m[q]);
            for k in 0..3 {
                m[p][k] = co * mp[k] - s * mq[k];
                m[q][k] = s * mp[k] + co * mq[k];
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = co * vp - s * vq;
                row[q] = s * vp + co * vq;
            }
        }
    }
    let mut axes: Vec<(f64, V3)> = (0..3)
        .map(|k| (m[k][k], [v[0][k], v[1][k], v[2][k]]))
        .collect();
    axes.sort_by(|a, b| b.0.total_cmp(&a.0));
    [axes[0].1, axes[1].1, axes[2].1]
}

/// Two unit vectors that make a right-handed basis with the unit `u`.
fn basis(u: V3) -> (V3, V3) {
    let helper = if u[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let e1 = unit(axpy(helper, -dot(helper, u), u)).unwrap_or([0.0, 1.0, 0.0]);
    let e2 = [
        u[1] * e1[2] - u[2] * e1[1],
        u[2] * e1[0] - u[0] * e1[2],
        u[0] * e1[1] - u[1] * e1[0],
    ];
    (e1, e2)
}

/// `v` scaled to unit length, if it has one.
fn unit(v: V3) -> Option<V3> {
    let n = norm(v);
    (n > 1e-300).then(|| v.map(|c| c / n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of a capsule's surface: the fit finds it (almost) exactly.
    #[test]
    fn a_capsule_cloud_gives_back_its_capsule() {
        let (r, l) = (0.05, 0.3);
        let mut pts = Vec::new();
        for i in 0..=20 {
            for k in 0..24 {
                let a = f64::from(k) * PI / 12.0;
                let z = l * f64::from(i) / 20.0;
                pts.push([0.1 + r * a.cos(), -0.2 + r * a.sin(), z]);
            }
        }
        for k in 0..24 {
            let a = f64::from(k) * PI / 12.0;
            pts.push([0.1, -0.2 + r * a.cos(), l + r * a.sin().abs()]);
            pts.push([0.1, -0.2 + r * a.cos(), -r * a.sin().abs()]);
        }
        let hull = Hull::of(&pts);
        let f = fit(&pts, &hull, 1);
        let (c, _) = f.capsules[0];
        assert!(
            pts.iter()
                .all(|&p| segment_distance(c.a, c.b, p) <= c.radius + 1e-12)
        );
        let want = capsule_volume(l, r);
        assert!(
            c.volume() < 1.02 * want && c.volume() >= 0.99 * want,
            "{} vs {want}",
            c.volume()
        );
    }

    /// A ball and a small ball far from it (a hull like a cone) is tighter in two capsules, by
    /// more than [`SPLIT_GAIN`] (0.72 of one's volume); both together enclose every vertex.
    #[test]
    fn a_dumbbell_splits() {
        let mut pts = Vec::new();
        for (cz, r) in [(0.0, 0.2), (1.0, 0.02)] {
            for i in 0..12 {
                for k in 0..12 {
                    let (th, ph) = (PI * f64::from(i) / 11.0, 2.0 * PI * f64::from(k) / 12.0);
                    pts.push([
                        r * th.sin() * ph.cos(),
                        r * th.sin() * ph.sin(),
                        cz + r * th.cos(),
                    ]);
                }
            }
        }
        let hull = Hull::of(&pts);
        let one = fit(&pts, &hull, 1);
        let two = fit(&pts, &hull, 2);
        assert_eq!(two.capsules.len(), 2);
        assert!(
            two.volume() < SPLIT_GAIN * one.volume(),
            "{} vs {}",
            two.volume(),
            one.volume()
        );
        for &p in &pts {
            assert!(
                two.capsules
                    .iter()
                    // The hull's vertices (what each side encloses) are the points to
                    // about 2e-8; the importer grows every radius by 1 um after rounding.
                    .any(|(c, _)| segment_distance(c.a, c.b, p) <= c.radius + 1e-7)
            );
        }
    }
}
