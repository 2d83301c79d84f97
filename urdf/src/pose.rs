//! Rigid transforms in `f64`, as URDF writes them: a translation `xyz`, then a rotation `rpy`
//! (`R = Rz(yaw) Ry(pitch) Rx(roll)`).

/// A point or vector.
pub type V3 = [f64; 3];

/// A rigid transform: `x -> r x + t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Row-major rotation.
    pub r: [[f64; 3]; 3],
    /// Translation.
    pub t: V3,
}

impl Pose {
    /// No motion.
    pub const IDENTITY: Self = Self {
        r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        t: [0.0; 3],
    };

    /// The transform of a URDF `<origin xyz rpy>`.
    pub fn from_xyz_rpy(xyz: V3, [roll, pitch, yaw]: V3) -> Self {
        let (sr, cr) = roll.sin_cos();
        let (sp, cp) = pitch.sin_cos();
        let (sy, cy) = yaw.sin_cos();
        Self {
            r: [
                [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                [-sp, cp * sr, cp * cr],
            ],
            t: xyz,
        }
    }

    /// `self * other`: first `other`, then `self`.
    pub fn then(&self, other: &Self) -> Self {
        let mut r = [[0.0; 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = (0..3).map(|k| self.r[i][k] * other.r[k][j]).sum();
            }
        }
        Self {
            r,
            t: self.apply(other.t),
        }
    }

    /// The image of point `p`.
    pub fn apply(&self, p: V3) -> V3 {
        let mut out = self.t;
        for (o, row) in out.iter_mut().zip(&self.r) {
            *o += row[0] * p[0] + row[1] * p[1] + row[2] * p[2];
        }
        out
    }

    /// The rotation as roll, pitch, yaw (`R = Rz(yaw) Ry(pitch) Rx(roll)`); at a pitch of
    /// +-90 degrees, where only `yaw -+ roll` is defined, roll is 0.
    pub fn rpy(&self) -> V3 {
        let r = &self.r;
        let pitch = (-r[2][0]).atan2((r[0][0] * r[0][0] + r[1][0] * r[1][0]).sqrt());
        if (r[0][0].abs() + r[1][0].abs()) < 1e-12 {
            // Gimbal lock: yaw - roll (or yaw + roll) only; take roll = 0.
            return [0.0, pitch, (-r[0][1]).atan2(r[1][1])];
        }
        [r[2][1].atan2(r[2][2]), pitch, r[1][0].atan2(r[0][0])]
    }

    /// Whether this is the identity, exactly.
    pub fn is_identity(&self) -> bool {
        *self == Self::IDENTITY
    }
}

/// `a - b`.
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a . b`.
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `p + s d`.
pub fn axpy(p: V3, s: f64, d: V3) -> V3 {
    [p[0] + s * d[0], p[1] + s * d[1], p[2] + s * d[2]]
}

/// The length of `v`.
pub fn norm(v: V3) -> f64 {
    dot(v, v).sqrt()
}

/// The distance from `p` to the segment `a -> b`.
pub fn segment_distance(a: V3, b: V3, p: V3) -> f64 {
    let d = sub(b, a);
    let len_sq = dot(d, d);
    let s = if len_sq > 0.0 {
        (dot(sub(p, a), d) / len_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(sub(p, axpy(a, s, d)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_round_trips_even_at_gimbal_lock() {
        for rpy in [
            [0.3, -1.1, 2.0],
            [0.0, std::f64::consts::FRAC_PI_2, 0.0],
            [-std::f64::consts::FRAC_PI_2, 0.0, 0.0],
            [0.4, -std::f64::consts::FRAC_PI_2, 1.0],
        ] {
            let p = Pose::from_xyz_rpy([0.0; 3], rpy);
            let q = Pose::from_xyz_rpy([0.0; 3], p.rpy());
            for (a, b) in p.r.iter().flatten().zip(q.r.iter().flatten()) {
                assert!((a - b).abs() < 1e-12, "{rpy:?}");
            }
        }
    }

    #[test]
    fn composition_and_distance() {
        let a = Pose::from_xyz_rpy([1.0, 0.0, 0.0], [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let p = a.then(&a).apply([1.0, 0.0, 0.0]);
        assert!(
            (p[0] - 0.0).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12,
            "{p:?}"
        );
        assert_eq!(
            segment_distance([0.0; 3], [2.0, 0.0, 0.0], [1.0, 3.0, 4.0]),
            5.0
        );
        assert_eq!(segment_distance([0.0; 3], [0.0; 3], [3.0, 4.0, 0.0]), 5.0);
    }
}
