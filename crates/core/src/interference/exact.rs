//! Exact clearances for the pairs whose distance has a closed form or a
//! one-dimensional convex minimum, so that a clearance is not left at
//! GJK's stopping tolerance (parry's GJK stops at about 1e-7 relative, and
//! earlier on curved shapes: 4.6e-6 m was seen on a cable against the
//! PU-3RPR's platform).
//!
//! * A capsule against a disc (a solid cylinder): the distance from a
//!   point of the capsule's axis to the cylinder is convex along the axis,
//!   so a golden-section search finds its minimum δ to rounding; the
//!   clearance is δ − r, exact also when the capsule's skin overlaps the
//!   cylinder (the overlap's depth is then r − δ: the nearest point of the
//!   boundary of a convex set grown by r is r − δ away). Only an axis that
//!   pierces the cylinder is left to EPA.
//! * Two discs with parallel axes (the 3-RPC's plates): their Minkowski
//!   difference is a cylinder of the summed radii and heights, so the
//!   signed distance is a point's signed distance to that cylinder, in
//!   closed form, overlapping or not.
//! * Two discs at an angle (the tilted PU-3RPR platform against the base
//!   or the barrel), apart: GJK's closest points refined by alternating
//!   projections onto the two cylinders, which never increases the gap.

use nalgebra::Vector3;

use crate::polytope::P3;

type V = Vector3<f64>;

/// A solid cylinder: centre, unit axis, radius, half height (m).
#[derive(Clone, Copy, Debug)]
pub(super) struct Cyl {
    pub(super) c: V,
    pub(super) axis: V,
    pub(super) r: f64,
    pub(super) hh: f64,
}

impl Cyl {
    pub(super) fn new(center: P3, axis: P3, radius: f64, half_height: f64) -> Self {
        let a = V::from(axis);
        let n = a.norm();
        Self {
            c: V::from(center),
            axis: if n > 0.0 { a / n } else { V::z() },
            // `max(0.0) + 0.0`: a negative zero is zero (sizes are checked
            // to be non-negative before they get here).
            r: radius.max(0.0) + 0.0,
            hh: half_height.max(0.0) + 0.0,
        }
    }

    /// A unit vector perpendicular to the axis.
    fn perpendicular(&self) -> V {
        let t = if self.axis.x.abs() < 0.9 {
            V::x()
        } else {
            V::y()
        };
        let p = t - self.axis * t.dot(&self.axis);
        p / p.norm()
    }

    /// Signed distance from `p` to the cylinder (negative inside, by the
    /// distance to its boundary) and the nearest point of its boundary.
    pub(super) fn signed_distance(&self, p: &V) -> (f64, V) {
        let v = p - self.c;
        let h = v.dot(&self.axis);
        let radial = v - self.axis * h;
        let rho = radial.norm();
        let u = if rho > 0.0 {
            radial / rho
        } else {
            self.perpendicular()
        };
        let (dz, dr) = (h.abs() - self.hh, rho - self.r);
        if dz <= 0.0 && dr <= 0.0 {
            // Inside: out through the nearer of the cap and the side.
            return if dz >= dr {
                (dz, self.c + self.axis * (self.hh * h.signum()) + u * rho)
            } else {
                (dr, self.c + self.axis * h + u * self.r)
            };
        }
        let q = self.c + self.axis * h.clamp(-self.hh, self.hh) + u * rho.min(self.r);
        (dz.max(0.0).hypot(dr.max(0.0)), q)
    }
}

/// What an exact query found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Found {
    /// The distance (or clearance) and the two points.
    At(f64, V, V),
    /// Surely farther apart than asked.
    Beyond,
    /// The segment touches or enters the cylinder: no answer here.
    Enters,
}

/// The distance from segment `a`–`b` to the cylinder, with the nearest
/// points (on the segment, on the cylinder); [`Found::Beyond`] once it is
/// sure to exceed `beyond`.
///
/// # Algorithm
/// The signed distance to a convex set is convex, so along the segment its
/// slope only grows: a bisection on the sign of the slope (the unit vector
/// from the nearest point of the cylinder, dotted with the segment), 64
/// steps, which pins the nearest point to rounding (a search on the values
/// alone, such as golden section, pins it only to the square root of the
/// rounding, since the distance is flat at its minimum). The tangents at
/// the bracket's ends bound the minimum from below (convexity): once that
/// bound exceeds `beyond`, the search stops.
pub(super) fn segment_cylinder(a: P3, b: P3, cyl: &Cyl, beyond: f64) -> Found {
    let (a, b) = (V::from(a), V::from(b));
    let d = b - a;
    let at = |t: f64| a + d * t;
    // The distance at t and its slope along the segment.
    let probe = |t: f64| {
        let p = at(t);
        let (dist, q) = cyl.signed_distance(&p);
        let n = p - q;
        let len = n.norm();
        // Inside, the distance grows toward the boundary point.
        let slope = if len > 0.0 { n.dot(&d) / len } else { 0.0 };
        (dist, if dist < 0.0 { -slope } else { slope })
    };
    let (f0, s0) = probe(0.0);
    let (f1, s1) = probe(1.0);
    let t = if s0 >= 0.0 {
        0.0
    } else if s1 <= 0.0 {
        1.0
    } else {
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        let (mut flo, mut slo, mut fhi, mut shi) = (f0, s0, f1, s1);
        for _ in 0..64 {
            // The two tangents meet at the lowest the distance can be.
            let cross = (fhi - flo + slo * lo - shi * hi) / (slo - shi);
            if cross.is_finite() && flo + slo * (cross - lo) > beyond {
                return Found::Beyond;
            }
            let mid = 0.5 * (lo + hi);
            let (fm, sm) = probe(mid);
            if sm < 0.0 {
                (lo, flo, slo) = (mid, fm, sm);
            } else {
                (hi, fhi, shi) = (mid, fm, sm);
            }
        }
        0.5 * (lo + hi)
    };
    let p = at(t);
    let (dist, q) = cyl.signed_distance(&p);
    if !(dist > 0.0 && dist.is_finite()) {
        Found::Enters
    } else if dist > beyond {
        Found::Beyond
    } else {
        Found::At(dist, p, q)
    }
}

