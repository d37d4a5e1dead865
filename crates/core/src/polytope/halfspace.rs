//! The kinematically consistent polytope: an intersection of slabs
//! `min_k ≤ a_k · ẋ ≤ max_k`, one per actuator.

use std::collections::HashSet;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::zonotope::Bound;
use super::{FLAT_TOL, P3, PolytopeError, PolytopeIndices, REL_TOL, cross, dot, norm, scale, sub};
use crate::error::InputError;
use crate::limits::Limit;

/// `{ẋ : q̇min_k ≤ a_k · ẋ ≤ q̇max_k for every actuator k}`, where `a_k` is
/// row `k` of an inverse Jacobian `q̇ = J⁻¹ ẋ`.
///
/// For a redundantly actuated parallel robot every actuator must follow the
/// platform, so the task velocities it can really reach are the
/// intersection of all groups' slabs — smaller than any one group's
/// polytope, where the paper's Minkowski sum is larger. This set is beyond
/// the paper and labelled so wherever it is shown. For a single square,
/// invertible group it equals that group's [`Zonotope`](super::Zonotope).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SlabPolytope {
    dim: usize,
    rows: Vec<P3>,
    limits: Vec<Limit>,
}

/// Where the ray from the origin along `û` leaves a [`SlabPolytope`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlabExit {
    /// The unit direction `û`.
    pub direction: P3,
    /// The largest speed along `û`, task units.
    pub speed: f64,
    /// The exit point `speed · û`.
    pub point: P3,
    /// The actuator (row of the inverse Jacobian) whose slab stops it.
    pub actuator: usize,
    /// At which of its bounds.
    pub bound: Bound,
}

impl SlabPolytope {
    /// The slabs of an n×d inverse Jacobian (`q̇ = A ẋ`) and n limits.
    ///
    /// # Errors
    /// d outside 1..=3, a limit count different from the row count, or a
    /// non-finite entry.
    pub fn from_inverse_jacobian(
        a: &DMatrix<f64>,
        limits: &[Limit],
    ) -> Result<Self, PolytopeError> {
        let dim = a.ncols();
        if !(1..=3).contains(&dim) {
            return Err(InputError::Dimension(dim).into());
        }
        if a.nrows() != limits.len() {
            return Err(InputError::WrongLength {
                what: "limits",
                expected: a.nrows(),
                got: limits.len(),
            }
            .into());
        }
        let mut rows = Vec::with_capacity(a.nrows());
        for (k, lim) in limits.iter().enumerate() {
            lim.validate()?;
            let mut r = [0.0; 3];
            for (c, v) in r.iter_mut().enumerate().take(dim) {
                let x = a[(k, c)];
                if !x.is_finite() {
                    return Err(InputError::NonFinite {
                        what: "inverse Jacobian entry",
                        value: x,
                    }
                    .into());
                }
                *v = x;
            }
            rows.push(r);
        }
        Ok(Self {
            dim,
            rows,
            limits: limits.to_vec(),
        })
    }

    /// Intersection with another slab set of the same dimension.
    pub fn intersect(&self, other: &Self) -> Result<Self, PolytopeError> {
        if self.dim != other.dim {
            return Err(PolytopeError::DimensionMismatch(self.dim, other.dim));
        }
        let mut s = self.clone();
        s.rows.extend_from_slice(&other.rows);
        s.limits.extend_from_slice(&other.limits);
        Ok(s)
    }

    /// Task-space dimension d.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The half-spaces `normal · x ≤ offset`, two per slab (max side first).
    fn halfspaces(&self) -> Vec<(P3, f64)> {
        self.rows
            .iter()
            .zip(&self.limits)
            .flat_map(|(a, l)| [(*a, l.max), (scale(*a, -1.0), -l.min)])
            .filter(|(a, _)| norm(*a) > 0.0)
            .collect()
    }

    /// Rank of the stacked constraint rows.
    pub fn rank(&self) -> usize {
        if self.rows.is_empty() {
            return 0;
        }
        let m = DMatrix::from_fn(self.rows.len(), self.dim, |r, c| self.rows[r][c]);
        let sv = m.singular_values();
        let top = sv.iter().copied().fold(0.0, f64::max);
        sv.iter().filter(|&&s| s > REL_TOL * top && s > 0.0).count()
    }

