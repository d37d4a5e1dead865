//! The Concepts view (paper sec. 3, Fig. 1–2): a planar 2-DOF task with
//! editable 2 × 2 Jacobian blocks and limits, for the first minutes of a
//! lecture.
//!
//! - *Cartesian robot* (sec. 3.2): `J = I`. The 2-norm ellipse is a circle,
//!   so `w` and `κ⁻¹ = 1` call the robot isotropic; the ∞-norm square shows
//!   that it is not: `μmin = 1`, `μmax = √2`, `ι = 1/√2` (eq. 3.1–3.3).
//! - *Mixed actuation* (eq. 3.4): two linear and two rotary actuators, one
//!   parallelogram per group; the rotary one slides around the linear one's
//!   perimeter and sweeps out the mixed polygon, whose area is `m` and whose
//!   `ζ = |ṙ|min / |ṙ|max` (eq. 3.5).
//!
//! Everything is computed by the same core as the 3D views
//! ([`VelocityModel`] with d = 2); this module only orders vertices for
//! drawing and builds the ellipse and the sweep.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::indices::{
    ActuatorGroup, ActuatorKind, Ellipsoid, Indices, PolytopeKind, SumPolytopes, TaskRow,
    VelocityModel,
};
use crate::limits::Limit;
use crate::polytope::Zonotope;

mod ui;

pub(crate) use ui::{controls, readouts, view};

/// The two examples of sec. 3.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Example {
    /// The orthogonal Cartesian robot, `J = I` (sec. 3.2, Fig. 1).
    #[default]
    Cartesian,
    /// Two linear and two rotary actuators (eq. 3.4, Fig. 2).
    Mixed,
}

/// A 2 × 2 matrix, row-major.
pub type M2 = [[f64; 2]; 2];

/// What the user sets in the Concepts view.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ConceptSettings {
    /// Which example.
    pub example: Example,
    /// Cartesian robot: its Jacobian (m/s per m/s).
    pub j: M2,
    /// Cartesian robot: the joints' speed limits, m/s.
    pub limits: [Limit; 2],
    /// Mixed: the linear actuators' block `J_q` (m/s per m/s).
    pub jq: M2,
    /// Mixed: the rotary actuators' block `J_θ` (m/s per rad/s).
    pub jtheta: M2,
    /// Mixed: linear speed limits, m/s.
    pub q_limits: [Limit; 2],
    /// Mixed: rotary speed limits, rad/s.
    pub theta_limits: [Limit; 2],
    /// Mixed: show the rotary parallelogram sliding around the linear one
    /// (its phase and whether it plays are animation, in
    /// [`super::Animation`]).
    pub sweep: bool,
}

const UNIT: Limit = Limit {
    min: -1.0,
    max: 1.0,
};

impl Default for ConceptSettings {
    fn default() -> Self {
        Self {
            example: Example::Cartesian,
            j: [[1.0, 0.0], [0.0, 1.0]],
            limits: [UNIT; 2],
            // The linear block the identity, the rotary one a rotated,
            // smaller square: the paper bounds both speeds in [−1, 1].
            jq: [[1.0, 0.0], [0.0, 1.0]],
            jtheta: [[0.3, -0.3], [0.3, 0.3]],
            q_limits: [UNIT; 2],
            theta_limits: [UNIT; 2],
            sweep: true,
        }
    }
}

fn matrix(m: &M2) -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[m[0][0], m[0][1], m[1][0], m[1][1]])
}

fn group(name: &str, kind: ActuatorKind, j: &M2, limits: &[Limit; 2]) -> ActuatorGroup {
    ActuatorGroup {
        name: name.into(),
        kind,
        jacobian: matrix(j),
        inverse: None,
        limits: limits.to_vec(),
    }
}

/// A convex polygon's vertices, counter-clockwise.
pub type Polygon = Vec<[f64; 2]>;

/// What the view draws and the readouts print.
#[derive(Clone, Debug)]
pub struct Figure {
    /// The indices: the polytope's (eq. 3.1–3.5) and the 2-norm ones (2.1, 2.3).
    pub indices: Indices,
    /// Each group's parallelogram, with its name.
    pub groups: Vec<(String, Polygon)>,
    /// The polytope of all actuators (the mixed polygon, or the Cartesian
    /// robot's square).
    pub polygon: Polygon,
    /// The 2-norm ellipse `{J_s u : |u| ≤ 1}` of the limit-scaled Jacobian.
    pub ellipse: Polygon,
    /// The sweep: where the rotary parallelogram's centre is on the linear
    /// one's perimeter, the parallelogram there, and a trail behind it.
    pub sweep: Option<([f64; 2], Polygon, Vec<Polygon>)>,
    /// The polygon's boundary point nearest the origin (`|ṙ|min`, when the
    /// origin is inside) and its farthest point (`|ṙ|max`), measured on the
    /// drawn outline.
    pub extremes: Option<([f64; 2], [f64; 2])>,
}