/// Signed distance of a capsule (axis `a`–`b`, radius `r`) and a cylinder,
/// with the points on their surfaces, if at most `prediction`;
/// [`Found::Enters`] when the axis enters the cylinder (left to EPA).
pub(super) fn capsule_cylinder(a: P3, b: P3, r: f64, cyl: &Cyl, prediction: f64) -> Found {
    match segment_cylinder(a, b, cyl, prediction + r) {
        Found::At(delta, p, q) => Found::At(delta - r, p + (q - p) * (r / delta), q),
        other => other,
    }
}

/// The common point of intervals `[a0, a1]` and `[b0, b1]` nearest to each
/// (their overlap's middle), or the facing ends when they are apart.
fn facing(a0: f64, a1: f64, b0: f64, b1: f64) -> (f64, f64) {
    if a1 < b0 {
        (a1, b0)
    } else if b1 < a0 {
        (a0, b1)
    } else {
        let m = 0.5 * (a0.max(b0) + a1.min(b1));
        (m, m)
    }
}

/// Signed distance of two cylinders with parallel axes, exactly, with the
/// closest (apart) or deepest (overlapping) points; `None` when the axes
/// are not parallel.
pub(super) fn parallel_cylinders(x: &Cyl, y: &Cyl) -> Option<(f64, P3, P3)> {
    if x.axis.cross(&y.axis).norm() > 1e-15 {
        return None;
    }
    let axis = x.axis;
    let d = y.c - x.c;
    let h = d.dot(&axis);
    let radial = d - axis * h;
    let rho = radial.norm();
    let u = if rho > 0.0 {
        radial / rho
    } else {
        x.perpendicular()
    };
    let depth_h = x.hh + y.hh - h.abs();
    let depth_r = x.r + y.r - rho;
    let (mut ah, mut bh) = facing(-x.hh, x.hh, h - y.hh, h + y.hh);
    let (mut ar, mut br) = facing(-x.r, x.r, rho - y.r, rho + y.r);
    let dist = if depth_h > 0.0 && depth_r > 0.0 {
        // Overlapping: out along the axis or sideways, whichever is less.
        if depth_h <= depth_r {
            let s = if h >= 0.0 { 1.0 } else { -1.0 };
            (ah, bh) = (s * x.hh, h - s * y.hh);
        } else {
            (ar, br) = (x.r, rho - y.r);
        }
        -depth_h.min(depth_r)
    } else {
        (-depth_h).max(0.0).hypot((-depth_r).max(0.0))
    };
    let p = x.c + axis * ah + u * ar;
    let q = x.c + axis * bh + u * br;
    Some((dist, p.into(), q.into()))
}

/// Closest points of two cylinders that are apart, refined from a start
/// (`p` on `x`, `q` on `y`) by alternating projections. Each projection
/// can only shorten the gap; the loop stops when the points move less than
/// 1e-15 of the gap (they converge linearly; the gap, flat at its minimum,
/// stops changing much sooner), or after 2000 rounds.
pub(super) fn refine_apart(x: &Cyl, y: &Cyl, p: P3, q: P3) -> (f64, P3, P3) {
    let (mut p, mut q) = (V::from(p), V::from(q));
    let mut gap = (q - p).norm();
    for _ in 0..2000 {
        let (dp, np) = x.signed_distance(&q);
        let (dq, nq) = y.signed_distance(&np);
        if dp <= 0.0 || dq <= 0.0 {
            break;
        }
        let g = (nq - np).norm();
        if g > gap {
            break;
        }
        let moved = (np - p).norm() + (nq - q).norm();
        (p, q, gap) = (np, nq, g);
        if moved <= 1e-15 * gap {
            break;
        }
    }
    (gap, p.into(), q.into())
}