    /// The exit of the ray from the origin along `u` (issue #15, picking):
    /// the largest `t` with `t·û` in every slab, `t = min_k bound_k / (a_k·û)`
    /// over the rows with `a_k·û ≠ 0` (the max bound where `a_k·û > 0`, the
    /// min where `< 0`), and the actuator whose slab stops it. Every other
    /// actuator is within its limits there. `None` for a zero or non-finite
    /// direction, an origin not strictly inside, or an unbounded ray.
    pub fn ray_exit(&self, u: P3) -> Option<SlabExit> {
        let n = norm(u);
        if !n.is_finite() || n == 0.0 {
            return None;
        }
        let u = [u[0] / n, u[1] / n, u[2] / n];
        if self.limits.iter().any(|l| l.min >= 0.0 || l.max <= 0.0) {
            return None;
        }
        let mut best: Option<(usize, f64, Bound)> = None;
        for (k, (a, l)) in self.rows.iter().zip(&self.limits).enumerate() {
            let au = dot(*a, u);
            // A row at right angles to û (relative to its own length) never
            // stops the ray.
            if au.abs() <= 1e-12 * norm(*a) {
                continue;
            }
            let (t, bound) = if au > 0.0 {
                (l.max / au, Bound::Max)
            } else {
                (l.min / au, Bound::Min)
            };
            if best.is_none_or(|b| t < b.1) {
                best = Some((k, t, bound));
            }
        }
        let (actuator, speed, bound) = best?;
        speed.is_finite().then(|| SlabExit {
            direction: u,
            speed,
            point: [speed * u[0], speed * u[1], speed * u[2]],
            actuator,
            bound,
        })
    }

    /// Whether `x` satisfies every slab (with a relative tolerance).
    pub fn contains(&self, x: P3) -> bool {
        self.rows.iter().zip(&self.limits).all(|(a, l)| {
            let v = dot(*a, x);
            let tol = 1e-9 * (norm(*a) * norm(x) + l.min.abs().max(l.max.abs()));
            v >= l.min - tol && v <= l.max + tol
        })
    }

    /// Vertices of the intersection.
    ///
    /// # Algorithm
    /// Every d-subset of the `2n` half-space boundaries is solved (Cramer's
    /// rule); solutions inside all slabs are kept and deduplicated.
    /// `O((2n)^d · n)`: 220 triples for the 12 half-spaces of the mixed 3-RPC.
    ///
    /// # Errors
    /// [`PolytopeError::Unbounded`] when the rows do not span task space.
    /// An empty intersection (possible with asymmetric limits) gives no
    /// vertices, not an error.
    pub fn vertices(&self) -> Result<Vec<P3>, PolytopeError> {
        let rank = self.rank();
        if rank < self.dim {
            return Err(PolytopeError::Unbounded {
                rank,
                dim: self.dim,
            });
        }
        let hs = self.halfspaces();
        let mut cand: Vec<P3> = Vec::new();
        let m = hs.len();
        match self.dim {
            1 => cand.extend(hs.iter().map(|(a, b)| [b / a[0], 0.0, 0.0])),
            2 => {
                for i in 0..m {
                    for j in i + 1..m {
                        let (a, b) = (hs[i].0, hs[j].0);
                        let det = a[0] * b[1] - a[1] * b[0];
                        if det.abs() <= REL_TOL * norm(a) * norm(b) {
                            continue;
                        }
                        let (bi, bj) = (hs[i].1, hs[j].1);
                        cand.push([
                            (bi * b[1] - bj * a[1]) / det,
                            (a[0] * bj - b[0] * bi) / det,
                            0.0,
                        ]);
                    }
                }
            }
            _ => {
                for i in 0..m {
                    for j in i + 1..m {
                        let cij = cross(hs[i].0, hs[j].0);
                        for k in j + 1..m {
                            let (a, b, c) = (hs[i].0, hs[j].0, hs[k].0);
                            let det = dot(cij, c);
                            if det.abs() <= REL_TOL * norm(a) * norm(b) * norm(c) {
                                continue;
                            }
                            let bc = cross(b, c);
                            let ca = cross(c, a);
                            let mut p = [0.0; 3];
                            for r in 0..3 {
                                p[r] = (hs[i].1 * bc[r] + hs[j].1 * ca[r] + hs[k].1 * cij[r]) / det;
                            }
                            cand.push(p);
                        }
                    }
                }
            }
        }
        // Only feasible points set the length scale of the merge tolerance:
        // nearly parallel rows make far-away infeasible candidates.
        cand.retain(|p| p.iter().all(|v| v.is_finite()) && self.contains(*p));
        let scale_len = cand
            .iter()
            .map(|p| norm(*p))
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let mut out: Vec<P3> = Vec::new();
        for p in cand {
            if out.iter().all(|q| norm(sub(*q, p)) > 1e-9 * scale_len) {
                out.push(p);
            }
        }
        Ok(out)
    }

