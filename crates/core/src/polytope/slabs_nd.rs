//! The kinematically consistent polytope in n dimensions (1 to 6, issue
//! #37): the intersection of the slabs `min_k ≤ a_k · ẋ ≤ max_k`, one per
//! actuator, beyond the paper as its 3-D form
//! ([`super::SlabPolytope`]) is.
//!
//! Exact, from its vertices: every n-subset of the half-spaces' planes is
//! solved, the solutions inside every slab kept (the 3-D code's
//! enumeration in n dimensions, with a work bound checked before it
//! starts). Its volume is the pyramids' from a point inside over every
//! facet, each facet's (n−1)-volume the same recursion one dimension down
//! (the faces found from which vertices lie on which planes), so it stays
//! exact for any polytope the enumeration gives.

use std::collections::HashMap;

use nalgebra::DMatrix;

use super::nd::{MAX_DIM, MAX_WORK, PN, choose, for_each_subset};
use super::{PolytopeError, PolytopeIndices, REL_TOL};
use crate::error::InputError;
use crate::limits::Limit;

/// Most slabs (actuators) it takes.
pub const MAX_SLABS: usize = 64;

/// `{ẋ : q̇min_k ≤ a_k · ẋ ≤ q̇max_k for every actuator k}` in n dimensions.
#[derive(Clone, Debug, PartialEq)]
pub struct SlabPolytopeN {
    dim: usize,
    rows: Vec<PN>,
    limits: Vec<Limit>,
}

fn dot(a: &PN, b: &PN, n: usize) -> f64 {
    (0..n).map(|i| a[i] * b[i]).sum()
}

fn norm(a: &PN, n: usize) -> f64 {
    dot(a, a, n).sqrt()
}

/// The solution of the `n × n` system `rows · x = rhs` (Gaussian
/// elimination with partial pivoting), `None` where a pivot is below
/// `REL_TOL` of its row's length: the planes meet in no single point.
#[allow(clippy::needless_range_loop)] // two rows of `m` at once
fn solve(rows: &[&PN], rhs: &[f64], n: usize) -> Option<PN> {
    let mut m = [[0.0; MAX_DIM + 1]; MAX_DIM];
    let mut scale = [0.0; MAX_DIM];
    for r in 0..n {
        m[r][..n].copy_from_slice(&rows[r][..n]);
        m[r][n] = rhs[r];
        scale[r] = norm(rows[r], n);
    }
    for c in 0..n {
        let p = (c..n)
            .max_by(|&a, &b| (m[a][c].abs() / scale[a]).total_cmp(&(m[b][c].abs() / scale[b])))?;
        // A NaN pivot is no pivot either.
        if m[p][c].is_nan() || m[p][c].abs() <= REL_TOL * scale[p] {
            return None;
        }
        m.swap(p, c);
        scale.swap(p, c);
        for r in c + 1..n {
            let f = m[r][c] / m[c][c];
            for j in c..=n {
                m[r][j] -= f * m[c][j];
            }
        }
    }
    let mut x = [0.0; MAX_DIM];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|j| m[r][j] * x[j]).sum();
        x[r] = (m[r][n] - s) / m[r][r];
    }
    x.iter().take(n).all(|v| v.is_finite()).then_some(x)
}

/// An orthonormal basis of the directions `p − p0` of `points` (modified
/// Gram–Schmidt, a direction kept where it is longer than `tol`).
fn span(points: &[PN], n: usize, tol: f64) -> Vec<PN> {
    let mut basis: Vec<PN> = Vec::new();
    let Some(p0) = points.first() else {
        return basis;
    };
    for p in &points[1..] {
        let mut r = [0.0; MAX_DIM];
        for i in 0..n {
            r[i] = p[i] - p0[i];
        }
        for b in &basis {
            let d = dot(b, &r, n);
            for i in 0..n {
                r[i] -= d * b[i];
            }
        }
        let l = norm(&r, n);
        if l > tol && basis.len() < n {
            for v in r.iter_mut().take(n) {
                *v /= l;
            }
            basis.push(r);
        }
    }
    basis
}

