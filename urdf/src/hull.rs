//! Convex hulls of point sets (parry3d's): their vertices and faces, their volume, and where a
//! plane cuts them.

use crate::pose::{V3, dot, sub};
use parry3d::glamx::Vec3;

/// A convex hull: its vertices and triangles (outward or not: the volume takes the magnitude).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Hull {
    /// The vertices.
    pub vertices: Vec<V3>,
    /// Triangles, as indices into `vertices`.
    pub faces: Vec<[u32; 3]>,
}

impl Hull {
    /// The hull of `points`; a flat or degenerate set (fewer than four points not in one plane)
    /// gives its points and no faces.
    pub fn of(points: &[V3]) -> Self {
        let input: Vec<Vec3> = points
            .iter()
            .map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32))
            .collect();
        match parry3d::transformation::try_convex_hull(&input) {
            Ok((v, f)) if !f.is_empty() => Self {
                vertices: v
                    .iter()
                    .map(|p| [f64::from(p.x), f64::from(p.y), f64::from(p.z)])
                    .collect(),
                faces: f,
            },
            _ => Self {
                vertices: points.to_vec(),
                faces: Vec::new(),
            },
        }
    }

    /// The enclosed volume (0 without faces).
    pub fn volume(&self) -> f64 {
        let Some(&o) = self.vertices.first() else {
            return 0.0;
        };
        let mut sum = 0.0;
        for f in &self.faces {
            let [a, b, c] = f.map(|i| self.vertices.get(i as usize).copied().unwrap_or(o));
            let (u, v, w) = (sub(a, o), sub(b, o), sub(c, o));
            let cross = [
                v[1] * w[2] - v[2] * w[1],
                v[2] * w[0] - v[0] * w[2],
                v[0] * w[1] - v[1] * w[0],
            ];
            sum += dot(u, cross);
        }
        (sum / 6.0).abs()
    }

    /// Where the plane `x . axis = s` cuts the hull's edges: the corners of its section.
    pub fn section(&self, axis: V3, s: f64) -> Vec<V3> {
        let mut out = Vec::new();
        for f in &self.faces {
            for (i, j) in [(f[0], f[1]), (f[1], f[2]), (f[2], f[0])] {
                let (Some(&p), Some(&q)) =
                    (self.vertices.get(i as usize), self.vertices.get(j as usize))
                else {
                    continue;
                };
                let (tp, tq) = (dot(p, axis), dot(q, axis));
                if (tp - s) * (tq - s) < 0.0 {
                    let w = (s - tp) / (tq - tp);
                    out.push([
                        p[0] + w * (q[0] - p[0]),
                        p[1] + w * (q[1] - p[1]),
                        p[2] + w * (q[2] - p[2]),
                    ]);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cube_has_its_volume_and_sections() {
        let mut cube = Vec::new();
        for x in [0.0, 2.0] {
            for y in [0.0, 2.0] {
                for z in [0.0, 2.0] {
                    cube.push([x, y, z]);
                }
            }
        }
        cube.push([1.0, 1.0, 1.0]); // inside
        let h = Hull::of(&cube);
        assert!((h.volume() - 8.0).abs() < 1e-5, "{}", h.volume());
        let cut = h.section([0.0, 0.0, 1.0], 1.0);
        assert!(!cut.is_empty() && cut.iter().all(|p| (p[2] - 1.0).abs() < 1e-9));
        assert_eq!(Hull::of(&cube[..3]).volume(), 0.0);
    }
}