    /// The facets of a 3-D polytope: outward unit normal, offset
    /// (`normal · x = offset`) and the polygon of vertices on it,
    /// counter-clockwise seen from outside; one per distinct plane.
    /// Empty below 3-D or when the polytope is flat or empty.
    pub fn facets(&self) -> Result<Vec<(P3, f64, Vec<P3>)>, PolytopeError> {
        let verts = self.vertices()?;
        Ok(facets_of(self.dim, &self.halfspaces(), &verts))
    }

    /// Volume (area in 2-D, length in 1-D) of the intersection; 0 when it
    /// is empty or flat.
    ///
    /// # Algorithm
    /// 3-D: the pyramids from the vertex centroid over every facet polygon,
    /// `Σ_f h_f · area_f / 3` — from the vertex enumeration alone, so it
    /// stays exact for thin polytopes where a general hull algorithm can
    /// lose facets.
    pub fn volume(&self) -> Result<f64, PolytopeError> {
        let v = self.vertices()?;
        Ok(if self.dim == 3 {
            volume_from_facets(&v, &facets_of(3, &self.halfspaces(), &v))
        } else {
            volume_of(self.dim, &v)
        })
    }

    /// Volume, μmin, μmax, dexterity, vertex and facet counts.
    ///
    /// `μmin` is the distance from the origin to the nearest constraint
    /// plane, `min_k b_k/|a_k|`: the ball of that radius lies in every
    /// half-space, and its touching point lies on the boundary.
    pub fn summary(&self) -> Result<PolytopeIndices, PolytopeError> {
        let verts = self.vertices()?;
        let hs = self.halfspaces();
        let volume = if self.dim == 3 {
            volume_from_facets(&verts, &facets_of(3, &hs, &verts))
        } else {
            volume_of(self.dim, &verts)
        };
        let mut mu_min = f64::INFINITY;
        let mut inside = volume > 0.0;
        for (a, b) in &hs {
            let d = b / norm(*a);
            if *b <= 1e-12 * norm(*a) * verts.iter().map(|p| norm(*p)).fold(0.0, f64::max) {
                inside = false;
            }
            mu_min = mu_min.min(d);
        }
        let mu_max = verts.iter().map(|p| norm(*p)).fold(0.0, f64::max);
        // Facets: half-spaces touched by at least d vertices, one per
        // distinct vertex set (duplicate rows describe the same facet).
        let mut seen: HashSet<Vec<usize>> = HashSet::new();
        if volume > 0.0 && self.dim < 3 {
            for (a, b) in &hs {
                let tol = 1e-9 * (norm(*a) * mu_max + b.abs());
                let on: Vec<usize> = (0..verts.len())
                    .filter(|&i| (dot(*a, verts[i]) - b).abs() <= tol)
                    .collect();
                if on.len() >= self.dim {
                    seen.insert(on);
                }
            }
        }
        let facets = if self.dim == 3 && volume > 0.0 {
            facets_of(3, &hs, &verts).len()
        } else {
            seen.len()
        };
        Ok(PolytopeIndices::new(
            self.dim,
            volume,
            mu_min,
            mu_max,
            inside,
            verts.len(),
            facets,
        ))
    }
}

impl SlabPolytope {
    /// The indices of the polytope's projection on task `rows` (a part of
    /// the task space, sec. 3.3): exact, from its vertices projected and
    /// their convex hull (an interval in 1-D, a polygon in 2-D). The
    /// whole polytope's [`Self::summary`] when `rows` are all its rows.
    ///
    /// `μmin` is the distance from the origin to the projection's
    /// boundary (its nearest end or edge), `μmax` its farthest vertex.
    ///
    /// # Errors
    /// Rows out of range or repeated, or as [`Self::vertices`].
    pub fn project_summary(&self, rows: &[usize]) -> Result<PolytopeIndices, PolytopeError> {
        if rows.is_empty() || rows.len() > self.dim {
            return Err(InputError::Dimension(rows.len()).into());
        }
        if let Some(&row) = rows.iter().find(|&&r| r >= self.dim) {
            return Err(InputError::Row { row, dim: self.dim }.into());
        }
        if rows.len() == self.dim {
            return self.summary();
        }
        let verts = self.vertices()?;
        super::hull::points_summary(&verts, rows)
    }
}