impl SlabPolytopeN {
    /// The slabs of an m × n inverse Jacobian (`q̇ = A ẋ`) and m limits.
    ///
    /// # Errors
    /// n outside 1..=6, more than [`MAX_SLABS`] rows, a limit count other
    /// than the row count, a bad limit or a non-finite entry.
    pub fn from_inverse_jacobian(
        a: &DMatrix<f64>,
        limits: &[Limit],
    ) -> Result<Self, PolytopeError> {
        let dim = a.ncols();
        if !(1..=MAX_DIM).contains(&dim) {
            return Err(InputError::TaskCount(dim).into());
        }
        if a.nrows() != limits.len() {
            return Err(InputError::WrongLength {
                what: "limits",
                expected: a.nrows(),
                got: limits.len(),
            }
            .into());
        }
        if a.nrows() > MAX_SLABS {
            return Err(InputError::TooLarge {
                what: "the consistent polytope",
                size: a.nrows() as f64,
                unit: "slabs",
                limit: MAX_SLABS as f64,
            }
            .into());
        }
        let mut rows = Vec::with_capacity(a.nrows());
        for (k, lim) in limits.iter().enumerate() {
            lim.validate()?;
            let mut r = [0.0; MAX_DIM];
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
    ///
    /// # Errors
    /// Different dimensions, or more than [`MAX_SLABS`] slabs.
    pub fn intersect(&self, other: &Self) -> Result<Self, PolytopeError> {
        if self.dim != other.dim {
            return Err(PolytopeError::DimensionMismatch(self.dim, other.dim));
        }
        if self.rows.len() + other.rows.len() > MAX_SLABS {
            return Err(InputError::TooLarge {
                what: "the consistent polytope",
                size: (self.rows.len() + other.rows.len()) as f64,
                unit: "slabs",
                limit: MAX_SLABS as f64,
            }
            .into());
        }
        let mut s = self.clone();
        s.rows.extend_from_slice(&other.rows);
        s.limits.extend_from_slice(&other.limits);
        Ok(s)
    }

    /// Its dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The half-spaces `normal · x ≤ offset`, two per slab (max side
    /// first), zero rows left out.
    fn halfspaces(&self) -> Vec<(PN, f64)> {
        let n = self.dim;
        self.rows
            .iter()
            .zip(&self.limits)
            .flat_map(|(a, l)| {
                let mut neg = [0.0; MAX_DIM];
                for i in 0..n {
                    neg[i] = -a[i];
                }
                [(*a, l.max), (neg, -l.min)]
            })
            .filter(|(a, _)| norm(a, n) > 0.0)
            .collect()
    }

    /// The rank of its rows (relative to the longest).
    pub fn rank(&self) -> usize {
        let n = self.dim;
        let top = self.rows.iter().map(|r| norm(r, n)).fold(0.0, f64::max);
        let mut with_origin = vec![[0.0; MAX_DIM]];
        with_origin.extend_from_slice(&self.rows);
        span(&with_origin, n, REL_TOL * top).len()
    }

    /// Whether `x` satisfies every slab (with the 3-D code's relative
    /// tolerance).
    pub fn contains(&self, x: &PN) -> bool {
        let n = self.dim;
        self.rows.iter().zip(&self.limits).all(|(a, l)| {
            let v = dot(a, x, n);
            // The dot product's own rounding scale, Σ|a_i x_i|: not
            // |a|·|x|, which a large coordinate across the slab's
            // normal would inflate past a thin slab's width.
            let terms: f64 = (0..n).map(|i| (a[i] * x[i]).abs()).sum();
            let tol = 1e-9 * (terms + l.min.abs().max(l.max.abs()));
            v >= l.min - tol && v <= l.max + tol
        })
    }

    /// The same polytope in the coordinates of its slabs: `x = T u`,
    /// with `T⁻¹` the rows of `n` of its slabs, each divided by its width
    /// (the thinnest independent ones, chosen as a pivoted Gram–Schmidt
    /// chooses), so that in `u` those slabs are unit intervals and every
    /// other slab is a slab of width 1 too. Its tolerances are then
    /// relative to one scale, whatever the task coordinates' units or
    /// the limits' spread (a turn's 1e-12 rad/s beside a translation's
    /// 1e9 m/s); volumes scale by `|det T|`. `None` where no such frame
    /// is well conditioned (the caller works in `x`).
    fn slab_frame(&self) -> Option<(Self, DMatrix<f64>, f64)> {
        let n = self.dim;
        let hat: Vec<PN> = self
            .rows
            .iter()
            .zip(&self.limits)
            .map(|(a, l)| {
                let w = l.max - l.min;
                let w = if w > 0.0 {
                    w
                } else {
                    l.min.abs().max(l.max.abs())
                };
                let w = if w > 0.0 && w.is_finite() { w } else { 1.0 };
                let mut r = [0.0; MAX_DIM];
                for i in 0..n {
                    r[i] = a[i] / w;
                }
                r
            })
            .collect();
        // Pivoted Gram–Schmidt over the scaled rows: the longest residual
        // (the thinnest slab not yet spanned) next.
        let mut chosen: Vec<usize> = Vec::with_capacity(n);
        let mut basis: Vec<PN> = Vec::with_capacity(n);
        for _ in 0..n {
            let mut best: Option<(usize, f64, PN)> = None;
            for (k, h) in hat.iter().enumerate() {
                if chosen.contains(&k) {
                    continue;
                }
                let mut r = *h;
                for b in &basis {
                    let d = dot(b, &r, n);
                    for i in 0..n {
                        r[i] -= d * b[i];
                    }
                }
                let l = norm(&r, n);
                if l > REL_TOL * norm(h, n) && best.as_ref().is_none_or(|(_, m, _)| l > *m) {
                    best = Some((k, l, r));
                }
            }
            let (k, l, mut r) = best?;
            for v in r.iter_mut().take(n) {
                *v /= l;
            }
            chosen.push(k);
            basis.push(r);
        }
        // T = A_B⁻¹ · diag(w_B) from the rows as they are (a well-posed
        // A_B however far apart the widths are), and the chosen rows in
        // `u` set exactly (w_k e_k): a product through T would carry the
        // widest slab's rounding into the thinnest's row.
        let width = |k: usize| norm(&self.rows[k], n) / norm(&hat[k], n);
        let frame = DMatrix::from_fn(n, n, |r, c| self.rows[chosen[r]][c]);
        let lu = frame.lu();
        let det = lu.determinant();
        let inv = lu.try_inverse()?;
        let w: Vec<f64> = chosen.iter().map(|&k| width(k)).collect();
        let t = DMatrix::from_fn(n, n, |r, c| inv[(r, c)] * w[c]);
        let scale: f64 = w.iter().product::<f64>() / det.abs();
        if !scale.is_finite() || scale == 0.0 || t.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let rows = self
            .rows
            .iter()
            .enumerate()
            .map(|(k, a)| {
                let mut r = [0.0; MAX_DIM];
                if let Some(p) = chosen.iter().position(|&j| j == k) {
                    r[p] = w[p];
                    return r;
                }
                for (c, v) in r.iter_mut().enumerate().take(n) {
                    *v = (0..n).map(|i| a[i] * inv[(i, c)]).sum::<f64>() * w[c];
                }
                r
            })
            .collect();
        let u = Self {
            dim: n,
            rows,
            limits: self.limits.clone(),
        };
        Some((u, t, scale))
    }

    /// `T u`.
    fn from_frame(t: &DMatrix<f64>, u: &PN, n: usize) -> PN {
        let mut x = [0.0; MAX_DIM];
        for (r, v) in x.iter_mut().enumerate().take(n) {
            *v = (0..n).map(|c| t[(r, c)] * u[c]).sum();
        }
        x
    }

    /// The work of its vertex enumeration, checked before it starts:
    /// `C(h, n)` systems of `n³` for its `h` half-spaces, each candidate
    /// tested against every slab.
    fn check_work(&self) -> Result<(), PolytopeError> {
        let n = self.dim as f64;
        let h = 2 * self.rows.len();
        let size = choose(h, self.dim) * (n.powi(3) + h as f64 * n);
        if size > MAX_WORK {
            return Err(InputError::TooLarge {
                what: "the consistent polytope's vertices",
                size,
                unit: "operations (C(h, n) subsets of its h half-spaces)",
                limit: MAX_WORK,
            }
            .into());
        }
        Ok(())
    }

    /// Its vertices: every n-subset of its planes solved, the solutions
    /// inside every slab kept and merged (within 1e-9 of the farthest).
    ///
    /// # Errors
    /// [`PolytopeError::Unbounded`] when the rows do not span the task
    /// space, or more work than [`MAX_WORK`]. An empty intersection
    /// (possible with asymmetric limits) has no vertices.
    pub fn vertices(&self) -> Result<Vec<PN>, PolytopeError> {
        let n = self.dim;
        let rank = self.rank();
        if rank < n {
            return Err(PolytopeError::Unbounded { rank, dim: n });
        }
        self.check_work()?;
        match self.slab_frame() {
            Some((u, t, _)) => Ok(u
                .enumerate()
                .iter()
                .map(|p| Self::from_frame(&t, p, n))
                .collect()),
            None => Ok(self.enumerate()),
        }
    }

    /// The vertices in its own coordinates (its rank and work checked by
    /// the caller): every n-subset of its planes solved, the solutions
    /// inside every slab kept and merged (within 1e-9 of the farthest).
    fn enumerate(&self) -> Vec<PN> {
        let n = self.dim;
        let hs = self.halfspaces();
        let mut cand: Vec<PN> = Vec::new();
        for_each_subset(hs.len(), n, |idx| {
            let rows: Vec<&PN> = idx.iter().map(|&i| &hs[i].0).collect();
            let rhs: Vec<f64> = idx.iter().map(|&i| hs[i].1).collect();
            if let Some(x) = solve(&rows, &rhs, n)
                && self.contains(&x)
            {
                cand.push(x);
            }
        });
        let scale = cand
            .iter()
            .map(|p| norm(p, n))
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let mut out: Vec<PN> = Vec::new();
        for p in cand {
            let far = |q: &PN| {
                let mut d = [0.0; MAX_DIM];
                for i in 0..n {
                    d[i] = q[i] - p[i];
                }
                norm(&d, n) > 1e-9 * scale
            };
            if out.iter().all(far) {
                out.push(p);
            }
        }
        out
    }

    /// Volume, μmin, μmax, dexterity, vertex and facet counts (eq.
    /// 3.1–3.3 of the consistent polytope): μmin the distance from the
    /// origin to the nearest constraint plane, `min_k b_k/|a_k|` (signed:
    /// negative where the origin is outside), μmax the farthest vertex.
    ///
    /// # Errors
    /// As [`Self::vertices`].
    pub fn summary(&self) -> Result<PolytopeIndices, PolytopeError> {
        let n = self.dim;
        let rank = self.rank();
        if rank < n {
            return Err(PolytopeError::Unbounded { rank, dim: n });
        }
        self.check_work()?;
        // Measured in the slabs' frame (one scale for every tolerance),
        // its volume scaled back, μmin and μmax taken in the task space.
        let Some((u, t, det)) = self.slab_frame() else {
            return Ok(self.measure(&self.enumerate()));
        };
        let verts_u = u.enumerate();
        let s = u.measure(&verts_u);
        let mu_max = verts_u
            .iter()
            .map(|p| norm(&Self::from_frame(&t, p, n), n))
            .fold(0.0, f64::max);
        let mu_min = self
            .halfspaces()
            .iter()
            .map(|(a, b)| b / norm(a, n))
            .fold(f64::INFINITY, f64::min);
        let mu_min = if mu_min.is_finite() { mu_min } else { 0.0 };
        Ok(PolytopeIndices::new(
            n,
            s.volume * det,
            mu_min,
            mu_max,
            s.origin_inside,
            s.vertices,
            s.facets,
        ))
    }

    /// [`Self::summary`] of `verts`, its vertices, in its own coordinates.
    fn measure(&self, verts: &[PN]) -> PolytopeIndices {
        let n = self.dim;
        let hs = self.halfspaces();
        let mu_max = verts.iter().map(|p| norm(p, n)).fold(0.0, f64::max);
        let tol = |a: &PN, b: f64| 1e-9 * (norm(a, n) * mu_max + b.abs());
        // Which vertices lie on each plane.
        let on: Vec<Vec<usize>> = hs
            .iter()
            .map(|(a, b)| {
                (0..verts.len())
                    .filter(|&i| (dot(a, &verts[i], n) - b).abs() <= tol(a, *b))
                    .collect()
            })
            .collect();
        let all: Vec<usize> = (0..verts.len()).collect();
        let mut memo = HashMap::new();
        let volume = if verts.len() > n {
            face_volume(verts, &all, n, n, &on, mu_max, &mut memo)
        } else {
            0.0
        };
        let mut mu_min = f64::INFINITY;
        let mut inside = volume > 0.0;
        for (a, b) in &hs {
            if *b <= 1e-12 * norm(a, n) * mu_max {
                inside = false;
            }
            mu_min = mu_min.min(b / norm(a, n));
        }
        if !mu_min.is_finite() {
            mu_min = 0.0;
        }
        // Facets: the planes whose vertices span n − 1 dimensions, one per
        // distinct vertex set.
        let mut facets: Vec<&Vec<usize>> = Vec::new();
        if volume > 0.0 {
            for s in &on {
                let pts: Vec<PN> = s.iter().map(|&i| verts[i]).collect();
                if s.len() >= n
                    && span(&pts, n, 1e-9 * mu_max).len() == n - 1
                    && !facets.contains(&s)
                {
                    facets.push(s);
                }
            }
        }
        PolytopeIndices::new(n, volume, mu_min, mu_max, inside, verts.len(), facets.len())
    }

    /// The indices of its projection on task `rows` (a part of the task
    /// space, sec. 3.3; at most 3 rows): exact, the convex hull of its
    /// vertices projected (an interval, a polygon or a polyhedron). The
    /// whole's [`Self::summary`] when `rows` are all its rows.
    ///
    /// # Errors
    /// No rows, more than 3 (unless they are all its rows), a row out of
    /// range or repeated, or as [`Self::vertices`].
    pub fn project_summary(&self, rows: &[usize]) -> Result<PolytopeIndices, PolytopeError> {
        let n = self.dim;
        if let Some(&row) = rows.iter().find(|&&r| r >= n) {
            return Err(InputError::Row { row, dim: n }.into());
        }
        if rows.len() == n && (0..n).all(|r| rows.contains(&r)) {
            return self.summary();
        }
        if rows.len() > 3 {
            return Err(InputError::Unsupported(
                "a part of the consistent polytope has at most 3 task rows (or all of them)",
            )
            .into());
        }
        // Its vertices come from its slabs' frame; the hull is of their
        // projections as they are (a part far thinner across its rows
        // than their extent, 1e-9 and below, reads as flat).
        let verts = self.vertices()?;
        super::hull::points_summary(&verts, rows)
    }

    /// The mesh of its projection on task `rows` (1 to 3 rows: a part of
    /// the task space), the convex hull of its vertices projected, for
    /// the views.
    ///
    /// # Errors
    /// As [`Self::project_summary`].
    pub fn project_mesh(&self, rows: &[usize]) -> Result<super::Mesh, PolytopeError> {
        super::hull::points_mesh(&self.vertices()?, rows)
    }

    /// Its volume (area in 2-D, length in 1-D); 0 when it is empty or flat.
    ///
    /// # Errors
    /// As [`Self::vertices`].
    pub fn volume(&self) -> Result<f64, PolytopeError> {
        Ok(self.summary()?.volume)
    }
}

/// The `k`-volume of the face whose vertices are `face` (indices into
/// `verts`), in R^n: the pyramids from its vertices' centroid over each of
/// its facets, `Σ_G dist(c, aff G) · vol_{k−1}(G) / k`, each facet `G` the
/// face's vertices on one of the planes (`on`) spanning `k − 1`
/// dimensions. A segment's length, a point's 1. Memoised by vertex set
/// (a face is reached through many of its super-faces).
fn face_volume(
    verts: &[PN],
    face: &[usize],
    k: usize,
    n: usize,
    on: &[Vec<usize>],
    extent: f64,
    memo: &mut HashMap<Vec<usize>, f64>,
) -> f64 {
    if let Some(&v) = memo.get(face) {
        return v;
    }
    let tol = 1e-9 * extent;
    let v = match k {
        0 => 1.0,
        1 => {
            let mut best = 0.0f64;
            for &i in face {
                for &j in face {
                    let mut d = [0.0; MAX_DIM];
                    for r in 0..n {
                        d[r] = verts[i][r] - verts[j][r];
                    }
                    best = best.max(norm(&d, n));
                }
            }
            best
        }
        _ => {
            let mut c = [0.0; MAX_DIM];
            for &i in face {
                for r in 0..n {
                    c[r] += verts[i][r];
                }
            }
            for v in c.iter_mut().take(n) {
                *v /= face.len() as f64;
            }
            let mut seen: Vec<Vec<usize>> = Vec::new();
            let mut total = 0.0;
            for plane in on {
                let sub: Vec<usize> = face.iter().copied().filter(|i| plane.contains(i)).collect();
                if sub.len() < k || sub.len() == face.len() || seen.contains(&sub) {
                    continue;
                }
                let pts: Vec<PN> = sub.iter().map(|&i| verts[i]).collect();
                let basis = span(&pts, n, tol);
                if basis.len() != k - 1 {
                    continue;
                }
                // The centroid's distance to the facet's affine hull.
                let mut r = [0.0; MAX_DIM];
                for i in 0..n {
                    r[i] = c[i] - pts[0][i];
                }
                for b in &basis {
                    let d = dot(b, &r, n);
                    for i in 0..n {
                        r[i] -= d * b[i];
                    }
                }
                let h = norm(&r, n);
                total += h * face_volume(verts, &sub, k - 1, n, on, extent, memo) / k as f64;
                seen.push(sub);
            }
            total
        }
    };
    memo.insert(face.to_vec(), v);
    v
}

#[cfg(test)]
mod tests {
    use super::super::SlabPolytope;
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
    }

    /// A small deterministic generator (xorshift64*), uniform in [−1, 1).
    struct Rng(u64);
    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    fn limits(v: &[(f64, f64)]) -> Vec<Limit> {
        v.iter().map(|&(a, b)| Limit::new(a, b).unwrap()).collect()
    }

    /// Up to 3-D it is the 3-D code's: its volume, μmin, μmax and counts on
    /// random slab sets (redundant, with asymmetric limits, some with the
    /// origin outside).
    #[test]
    fn up_to_three_dimensions_it_is_the_3d_code() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        let mut compared = 0;
        for case in 0..200 {
            let n = 1 + case % 3;
            let m = n + case % 4;
            let a = DMatrix::from_fn(m, n, |_, _| rng.unit());
            let lims: Vec<(f64, f64)> = (0..m)
                .map(|k| {
                    let w = 0.2 + rng.unit().abs();
                    let shift = if case % 5 == 0 && k == 0 {
                        1.5 * w
                    } else {
                        0.3 * w * rng.unit()
                    };
                    (shift - w, shift + w)
                })
                .collect();
            let l = limits(&lims);
            let (Ok(three), Ok(nd)) = (
                SlabPolytope::from_inverse_jacobian(&a, &l),
                SlabPolytopeN::from_inverse_jacobian(&a, &l),
            ) else {
                panic!("{case}: both take it");
            };
            let (x, y) = (three.summary(), nd.summary());
            match (x, y) {
                (Ok(x), Ok(y)) => {
                    assert!(close(x.volume, y.volume, 1e-9), "{case}: {x:?} {y:?}");
                    assert!(close(x.mu_max, y.mu_max, 1e-9), "{case}: {x:?} {y:?}");
                    assert!(
                        close(x.mu_min, y.mu_min, 1e-12) || x.mu_min == y.mu_min,
                        "{case}"
                    );
                    assert_eq!(x.origin_inside, y.origin_inside, "{case}");
                    assert_eq!(x.vertices, y.vertices, "{case}: {x:?} {y:?}");
                    if x.volume > 0.0 {
                        assert_eq!(x.facets, y.facets, "{case}: {x:?} {y:?}");
                    }
                    compared += 1;
                }
                (Err(_), Err(_)) => {}
                (x, y) => panic!("{case}: {x:?} vs {y:?}"),
            }
        }
        assert!(compared > 150, "{compared}");
    }

