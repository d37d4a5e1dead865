//! Zonotopes: `Z = { c + Σ_k t_k g_k : t_k ∈ [−1, 1] }`.

use std::collections::HashMap;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

use super::{P3, PolytopeError, PolytopeIndices, REL_TOL, add, cross, dot, norm, scale, sub};
use crate::error::InputError;
use crate::limits::Limit;

/// A zonotope in 1-, 2- or 3-D task space: centre `c` and segment
/// generators `g_k` (half-extent vectors), `Z = c + Σ_k [−1, 1] g_k`.
///
/// Built from a Jacobian block and actuator limits by
/// [`Zonotope::from_jacobian`]: `c = J (q̇max + q̇min)/2`,
/// `g_k = J_k (q̇max_k − q̇min_k)/2` (docs/MODEL.md, *Definitions*). Generator `k` stays tied to
/// actuator `k`, so a vertex's sign vector tells which actuator speeds make
/// it (see [`Vertex`]). The Minkowski sum keeps that order: first the
/// generators of `self`, then those of `other`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Zonotope {
    dim: usize,
    center: P3,
    generators: Vec<P3>,
}

/// A vertex `c + Σ_k s_k g_k` of a zonotope.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vertex {
    /// Position in task space.
    pub point: P3,
    /// `s_k ∈ {−1, +1}` per generator (0 for a zero generator): actuator
    /// `k` runs at its max speed for +1 and its min speed for −1.
    pub signs: Vec<i8>,
}

/// A facet: the supporting half-space `normal · x ≤ offset` and the
/// polygon of vertex indices on it, counter-clockwise seen from outside
/// (in 2-D: the two end vertices of an edge; in 1-D: one end point).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Facet {
    /// Outward unit normal.
    pub normal: P3,
    /// Support value `h(normal)`: the plane is `normal · x = offset`.
    pub offset: f64,
    /// Indices into [`Boundary::vertices`].
    pub vertices: Vec<usize>,
}

/// Vertices and facets of a polytope.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Boundary {
    /// Distinct vertices.
    pub vertices: Vec<Vertex>,
    /// Facets with outward normals.
    pub facets: Vec<Facet>,
}

/// Where an actuator stands on a facet of a zonotope.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Bound {
    /// At its lowest admissible speed.
    Min,
    /// At its highest admissible speed.
    Max,
    /// Free: its generator lies in the facet's plane.
    Free,
}

/// The largest speed along a direction (issue #15: picking a point of a
/// polytope): the ray from the origin along `û` leaves the zonotope at
/// `speed · û`, through `facet`, where each actuator is at a bound or
/// free.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RayExit {
    /// The unit direction `û`.
    pub direction: P3,
    /// The gauge: the largest `t` with `t·û` in the zonotope, task units.
    pub speed: f64,
    /// The exit point `speed · û`.
    pub point: P3,
    /// Index of the facet it leaves through, into [`Boundary::facets`].
    pub facet: usize,
    /// Per actuator (generator), where it stands on that facet: free if
    /// its generator lies in the facet's plane, else at the bound its sign
    /// on the facet gives (the facet's sign vector).
    pub bounds: Vec<Bound>,
}