impl ConceptSettings {
    /// The velocity model of the chosen example (task ẋ1, ẋ2 in m/s).
    ///
    /// # Errors
    /// A limit with min > max or a non-finite entry.
    pub fn model(&self) -> Result<VelocityModel, String> {
        let rows = vec![TaskRow::new("ẋ1", "m/s"), TaskRow::new("ẋ2", "m/s")];
        let groups = match self.example {
            Example::Cartesian => vec![group(
                "joints",
                ActuatorKind::Prismatic,
                &self.j,
                &self.limits,
            )],
            Example::Mixed => vec![
                group("linear", ActuatorKind::Prismatic, &self.jq, &self.q_limits),
                group(
                    "rotary",
                    ActuatorKind::Revolute,
                    &self.jtheta,
                    &self.theta_limits,
                ),
            ],
        };
        let all = [self.j, self.jq, self.jtheta];
        if all.iter().flatten().flatten().any(|v| !v.is_finite()) {
            return Err("a Jacobian entry is not a finite number".into());
        }
        VelocityModel::new(rows, groups).map_err(|e| e.to_string())
    }

    /// Indices, polygons, ellipse and the sweep at `sweep_phase` (in
    /// `[0, 1)` along the linear parallelogram's perimeter).
    ///
    /// # Errors
    /// Bad settings (see [`model`](Self::model)).
    pub fn figure(&self, sweep_phase: f64) -> Result<Figure, String> {
        let model = self.model()?;
        let SumPolytopes { groups: zs, mixed } =
            model.sum_polytopes().map_err(|e| e.to_string())?;
        let indices = model.indices_of(PolytopeKind::Sum, &zs, mixed.summary());
        let groups: Vec<(String, Polygon)> = model
            .groups
            .iter()
            .zip(&zs)
            .map(|(g, z)| (g.name.clone(), polygon(z)))
            .collect();
        let sweep = match (self.example, zs.as_slice()) {
            (Example::Mixed, [lin, rot]) if self.sweep => {
                let outline = polygon(lin);
                let rotary = polygon(rot);
                let at = |phase: f64| perimeter_point(&outline, phase);
                let moved = |c: [f64; 2]| translated(&rotary, c);
                let c = at(sweep_phase);
                let trail = (1..=12)
                    .map(|k| moved(at(sweep_phase - f64::from(k) / 48.0)))
                    .collect();
                Some((c, moved(c), trail))
            }
            _ => None,
        };
        let outline = polygon(&mixed);
        Ok(Figure {
            extremes: extremes(&outline).filter(|_| indices.summary.origin_inside),
            polygon: outline,
            ellipse: ellipse(&model.ellipsoid(), 96),
            indices,
            groups,
            sweep,
        })
    }
}

/// The vertices of a planar zonotope in counter-clockwise order (by angle
/// about its centre). A segment gives its two end points, a point one.
pub fn polygon(z: &Zonotope) -> Polygon {
    let c = z.center();
    let mut v: Vec<[f64; 2]> = z
        .boundary()
        .vertices
        .iter()
        .map(|v| [v.point[0], v.point[1]])
        .collect();
    v.sort_by(|a, b| {
        let ang = |p: &[f64; 2]| (p[1] - c[1]).atan2(p[0] - c[0]);
        ang(a).total_cmp(&ang(b))
    });
    v
}