/// Facet polygons of a 3-D polytope from its half-spaces and vertices.
fn facets_of(dim: usize, hs: &[(P3, f64)], verts: &[P3]) -> Vec<(P3, f64, Vec<P3>)> {
    if dim != 3 || verts.len() < 4 {
        return Vec::new();
    }
    let ext = verts.iter().map(|p| norm(*p)).fold(0.0, f64::max);
    let mut seen: HashSet<Vec<usize>> = HashSet::new();
    let mut out = Vec::new();
    for (a, b) in hs {
        let na = norm(*a);
        let (n, off) = (scale(*a, 1.0 / na), b / na);
        let tol = 1e-9 * (ext + off.abs());
        let on: Vec<usize> = (0..verts.len())
            .filter(|&i| (dot(n, verts[i]) - off).abs() <= tol)
            .collect();
        if on.len() < 3 || !seen.insert(on.clone()) {
            continue;
        }
        let k = on.len() as f64;
        let c = on.iter().fold([0.0; 3], |acc, &i| {
            [
                acc[0] + verts[i][0] / k,
                acc[1] + verts[i][1] / k,
                acc[2] + verts[i][2] / k,
            ]
        });
        // In-plane basis (e1, e2) with (e1, e2, n) right-handed.
        let Some(e1) = on
            .iter()
            .map(|&i| sub(verts[i], c))
            .find(|d| norm(*d) > tol)
            .map(|d| scale(d, 1.0 / norm(d)))
        else {
            continue;
        };
        let e2 = cross(n, e1);
        let mut poly: Vec<(f64, P3)> = on
            .iter()
            .map(|&i| {
                let d = sub(verts[i], c);
                (dot(d, e2).atan2(dot(d, e1)), verts[i])
            })
            .collect();
        poly.sort_by(|x, y| x.0.total_cmp(&y.0));
        out.push((n, off, poly.into_iter().map(|(_, p)| p).collect()));
    }
    out
}

/// `Σ_f h_f · area_f / 3` from the vertex centroid; 0 when flat.
fn volume_from_facets(verts: &[P3], facets: &[(P3, f64, Vec<P3>)]) -> f64 {
    if verts.is_empty() {
        return 0.0;
    }
    let k = verts.len() as f64;
    let p = verts.iter().fold([0.0; 3], |acc, v| {
        [acc[0] + v[0] / k, acc[1] + v[1] / k, acc[2] + v[2] / k]
    });
    let mut vol = 0.0;
    for (n, off, poly) in facets {
        let mut area = 0.0;
        for i in 1..poly.len().saturating_sub(1) {
            area += 0.5 * dot(*n, cross(sub(poly[i], poly[0]), sub(poly[i + 1], poly[0])));
        }
        vol += (off - dot(*n, p)) * area / 3.0;
    }
    let ext = verts.iter().map(|q| norm(*q)).fold(0.0, f64::max);
    if vol <= FLAT_TOL * (2.0 * ext).powi(3) {
        0.0
    } else {
        vol
    }
}

