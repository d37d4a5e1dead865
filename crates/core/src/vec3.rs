//! The 3-vector operations on plain `[f64; 3]` arrays, written once: the
//! per-pose paths keep their points and directions as arrays (no nalgebra
//! type on the hot path), the linear algebra uses nalgebra.

/// A point or a vector in 3-space (m, m/s or rad/s by context).
pub type V3 = [f64; 3];

/// `a + b`.
#[inline]
pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
/// `a − b`.
#[inline]
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
/// `s·a`.
#[inline]
pub fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
/// `a · b`.
#[inline]
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
/// `a × b`.
#[inline]
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
/// `|a|`.
#[inline]
pub fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
/// `a + s·b`.
#[inline]
pub fn add_scaled(a: V3, b: V3, s: f64) -> V3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// `a` scaled to length 1 without overflow or underflow (`[1e200, 1e200,
/// 0]` and `[1e-200, 0, 0]` have directions), `None` for a zero or
/// non-finite vector.
pub fn unit_scaled(a: V3) -> Option<V3> {
    let m = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if m == 0.0 || !m.is_finite() {
        return None;
    }
    let w = a.map(|v| v / m);
    let n = norm(w);
    Some(w.map(|v| v / n))
}