impl Boundary {
    /// The exit of the ray from the origin along `u` (any non-zero
    /// length): `speed = min over facets with n·û > 0 of offset / (n·û)`
    /// (the origin must be strictly inside). `None` for a zero or
    /// non-finite direction, a flat polytope, or an origin outside.
    pub fn ray_exit(&self, u: P3) -> Option<RayExit> {
        let n = norm(u);
        if !n.is_finite() || n == 0.0 || self.facets.is_empty() {
            return None;
        }
        let u = scale(u, 1.0 / n);
        if self.facets.iter().any(|f| f.offset <= 0.0) {
            return None;
        }
        let (facet, speed) = self
            .facets
            .iter()
            .enumerate()
            .filter_map(|(i, f)| {
                let d = dot(f.normal, u);
                (d > 0.0).then(|| (i, f.offset / d))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        let f = &self.facets[facet];
        let count = f
            .vertices
            .first()
            .map_or(0, |&v| self.vertices[v].signs.len());
        let bounds = (0..count)
            .map(|k| {
                let mut signs = f.vertices.iter().map(|&v| self.vertices[v].signs[k]);
                let first = signs.next().unwrap_or(0);
                if first != 0 && signs.all(|s| s == first) {
                    if first > 0 { Bound::Max } else { Bound::Min }
                } else {
                    Bound::Free
                }
            })
            .collect();
        Some(RayExit {
            direction: u,
            speed,
            point: scale(u, speed),
            facet,
            bounds,
        })
    }
}

/// One supporting plane of a 3-D zonotope, spanned by generators `i`, `j`.
struct Plane<'a> {
    /// Unit normal `g_i × g_j / |…|`.
    u: P3,
    /// Support values `h(u)` and `h(−u)`.
    h_plus: f64,
    h_minus: f64,
    /// Centre of the `+u` facet, `c + Σ_{k ∉ P} sign(u·g_k) g_k`.
    fc: P3,
    /// Generators in the plane (`P`), first `i`, then the others.
    inplane: &'a [usize],
}

impl Zonotope {
    /// A zonotope from its centre and generators, checked: `dim ∈ 1..=3`,
    /// finite values. Coordinates beyond `dim` are ignored (set to zero).
    pub fn new(dim: usize, center: P3, generators: Vec<P3>) -> Result<Self, PolytopeError> {
        if !(1..=3).contains(&dim) {
            return Err(InputError::Dimension(dim).into());
        }
        let mut z = Self {
            dim,
            center,
            generators,
        };
        for p in std::iter::once(&mut z.center).chain(z.generators.iter_mut()) {
            for (r, v) in p.iter_mut().enumerate() {
                if r >= dim {
                    *v = 0.0;
                } else if !v.is_finite() {
                    return Err(InputError::NonFinite {
                        what: "zonotope coordinate",
                        value: *v,
                    }
                    .into());
                }
            }
        }
        Ok(z)
    }

    /// The zonotope `{J q̇ : min_k ≤ q̇_k ≤ max_k}` of a d×n Jacobian block
    /// (d ∈ 1..=3) and n actuator limits.
    ///
    /// # Errors
    /// Wrong dimension, a limit count different from the column count, or a
    /// non-finite Jacobian entry.
    pub fn from_jacobian(j: &DMatrix<f64>, limits: &[Limit]) -> Result<Self, PolytopeError> {
        let dim = j.nrows();
        if !(1..=3).contains(&dim) {
            return Err(InputError::Dimension(dim).into());
        }
        if j.ncols() != limits.len() {
            return Err(InputError::WrongLength {
                what: "limits",
                expected: j.ncols(),
                got: limits.len(),
            }
            .into());
        }
        let mut center = [0.0; 3];
        let mut generators = Vec::with_capacity(limits.len());
        for (k, lim) in limits.iter().enumerate() {
            lim.validate()?;
            let mut col = [0.0; 3];
            for (r, c) in col.iter_mut().enumerate().take(dim) {
                let v = j[(r, k)];
                if !v.is_finite() {
                    return Err(InputError::NonFinite {
                        what: "Jacobian entry",
                        value: v,
                    }
                    .into());
                }
                *c = v;
            }
            center = add(center, scale(col, lim.mid()));
            generators.push(scale(col, lim.half_width()));
        }
        Ok(Self {
            dim,
            center,
            generators,
        })
    }

    /// Task-space dimension d.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Centre `c`.
    pub fn center(&self) -> P3 {
        self.center
    }

    /// Generators `g_k` (half-extents), one per actuator.
    pub fn generators(&self) -> &[P3] {
        &self.generators
    }

    /// Minkowski sum `self ⊕ other` (paper eq. 3.4–3.5, Fig. 2: one polytope
    /// slides around the perimeter of the other): centres add, generator
    /// lists concatenate (`self`'s first).
    pub fn minkowski_sum(&self, other: &Self) -> Result<Self, PolytopeError> {
        if self.dim != other.dim {
            return Err(PolytopeError::DimensionMismatch(self.dim, other.dim));
        }
        let mut generators = self.generators.clone();
        generators.extend_from_slice(&other.generators);
        Ok(Self {
            dim: self.dim,
            center: add(self.center, other.center),
            generators,
        })
    }

    /// Projection onto the chosen task rows (sec. 3.3: the axial part keeps
    /// the translational rows, the angular part the rotational rows). The
    /// result's dimension is `rows.len()`; its units are those rows' units.
    pub fn project(&self, rows: &[usize]) -> Result<Self, PolytopeError> {
        if !(1..=3).contains(&rows.len()) {
            return Err(InputError::Dimension(rows.len()).into());
        }
        if let Some(&row) = rows.iter().find(|&&r| r >= self.dim) {
            return Err(InputError::Row { row, dim: self.dim }.into());
        }
        let pick = |p: &P3| {
            let mut q = [0.0; 3];
            for (o, &r) in rows.iter().enumerate() {
                q[o] = p[r];
            }
            q
        };
        // A generator with no component along the kept rows can come out of
        // the Jacobian with rounding noise there instead of exact zeros;
        // noise is judged against the generator's own length, never
        // against the other generators'.
        let generators = self
            .generators
            .iter()
            .map(|g| {
                let q = pick(g);
                if norm(q) <= PROJECTION_NOISE * norm(*g) {
                    [0.0; 3]
                } else {
                    q
                }
            })
            .collect();
        Ok(Self {
            dim: rows.len(),
            center: pick(&self.center),
            generators,
        })
    }