/// Length (1-D) or area (2-D) of the convex hull of `points`; 0 if flat.
/// 3-D volumes come from the facets ([`volume_from_facets`]).
pub(crate) fn volume_of(dim: usize, points: &[P3]) -> f64 {
    let ext = points.iter().map(|p| norm(*p)).fold(0.0, f64::max);
    let raw = match dim {
        1 => {
            let lo = points.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
            let hi = points
                .iter()
                .map(|p| p[0])
                .fold(f64::NEG_INFINITY, f64::max);
            if points.is_empty() { 0.0 } else { hi - lo }
        }
        2 => {
            if points.len() < 3 {
                return 0.0;
            }
            let n = points.len() as f64;
            let cx = points.iter().map(|p| p[0]).sum::<f64>() / n;
            let cy = points.iter().map(|p| p[1]).sum::<f64>() / n;
            let mut pts: Vec<(f64, P3)> = points
                .iter()
                .map(|p| ((p[1] - cy).atan2(p[0] - cx), *p))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut s = 0.0;
            for i in 0..pts.len() {
                let (a, b) = (pts[i].1, pts[(i + 1) % pts.len()].1);
                s += a[0] * b[1] - a[1] * b[0];
            }
            0.5 * s.abs()
        }
        _ => 0.0,
    };
    if raw <= FLAT_TOL * (2.0 * ext).powi(dim as i32) {
        0.0
    } else {
        raw
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polytope::Zonotope;
    use approx::assert_relative_eq;

    fn sym(v: &[f64]) -> Vec<Limit> {
        v.iter().map(|&x| Limit::symmetric(x).unwrap()).collect()
    }

    #[test]
    fn single_square_group_equals_its_zonotope() {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 0.2, 0.0, 0.1, 0.9, 0.3, -0.2, 0.0, 1.1]);
        let lim = sym(&[0.25, 0.5, 1.0]);
        let slab = SlabPolytope::from_inverse_jacobian(&a, &lim).unwrap();
        let j = a.clone().try_inverse().unwrap();
        let z = Zonotope::from_jacobian(&j, &lim).unwrap();
        let (s, zs) = (slab.summary().unwrap(), z.summary());
        assert_relative_eq!(s.volume, zs.volume, max_relative = 1e-9);
        assert_relative_eq!(s.mu_min, zs.mu_min, max_relative = 1e-9);
        assert_relative_eq!(s.mu_max, zs.mu_max, max_relative = 1e-9);
        assert_eq!((s.vertices, s.facets), (8, 6));
    }

    #[test]
    fn intersection_is_inside_each_group() {
        let a1 = DMatrix::<f64>::identity(2, 2);
        let a2 = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, -1.0]);
        let p1 = SlabPolytope::from_inverse_jacobian(&a1, &sym(&[1.0, 1.0])).unwrap();
        let p2 = SlabPolytope::from_inverse_jacobian(&a2, &sym(&[1.0, 1.0])).unwrap();
        let both = p1.intersect(&p2).unwrap();
        // Square ∩ diamond |x|+|y| ≤ 1 is the diamond: area 2.
        assert_relative_eq!(both.volume().unwrap(), 2.0, epsilon = 1e-12);
        let s = both.summary().unwrap();
        assert_relative_eq!(s.mu_min, 0.5f64.sqrt(), epsilon = 1e-12);
        assert_relative_eq!(s.mu_max, 1.0, epsilon = 1e-12);
        assert_eq!((s.vertices, s.facets), (4, 4));
    }

    #[test]
    fn nearly_parallel_rows_do_not_merge_vertices() {
        // The (1, 0) and (1, 2e-10) rows meet ±1e10 away; that infeasible
        // candidate must not set the merge tolerance.
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 2e-10]);
        let p = SlabPolytope::from_inverse_jacobian(&a, &sym(&[1.0, 1.0, 1.0])).unwrap();
        let s = p.summary().unwrap();
        assert_relative_eq!(s.volume, 4.0, max_relative = 1e-6);
        // The four corners are found (the crossing of the two nearly
        // parallel edges may add a point on an edge).
        let v = p.vertices().unwrap();
        for c in [[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]] {
            assert!(
                v.iter()
                    .any(|q| (q[0] - c[0]).abs() < 1e-6 && (q[1] - c[1]).abs() < 1e-6)
            );
        }
    }

    #[test]
    fn unbounded_and_empty() {
        let a = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
        let p = SlabPolytope::from_inverse_jacobian(&a, &sym(&[1.0, 1.0])).unwrap();
        assert!(matches!(
            p.volume(),
            Err(PolytopeError::Unbounded { rank: 2, dim: 3 })
        ));
        // x ∈ [1, 2] and x ∈ [−2, −1]: empty.
        let a = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
        let lims = vec![
            Limit::new(1.0, 2.0).unwrap(),
            Limit::new(-2.0, -1.0).unwrap(),
        ];
        let p = SlabPolytope::from_inverse_jacobian(&a, &lims).unwrap();
        let s = p.summary().unwrap();
        assert_eq!(
            (s.volume, s.vertices, s.mu_max, s.dexterity),
            (0.0, 0, 0.0, 0.0)
        );
    }
}
