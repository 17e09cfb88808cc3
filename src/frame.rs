//! Frames (SPEC 1): rotations between the world frame and the body frame at heading φ, given
//! (sin φ, cos φ) so that one sin/cos pair per sample serves every use; and the three-number
//! quantities whose frame matters, as types ([`Pose`], [`WorldTwist`], [`WorldAccel`],
//! [`BodyTwist`]), so that a body twist is not passed where a world velocity is meant.

use std::ops::{Index, IndexMut};

/// Three numbers with a frame: a newtype over `[f64; 3]`, indexed like the array.
macro_rules! triple {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        pub struct $name(pub [f64; 3]);

        impl Index<usize> for $name {
            type Output = f64;
            #[inline]
            fn index(&self, i: usize) -> &f64 {
                &self.0[i]
            }
        }

        impl IndexMut<usize> for $name {
            #[inline]
            fn index_mut(&mut self, i: usize) -> &mut f64 {
                &mut self.0[i]
            }
        }

        impl From<[f64; 3]> for $name {
            fn from(v: [f64; 3]) -> Self {
                $name(v)
            }
        }
    };
}

triple!(
    /// A pose in the world frame: x, y (m) and heading φ (rad).
    Pose
);
triple!(
    /// A velocity in the world frame: ẋ, ẏ (m/s) and φ̇ (rad/s).
    WorldTwist
);
triple!(
    /// An acceleration in the world frame: ẍ, ÿ (m/s²) and φ̈ (rad/s²).
    WorldAccel
);
triple!(
    /// A twist in the body frame at heading φ: (u, v) = Rot(−φ)·(ẋ, ẏ) (m/s) and φ̇ (rad/s),
    /// the u of equations 1.10 and 4.7.
    BodyTwist
);

impl WorldTwist {
    /// The same motion in the body frame at heading φ, given (sin φ, cos φ).
    #[inline]
    pub fn to_body(self, sin_cos: (f64, f64)) -> BodyTwist {
        let [u, v] = to_body(sin_cos, [self[0], self[1]]);
        BodyTwist([u, v, self[2]])
    }
}

impl BodyTwist {
    /// The same motion in the world frame at heading φ, given (sin φ, cos φ).
    #[inline]
    pub fn to_world(self, sin_cos: (f64, f64)) -> WorldTwist {
        let [x, y] = to_world(sin_cos, [self[0], self[1]]);
        WorldTwist([x, y, self[2]])
    }
}

/// The frame a velocity is given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// The world frame (x, y fixed on the ground).
    World,
    /// The body frame at the robot's heading.
    Body,
}

/// Rotates a world-frame vector into the body frame at heading φ, given (sin φ, cos φ).
#[inline]
pub fn to_body((s, c): (f64, f64), v: [f64; 2]) -> [f64; 2] {
    [c * v[0] + s * v[1], -s * v[0] + c * v[1]]
}

/// Rotates a body-frame vector into the world frame at heading φ, given (sin φ, cos φ).
#[inline]
pub fn to_world((s, c): (f64, f64), v: [f64; 2]) -> [f64; 2] {
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// The body-frame displacement of the SE(2) exponential: moving with a constant body twist
/// whose integral over the interval is (dx, dy, dθ) carries the body along an arc to
/// V(dθ)·(dx, dy), V = [[sin dθ, −(1 − cos dθ)], [1 − cos dθ, sin dθ]] / dθ (ros2_controllers'
/// exact arc, WPILib's `Pose2d.exp`). From the half angle, so 1 − cos dθ = 2·sin²(dθ/2)
/// loses nothing to cancellation when dθ is small.
pub fn arc([dx, dy, dtheta]: [f64; 3]) -> [f64; 2] {
    if dtheta == 0.0 {
        return [dx, dy];
    }
    let (sh, ch) = (0.5 * dtheta).sin_cos();
    let (a, b) = (2.0 * sh * ch / dtheta, 2.0 * sh * sh / dtheta);
    [a * dx - b * dy, b * dx + a * dy]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_arc_is_continuous_and_exact() {
        // A quarter turn with unit forward motion: radius 2/π, ends at (2/π, 2/π).
        let [x, y] = arc([1.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let r = 2.0 / std::f64::consts::PI;
        assert!((x - r).abs() < 1e-15 && (y - r).abs() < 1e-15, "{x} {y}");
        // Small turns follow the series of sin θ/θ and (1 − cos θ)/θ.
        for d in [1e-3, -1e-5, 1e-9, 1e-300] {
            let [x, y] = arc([0.3, -0.7, d]);
            let d2 = d * d;
            let a = 1.0 - d2 / 6.0 + d2 * d2 / 120.0;
            let b = d / 2.0 - d * d2 / 24.0 + d * d2 * d2 / 720.0;
            assert!((x - (a * 0.3 + b * 0.7)).abs() < 1e-15, "{d}");
            assert!((y - (b * 0.3 - a * 0.7)).abs() < 1e-15, "{d}");
        }
        assert_eq!(arc([0.3, -0.7, 0.0]), [0.3, -0.7]);
    }

    /// A twist taken to the body frame and back is the same twist; the rate is unchanged.
    #[test]
    fn twists_change_frame_and_back() {
        let sc = 0.7f64.sin_cos();
        let w = WorldTwist([0.3, -1.2, 0.4]);
        let b = w.to_body(sc);
        assert_eq!(b[2], 0.4);
        assert_eq!([b[0], b[1]], to_body(sc, [0.3, -1.2]));
        let back = b.to_world(sc);
        for i in 0..3 {
            assert!((back[i] - w[i]).abs() < 1e-15, "{back:?}");
        }
    }

    #[test]
    fn rotations_turn_counter_clockwise_and_undo_each_other() {
        let quarter = std::f64::consts::FRAC_PI_2.sin_cos();
        let w = to_world(quarter, [1.0, 0.0]);
        assert!((w[0]).abs() < 1e-15 && (w[1] - 1.0).abs() < 1e-15, "{w:?}");
        let b = to_body(quarter, [0.0, 1.0]);
        assert!((b[0] - 1.0).abs() < 1e-15 && b[1].abs() < 1e-15, "{b:?}");
        let sc = 0.7f64.sin_cos();
        let v = [0.3, -1.2];
        let back = to_body(sc, to_world(sc, v));
        assert!((back[0] - v[0]).abs() < 1e-15 && (back[1] - v[1]).abs() < 1e-15);
        let w = to_world(sc, v);
        assert!((w[0] - (sc.1 * 0.3 + sc.0 * 1.2)).abs() < 1e-15);
        assert!((w[1] - (sc.0 * 0.3 - sc.1 * 1.2)).abs() < 1e-15);
    }
}