    /// Support function `h(u) = u·c + Σ_k |u·g_k|`: the largest `u·x` over
    /// the zonotope. `u` need not be a unit vector.
    pub fn support(&self, u: P3) -> f64 {
        dot(u, self.center)
            + self
                .generators
                .iter()
                .map(|g| dot(u, *g).abs())
                .sum::<f64>()
    }

    /// Extent `L = Σ_k |g_k|`: the zonotope lies in the ball of radius `L`
    /// around its centre. The length scale of every tolerance.
    fn extent(&self) -> f64 {
        self.generators.iter().map(|g| norm(*g)).sum()
    }

    /// Indices of the generators that are not zero. Exact: a generator's
    /// size is never judged against the others' (an actuator 10⁻¹² times
    /// slower than the rest still spans its direction); rounding noise
    /// left by a projection is removed in [`Zonotope::project`], relative
    /// to each generator's own length.
    fn nonzero(&self) -> SmallVec<[usize; 12]> {
        (0..self.generators.len())
            .filter(|&k| norm(self.generators[k]) > 0.0)
            .collect()
    }

    /// Whether the support `h(u) = u·c + Σ|u·g_k|` is positive beyond its
    /// rounding error, which is relative to the terms that make it up (not
    /// to the zonotope's extent): with the centre at the origin any
    /// generator with a component along `u` makes it positive, whatever
    /// the other generators' sizes.
    fn support_positive(&self, u: P3) -> bool {
        let uc = dot(u, self.center);
        let hs: f64 = self.generators.iter().map(|g| dot(u, *g).abs()).sum();
        uc + hs > REL_TOL * (uc.abs() + hs)
    }

    /// Exact volume `vol_d = 2^d Σ_{|S| = d} |det G_S|` over all d-subsets
    /// of generators (docs/MODEL.md, *Definitions*). `O(n^d)`; 20 determinants for a 3×6
    /// Jacobian.
    ///
    /// A subset counts as flat (its determinant is rounding noise) when
    /// `|det G_S|` is at most `REL_TOL` times the product of its
    /// generators' lengths (in 3-D: `|g_i × g_j| |g_k|`) — the same test
    /// that puts a generator in a facet's plane, so `volume() > 0` exactly
    /// when the boundary has two-sided facets. Relative to each subset's
    /// own lengths, the test is invariant under scaling any generator:
    /// limits × c give volume × c^d, and one actuator far slower than the
    /// others still counts (tested from c = 1e-9 to 1e9).
    pub fn volume(&self) -> f64 {
        let g = &self.generators;
        let n = g.len();
        match self.dim {
            1 => 2.0 * g.iter().map(|v| v[0].abs()).sum::<f64>(),
            2 => {
                let mut s = 0.0;
                for i in 0..n {
                    let ni = g[i][0].hypot(g[i][1]);
                    for j in i + 1..n {
                        let d = (g[i][0] * g[j][1] - g[i][1] * g[j][0]).abs();
                        if d > REL_TOL * ni * g[j][0].hypot(g[j][1]) {
                            s += d;
                        }
                    }
                }
                4.0 * s
            }
            _ => {
                // Each generator's length once (the flatness tests are
                // relative to them; the sum itself does not use them).
                let lens: SmallVec<[f64; 12]> = g.iter().map(|&v| norm(v)).collect();
                let mut s = 0.0;
                for i in 0..n {
                    for j in i + 1..n {
                        let c = cross(g[i], g[j]);
                        let nc = norm(c);
                        if nc <= REL_TOL * lens[i] * lens[j] {
                            continue;
                        }
                        for (gk, lk) in g[j + 1..].iter().zip(&lens[j + 1..]) {
                            let d = dot(c, *gk).abs();
                            if d > REL_TOL * nc * lk {
                                s += d;
                            }
                        }
                    }
                }
                8.0 * s
            }
        }
    }

