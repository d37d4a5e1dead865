//! Zonotopes: `Z = { c + Σ_k t_k g_k : t_k ∈ [−1, 1] }`.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

use super::{P3, PolytopeError, PolytopeIndices, REL_TOL, add, cross, dot, norm, scale, sub};
use crate::error::InputError;
use crate::limits::Limit;

/// How many generators (actuators) live on the stack before the heap: the
/// built-ins have at most 6, the example files at most 7.
const INLINE: usize = 12;

/// A zonotope's generators: on the stack up to 12, so that building and
/// measuring a polytope per pose allocates nothing.
pub type Generators = SmallVec<[P3; INLINE]>;

/// A vertex's sign vector, one entry per generator: on the stack up to 12.
pub type Signs = SmallVec<[i8; INLINE]>;

/// A facet's vertex indices: on the stack up to 8 (a 3-D zonotope's facets
/// are parallelograms unless three or more generators share a plane).
pub type FacetLoop = SmallVec<[usize; 8]>;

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
    generators: Generators,
}

/// A vertex `c + Σ_k s_k g_k` of a zonotope.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vertex {
    /// Position in task space.
    pub point: P3,
    /// `s_k ∈ {−1, +1}` per generator (0 for a zero generator): actuator
    /// `k` runs at its max speed for +1 and its min speed for −1.
    pub signs: Signs,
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
    pub vertices: FacetLoop,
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
    // Inlined, so that the zonotope is built where its caller keeps it
    // (the per-pose path, `mechanism::polytope`), not copied there.
    #[inline(always)]
    pub fn new(
        dim: usize,
        center: P3,
        generators: impl Into<Generators>,
    ) -> Result<Self, PolytopeError> {
        if !(1..=3).contains(&dim) {
            return Err(InputError::Dimension(dim).into());
        }
        let mut z = Self {
            dim,
            center,
            generators: generators.into(),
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
        // The checks first, each over its whole slice (the matrix is
        // stored column by column), then the arithmetic without them.
        for lim in limits {
            lim.validate()?;
        }
        let entries = j.as_slice();
        if let Some(&v) = entries.iter().find(|v| !v.is_finite()) {
            return Err(InputError::NonFinite {
                what: "Jacobian entry",
                value: v,
            }
            .into());
        }
        let mut center = [0.0; 3];
        let mut generators = Generators::new();
        for (column, lim) in entries.chunks_exact(dim).zip(limits) {
            let mut col = [0.0; 3];
            col[..dim].copy_from_slice(column);
            center = add(center, scale(col, lim.mid()));
            generators.push(scale(col, lim.half_width()));
        }
        Ok(Self {
            dim,
            center,
            generators,
        })
    }

    /// A 3-D zonotope as [`Self::from_jacobian`] and
    /// [`Self::minkowski_sum`] leave it, without [`Self::new`]'s check of
    /// its coordinates (a mechanism that builds its polytope on the stack,
    /// with the checks `from_jacobian` makes before: the same zonotope,
    /// the same errors).
    pub(crate) fn from_columns_unchecked(center: P3, generators: Generators) -> Self {
        Self {
            dim: 3,
            center,
            generators,
        }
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
        // `|g| > 0` exactly when `g·g > 0` (the square root is monotone
        // and keeps 0), without the root.
        (0..self.generators.len())
            .filter(|&k| dot(self.generators[k], self.generators[k]) > 0.0)
            .collect()
    }

    /// The planar walk around the zonogon of the generators `nz` (their
    /// first two coordinates), as [`zonogon_into`] makes it.
    fn zonogon(&self, nz: &[usize]) -> Walk {
        let coords: SmallVec<[[f64; 2]; INLINE]> = nz
            .iter()
            .map(|&k| [self.generators[k][0], self.generators[k][1]])
            .collect();
        let mut walk = Walk::new();
        zonogon_into(&coords, &mut walk);
        walk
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
                let lens: SmallVec<[f64; INLINE]> = g.iter().map(|&v| norm(v)).collect();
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
    ///
    /// With `volume`, it also sums the volume on the way (the pairs'
    /// cross products are the volume's, [`Self::volume`]; its terms are
    /// added in the same order, so the sum is the same to the last bit)
    /// and returns it; else it returns 0.
    fn for_each_plane(&self, nz: &[usize], volume: bool, mut f: impl FnMut(Plane<'_>)) -> f64 {
        /// Pairs measured together: each stage below runs over a chunk's
        /// pairs before the next, so that the pairs' square roots,
        /// divisions and sums, which depend on nothing of the other pairs,
        /// overlap in the processor (pair after pair, each plane's chain
        /// from cross product to support value waited on the one before).
        const CHUNK: usize = 8;
        let g = &self.generators;
        // The non-zero generators in order, each with its length (the
        // tests below are relative to it), side by side so that the loops
        // run over one slice. Positions in it compare as the generators'
        // indices do.
        let gs: SmallVec<[(P3, f64); INLINE]> = nz.iter().map(|&k| (g[k], norm(g[k]))).collect();
        let gs = gs.as_slice();
        let m = gs.len();
        let mut inplane: SmallVec<[usize; INLINE]> = SmallVec::new();
        // The volume's terms of zero generators are zero and skipped, so
        // its sum over the non-zero ones is its sum over all.
        let mut vol = 0.0;
        // The pairs (a, b), a < b, in order, CHUNK at a time.
        let (mut a0, mut b0) = (0, 1);
        while b0 < m {
            let mut ab = [(0usize, 0usize); CHUNK];
            let mut len = 0;
            while len < CHUNK && b0 < m {
                ab[len] = (a0, b0);
                len += 1;
                b0 += 1;
                if b0 == m {
                    a0 += 1;
                    b0 = a0 + 1;
                }
            }
            let ab = &ab[..len];
            // Stage 1: the normals.
            let mut n = [[0.0; 3]; CHUNK];
            let mut nn = [0.0; CHUNK];
            let mut u = [[0.0; 3]; CHUNK];
            for (l, &(a, b)) in ab.iter().enumerate() {
                n[l] = cross(gs[a].0, gs[b].0);
                nn[l] = norm(n[l]);
                u[l] = scale(n[l], 1.0 / nn[l]);
            }
            // Stage 2: the common case, no generator but g_a and g_b in
            // the plane (so the pair is the plane's canonical one): the
            // support's sum and the facet's centre over the other
            // generators, in order.
            let mut hs = [0.0; CHUNK];
            let mut fc = [self.center; CHUNK];
            let mut alone = [true; CHUNK];
            for (l, &(a, b)) in ab.iter().enumerate() {
                let (u, hs, fc) = (u[l], &mut hs[l], &mut fc[l]);
                // The generators before a, between a and b, after b.
                alone[l] = [&gs[..a], &gs[a + 1..b], &gs[b + 1..]].iter().all(|part| {
                    part.iter().all(|&(gk, lk)| {
                        let p = dot(u, gk);
                        if p.abs() <= REL_TOL * lk {
                            return false;
                        }
                        *hs += p.abs();
                        *fc = if p > 0.0 { add(*fc, gk) } else { sub(*fc, gk) };
                        true
                    })
                });
            }
            // Stage 3: the planes in order.
            for (l, &(a, b)) in ab.iter().enumerate() {
                let ((gi, ni), (_, nj)) = (gs[a], gs[b]);
                let (n, nn, u) = (n[l], nn[l], u[l]);
                if nn <= REL_TOL * ni * nj {
                    continue;
                }
                if volume {
                    for &(gk, lk) in &gs[b + 1..] {
                        let d = dot(n, gk).abs();
                        if d > REL_TOL * nn * lk {
                            vol += d;
                        }
                    }
                }
                let (mut hs, mut fc) = (hs[l], fc[l]);
                if !alone[l] {
                    // A third generator in the plane: start again, with
                    // the plane's generators gathered.
                    inplane.clear();
                    inplane.push(nz[a]);
                    fc = self.center;
                    hs = 0.0;
                    let mut canonical = true;
                    for (c, &(gk, lk)) in gs.iter().enumerate() {
                        if c == a {
                            continue;
                        }
                        let p = dot(u, gk);
                        if c == b || p.abs() <= REL_TOL * lk {
                            // Canonical pair check: an earlier in-plane
                            // generator not parallel to g_a means this
                            // plane is visited from another pair.
                            if c < b && (c < a || norm(cross(gi, gk)) > REL_TOL * ni * lk) {
                                canonical = false;
                                break;
                            }
                            inplane.push(nz[c]);
                        } else {
                            hs += p.abs();
                            fc = if p > 0.0 { add(fc, gk) } else { sub(fc, gk) };
                        }
                    }
                    if !canonical {
                        continue;
                    }
                }
                let uc = dot(u, self.center);
                let both = [nz[a], nz[b]];
                f(Plane {
                    u,
                    h_plus: uc + hs,
                    h_minus: -uc + hs,
                    fc,
                    inplane: if alone[l] { &both } else { &inplane },
                });
            }
        }
        8.0 * vol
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
        let nz = self.nonzero();
        match self.dim {
            1 => {
                let volume = self.volume();
                let l = self.extent();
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
                let volume = self.volume();
                if nz.is_empty() {
                    // A point: one vertex, no facets.
                    return PolytopeIndices::new(2, volume, 0.0, norm(self.center), false, 1, 0);
                }
                // The polygon's edges as `boundary` makes them (the same
                // operations in the same order), without building it.
                let walk = self.zonogon(&nz);
                let c = self.center;
                let point = |a: usize| [c[0] + walk[a].0[0], c[1] + walk[a].0[1], 0.0];
                let m = walk.len();
                let mut mu_min = f64::INFINITY;
                let mut mu_max: f64 = 0.0;
                let mut positive = true;
                for a in 0..m {
                    let (normal, offset) = edge_2d(point(a), point((a + 1) % m));
                    mu_min = mu_min.min(offset);
                    mu_max = mu_max.max(norm(point(a)));
                    positive = positive && self.support_positive(normal);
                }
                let inside = volume > 0.0 && mu_min > 0.0 && positive;
                PolytopeIndices::new(2, volume, mu_min, mu_max, inside, m, m)
            }
            _ => {
                let mut faces = 0usize;
                let mut edges = 0usize;
                let mut h_min = f64::INFINITY;
                let mut positive = true;
                let mut r2_max: f64 = 0.0;
                let c = self.center;
                let mut scratch: SmallVec<[[f64; 2]; INLINE]> = SmallVec::new();
                let mut walk = Walk::new();
                // 2c, for the reflections w = 2c − v of the +u faces'
                // vertices v.
                let c2 = scale(c, 2.0);
                let centred = c == [0.0; 3];
                let volume = self.for_each_plane(&nz, true, |pl| {
                    faces += 2;
                    // Plain comparisons in place of `min` (as for μmax below;
                    // a ±0 here is not inside, and μmin is then 0).
                    for h in [pl.h_plus, pl.h_minus] {
                        if h < h_min {
                            h_min = h;
                        }
                    }
                    // h(±u) = hs ± u·c, whose rounding error is relative
                    // to |u·c| + hs = max(h(u), h(−u)) (as in
                    // `support_positive`, from the plane's own sums).
                    let tol = REL_TOL * pl.h_plus.max(pl.h_minus);
                    positive = positive && pl.h_plus > tol && pl.h_minus > tol;
                    // Plain comparisons in place of `max`: the values are
                    // squares (never −0), and a NaN (∞ − ∞ from absurd
                    // inputs) is skipped by both, so the result is the same.
                    let mut visit = |v: P3| {
                        let rv = dot(v, v);
                        if rv > r2_max {
                            r2_max = rv;
                        }
                        // With c = 0 (symmetric limits), w = 0 − v = −v to
                        // the last bit, and |w|² = |v|².
                        if !centred {
                            let w = sub(c2, v);
                            let rw = dot(w, w);
                            if rw > r2_max {
                                r2_max = rw;
                            }
                        }
                    };
                    let g = &self.generators;
                    if pl.inplane.len() == 2 {
                        let (gi, gj) = (g[pl.inplane[0]], g[pl.inplane[1]]);
                        // Two parallelograms (the ±u faces), four edges each.
                        edges += 8;
                        // The corners fc ± g_i ± g_j: a negated sum is the
                        // sum of the negations to the last bit.
                        let (sp, sm) = (add(gi, gj), sub(gi, gj));
                        for off in [scale(sp, -1.0), scale(sm, -1.0), sm, sp] {
                            visit(add(pl.fc, off));
                        }
                    } else {
                        let (e1, e2) = plane_basis(pl.u, g[pl.inplane[0]]);
                        scratch.clear();
                        scratch.extend(pl.inplane.iter().map(|&k| [dot(g[k], e1), dot(g[k], e2)]));
                        zonogon_into(&scratch, &mut walk);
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
        let mut out = Boundary::default();
        self.boundary_into(&mut out);
        out
    }

    /// [`Self::boundary`] written into a caller's buffers: `out` is cleared
    /// and refilled, and keeps its capacity, so a caller that measures
    /// many polytopes (the renderer at every frame, a sweep) allocates
    /// nothing once `out` has grown to size (up to 12 generators and
    /// facets of up to 8 vertices; beyond that a vertex's signs or a
    /// facet's loop go to the heap).
    pub fn boundary_into(&self, out: &mut Boundary) {
        out.vertices.clear();
        out.facets.clear();
        let nz = self.nonzero();
        let n = self.generators.len();
        match self.dim {
            1 => {
                let l = self.extent();
                let mut signs_hi = Signs::from_elem(0, n);
                for &k in &nz {
                    signs_hi[k] = if self.generators[k][0] > 0.0 { 1 } else { -1 };
                }
                let signs_lo: Signs = signs_hi.iter().map(|s| -s).collect();
                if nz.is_empty() {
                    out.vertices.push(Vertex {
                        point: self.center,
                        signs: signs_hi,
                    });
                    return;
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
                    vertices: smallvec::smallvec![0],
                });
                out.facets.push(Facet {
                    normal: [1.0, 0.0, 0.0],
                    offset: l + c,
                    vertices: smallvec::smallvec![1],
                });
            }
            2 => {
                if nz.is_empty() {
                    out.vertices.push(Vertex {
                        point: self.center,
                        signs: Signs::from_elem(0, n),
                    });
                    return;
                }
                let walk = self.zonogon(&nz);
                out.vertices.reserve(walk.len());
                out.facets.reserve(walk.len());
                for (xy, s) in &walk {
                    let mut signs = Signs::from_elem(0, n);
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
                    let (normal, offset) = edge_2d(out.vertices[a].point, out.vertices[b].point);
                    out.facets.push(Facet {
                        normal,
                        offset,
                        vertices: smallvec::smallvec![a, b],
                    });
                }
            }
            _ => self.boundary_3d(&nz, out),
        }
    }

    /// The 3-D case of [`Self::boundary_into`].
    fn boundary_3d(&self, nz: &[usize], out: &mut Boundary) {
        let n = self.generators.len();
        // At most m(m − 1) facets and m(m − 1) + 2 vertices for m
        // generators in general position.
        let m = nz.len();
        let faces = m * m.saturating_sub(1);
        out.vertices.reserve(faces + 2);
        out.facets.reserve(faces);
        let mut index = Interner::new(faces + 2, n);
        let c2 = scale(self.center, 2.0);
        let g = &self.generators;
        let c = self.center;
        let mut planes = 0usize;
        let mut coords: SmallVec<[[f64; 2]; INLINE]> = SmallVec::new();
        let mut walk = Walk::new();
        // The +u facet's signs off its plane, and their negation (the −u
        // facet's), reused.
        let mut base = Signs::from_elem(0, n);
        let mut neg = Signs::from_elem(0, n);
        let (base, neg) = (base.as_mut_slice(), neg.as_mut_slice());
        self.for_each_plane(nz, false, |pl| {
            planes += 1;
            let (e1, e2) = plane_basis(pl.u, g[pl.inplane[0]]);
            coords.clear();
            coords.extend(pl.inplane.iter().map(|&k| [dot(g[k], e1), dot(g[k], e2)]));
            // The facets' keys, of the signs off the plane: a corner's key
            // is its facet's with the in-plane signs' fields added (a key
            // is the sum of one field per sign, `Interner::key`).
            let (mut key_plus, mut key_minus) = (0, 0);
            for &k in nz {
                base[k] = if pl.inplane.contains(&k) {
                    0
                } else if dot(pl.u, g[k]) > 0.0 {
                    1
                } else {
                    -1
                };
                neg[k] = -base[k];
                key_plus ^= Interner::field(k, base[k]);
                key_minus ^= Interner::field(k, neg[k]);
            }
            zonogon_into(&coords, &mut walk);
            let mut plus = FacetLoop::with_capacity(walk.len());
            let mut minus = FacetLoop::with_capacity(walk.len());
            for (xy, s) in &walk {
                let p = add(pl.fc, add(scale(e1, xy[0]), scale(e2, xy[1])));
                let (mut kp, mut km) = (key_plus, key_minus);
                for (a, &k) in pl.inplane.iter().enumerate() {
                    kp ^= Interner::field(k, s[a]);
                    km ^= Interner::field(k, -s[a]);
                }
                // The signs themselves are written only for a new vertex.
                let signs_of = |off: &[i8], flip: i8| {
                    let mut v = Signs::from_slice(off);
                    for (a, &k) in pl.inplane.iter().enumerate() {
                        v[k] = flip * s[a];
                    }
                    v
                };
                plus.push(index.intern(&mut out.vertices, kp, p, || signs_of(base, 1)));
                minus.push(index.intern(&mut out.vertices, km, sub(c2, p), || signs_of(neg, -1)));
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
            let mut signs = Signs::from_elem(0, n);
            let mut half = [0.0; 3];
            if let Some(&k0) = nz.first() {
                let d0 = g[k0];
                for &k in nz {
                    let s: i8 = if dot(g[k], d0) >= 0.0 { 1 } else { -1 };
                    signs[k] = s;
                    half = add(half, scale(g[k], f64::from(s)));
                }
                let neg: Signs = signs.iter().map(|v| -v).collect();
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

/// The outward unit normal and offset of the edge `p → q` of a
/// counter-clockwise polygon in the plane z = 0.
fn edge_2d(p: P3, q: P3) -> (P3, f64) {
    let t = sub(q, p);
    let tn = norm(t);
    let normal = [t[1] / tn, -t[0] / tn, 0.0];
    (normal, dot(normal, p))
}

/// Vertex indices by sign vector: open addressing over the vertices
/// already found (a sign vector names a vertex), keyed by the signs packed
/// two bits each (exact up to 32 generators, folded beyond, where the
/// signs themselves are compared), on the stack for the built-ins' sizes,
/// grown before it is half full, so a probe always ends.
struct Interner {
    slots: SmallVec<[(u64, usize); 128]>,
    exact: bool,
}

impl Interner {
    const EMPTY: usize = usize::MAX;

    fn new(expected: usize, generators: usize) -> Self {
        Self {
            slots: SmallVec::from_elem((0, Self::EMPTY), Self::capacity(expected)),
            exact: generators <= 32,
        }
    }

    /// A power of two above twice `vertices`.
    fn capacity(vertices: usize) -> usize {
        (2 * vertices + 2).next_power_of_two().max(8)
    }

    /// The signs packed two bits each (−1 → 3, 0 → 0, +1 → 1), folded
    /// into 64 bits beyond 32 signs: the XOR of every sign's
    /// [`Self::field`].
    fn key(signs: &[i8]) -> u64 {
        signs
            .iter()
            .enumerate()
            .fold(0u64, |h, (k, &s)| h ^ Self::field(k, s))
    }

    /// Sign `s` of generator `k` in its place in a key.
    fn field(k: usize, s: i8) -> u64 {
        u64::from(s as u8 & 3) << (2 * (k % 32))
    }

    fn start(&self, key: u64) -> usize {
        let bits = self.slots.len().trailing_zeros();
        (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - bits)) as usize
    }

    /// The slot of `signs` (with `key`): where it is, or the empty slot
    /// where it goes. Up to 32 generators the key alone names the vertex
    /// and `signs` is not read.
    fn slot(&self, vertices: &[Vertex], key: u64, signs: &[i8]) -> usize {
        let mask = self.slots.len() - 1;
        let mut h = self.start(key);
        // The table is never more than half full: an empty slot is met.
        loop {
            let (k, i) = self.slots[h];
            if i == Self::EMPTY
                || (k == key && (self.exact || vertices[i].signs.as_slice() == signs))
            {
                return h;
            }
            h = (h + 1) & mask;
        }
    }

    /// The index of the vertex with `key` and the signs `signs()` makes,
    /// pushed onto `vertices` at `point` if it is new (`signs` is called
    /// only then, or to tell apart keys folded beyond 32 generators).
    fn intern(
        &mut self,
        vertices: &mut Vec<Vertex>,
        key: u64,
        point: P3,
        signs: impl FnOnce() -> Signs,
    ) -> usize {
        let (h, signs) = if self.exact {
            (self.slot(vertices, key, &[]), Err(signs))
        } else {
            let s = signs();
            (self.slot(vertices, key, &s), Ok(s))
        };
        let found = self.slots[h].1;
        if found != Self::EMPTY {
            return found;
        }
        let i = vertices.len();
        vertices.push(Vertex {
            point,
            signs: signs.unwrap_or_else(|make| make()),
        });
        self.slots[h] = (key, i);
        if 2 * vertices.len() >= self.slots.len() {
            let cap = 2 * self.slots.len();
            self.slots = SmallVec::from_elem((0, Self::EMPTY), cap);
            for (i, v) in vertices.iter().enumerate() {
                let key = Self::key(&v.signs);
                let h = self.slot(&vertices[..i], key, &v.signs);
                self.slots[h] = (key, i);
            }
        }
        i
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

/// [`zonogon_into`] of two generators in general position (a facet of a
/// zonotope in general position): the same walk to the last bit, without
/// the lengths (a `hypot` each) or the angles (an `atan2` each), where
/// both are certain without them; `false` (and nothing written) where
/// they are not.
///
/// Certain are: a generator's half-plane when `|y|` exceeds twice the
/// tolerance times `|x| + |y|` (at least its length) or is below half the
/// tolerance times `|x|` (at most its length), and the angle order
/// of two directions more than 1e-6 rad apart, from the sign of their
/// cross product (the angles' rounding is a few 1e-16 rad), which also
/// makes them far from parallel.
fn parallelogram(a: [f64; 2], b: [f64; 2], out: &mut Walk) -> bool {
    let l1 = |g: [f64; 2]| g[0].abs() + g[1].abs();
    let up = |g: [f64; 2]| {
        if g[1].abs() > 2.0 * REL_TOL * l1(g) {
            Some(g[1] > 0.0)
        } else if g[1].abs() < 0.5 * REL_TOL * g[0].abs() {
            // On the x axis within the tolerance (the plane's first
            // generator is its basis vector e1).
            Some(g[0] > 0.0)
        } else {
            None
        }
    };
    let (Some(ua), Some(ub)) = (up(a), up(b)) else {
        return false;
    };
    let sigma = [if ua { 1i8 } else { -1 }, if ub { 1 } else { -1 }];
    let s = sigma.map(f64::from);
    let (oa, ob) = ([s[0] * a[0], s[0] * a[1]], [s[1] * b[0], s[1] * b[1]]);
    let cr = oa[0] * ob[1] - oa[1] * ob[0];
    if cr.abs() <= 1e-6 * l1(a) * l1(b) {
        return false;
    }
    // The groups in angle order: `first` turns counter-clockwise to the
    // other.
    let first = usize::from(cr < 0.0);
    let v = [a, b];
    let mut p = [0.0, 0.0];
    for k in 0..2 {
        p[0] -= s[k] * v[k][0];
        p[1] -= s[k] * v[k][1];
    }
    let mut signs = [-sigma[0], -sigma[1]];
    out.push((p, Signs::from_slice(&signs)));
    // The lower chain (both groups), then the upper one but for the last.
    for (k, dir) in [(first, 2.0), (1 - first, 2.0), (first, -2.0)] {
        p[0] += dir * s[k] * v[k][0];
        p[1] += dir * s[k] * v[k][1];
        signs[k] = if dir > 0.0 { sigma[k] } else { -sigma[k] };
        out.push((p, Signs::from_slice(&signs)));
    }
    true
}

/// A zonogon's walk: its vertices with their sign vectors.
type Walk = SmallVec<[([f64; 2], Signs); 16]>;

/// Vertices of the 2-D zonogon `Σ_k [−1, 1] v_k`, counter-clockwise from
/// the lowest point, each with its sign vector aligned with `v`, written
/// into `out` (cleared first).
///
/// # Algorithm
/// Orient every generator into the upper half-plane, sort by angle, merge
/// parallel ones, then walk: start at `−Σ v`, add `2v` group by group (the
/// lower chain), then subtract them in the same order (the upper chain).
/// `2m` vertices for `m` distinct directions; `O(n log n)`.
fn zonogon_into(v: &[[f64; 2]], out: &mut Walk) {
    out.clear();
    if let [a, b] = v
        && parallelogram(*a, *b, out)
    {
        return;
    }
    let n = v.len();
    let mut sigma = Signs::from_elem(1, n);
    // (angle, oriented generator, index, length).
    type Oriented = (f64, [f64; 2], usize, f64);
    let mut oriented: SmallVec<[Oriented; INLINE]> = SmallVec::with_capacity(n);
    for (k, g) in v.iter().enumerate() {
        let len = g[0].hypot(g[1]);
        let up = g[1] > REL_TOL * len || (g[1].abs() <= REL_TOL * len && g[0] > 0.0);
        let s = if up { 1.0 } else { -1.0 };
        sigma[k] = if up { 1 } else { -1 };
        let o = [s * g[0], s * g[1]];
        // Angles in [0, π); a direction numerically on the negative x axis
        // was flipped to the positive one above. A direction on the axis
        // flipped from the negative side has the angle −0, which is +0
        // here: `max(0.0)` may return either zero (it did differently in
        // debug and release builds), and the sort below tells them apart.
        let a = o[1].atan2(o[0]);
        oriented.push((if a > 0.0 { a } else { 0.0 }, o, k, len));
    }
    // Stable: parallel generators keep their order.
    oriented.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Groups of parallel generators: runs of `oriented`, by where each ends.
    let mut ends: SmallVec<[usize; INLINE]> = SmallVec::new();
    let mut last: Option<([f64; 2], f64)> = None;
    for (i, &(_, o, _, lo)) in oriented.iter().enumerate() {
        let parallel = last.is_some_and(|(l, ll)| {
            let cr = l[0] * o[1] - l[1] * o[0];
            cr.abs() <= REL_TOL * ll * lo
        });
        match ends.last_mut() {
            Some(e) if parallel => *e = i + 1,
            _ => ends.push(i + 1),
        }
        last = Some((o, lo));
    }
    let mut p = [0.0, 0.0];
    let mut signs: Signs = sigma.iter().map(|s| -s).collect();
    for (k, g) in v.iter().enumerate() {
        let s = f64::from(sigma[k]);
        p[0] -= s * g[0];
        p[1] -= s * g[1];
    }
    out.reserve(2 * ends.len());
    out.push((p, Signs::from_slice(&signs)));
    for pass in 0..2 {
        let mut start = 0;
        for (gi, &end) in ends.iter().enumerate() {
            if pass == 1 && gi == ends.len() - 1 {
                break; // back at the start
            }
            let dir = if pass == 0 { 2.0 } else { -2.0 };
            for &(_, _, k, _) in &oriented[start..end] {
                let s = f64::from(sigma[k]);
                p[0] += dir * s * v[k][0];
                p[1] += dir * s * v[k][1];
                signs[k] = if pass == 0 { sigma[k] } else { -sigma[k] };
            }
            start = end;
            out.push((p, Signs::from_slice(&signs)));
        }
    }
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

    /// Beyond 32 generators the vertex keys fold and the interner tells
    /// vertices apart by their signs; below, by the key alone. Both give
    /// every vertex once, at `c + Σ s_k g_k`, as many as a zonotope in
    /// general position has: `2 (1 + (n − 1) + (n − 1)(n − 2)/2)`.
    #[test]
    fn vertices_are_found_once_with_and_without_folded_keys() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut unit = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [6, 32, 33, 40] {
            let g: Vec<P3> = (0..n).map(|_| [unit(), unit(), unit()]).collect();
            let c = [0.1 * unit(), 0.1 * unit(), 0.1 * unit()];
            let z = Zonotope::new(3, c, g.clone()).unwrap();
            let b = z.boundary();
            let expected = 2 * (1 + (n - 1) + (n - 1) * (n - 2) / 2);
            assert_eq!(b.vertices.len(), expected, "n = {n}");
            assert_eq!(z.summary().vertices, expected);
            let distinct: std::collections::HashSet<&[i8]> =
                b.vertices.iter().map(|v| v.signs.as_slice()).collect();
            assert_eq!(distinct.len(), expected);
            let l = z.extent();
            for v in &b.vertices {
                let mut p = c;
                for (gk, &sk) in g.iter().zip(&v.signs) {
                    p = add(p, scale(*gk, f64::from(sk)));
                }
                assert!(norm(sub(p, v.point)) <= 1e-12 * l, "n = {n}");
            }
            for f in &b.facets {
                for &i in &f.vertices {
                    let h = dot(f.normal, b.vertices[i].point);
                    assert!((h - f.offset).abs() <= 1e-12 * l, "n = {n}");
                }
            }
        }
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
