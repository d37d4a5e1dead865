//! Scene geometry for the 3D views: triangles and lines in world space,
//! built from the kinematics and polytopes. Pure data, no GPU: the
//! renderer uploads it, the tests inspect it.

use bytemuck::{Pod, Zeroable};
use nalgebra::{Matrix3, Vector3};

use crate::polytope::{Mesh, P3};

/// A lit triangle vertex. Colours are linear RGB with straight alpha.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    /// World position.
    pub pos: [f32; 3],
    /// Unit normal (lighting is two-sided).
    pub normal: [f32; 3],
    /// Linear RGBA.
    pub color: [f32; 4],
}

/// A line vertex (two per segment).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LineVertex {
    /// World position.
    pub pos: [f32; 3],
    /// Linear RGBA.
    pub color: [f32; 4],
}

/// What one 3D view draws: opaque triangles, translucent convex bodies
/// (each drawn back faces first, then front faces, in list order), lines.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Opaque triangles (depth-tested and written).
    pub opaque: Vec<MeshVertex>,
    /// Translucent convex bodies, in draw order (inner bodies first).
    pub translucent: Vec<Vec<MeshVertex>>,
    /// Line segments, vertex pairs.
    pub lines: Vec<LineVertex>,
}

/// An sRGB colour with alpha in `[0, 1]`, as linear RGBA.
pub fn srgb(r: u8, g: u8, b: u8, a: f32) -> [f32; 4] {
    let lin = |c: u8| {
        let c = f32::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    [lin(r), lin(g), lin(b), a]
}

/// Palette shared by the views and the legend: Okabe and Ito's
/// colour-blind-safe set. Every pair that must be told apart stays at
/// least 15 ΔE (CIE 1976) apart for normal vision and under simulated
/// protanopia, deuteranopia and tritanopia (Machado et al. 2009, full
/// severity): `src/app/color.rs`'s test.
pub mod palette {
    /// Colour of actuator group `k` (prismatic first): orange, blue, then
    /// sky blue and yellow.
    pub fn group(k: usize) -> (u8, u8, u8) {
        const C: [(u8, u8, u8); 4] = [(230, 159, 0), (0, 114, 178), (86, 180, 233), (240, 228, 66)];
        C[k % C.len()]
    }
    /// The mixed polytope: bluish green.
    pub const MIXED: (u8, u8, u8) = (0, 158, 115);
    /// The kinematically consistent polytope: violet, which stays far
    /// from the mixed polytope it sits in under every deficiency (34 ΔE
    /// at least; Okabe and Ito's reddish purple came to 18 under
    /// deuteranopia, two greys in the simulated screenshot).
    pub const CONSISTENT: (u8, u8, u8) = (120, 94, 240);
    /// The 2-norm ellipsoid: vermillion.
    pub const ELLIPSOID: (u8, u8, u8) = (213, 94, 0);
    /// Joints and links within their limits.
    pub const LINK: (u8, u8, u8) = (150, 155, 165);
    /// Joints beyond their limits, and interfering bodies: vermillion (and
    /// a warning in words over the view).
    pub const FAULT: (u8, u8, u8) = (213, 94, 0);
    /// Base and platform plates.
    pub const PLATE: (u8, u8, u8) = (95, 100, 112);
}

fn f3(p: P3) -> Vector3<f32> {
    #[allow(clippy::cast_possible_truncation)]
    Vector3::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

fn arr(v: Vector3<f32>) -> [f32; 3] {
    [v.x, v.y, v.z]
}

/// Any unit vector orthogonal to `d`.
fn orthogonal(d: Vector3<f32>) -> Vector3<f32> {
    let a = if d.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    d.cross(&a).normalize()
}

impl Scene {
    /// Append another scene (its translucent bodies after ours).
    pub fn extend(&mut self, other: Self) {
        self.opaque.extend(other.opaque);
        self.translucent.extend(other.translucent);
        self.lines.extend(other.lines);
    }

    /// One line segment.
    pub fn line(&mut self, a: P3, b: P3, color: [f32; 4]) {
        self.lines.push(LineVertex {
            pos: arr(f3(a)),
            color,
        });
        self.lines.push(LineVertex {
            pos: arr(f3(b)),
            color,
        });
    }

    fn tri(&mut self, p: [Vector3<f32>; 3], n: Vector3<f32>, color: [f32; 4]) {
        for q in p {
            self.opaque.push(MeshVertex {
                pos: arr(q),
                normal: arr(n),
                color,
            });
        }
    }

    /// An opaque cylinder from `a` to `b` (a link, a cylinder, a cable).
    pub fn cylinder(&mut self, a: P3, b: P3, radius: f32, color: [f32; 4]) {
        let (a, b) = (f3(a), f3(b));
        let axis = b - a;
        if axis.norm() < 1e-9 || !axis.norm().is_finite() {
            return;
        }
        let d = axis.normalize();
        let u = orthogonal(d);
        let v = d.cross(&u);
        const SIDES: usize = 12;
        for k in 0..SIDES {
            #[allow(clippy::cast_precision_loss)]
            let t = |k: usize| (k as f32) / (SIDES as f32) * std::f32::consts::TAU;
            let (s0, c0) = t(k).sin_cos();
            let (s1, c1) = t(k + 1).sin_cos();
            let n0 = u * c0 + v * s0;
            let n1 = u * c1 + v * s1;
            let (p0, p1) = (a + n0 * radius, a + n1 * radius);
            let (q0, q1) = (b + n0 * radius, b + n1 * radius);
            let n = (n0 + n1).normalize();
            self.tri([p0, p1, q1], n, color);
            self.tri([p0, q1, q0], n, color);
            self.tri([a, p1, p0], -d, color);
            self.tri([b, q0, q1], d, color);
        }
    }

    /// An opaque sphere (a joint).
    pub fn sphere(&mut self, c: P3, radius: f32, color: [f32; 4]) {
        let c = f3(c);
        const LAT: usize = 8;
        const LON: usize = 14;
        #[allow(clippy::cast_precision_loss)]
        let point = |i: usize, j: usize| {
            let th = std::f32::consts::PI * i as f32 / LAT as f32;
            let ph = std::f32::consts::TAU * j as f32 / LON as f32;
            Vector3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
        };
        for i in 0..LAT {
            for j in 0..LON {
                let (n00, n01, n10, n11) = (
                    point(i, j),
                    point(i, j + 1),
                    point(i + 1, j),
                    point(i + 1, j + 1),
                );
                for tri in [[n00, n10, n11], [n00, n11, n01]] {
                    let n = (tri[0] + tri[1] + tri[2]).normalize();
                    self.tri(tri.map(|q| c + q * radius), n, color);
                }
            }
        }
    }

    /// An opaque, double-sided flat polygon (base or platform plate).
    pub fn plate(&mut self, poly: &[P3], color: [f32; 4]) {
        if poly.len() < 3 {
            return;
        }
        let p: Vec<Vector3<f32>> = poly.iter().map(|&q| f3(q)).collect();
        let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
        if n.norm() < 1e-12 {
            return;
        }
        let n = n.normalize();
        for k in 1..p.len() - 1 {
            self.tri([p[0], p[k], p[k + 1]], n, color);
        }
        for k in 0..p.len() {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            self.line(a, b, [0.05, 0.05, 0.06, 1.0]);
        }
    }

    /// A translucent convex body from a polytope mesh, its edges as lines,
    /// translated by `offset`. Empty meshes add only their edges.
    pub fn polytope(&mut self, mesh: &Mesh, offset: P3, face: [f32; 4], edge: [f32; 4]) {
        let o = f3(offset);
        let mut body = Vec::with_capacity(mesh.triangles.len() * 3);
        for (t, n) in mesh.triangles.iter().zip(&mesh.normals) {
            let n = arr(f3(*n));
            for &i in t {
                let Some(&p) = mesh.positions.get(i as usize) else {
                    continue;
                };
                body.push(MeshVertex {
                    pos: arr(f3(p) + o),
                    normal: n,
                    color: face,
                });
            }
        }
        if !body.is_empty() {
            self.translucent.push(body);
        }
        for [a, b] in &mesh.edges {
            let (a, b) = (f3(*a) + o, f3(*b) + o);
            self.lines.push(LineVertex {
                pos: arr(a),
                color: edge,
            });
            self.lines.push(LineVertex {
                pos: arr(b),
                color: edge,
            });
        }
    }

    /// The ellipsoid `center + A·S²` as a wireframe of 6 meridians and 5
    /// parallels (`A` maps the unit sphere; rank-deficient `A` flattens it).
    pub fn ellipsoid(&mut self, center: P3, a: &Matrix3<f64>, color: [f32; 4]) {
        let c = f3(center);
        #[allow(clippy::cast_possible_truncation)]
        let m: Matrix3<f32> = a.map(|v| v as f32);
        const SEG: usize = 48;
        let mut ring = |f: &dyn Fn(f32) -> Vector3<f32>| {
            for k in 0..SEG {
                #[allow(clippy::cast_precision_loss)]
                let t = |k: usize| std::f32::consts::TAU * k as f32 / SEG as f32;
                let (p, q) = (c + m * f(t(k)), c + m * f(t(k + 1)));
                self.lines.push(LineVertex { pos: arr(p), color });
                self.lines.push(LineVertex { pos: arr(q), color });
            }
        };
        for i in 0..6 {
            #[allow(clippy::cast_precision_loss)]
            let ph = std::f32::consts::PI * i as f32 / 6.0;
            ring(&|t| Vector3::new(t.sin() * ph.cos(), t.sin() * ph.sin(), t.cos()));
        }
        for i in 1..6 {
            #[allow(clippy::cast_precision_loss)]
            let th = std::f32::consts::PI * i as f32 / 6.0;
            ring(&|t| Vector3::new(th.sin() * t.cos(), th.sin() * t.sin(), th.cos()));
        }
    }

    /// A square grid in the z = 0 plane, `half` wide each way, `step` apart.
    pub fn ground_grid(&mut self, half: f64, step: f64) {
        if !(half > 0.0 && step > 0.0) {
            return;
        }
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = (half / step).round() as i64;
        let minor = srgb(200, 203, 210, 1.0);
        let major = srgb(160, 164, 172, 1.0);
        for k in -n..=n {
            #[allow(clippy::cast_precision_loss)]
            let v = k as f64 * step;
            let c = if k == 0 { major } else { minor };
            self.line([v, -half, 0.0], [v, half, 0.0], c);
            self.line([-half, v, 0.0], [half, v, 0.0], c);
        }
    }

    /// x, y, z axes in red, green, blue.
    pub fn axes(&mut self, origin: P3, length: f64) {
        let o = origin;
        self.line(o, [o[0] + length, o[1], o[2]], srgb(220, 40, 40, 1.0));
        self.line(o, [o[0], o[1] + length, o[2]], srgb(40, 170, 60, 1.0));
        self.line(o, [o[0], o[1], o[2] + length], srgb(40, 80, 220, 1.0));
    }

    /// Centre and radius of a sphere around everything drawn (for framing).
    pub fn bounds(&self) -> Option<([f32; 3], f32)> {
        let pts = self
            .opaque
            .iter()
            .map(|v| v.pos)
            .chain(self.translucent.iter().flatten().map(|v| v.pos))
            .chain(self.lines.iter().map(|v| v.pos));
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        let mut any = false;
        for p in pts {
            any = true;
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if !any {
            return None;
        }
        let c = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
        let r = 0.5 * Vector3::from(hi).metric_distance(&Vector3::from(lo));
        Some((c, r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limits::Limit;
    use crate::polytope::Zonotope;
    use nalgebra::DMatrix;

    #[test]
    fn cylinder_and_sphere_are_closed_and_sized() {
        let mut s = Scene::default();
        s.cylinder([0.0; 3], [0.0, 0.0, 1.0], 0.1, [1.0; 4]);
        assert_eq!(s.opaque.len(), 12 * 4 * 3);
        for v in &s.opaque {
            let r = (v.pos[0].powi(2) + v.pos[1].powi(2)).sqrt();
            assert!(r <= 0.100_01);
            assert!((0.0..=1.0).contains(&v.pos[2]));
        }
        let mut t = Scene::default();
        t.sphere([1.0, 2.0, 3.0], 0.5, [1.0; 4]);
        for v in &t.opaque {
            let d = Vector3::from(v.pos) - Vector3::new(1.0, 2.0, 3.0);
            assert!((d.norm() - 0.5).abs() < 1e-5);
        }
        // Degenerate input draws nothing and does not panic.
        let mut u = Scene::default();
        u.cylinder([0.0; 3], [0.0; 3], 0.1, [1.0; 4]);
        u.cylinder([f64::NAN; 3], [0.0; 3], 0.1, [1.0; 4]);
        u.plate(&[[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]], [1.0; 4]);
        assert!(u.opaque.is_empty());
    }

    #[test]
    fn polytope_body_uses_every_triangle() {
        let z = Zonotope::from_jacobian(
            &DMatrix::identity(3, 3),
            &[Limit::symmetric(1.0).unwrap(); 3],
        )
        .unwrap();
        let m = z.mesh();
        let mut s = Scene::default();
        s.polytope(
            &m,
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.3],
            [0.0, 0.0, 0.0, 1.0],
        );
        assert_eq!(s.translucent.len(), 1);
        assert_eq!(s.translucent[0].len(), 12 * 3);
        // Each of the 6 square facets outlines its 4 edges: 24 segments.
        assert_eq!(s.lines.len(), 24 * 2);
        let (c, r) = s.bounds().unwrap();
        assert!((c[0] - 1.0).abs() < 1e-6 && (r - 3f32.sqrt()).abs() < 1e-5);
    }

    #[test]
    fn ellipsoid_points_lie_on_the_quadric() {
        let a = Matrix3::new(0.3, 0.1, 0.0, 0.0, 0.2, 0.05, 0.0, 0.0, 0.1);
        let mut s = Scene::default();
        s.ellipsoid([0.0; 3], &a, [1.0; 4]);
        let inv = a.try_inverse().unwrap();
        assert_eq!(s.lines.len(), 11 * 48 * 2);
        for v in &s.lines {
            let p = Vector3::new(
                f64::from(v.pos[0]),
                f64::from(v.pos[1]),
                f64::from(v.pos[2]),
            );
            assert!(((inv * p).norm() - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn srgb_endpoints() {
        assert_eq!(srgb(0, 0, 0, 1.0), [0.0, 0.0, 0.0, 1.0]);
        assert!((srgb(255, 255, 255, 0.5)[0] - 1.0).abs() < 1e-6);
    }
}