    /// Visit every supporting plane of a 3-D zonotope once. A plane is
    /// spanned by a non-parallel generator pair `(i, j)`; it is visited
    /// for its canonical pair only (the first in-plane generator, then the
    /// first in-plane generator not parallel to it).
    fn for_each_plane(&self, nz: &[usize], mut f: impl FnMut(Plane<'_>)) {
        let g = &self.generators;
        let mut inplane: SmallVec<[usize; 12]> = SmallVec::new();
        // Each generator's length, once (the tests below are relative to it).
        let lens: SmallVec<[f64; 12]> = g.iter().map(|&v| norm(v)).collect();
        for (a, &i) in nz.iter().enumerate() {
            let ni = lens[i];
            'pairs: for &j in &nz[a + 1..] {
                let nj = lens[j];
                let n = cross(g[i], g[j]);
                let nn = norm(n);
                if nn <= REL_TOL * ni * nj {
                    continue;
                }
                let u = scale(n, 1.0 / nn);
                inplane.clear();
                inplane.push(i);
                let mut fc = self.center;
                let mut hs = 0.0;
                for &k in nz {
                    if k == i {
                        continue;
                    }
                    let gk = g[k];
                    let p = dot(u, gk);
                    if k == j || p.abs() <= REL_TOL * lens[k] {
                        // Canonical pair check: an earlier in-plane
                        // generator not parallel to g_i means this plane
                        // is visited from another pair.
                        if k < j && (k < i || norm(cross(g[i], gk)) > REL_TOL * ni * lens[k]) {
                            continue 'pairs;
                        }
                        inplane.push(k);
                    } else {
                        hs += p.abs();
                        fc = if p > 0.0 { add(fc, gk) } else { sub(fc, gk) };
                    }
                }
                let uc = dot(u, self.center);
                f(Plane {
                    u,
                    h_plus: uc + hs,
                    h_minus: -uc + hs,
                    fc,
                    inplane: &inplane,
                });
            }
        }
    }

    /// The scalar indices: volume, μmin, μmax, dexterity, vertex and facet
    /// counts — without building the boundary (the fast path of the
    /// benchmarks and the workspace maps).
    ///
    /// # Algorithm
    /// Volume from the determinant sum. Facet normals are the normalised
    /// cross products of non-parallel generator pairs (3-D) or the
    /// perpendiculars of the generators (2-D); `μmin = min_u h(u)` over the
    /// facet normals when the origin is strictly inside, `μmax` the largest
    /// vertex norm. Vertex counts follow from Euler's formula
    /// `V = 2 − F + E`. `O(n^3)` in 3-D.
    pub fn summary(&self) -> PolytopeIndices {
        let volume = self.volume();
        let nz = self.nonzero();
        let l = self.extent();
        match self.dim {
            1 => {
                let lo = self.center[0] - l;
                let hi = self.center[0] + l;
                let inside = volume > 0.0
                    && self.support_positive([1.0, 0.0, 0.0])
                    && self.support_positive([-1.0, 0.0, 0.0]);
                let verts = if nz.is_empty() { 1 } else { 2 };
                PolytopeIndices::new(
                    1,
                    volume,
                    (-lo).min(hi),
                    lo.abs().max(hi.abs()),
                    inside,
                    verts,
                    2 * (verts - 1),
                )
            }
            2 => {
                let b = self.boundary();
                let mu_min = b
                    .facets
                    .iter()
                    .map(|f| f.offset)
                    .fold(f64::INFINITY, f64::min);
                let mu_max = b.vertices.iter().map(|v| norm(v.point)).fold(0.0, f64::max);
                let inside = volume > 0.0
                    && mu_min > 0.0
                    && b.facets.iter().all(|f| self.support_positive(f.normal));
                PolytopeIndices::new(
                    2,
                    volume,
                    mu_min,
                    mu_max,
                    inside,
                    b.vertices.len(),
                    b.facets.len(),
                )
            }
            _ => {
                let mut faces = 0usize;
                let mut edges = 0usize;
                let mut h_min = f64::INFINITY;
                let mut positive = true;
                let mut r2_max: f64 = 0.0;
                let c = self.center;
                let mut scratch: Vec<[f64; 2]> = Vec::new();
                self.for_each_plane(&nz, |pl| {
                    faces += 2;
                    h_min = h_min.min(pl.h_plus).min(pl.h_minus);
                    // h(±u) = hs ± u·c, whose rounding error is relative
                    // to |u·c| + hs = max(h(u), h(−u)) (as in
                    // `support_positive`, from the plane's own sums).
                    let tol = REL_TOL * pl.h_plus.max(pl.h_minus);
                    positive = positive && pl.h_plus > tol && pl.h_minus > tol;
                    let mut visit = |v: P3| {
                        let w = sub(scale(c, 2.0), v);
                        r2_max = r2_max.max(dot(v, v)).max(dot(w, w));
                    };
                    let g = &self.generators;
                    if pl.inplane.len() == 2 {
                        let (gi, gj) = (g[pl.inplane[0]], g[pl.inplane[1]]);
                        // Two parallelograms (the ±u faces), four edges each.
                        edges += 8;
                        for a in [-1.0, 1.0] {
                            for b in [-1.0, 1.0] {
                                visit(add(pl.fc, add(scale(gi, a), scale(gj, b))));
                            }
                        }
                    } else {
                        let (e1, e2) = plane_basis(pl.u, g[pl.inplane[0]]);
                        scratch.clear();
                        scratch.extend(pl.inplane.iter().map(|&k| [dot(g[k], e1), dot(g[k], e2)]));
                        let walk = zonogon(&scratch);
                        edges += 2 * walk.len();
                        for (xy, _) in &walk {
                            visit(add(pl.fc, add(scale(e1, xy[0]), scale(e2, xy[1]))));
                        }
                    }
                });
                if faces == 0 {
                    // Rank ≤ 1: a segment or a point.
                    let b = self.boundary();
                    let mu_max = b.vertices.iter().map(|v| norm(v.point)).fold(0.0, f64::max);
                    return PolytopeIndices::new(3, 0.0, 0.0, mu_max, false, b.vertices.len(), 0);
                }
                // Every edge is shared by two faces.
                let e = edges / 2;
                let verts = 2 + e - faces;
                let inside = volume > 0.0 && h_min > 0.0 && positive;
                PolytopeIndices::new(3, volume, h_min, r2_max.sqrt(), inside, verts, faces)
            }
        }
    }