    /// The box `[−1, 1]⁴` cut by the slab `|x1 + x2 + x3 + x4| ≤ 2`: each
    /// of the two corners it cuts off is a simplex of volume 2⁴/4! = 2/3,
    /// so the volume is 16 − 4/3 = 44/3. The cut planes meet the box's
    /// edges only at its corners (those with a coordinate sum of ±2), so
    /// its vertices are the box's corners with |sum| ≤ 2, counted here by
    /// brute force; its facets the box's 8 and the two cuts (tetrahedra);
    /// every corner at distance 2.
    #[test]
    fn a_cut_hypercube_has_its_closed_form() {
        let mut a = DMatrix::zeros(5, 4);
        for i in 0..4 {
            a[(i, i)] = 1.0;
            a[(4, i)] = 1.0;
        }
        let mut l = vec![(-1.0, 1.0); 4];
        l.push((-2.0, 2.0));
        let p = SlabPolytopeN::from_inverse_jacobian(&a, &limits(&l)).unwrap();
        let s = p.summary().unwrap();
        assert!(close(s.volume, 44.0 / 3.0, 1e-12), "{s:?}");
        let mut count = 0;
        for bits in 0u32..16 {
            let sum: i32 = (0..4)
                .map(|k| if bits >> k & 1 == 1 { 1 } else { -1 })
                .sum();
            if sum.abs() <= 2 {
                count += 1;
            }
        }
        assert_eq!(s.vertices, count, "{s:?}");
        // μmin: the slab's plane at 2/|(1,1,1,1)| = 1 and the box's at 1.
        assert!(close(s.mu_min, 1.0, 1e-12));
        assert!(close(s.mu_max, 2.0, 1e-12), "{s:?}");
        assert_eq!(s.facets, 8 + 2, "{s:?}");
    }

