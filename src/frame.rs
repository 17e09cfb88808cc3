//! Frames (SPEC 1): rotations between the world frame and the body frame at heading φ, given
//! (sin φ, cos φ) so that one sin/cos pair per sample serves every use.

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

#[cfg(test)]
mod tests {
    use super::*;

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
