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