    /// A single square group: the slabs of `A` are the zonotope of
    /// `J = A⁻¹` times the box, whose volume is `∏ ranges / |det A|`, in
    /// 4, 5 and 6 dimensions.
    #[test]
    fn a_square_group_is_its_parallelotope() {
        let mut rng = Rng(0xfeed_beef_dead_c0de);
        for n in 4..=6 {
            for _ in 0..5 {
                let a = DMatrix::from_fn(
                    n,
                    n,
                    |r, c| if r == c { 2.0 } else { 0.0 } + 0.4 * rng.unit(),
                );
                let l: Vec<(f64, f64)> = (0..n).map(|_| (-0.5 - rng.unit().abs(), 0.7)).collect();
                let ranges: f64 = l.iter().map(|(lo, hi)| hi - lo).product();
                let p = SlabPolytopeN::from_inverse_jacobian(&a, &limits(&l)).unwrap();
                let s = p.summary().unwrap();
                let want = ranges / a.determinant().abs();
                assert!(close(s.volume, want, 1e-10), "{n}: {} vs {want}", s.volume);
                assert_eq!((s.vertices, s.facets), (1 << n, 2 * n));
            }
        }
    }

    /// Bad input and too much work are one line each.
    #[test]
    fn bad_input_and_too_much_work_are_errors() {
        let a = DMatrix::from_fn(2, 7, |_, _| 1.0);
        assert!(SlabPolytopeN::from_inverse_jacobian(&a, &limits(&[(-1.0, 1.0); 2])).is_err());
        let a = DMatrix::from_fn(3, 2, |_, _| 1.0);
        let e = SlabPolytopeN::from_inverse_jacobian(&a, &limits(&[(-1.0, 1.0); 2])).unwrap_err();
        assert!(e.to_string().contains("limits"), "{e}");
        // Rank 1 of 2: unbounded.
        let a = DMatrix::from_fn(3, 2, |_, _| 1.0);
        let p = SlabPolytopeN::from_inverse_jacobian(&a, &limits(&[(-1.0, 1.0); 3])).unwrap();
        assert!(matches!(
            p.summary(),
            Err(PolytopeError::Unbounded { rank: 1, dim: 2 })
        ));
        // 64 slabs in 6-D: C(128, 6) systems, refused before it starts.
        let mut rng = Rng(7);
        let a = DMatrix::from_fn(64, 6, |_, _| rng.unit());
        let p = SlabPolytopeN::from_inverse_jacobian(&a, &limits(&[(-1.0, 1.0); 64])).unwrap();
        let e = p.summary().unwrap_err().to_string();
        assert!(
            e.contains("consistent polytope's vertices") && e.contains("at most"),
            "{e}"
        );
    }