/// The boundary point of a closed polygon nearest the origin (the closest
/// point of each edge) and its vertex farthest from it; `None` for fewer
/// than three vertices.
pub fn extremes(p: &[[f64; 2]]) -> Option<([f64; 2], [f64; 2])> {
    if p.len() < 3 {
        return None;
    }
    let n = p.len();
    let norm = |q: [f64; 2]| q[0].hypot(q[1]);
    let nearest = (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            let t = if l2 > 0.0 {
                (-(a[0] * d[0] + a[1] * d[1]) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            [a[0] + t * d[0], a[1] + t * d[1]]
        })
        .min_by(|x, y| norm(*x).total_cmp(&norm(*y)))?;
    let farthest = p
        .iter()
        .copied()
        .max_by(|x, y| norm(*x).total_cmp(&norm(*y)))?;
    Some((nearest, farthest))
}

/// A polygon moved by `t`.
fn translated(p: &[[f64; 2]], t: [f64; 2]) -> Polygon {
    p.iter().map(|q| [q[0] + t[0], q[1] + t[1]]).collect()
}

/// Signed area of a polygon (shoelace; positive when counter-clockwise).
pub fn area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

/// The point at `phase` (wrapped into `[0, 1)`) of the way around a closed
/// polygon's perimeter, by arc length, from its first vertex.
pub fn perimeter_point(p: &[[f64; 2]], phase: f64) -> [f64; 2] {
    let n = p.len();
    match n {
        0 => return [0.0; 2],
        1 => return p[0],
        _ => {}
    }
    let len = |i: usize| {
        let (a, b) = (p[i], p[(i + 1) % n]);
        (b[0] - a[0]).hypot(b[1] - a[1])
    };
    let total: f64 = (0..n).map(len).sum();
    if total.is_nan() || total <= 0.0 {
        return p[0];
    }
    let mut s = phase.rem_euclid(1.0) * total;
    for i in 0..n {
        let l = len(i);
        if s <= l || i == n - 1 {
            let (a, b) = (p[i], p[(i + 1) % n]);
            let t = if l > 0.0 { (s / l).min(1.0) } else { 0.0 };
            return [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        }
        s -= l;
    }
    p[0]
}

/// `n` points on the 2-norm ellipse of a planar model (its first two
/// rows): `c + A (cos t, sin t)` with `A = U Σ` from the core
/// ([`VelocityModel::ellipsoid`]). A rank-1 model gives a segment traced
/// back and forth, a zero one its centre.
pub fn ellipse(e: &Ellipsoid, n: usize) -> Polygon {
    let a = &e.axes;
    (0..n)
        .map(|k| {
            #[allow(clippy::cast_precision_loss)]
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            let (c, s) = (t.cos(), t.sin());
            [
                e.center[0] + a[(0, 0)] * c + a[(0, 1)] * s,
                e.center[1] + a[(1, 0)] * c + a[(1, 1)] * s,
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn mixed() -> ConceptSettings {
        ConceptSettings {
            example: Example::Mixed,
            ..ConceptSettings::default()
        }
    }

    #[test]
    fn the_cartesian_robot_is_isotropic_only_by_the_2_norm() {
        let f = ConceptSettings::default().figure(0.125).unwrap();
        let s = f.indices.summary;
        assert_relative_eq!(s.mu_min, 1.0, epsilon = 1e-12);
        assert_relative_eq!(s.mu_max, 2f64.sqrt(), epsilon = 1e-12);
        assert_relative_eq!(s.dexterity, 0.5f64.sqrt(), epsilon = 1e-12);
        assert_relative_eq!(s.volume, 4.0, epsilon = 1e-12);
        assert_relative_eq!(f.indices.inv_condition, 1.0, epsilon = 1e-12);
        // The square, counter-clockwise, and the unit circle.
        assert_eq!(f.polygon.len(), 4);
        assert_relative_eq!(area(&f.polygon), 4.0, epsilon = 1e-12);
        for p in &f.ellipse {
            assert_relative_eq!(p[0].hypot(p[1]), 1.0, epsilon = 1e-12);
        }
    }

    #[test]
    fn the_mixed_polygon_is_the_minkowski_sum_drawn() {
        let f = mixed().figure(0.125).unwrap();
        // The drawn outline has the core's area (an independent shoelace).
        assert!(area(&f.polygon) > 0.0, "counter-clockwise");
        assert_relative_eq!(area(&f.polygon), f.indices.summary.volume, epsilon = 1e-12);
        // Two squares: side 2 and side 2·0.3√2; the sum is an octagon whose
        // area is 4 + 0.72 + 2 · 4 · 0.3 · (|det| of the mixed generator pairs).
        let g = [[1.0, 0.0], [0.0, 1.0], [0.3, 0.3], [-0.3, 0.3]];
        let mut want = 0.0;
        for i in 0..4 {
            for j in i + 1..4 {
                let d: f64 = g[i][0] * g[j][1] - g[i][1] * g[j][0];
                want += 4.0 * d.abs();
            }
        }
        assert_relative_eq!(f.indices.summary.volume, want, epsilon = 1e-12);
        assert_eq!(f.polygon.len(), 8);
        assert_relative_eq!(area(&f.groups[0].1), 4.0, epsilon = 1e-12);
        assert_relative_eq!(area(&f.groups[1].1), 0.72, epsilon = 1e-12);
    }

    #[test]
    fn the_swept_polygon_stays_inside_the_mixed_one_and_touches_it() {
        let s = mixed();
        let f0 = s.figure(0.125).unwrap();
        let outline = f0.polygon.clone();
        // Outward edge normals and offsets of the mixed polygon.
        let n = outline.len();
        let edges: Vec<([f64; 2], f64)> = (0..n)
            .map(|i| {
                let (a, b) = (outline[i], outline[(i + 1) % n]);
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let l = dx.hypot(dy);
                let u = [dy / l, -dx / l];
                (u, u[0] * a[0] + u[1] * a[1])
            })
            .collect();
        for k in 0..40 {
            let phase = f64::from(k) / 40.0;
            let (c, poly, trail) = s.figure(phase).unwrap().sweep.unwrap();
            assert_eq!(trail.len(), 12);
            let mut gap = f64::INFINITY;
            for v in &poly {
                for (u, h) in &edges {
                    let slack = h - (u[0] * v[0] + u[1] * v[1]);
                    assert!(slack > -1e-9, "phase {}: vertex {v:?} outside", phase);
                    gap = gap.min(slack);
                }
            }
            assert!(gap < 1e-9, "phase {}: does not touch the boundary", phase);
            // Its centre is on the linear square's perimeter.
            assert_relative_eq!(c[0].abs().max(c[1].abs()), 1.0, epsilon = 1e-12);
        }
    }

    #[test]
    fn area_scales_with_the_square_of_the_limits() {
        let mut s = mixed();
        let a = s.figure(0.125).unwrap().indices.summary.volume;
        for l in s.q_limits.iter_mut().chain(s.theta_limits.iter_mut()) {
            *l = Limit {
                min: 3.0 * l.min,
                max: 3.0 * l.max,
            };
        }
        assert_relative_eq!(
            s.figure(0.125).unwrap().indices.summary.volume,
            9.0 * a,
            epsilon = 1e-9
        );
    }

    #[test]
    fn singular_and_bad_settings_give_clear_results() {
        // A singular Jacobian: a flat polygon, zero indices, no NaN.
        let s = ConceptSettings {
            j: [[1.0, 1.0], [1.0, 1.0]],
            ..ConceptSettings::default()
        };
        let f = s.figure(0.125).unwrap();
        let sm = f.indices.summary;
        assert!(sm.volume.abs() < 1e-12 && sm.mu_min == 0.0 && sm.dexterity == 0.0);
        assert!(f.indices.inv_condition.abs() < 1e-12);
        assert!(f.ellipse.iter().flatten().all(|v| v.is_finite()));
        // min > max is an error that names the limit.
        let s = ConceptSettings {
            limits: [
                Limit {
                    min: 1.0,
                    max: -1.0,
                },
                UNIT,
            ],
            ..ConceptSettings::default()
        };
        let e = s.figure(0.125).unwrap_err();
        assert!(e.contains("min"), "{e}");
        // A NaN entry is an error too.
        let s = ConceptSettings {
            j: [[f64::NAN, 0.0], [0.0, 1.0]],
            ..ConceptSettings::default()
        };
        assert!(s.figure(0.125).is_err());
    }

    #[test]
    fn the_drawn_extremes_are_the_cores_mu_min_and_mu_max() {
        // Measured on the drawn outline, independently of the core's
        // support-function computation.
        for s in [ConceptSettings::default(), mixed()] {
            let f = s.figure(0.125).unwrap();
            let (near, far) = f.extremes.unwrap();
            assert_relative_eq!(
                near[0].hypot(near[1]),
                f.indices.summary.mu_min,
                epsilon = 1e-12
            );
            assert_relative_eq!(
                far[0].hypot(far[1]),
                f.indices.summary.mu_max,
                epsilon = 1e-12
            );
        }
        // The origin on the boundary: no |ṙ|min to show.
        let s = ConceptSettings {
            limits: [Limit { min: 0.0, max: 1.0 }, UNIT],
            ..ConceptSettings::default()
        };
        assert!(s.figure(0.125).unwrap().extremes.is_none());
    }

    #[test]
    fn perimeter_points_walk_around_by_arc_length() {
        let sq = vec![[1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]];
        assert_eq!(perimeter_point(&sq, 0.0), [1.0, -1.0]);
        assert_eq!(perimeter_point(&sq, 0.125), [1.0, 0.0]);
        assert_eq!(perimeter_point(&sq, 0.5), [-1.0, 1.0]);
        assert_eq!(perimeter_point(&sq, 1.25), [1.0, 1.0]);
        assert_eq!(perimeter_point(&sq, -0.25), [-1.0, -1.0]);
        assert_eq!(perimeter_point(&[], 0.3), [0.0, 0.0]);
    }
}