    /// Vertices (each with its actuator sign vector) and facets (outward
    /// unit normals, offsets, counter-clockwise polygons).
    ///
    /// In 3-D a facet is the zonogon of the generators lying in its plane,
    /// translated by `Σ_{k ∉ P} sign(u·g_k) g_k`; a flat zonotope has its two
    /// sides as faces. A zonotope of rank ≤ 1 is a segment (two vertices,
    /// no facets) or a point.
    pub fn boundary(&self) -> Boundary {
        let nz = self.nonzero();
        let n = self.generators.len();
        let mut out = Boundary::default();
        match self.dim {
            1 => {
                let l = self.extent();
                let mut signs_hi = vec![0i8; n];
                for &k in &nz {
                    signs_hi[k] = if self.generators[k][0] > 0.0 { 1 } else { -1 };
                }
                let signs_lo: Vec<i8> = signs_hi.iter().map(|s| -s).collect();
                if nz.is_empty() {
                    out.vertices.push(Vertex {
                        point: self.center,
                        signs: signs_hi,
                    });
                    return out;
                }
                let c = self.center[0];
                out.vertices.push(Vertex {
                    point: [c - l, 0.0, 0.0],
                    signs: signs_lo,
                });
                out.vertices.push(Vertex {
                    point: [c + l, 0.0, 0.0],
                    signs: signs_hi,
                });
                out.facets.push(Facet {
                    normal: [-1.0, 0.0, 0.0],
                    offset: l - c,
                    vertices: vec![0],
                });
                out.facets.push(Facet {
                    normal: [1.0, 0.0, 0.0],
                    offset: l + c,
                    vertices: vec![1],
                });
            }
            2 => {
                let coords: Vec<[f64; 2]> = nz
                    .iter()
                    .map(|&k| [self.generators[k][0], self.generators[k][1]])
                    .collect();
                if nz.is_empty() {
                    out.vertices.push(Vertex {
                        point: self.center,
                        signs: vec![0; n],
                    });
                    return out;
                }
                for (xy, s) in zonogon(&coords) {
                    let mut signs = vec![0i8; n];
                    for (a, &k) in nz.iter().enumerate() {
                        signs[k] = s[a];
                    }
                    out.vertices.push(Vertex {
                        point: [self.center[0] + xy[0], self.center[1] + xy[1], 0.0],
                        signs,
                    });
                }
                let m = out.vertices.len();
                for a in 0..m {
                    let b = (a + 1) % m;
                    let p = out.vertices[a].point;
                    let t = sub(out.vertices[b].point, p);
                    let tn = norm(t);
                    let normal = [t[1] / tn, -t[0] / tn, 0.0];
                    out.facets.push(Facet {
                        normal,
                        offset: dot(normal, p),
                        vertices: vec![a, b],
                    });
                }
            }
            _ => {
                let mut index: HashMap<Vec<i8>, usize> = HashMap::new();
                let mut intern = |out: &mut Boundary, point: P3, signs: Vec<i8>| -> usize {
                    if let Some(&i) = index.get(&signs) {
                        return i;
                    }
                    let i = out.vertices.len();
                    index.insert(signs.clone(), i);
                    out.vertices.push(Vertex { point, signs });
                    i
                };
                let g = &self.generators;
                let c = self.center;
                let mut planes = 0usize;
                self.for_each_plane(&nz, |pl| {
                    planes += 1;
                    let (e1, e2) = plane_basis(pl.u, g[pl.inplane[0]]);
                    let coords: Vec<[f64; 2]> = pl
                        .inplane
                        .iter()
                        .map(|&k| [dot(g[k], e1), dot(g[k], e2)])
                        .collect();
                    let mut base = vec![0i8; n];
                    for &k in &nz {
                        if !pl.inplane.contains(&k) {
                            base[k] = if dot(pl.u, g[k]) > 0.0 { 1 } else { -1 };
                        }
                    }
                    let walk = zonogon(&coords);
                    let mut plus = Vec::with_capacity(walk.len());
                    let mut minus = Vec::with_capacity(walk.len());
                    for (xy, s) in &walk {
                        let p = add(pl.fc, add(scale(e1, xy[0]), scale(e2, xy[1])));
                        let mut signs = base.clone();
                        for (a, &k) in pl.inplane.iter().enumerate() {
                            signs[k] = s[a];
                        }
                        let neg: Vec<i8> = signs.iter().map(|v| -v).collect();
                        plus.push(intern(&mut out, p, signs));
                        minus.push(intern(&mut out, sub(scale(c, 2.0), p), neg));
                    }
                    // The −u facet is the point reflection of the +u facet
                    // through c, which reverses its orientation.
                    minus.reverse();
                    out.facets.push(Facet {
                        normal: pl.u,
                        offset: pl.h_plus,
                        vertices: plus,
                    });
                    out.facets.push(Facet {
                        normal: scale(pl.u, -1.0),
                        offset: pl.h_minus,
                        vertices: minus,
                    });
                });
                if planes == 0 {
                    // Rank ≤ 1: segment along the first generator, or a point.
                    let mut signs = vec![0i8; n];
                    let mut half = [0.0; 3];
                    if let Some(&k0) = nz.first() {
                        let d0 = g[k0];
                        for &k in &nz {
                            let s: i8 = if dot(g[k], d0) >= 0.0 { 1 } else { -1 };
                            signs[k] = s;
                            half = add(half, scale(g[k], f64::from(s)));
                        }
                        let neg: Vec<i8> = signs.iter().map(|v| -v).collect();
                        out.vertices.push(Vertex {
                            point: sub(c, half),
                            signs: neg,
                        });
                    }
                    out.vertices.push(Vertex {
                        point: add(c, half),
                        signs,
                    });
                }
            }
        }
        out
    }
}

/// Relative length below which a projected generator is rounding noise
/// (a few ulps of its unprojected length).
const PROJECTION_NOISE: f64 = 1e-13;

/// An orthonormal basis `(e1, e2)` of the plane with unit normal `u`, with
/// `e1 ∥ g` and `(e1, e2, u)` right-handed, so counter-clockwise in
/// `(e1, e2)` is counter-clockwise seen from `+u`.
fn plane_basis(u: P3, g: P3) -> (P3, P3) {
    let e1 = scale(g, 1.0 / norm(g));
    (e1, cross(u, e1))
}

/// Vertices of the 2-D zonogon `Σ_k [−1, 1] v_k`, counter-clockwise from
/// the lowest point, each with its sign vector aligned with `v`.
///
/// # Algorithm
/// Orient every generator into the upper half-plane, sort by angle, merge
/// parallel ones, then walk: start at `−Σ v`, add `2v` group by group (the
/// lower chain), then subtract them in the same order (the upper chain).
/// `2m` vertices for `m` distinct directions; `O(n log n)`.
fn zonogon(v: &[[f64; 2]]) -> Vec<([f64; 2], Vec<i8>)> {
    let n = v.len();
    let mut sigma = vec![1i8; n];
    let mut oriented = Vec::with_capacity(n);
    for (k, g) in v.iter().enumerate() {
        let len = g[0].hypot(g[1]);
        let up = g[1] > REL_TOL * len || (g[1].abs() <= REL_TOL * len && g[0] > 0.0);
        let s = if up { 1.0 } else { -1.0 };
        sigma[k] = if up { 1 } else { -1 };
        let o = [s * g[0], s * g[1]];
        // Angles in [0, π); a direction numerically on the negative x axis
        // was flipped to the positive one above.
        let ang = o[1].atan2(o[0]).max(0.0);
        oriented.push((ang, o, k));
    }
    oriented.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Groups of parallel generators.
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut last: Option<[f64; 2]> = None;
    for (_, o, k) in &oriented {
        let parallel = last.is_some_and(|l| {
            let cr = l[0] * o[1] - l[1] * o[0];
            cr.abs() <= REL_TOL * l[0].hypot(l[1]) * o[0].hypot(o[1])
        });
        match groups.last_mut() {
            Some(g) if parallel => g.push(*k),
            _ => groups.push(vec![*k]),
        }
        last = Some(*o);
    }
    let mut p = [0.0, 0.0];
    let mut signs: Vec<i8> = sigma.iter().map(|s| -s).collect();
    for (k, g) in v.iter().enumerate() {
        let s = f64::from(sigma[k]);
        p[0] -= s * g[0];
        p[1] -= s * g[1];
    }
    let mut out = Vec::with_capacity(2 * groups.len());
    out.push((p, signs.clone()));
    for pass in 0..2 {
        for (gi, grp) in groups.iter().enumerate() {
            if pass == 1 && gi == groups.len() - 1 {
                break; // back at the start
            }
            let dir = if pass == 0 { 2.0 } else { -2.0 };
            for &k in grp {
                let s = f64::from(sigma[k]);
                p[0] += dir * s * v[k][0];
                p[1] += dir * s * v[k][1];
                signs[k] = if pass == 0 { sigma[k] } else { -sigma[k] };
            }
            out.push((p, signs.clone()));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn cube() -> Zonotope {
        Zonotope::new(
            3,
            [0.0; 3],
            vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        )
        .unwrap()
    }

    #[test]
    fn unit_cube() {
        let z = cube();
        assert_relative_eq!(z.volume(), 8.0);
        let s = z.summary();
        assert_relative_eq!(s.mu_min, 1.0);
        assert_relative_eq!(s.mu_max, 3f64.sqrt());
        assert_eq!((s.vertices, s.facets), (8, 6));
        assert!(s.origin_inside);
        let b = z.boundary();
        assert_eq!((b.vertices.len(), b.facets.len()), (8, 6));
        for f in &b.facets {
            assert_eq!(f.vertices.len(), 4);
            assert_relative_eq!(f.offset, 1.0);
            for &v in &f.vertices {
                assert_relative_eq!(dot(f.normal, b.vertices[v].point), 1.0, epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn facets_are_counter_clockwise_from_outside() {
        let z = Zonotope::new(
            3,
            [0.1, -0.2, 0.3],
            vec![
                [1.0, 0.2, 0.0],
                [0.0, 1.0, 0.3],
                [0.2, 0.1, 1.0],
                [0.5, -0.5, 0.5],
                [1.0, 1.0, 0.0], // coplanar with none in particular
            ],
        )
        .unwrap();
        let b = z.boundary();
        for f in &b.facets {
            let p: Vec<P3> = f.vertices.iter().map(|&i| b.vertices[i].point).collect();
            // Newell normal of the polygon points along the outward normal.
            let mut nw = [0.0; 3];
            for a in 0..p.len() {
                nw = add(nw, cross(p[a], p[(a + 1) % p.len()]));
            }
            assert!(dot(nw, f.normal) > 0.0, "facet {f:?}");
        }
        let s = z.summary();
        assert_eq!(s.vertices, b.vertices.len());
        assert_eq!(s.facets, b.facets.len());
    }

    #[test]
    fn coplanar_generators_make_hexagonal_facets() {
        // Three generators in the xy plane and one along z: a hexagonal prism.
        let z = Zonotope::new(
            3,
            [0.0; 3],
            vec![
                [1.0, 0.0, 0.0],
                [0.5, 0.8, 0.0],
                [-0.5, 0.8, 0.0],
                [0.0, 0.0, 1.0],
            ],
        )
        .unwrap();
        let b = z.boundary();
        assert_eq!(b.vertices.len(), 12);
        assert_eq!(b.facets.len(), 8);
        assert_eq!(b.facets.iter().filter(|f| f.vertices.len() == 6).count(), 2);
        let s = z.summary();
        assert_eq!((s.vertices, s.facets), (12, 8));
        // Hexagon area (2-D zonogon) × height 2.
        let hex = z.project(&[0, 1]).unwrap().volume();
        assert_relative_eq!(z.volume(), hex * 2.0, epsilon = 1e-12);
    }

    #[test]
    fn parallel_generators_merge() {
        let z = Zonotope::new(
            2,
            [0.0; 3],
            vec![[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        )
        .unwrap();
        let s = z.summary();
        assert_eq!((s.vertices, s.facets), (4, 4));
        assert_relative_eq!(s.volume, 4.0 * 3.0);
        assert_relative_eq!(s.mu_min, 1.0);
        assert_relative_eq!(s.mu_max, 10f64.sqrt());
    }

    #[test]
    fn flat_and_degenerate_give_zero_volume_and_no_nan() {
        let flat = Zonotope::new(
            3,
            [0.0; 3],
            vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]],
        )
        .unwrap();
        let s = flat.summary();
        assert_eq!(s.volume, 0.0);
        assert_eq!(s.mu_min, 0.0);
        assert_eq!(s.dexterity, 0.0);
        assert!(!s.origin_inside);
        assert_relative_eq!(s.mu_max, 8f64.sqrt());
        let seg = Zonotope::new(3, [0.0; 3], vec![[1.0, 1.0, 0.0], [-2.0, -2.0, 0.0]]).unwrap();
        let s = seg.summary();
        assert_eq!((s.volume, s.vertices, s.facets), (0.0, 2, 0));
        assert_relative_eq!(s.mu_max, 3.0 * 2f64.sqrt());
        let point = Zonotope::new(3, [0.0; 3], vec![[0.0; 3]; 4]).unwrap();
        let s = point.summary();
        assert_eq!(
            (s.volume, s.mu_max, s.dexterity, s.vertices),
            (0.0, 0.0, 0.0, 1)
        );
        let empty = Zonotope::new(2, [0.0; 3], vec![]).unwrap();
        assert_eq!(empty.summary().vertices, 1);
    }

    #[test]
    fn offset_centre_puts_origin_outside() {
        let z = Zonotope::new(3, [1.5, 0.0, 0.0], cube().generators().to_vec()).unwrap();
        assert!(Zonotope::new(3, [f64::NAN, 0.0, 0.0], cube().generators().to_vec()).is_err());
        let s = z.summary();
        assert!(!s.origin_inside);
        assert_eq!((s.mu_min, s.dexterity), (0.0, 0.0));
        assert_relative_eq!(s.mu_max, (2.5f64 * 2.5 + 2.0).sqrt());
    }

    #[test]
    fn support_function_matches_vertices() {
        let z = Zonotope::new(
            3,
            [0.2, 0.0, -0.1],
            vec![
                [1.0, 0.3, 0.0],
                [0.1, 1.0, 0.2],
                [0.0, 0.4, 1.0],
                [0.3, 0.3, 0.3],
            ],
        )
        .unwrap();
        let b = z.boundary();
        for u in [[1.0, 0.0, 0.0], [0.3, -0.7, 0.2], [0.0, 0.0, -1.0]] {
            let best = b
                .vertices
                .iter()
                .map(|v| dot(u, v.point))
                .fold(f64::NEG_INFINITY, f64::max);
            assert_relative_eq!(z.support(u), best, epsilon = 1e-12);
        }
        // Each vertex is c + Σ s_k g_k.
        for v in &b.vertices {
            let mut p = z.center();
            for (k, g) in z.generators().iter().enumerate() {
                p = add(p, scale(*g, f64::from(v.signs[k])));
            }
            for (a, b) in p.iter().zip(v.point) {
                assert_relative_eq!(*a, b, epsilon = 1e-12);
            }
        }
        assert!(
            super::super::det3(z.generators()[0], z.generators()[1], z.generators()[2]).abs() > 0.0
        );
    }

    #[test]
    fn one_dimensional() {
        let z = Zonotope::new(1, [0.5, 0.0, 0.0], vec![[1.0, 0.0, 0.0], [-0.5, 0.0, 0.0]]).unwrap();
        let s = z.summary();
        assert_relative_eq!(s.volume, 3.0);
        assert_relative_eq!(s.mu_min, 1.0);
        assert_relative_eq!(s.mu_max, 2.0);
        assert!(s.origin_inside);
    }

    #[test]
    fn projection_picks_rows() {
        let z = cube();
        let p = z.project(&[2]).unwrap();
        assert_eq!(p.dim(), 1);
        assert_relative_eq!(p.volume(), 2.0);
        assert!(z.project(&[3]).is_err());
        assert!(z.project(&[]).is_err());
    }
}