    /// Its 3-D hull (the projection on all three rows of a 3-D one) is
    /// the 3-D code's polytope: the same volume, μmin, μmax and counts
    /// from independent code (gift wrapping against facet enumeration).
    #[test]
    fn the_3d_hull_of_its_vertices_is_the_3d_codes_polytope() {
        let mut rng = Rng(0x0bad_cafe_f00d_1234);
        let mut compared = 0;
        for case in 0..200 {
            let m = 3 + case % 5;
            let a = DMatrix::from_fn(m, 3, |_, _| rng.unit());
            let lims: Vec<(f64, f64)> = (0..m)
                .map(|k| {
                    let w = 0.2 + rng.unit().abs();
                    let shift = if case % 7 == 0 && k == 0 {
                        1.5 * w
                    } else {
                        0.3 * w * rng.unit()
                    };
                    (shift - w, shift + w)
                })
                .collect();
            let three = SlabPolytope::from_inverse_jacobian(&a, &limits(&lims)).unwrap();
            let (Ok(x), Ok(verts)) = (three.summary(), three.vertices()) else {
                continue;
            };
            if x.volume <= 0.0 {
                continue;
            }
            let y = super::super::hull::points_summary(&verts, &[0, 1, 2]).unwrap();
            assert!(close(x.volume, y.volume, 1e-9), "{case}: {x:?} {y:?}");
            assert!(close(x.mu_max, y.mu_max, 1e-12), "{case}: {x:?} {y:?}");
            assert!(close(x.mu_min, y.mu_min, 1e-9), "{case}: {x:?} {y:?}");
            assert_eq!(x.origin_inside, y.origin_inside, "{case}");
            assert_eq!(
                (x.vertices, x.facets),
                (y.vertices, y.facets),
                "{case}: {x:?} {y:?}"
            );
            compared += 1;
        }
        assert!(compared > 150, "{compared}");
    }

    /// The box `[−1, 1]⁴` cut by `|x1 + x2 + x3 + x4| ≤ 1/2`, seen on its
    /// first three rows: `x4` takes up to 1 of the sum, so the part is the
    /// cube `[−1, 1]³` cut by `|y1 + y2 + y3| ≤ 3/2`. Each cut corner is a
    /// simplex of legs 3/2 (volume (3/2)³/6), so the volume is 8 − 9/8;
    /// μmin the cut planes' distance (3/2)/√3, μmax √3 (the cube's corners
    /// of sum ±1); 6 + 3 + 3 vertices and 6 + 2 facets. On two rows it is
    /// the square `[−1, 1]²` (area 4), on one the interval `[−1, 1]`.
    #[test]
    fn a_part_of_a_cut_hypercube_has_its_closed_form() {
        let mut a = DMatrix::zeros(5, 4);
        for i in 0..4 {
            a[(i, i)] = 1.0;
            a[(4, i)] = 1.0;
        }
        let mut l = limits(&[(-1.0, 1.0); 4]);
        l.push(Limit::new(-0.5, 0.5).unwrap());
        let p = SlabPolytopeN::from_inverse_jacobian(&a, &l).unwrap();
        let s = p.project_summary(&[0, 1, 2]).unwrap();
        assert!(close(s.volume, 8.0 - 9.0 / 8.0, 1e-12), "{s:?}");
        assert!(close(s.mu_min, 1.5 / 3f64.sqrt(), 1e-12), "{s:?}");
        assert!(close(s.mu_max, 3f64.sqrt(), 1e-12), "{s:?}");
        assert_eq!((s.vertices, s.facets), (12, 8));
        // Any three rows alike (the polytope is symmetric in them).
        let t = p.project_summary(&[3, 1, 0]).unwrap();
        assert!(close(s.volume, t.volume, 1e-12) && close(s.mu_min, t.mu_min, 1e-12));
        let s2 = p.project_summary(&[2, 3]).unwrap();
        assert!(
            close(s2.volume, 4.0, 1e-12) && close(s2.mu_min, 1.0, 1e-12),
            "{s2:?}"
        );
        let s1 = p.project_summary(&[1]).unwrap();
        assert!(
            close(s1.volume, 2.0, 1e-12) && close(s1.mu_max, 1.0, 1e-12),
            "{s1:?}"
        );
        // All rows are the whole; more than three of four are refused in words.
        assert_eq!(
            p.project_summary(&[0, 1, 2, 3]).unwrap(),
            p.summary().unwrap()
        );
        let n = SlabPolytopeN::from_inverse_jacobian(
            &DMatrix::identity(5, 5),
            &limits(&[(-1.0, 1.0); 5]),
        )
        .unwrap();
        assert!(n.project_summary(&[0, 1, 2, 3]).is_err());
        assert!(p.project_summary(&[0, 4]).is_err());
        assert!(p.project_summary(&[1, 1]).is_err());
    }

    /// A square group's slabs are the parallelotope `A⁻¹ · box`: each of
    /// its parts, on 1, 2 or 3 rows, is the zonotope of `A⁻¹`'s rows
    /// projected (independent code: the n-D zonotope's projection measured
    /// by the 3-D zonotope code), in 4 to 6 dimensions.
    #[test]
    fn a_square_groups_parts_are_its_parallelotopes() {
        let mut rng = Rng(0x0005_eed0_fa11_0ff5);
        let mut compared = 0;
        for case in 0..60 {
            let n = 4 + case % 3;
            let a = DMatrix::from_fn(n, n, |i, j| rng.unit() + if i == j { 2.0 } else { 0.0 });
            let lims: Vec<(f64, f64)> = (0..n)
                .map(|_| {
                    let w = 0.2 + rng.unit().abs();
                    let shift = 0.4 * w * rng.unit();
                    (shift - w, shift + w)
                })
                .collect();
            let l = limits(&lims);
            let p = SlabPolytopeN::from_inverse_jacobian(&a, &l).unwrap();
            let inv = a.clone().try_inverse().unwrap();
            let z = super::super::nd::ZonotopeN::from_jacobian(&inv, &l).unwrap();
            let k = 1 + case % 3;
            let mut rows: Vec<usize> = Vec::new();
            while rows.len() < k {
                let r = ((rng.unit() + 1.0) * 0.5 * n as f64) as usize % n;
                if !rows.contains(&r) {
                    rows.push(r);
                }
            }
            let x = z.project(&rows).unwrap().to_zonotope().unwrap().summary();
            let y = p.project_summary(&rows).unwrap();
            assert!(
                close(x.volume, y.volume, 1e-9),
                "{case} {rows:?}: {x:?} {y:?}"
            );
            assert!(
                close(x.mu_max, y.mu_max, 1e-9),
                "{case} {rows:?}: {x:?} {y:?}"
            );
            assert!(
                close(x.mu_min, y.mu_min, 1e-9),
                "{case} {rows:?}: {x:?} {y:?}"
            );
            assert_eq!(x.origin_inside, y.origin_inside, "{case}");
            assert_eq!(
                (x.vertices, x.facets),
                (y.vertices, y.facets),
                "{case} {rows:?}"
            );
            compared += 1;
        }
        assert_eq!(compared, 60);
    }

    /// Limits 21 orders of magnitude apart (a turn's 1e-12 rad/s beside a
    /// translation's 1e9 m/s): the whole is measured in its slabs' frame,
    /// its volume `∏ w_k / |det A|` and its 2ⁿ vertices kept (one scale
    /// over every coordinate had merged the turn's two ends and read it
    /// flat); a part along the task axes is its interval.
    #[test]
    fn limits_far_apart_keep_the_volume_and_say_what_they_cannot() {
        for n in 2..=6usize {
            let a = DMatrix::from_fn(n, n, |r, c| {
                if r == c {
                    1.0
                } else {
                    0.1 * ((r * 7 + c * 3) % 5) as f64 - 0.2
                }
            });
            let mut lims: Vec<(f64, f64)> = (0..n)
                .map(|k| {
                    if k % 2 == 0 {
                        (-1e9, 1e9)
                    } else {
                        (-1.5e-12, 0.5e-12)
                    }
                })
                .collect();
            lims[n - 1] = (1e-12, 3e-12);
            let l = limits(&lims);
            let p = SlabPolytopeN::from_inverse_jacobian(&a, &l).unwrap();
            let want: f64 = lims.iter().map(|(lo, hi)| hi - lo).product::<f64>()
                / a.clone().determinant().abs();
            let s = p.summary().unwrap();
            assert!(close(s.volume, want, 1e-9), "{n}: {} vs {want}", s.volume);
            assert_eq!(s.vertices, 1 << n, "{n}");
            assert_eq!(s.facets, 2 * n, "{n}");
            // A part along the last task axis alone, where a thin slab's
            // row is that axis: the interval of T's last row over the box.
            let v = p.vertices().unwrap();
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x[n - 1]), hi.max(x[n - 1]))
                });
            let part = p.project_summary(&[n - 1]).unwrap();
            assert!(
                close(part.volume, hi - lo, 1e-9) && hi > lo,
                "{n}: {part:?}"
            );
        }
        // 3-D, rows at an angle: two slabs 1e9 wide, one 2e-12: the
        // whole in its slabs' frame is measured to 1e-9.
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 0.3, -0.2, 0.1, 1.0, 0.4, 0.5, -0.3, 1.0]);
        let l = limits(&[(-1e9, 1e9), (-1e9, 1e9), (1e-12, 3e-12)]);
        let p = SlabPolytopeN::from_inverse_jacobian(&a, &l).unwrap();
        let want = 4e18 * 2e-12 / a.clone().determinant().abs();
        assert!(close(p.summary().unwrap().volume, want, 1e-9));
    }
}
