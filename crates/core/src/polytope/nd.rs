//! Zonotopes in n dimensions, `1 ≤ n ≤ 6` (issue #37): the construction of
//! the paper (eq. 3.4–3.5) does not depend on the dimension, and the
//! parallel robots people build have 2 (the five-bar), 4 (the Schönflies
//! robots) or 6 (the Gough–Stewart platform) task coordinates.
//!
//! `Z = { c + Σ_k t_k g_k : t_k ∈ [−1, 1] }` with at most
//! [`MAX_GENERATORS`] generators. Everything is exact in the sense of the
//! 3-D code ([`super::Zonotope`]), with the same relative tolerance
//! (`REL_TOL`) for "flat", "parallel" and "in the plane":
//!
//! * the volume is `2^n Σ_S |det G_S|` over the n-subsets `S` of the
//!   generators whose determinant is not rounding noise (`|det G_S|` above
//!   `REL_TOL` times the product of their lengths);
//! * the facets' planes are spanned by (n−1)-subsets of the generators:
//!   the normal of a subset is its generalised cross product (the
//!   cofactors of its n−1 rows), a plane is visited once, for the first
//!   subset (in lexicographic order) of its in-plane generators that spans
//!   it, and gives the two facets `±u` at the offsets
//!   `h(±u) = ±u·c + Σ_{k ∉ P} |u·g_k|`;
//! * `μmin` is the smallest facet offset when the origin is strictly
//!   inside (0 otherwise, as [`PolytopeIndices`] defines it), `μmax` the
//!   largest vertex norm;
//! * the vertices are the facets' vertices, found by the same
//!   construction one dimension down (a facet is the zonotope of its
//!   in-plane generators, in coordinates of its plane), each with its
//!   actuator signs;
//! * the ray exit is the facet a ray from the origin leaves through.
//!
//! Work that grows combinatorially is estimated before it starts and
//! checked against [`MAX_WORK`]: `C(p, n) n³` for the volume (a
//! determinant per n-subset), `C(p, n−1) (n⁴ + p n)` for the facets (n
//! cofactors per (n−1)-subset, then the in-plane test of each generator)
//! and `2^(n−1)` times that for the vertices (each facet's vertices, one
//! dimension down). Beyond it, a one-line error.

// foldhash (hashbrown's default): a 6×12 zonotope's vertices merge 50 000
// sign vectors.
use hashbrown::HashSet;

use super::{PolytopeError, PolytopeIndices, REL_TOL};
use crate::error::InputError;

/// Largest task dimension.
pub const MAX_DIM: usize = 6;
/// Most generators (actuators) of a zonotope.
pub const MAX_GENERATORS: usize = 64;
/// Most work one query does, in the units of the estimates above
/// (floating-point operations, roughly).
pub const MAX_WORK: f64 = 3e8;

/// Which query's work [`ZonotopeN::check_work`] estimates.
#[derive(Clone, Copy)]
enum Work {
    Volume,
    Facets,
    Vertices,
}

/// A point or direction in n-D task space (coordinates beyond `n` zero).
pub type PN = [f64; MAX_DIM];

/// A zonotope in `n` dimensions: centre and generators (half-extents).
#[derive(Clone, Debug, PartialEq)]
pub struct ZonotopeN {
    dim: usize,
    center: PN,
    generators: Vec<PN>,
}

/// A vertex `c + Σ_k s_k g_k`.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexN {
    /// Its position.
    pub point: PN,
    /// `s_k ∈ {−1, 0, +1}` per generator (0 for a zero generator).
    pub signs: Vec<i8>,
}

/// A facet: the half-space `normal · x ≤ offset` touching the zonotope.
#[derive(Clone, Debug, PartialEq)]
pub struct FacetN {
    /// Outward unit normal.
    pub normal: PN,
    /// `h(normal)`.
    pub offset: f64,
    /// Per generator: +1 or −1 at the bound the facet holds it at, 0 for a
    /// generator in the facet's plane (its actuator free on it).
    pub signs: Vec<i8>,
}

/// Where a ray from the origin leaves the zonotope.
#[derive(Clone, Debug, PartialEq)]
pub struct RayExitN {
    /// The largest `t` with `t·û` in the zonotope.
    pub speed: f64,
    /// The facet it leaves through (an index into [`ZonotopeN::facets`]).
    pub facet: usize,
}

fn dot(a: &PN, b: &PN, n: usize) -> f64 {
    (0..n).map(|i| a[i] * b[i]).sum()
}

fn norm(a: &PN, n: usize) -> f64 {
    dot(a, a, n).sqrt()
}

/// `C(p, k)` as a float (exact below 2^53, saturating beyond).
pub(crate) fn choose(p: usize, k: usize) -> f64 {
    if k > p {
        return 0.0;
    }
    let k = k.min(p - k);
    (0..k).fold(1.0, |acc, i| acc * (p - i) as f64 / (i + 1) as f64)
}

/// Visit every k-subset of `0..p` in lexicographic order.
pub(crate) fn for_each_subset(p: usize, k: usize, mut f: impl FnMut(&[usize])) {
    if k > p {
        return;
    }
    let mut idx: Vec<usize> = (0..k).collect();
    loop {
        f(&idx);
        // The rightmost index that can still move right.
        let Some(i) = (0..k).rev().find(|&i| idx[i] < p - k + i) else {
            return;
        };
        idx[i] += 1;
        for j in i + 1..k {
            idx[j] = idx[j - 1] + 1;
        }
    }
}

/// The determinant of the `k × k` matrix whose rows are `rows[r][..k]`
/// (Gaussian elimination with partial pivoting).
#[allow(clippy::needless_range_loop)] // two rows of `m` at once
fn det(rows: &[PN], k: usize) -> f64 {
    let mut m = [[0.0; MAX_DIM]; MAX_DIM];
    for (r, row) in rows.iter().enumerate().take(k) {
        m[r][..k].copy_from_slice(&row[..k]);
    }
    let mut d = 1.0;
    for c in 0..k {
        let p = (c..k)
            .max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))
            .unwrap_or(c);
        if m[p][c] == 0.0 {
            return 0.0;
        }
        if p != c {
            m.swap(p, c);
            d = -d;
        }
        d *= m[c][c];
        for r in c + 1..k {
            let f = m[r][c] / m[c][c];
            for j in c..k {
                m[r][j] -= f * m[c][j];
            }
        }
    }
    d
}

/// The generalised cross product of `n − 1` vectors of R^n: `u_i =
/// (−1)^i det(G without column i)`, orthogonal to each of them, of length
/// their (n−1)-volume. For n = 1: the unit vector.
fn normal_of(gens: &[PN], n: usize) -> PN {
    let mut u = [0.0; MAX_DIM];
    if n == 1 {
        u[0] = 1.0;
        return u;
    }
    let mut minor = [[0.0; MAX_DIM]; MAX_DIM - 1];
    for (i, ui) in u.iter_mut().enumerate().take(n) {
        for (r, g) in gens.iter().enumerate().take(n - 1) {
            let mut c = 0;
            for (j, &v) in g.iter().enumerate().take(n) {
                if j != i {
                    minor[r][c] = v;
                    c += 1;
                }
            }
        }
        let d = det(&minor[..n - 1], n - 1);
        *ui = if i % 2 == 0 { d } else { -d };
    }
    u
}

/// Coordinates in the plane `u⊥` (u a unit vector of R^n): the first
/// `n − 1` coordinates of the Householder reflection that takes `u` to
/// ±e_n.
fn in_plane(u: &PN, n: usize, g: &PN) -> PN {
    // w = u − s e_n with s = −sign(u_n): no cancellation.
    let s = if u[n - 1] >= 0.0 { -1.0 } else { 1.0 };
    let mut w = *u;
    w[n - 1] -= s;
    let ww = dot(&w, &w, n);
    let mut out = [0.0; MAX_DIM];
    let f = if ww > 0.0 {
        2.0 * dot(&w, g, n) / ww
    } else {
        0.0
    };
    for i in 0..n - 1 {
        out[i] = g[i] - f * w[i];
    }
    out
}

/// A vertex's sign vector as two masks over the generators: the bit of
/// generator k set in `nonzero` where its sign is ±1 (0 for a generator in
/// every plane of the vertex's facets, e.g. a zero one), and in `plus`
/// where it is +1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
struct Signs {
    plus: u64,
    nonzero: u64,
}

impl ZonotopeN {
    /// A zonotope from its centre and generators (each `dim` long),
    /// checked: `dim ∈ 1..=6`, at most [`MAX_GENERATORS`] generators,
    /// finite values.
    ///
    /// # Errors
    /// A bad dimension, count, length or value, in one line.
    pub fn new(dim: usize, center: &[f64], generators: &[Vec<f64>]) -> Result<Self, PolytopeError> {
        if !(1..=MAX_DIM).contains(&dim) {
            return Err(InputError::Unsupported(
                "a zonotope has 1 to 6 dimensions (task coordinates)",
            )
            .into());
        }
        if generators.len() > MAX_GENERATORS {
            return Err(InputError::TooLarge {
                what: "a zonotope",
                size: generators.len() as f64,
                unit: "generators",
                limit: MAX_GENERATORS as f64,
            }
            .into());
        }
        let point = |v: &[f64], what: &'static str| -> Result<PN, PolytopeError> {
            if v.len() != dim {
                return Err(InputError::WrongLength {
                    what,
                    expected: dim,
                    got: v.len(),
                }
                .into());
            }
            let mut p = [0.0; MAX_DIM];
            for (x, &y) in p.iter_mut().zip(v) {
                if !y.is_finite() {
                    return Err(InputError::NonFinite {
                        what: "zonotope coordinate",
                        value: y,
                    }
                    .into());
                }
                *x = y;
            }
            Ok(p)
        };
        Ok(Self {
            dim,
            center: point(center, "a zonotope's centre")?,
            generators: generators
                .iter()
                .map(|g| point(g, "a zonotope's generator"))
                .collect::<Result<_, _>>()?,
        })
    }

    /// The zonotope `{J q̇ : min_k ≤ q̇_k ≤ max_k}` of an n×p Jacobian
    /// block (n ∈ 1..=6) and p actuator limits, as the 3-D code makes it:
    /// `c = J (q̇max + q̇min)/2`, `g_k = J_k (q̇max_k − q̇min_k)/2`.
    ///
    /// # Errors
    /// A bad dimension, a limit count other than the column count, a bad
    /// limit or a non-finite entry.
    pub fn from_jacobian(
        j: &nalgebra::DMatrix<f64>,
        limits: &[crate::limits::Limit],
    ) -> Result<Self, PolytopeError> {
        let dim = j.nrows();
        if j.ncols() != limits.len() {
            return Err(InputError::WrongLength {
                what: "limits",
                expected: j.ncols(),
                got: limits.len(),
            }
            .into());
        }
        for lim in limits {
            lim.validate()?;
        }
        let mut center = vec![0.0; dim];
        let mut generators = Vec::with_capacity(limits.len());
        for (k, lim) in limits.iter().enumerate() {
            let col = j.column(k);
            for (c, v) in center.iter_mut().zip(col.iter()) {
                *c += v * lim.mid();
            }
            generators.push(
                col.iter()
                    .map(|v| v * lim.half_width())
                    .collect::<Vec<f64>>(),
            );
        }
        Self::new(dim, &center, &generators)
    }

    /// A zonotope from its centre and generators as points (their first
    /// `dim` values; the rest must be zero), checked as [`Self::new`]
    /// checks: the per-pose form, which copies nothing.
    ///
    /// # Errors
    /// A bad dimension, too many generators or a value that is not
    /// finite.
    pub fn from_points(dim: usize, center: PN, generators: Vec<PN>) -> Result<Self, PolytopeError> {
        if !(1..=MAX_DIM).contains(&dim) {
            return Err(InputError::Unsupported(
                "a zonotope has 1 to 6 dimensions (task coordinates)",
            )
            .into());
        }
        if generators.len() > MAX_GENERATORS {
            return Err(InputError::TooLarge {
                what: "a zonotope",
                size: generators.len() as f64,
                unit: "generators",
                limit: MAX_GENERATORS as f64,
            }
            .into());
        }
        for p in std::iter::once(&center).chain(&generators) {
            if let Some(&v) = p.iter().find(|v| !v.is_finite()) {
                return Err(InputError::NonFinite {
                    what: "zonotope coordinate",
                    value: v,
                }
                .into());
            }
        }
        Ok(Self {
            dim,
            center,
            generators,
        })
    }

    /// The 3-D code's zonotope in this form (the first `dim` coordinates).
    pub fn from_zonotope(z: &super::Zonotope) -> Self {
        let dim = z.dim();
        let lift = |p: super::P3| {
            let mut q = [0.0; MAX_DIM];
            q[..dim].copy_from_slice(&p[..dim]);
            q
        };
        Self {
            dim,
            center: lift(z.center()),
            generators: z.generators().iter().map(|&g| lift(g)).collect(),
        }
    }

    /// In the 3-D code's form, where it has at most 3 dimensions (the
    /// same zonotope: its indices are that code's, to the bit).
    pub fn to_zonotope(&self) -> Option<super::Zonotope> {
        (self.dim <= 3).then(|| {
            let low = |p: &PN| [p[0], p[1], p[2]];
            super::Zonotope::new(
                self.dim,
                low(&self.center),
                self.generators
                    .iter()
                    .map(low)
                    .collect::<super::Generators>(),
            )
            .ok()
        })?
    }

    /// Its dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Its centre.
    pub fn center(&self) -> &PN {
        &self.center
    }

    /// Its generators.
    pub fn generators(&self) -> &[PN] {
        &self.generators
    }

    /// The work of a query checked against [`MAX_WORK`]: the volume's
    /// (`Work::Volume`), the facets' or the vertices'.
    fn check_work(&self, what: Work) -> Result<(), PolytopeError> {
        let (n, p) = (self.dim as f64, self.generators.len());
        let facets = choose(p, self.dim - 1) * (n.powi(4) + p as f64 * n);
        let (size, name) = match what {
            Work::Volume => (choose(p, self.dim) * n.powi(3), "the zonotope's volume"),
            Work::Facets => (facets, "the zonotope's facets"),
            Work::Vertices => (
                facets * 2f64.powi(self.dim as i32 - 1),
                "the zonotope's vertices",
            ),
        };
        if size > MAX_WORK {
            return Err(InputError::TooLarge {
                what: name,
                size,
                unit: "operations (C(p, n) subsets of its p generators)",
                limit: MAX_WORK,
            }
            .into());
        }
        Ok(())
    }

    /// The Minkowski sum: the centres added, the generators of `self`
    /// then those of `other`.
    ///
    /// # Errors
    /// Different dimensions, or too many generators.
    pub fn minkowski_sum(&self, other: &Self) -> Result<Self, PolytopeError> {
        if self.dim != other.dim {
            return Err(PolytopeError::DimensionMismatch(self.dim, other.dim));
        }
        if self.generators.len() + other.generators.len() > MAX_GENERATORS {
            return Err(InputError::TooLarge {
                what: "a zonotope",
                size: (self.generators.len() + other.generators.len()) as f64,
                unit: "generators",
                limit: MAX_GENERATORS as f64,
            }
            .into());
        }
        let mut center = self.center;
        for (c, o) in center.iter_mut().zip(&other.center) {
            *c += o;
        }
        let mut generators = self.generators.clone();
        generators.extend_from_slice(&other.generators);
        Ok(Self {
            dim: self.dim,
            center,
            generators,
        })
    }

    /// The projection on the task rows `rows` (a part, sec. 3.3).
    ///
    /// # Errors
    /// No rows, more rows than the dimension, a row out of range or
    /// repeated.
    pub fn project(&self, rows: &[usize]) -> Result<Self, PolytopeError> {
        if rows.is_empty() || rows.len() > self.dim {
            return Err(InputError::Dimension(rows.len()).into());
        }
        for (k, &r) in rows.iter().enumerate() {
            if r >= self.dim {
                return Err(InputError::Row {
                    row: r,
                    dim: self.dim,
                }
                .into());
            }
            if rows[..k].contains(&r) {
                return Err(InputError::Unsupported("a part names a task row twice").into());
            }
        }
        let pick = |p: &PN| {
            let mut q = [0.0; MAX_DIM];
            for (k, &r) in rows.iter().enumerate() {
                q[k] = p[r];
            }
            q
        };
        Ok(Self {
            dim: rows.len(),
            center: pick(&self.center),
            generators: self.generators.iter().map(pick).collect(),
        })
    }

    /// The support function `h(u) = u·c + Σ_k |u·g_k|`.
    pub fn support(&self, u: &PN) -> f64 {
        let n = self.dim;
        dot(u, &self.center, n)
            + self
                .generators
                .iter()
                .map(|g| dot(u, g, n).abs())
                .sum::<f64>()
    }

    /// The n-volume (eq. 3.4's `m`).
    ///
    /// # Errors
    /// Work beyond [`MAX_WORK`].
    pub fn volume(&self) -> Result<f64, PolytopeError> {
        let n = self.dim;
        self.check_work(Work::Volume)?;
        let g = &self.generators;
        let lens: Vec<f64> = g.iter().map(|v| norm(v, n)).collect();
        let mut rows = [[0.0; MAX_DIM]; MAX_DIM];
        let mut s = 0.0;
        for_each_subset(g.len(), n, |idx| {
            let mut scale = 1.0;
            for (r, &k) in idx.iter().enumerate() {
                rows[r] = g[k];
                scale *= lens[k];
            }
            let d = det(&rows[..n], n).abs();
            if d > REL_TOL * scale {
                s += d;
            }
        });
        Ok(2f64.powi(n as i32) * s)
    }

    /// The planes of the facets, each once: its unit normal `u` and the
    /// generators in it.
    fn planes(&self) -> Vec<(PN, Vec<usize>)> {
        let n = self.dim;
        let g = &self.generators;
        // In general position, from the walk (no generalised cross
        // products, no search for the generators in each plane).
        if n >= 2 && g.len() >= n {
            let c = &self.center;
            let walked = match n {
                2 => general_walk::<2>(g, c, false, true),
                3 => general_walk::<3>(g, c, false, true),
                4 => general_walk::<4>(g, c, false, true),
                5 => general_walk::<5>(g, c, false, true),
                _ => general_walk::<6>(g, c, false, true),
            };
            if let Some(planes) = walked.and_then(|w| w.planes) {
                return planes;
            }
        }
        self.planes_by_search()
    }

    /// [`Self::planes`] for any zonotope: each (n−1)-subset's
    /// generalised cross product, the generators in its plane, the plane
    /// kept for the first subset of them that spans it.
    fn planes_by_search(&self) -> Vec<(PN, Vec<usize>)> {
        let n = self.dim;
        let g = &self.generators;
        let lens: Vec<f64> = g.iter().map(|v| norm(v, n)).collect();
        let nonzero: Vec<usize> = (0..g.len()).filter(|&k| lens[k] > 0.0).collect();
        // The unit normal of an (n−1)-subset of `nonzero`, if it spans a
        // plane.
        let spans = |idx: &[usize]| -> Option<PN> {
            let mut rows = [[0.0; MAX_DIM]; MAX_DIM];
            let mut scale = 1.0;
            for (r, &k) in idx.iter().enumerate() {
                rows[r] = g[nonzero[k]];
                scale *= lens[nonzero[k]];
            }
            let mut u = normal_of(&rows[..n - 1], n);
            let l = norm(&u, n);
            if l <= REL_TOL * scale || l == 0.0 {
                return None;
            }
            for v in u.iter_mut().take(n) {
                *v /= l;
            }
            Some(u)
        };
        let mut out = Vec::new();
        if n == 1 {
            if !nonzero.is_empty() {
                out.push((normal_of(&[], 1), Vec::new()));
            }
            return out;
        }
        for_each_subset(nonzero.len(), n - 1, |idx| {
            let Some(u) = spans(idx) else { return };
            // The generators in the plane (positions in `nonzero`).
            let inplane: Vec<usize> = (0..nonzero.len())
                .filter(|&k| dot(&u, &g[nonzero[k]], n).abs() <= REL_TOL * lens[nonzero[k]])
                .collect();
            // Visited for the first subset of them that spans it.
            let mut first: Option<Vec<usize>> = None;
            for_each_subset(inplane.len(), n - 1, |sub| {
                if first.is_none() {
                    let cand: Vec<usize> = sub.iter().map(|&s| inplane[s]).collect();
                    if spans(&cand).is_some() {
                        first = Some(cand);
                    }
                }
            });
            if first.as_deref() == Some(idx) {
                out.push((u, inplane.iter().map(|&k| nonzero[k]).collect()));
            }
        });
        out
    }

    /// The facets, `+u` then `−u` for each plane. A flat zonotope (its
    /// generators in one hyperplane) has the plane's two sides; one of
    /// lower rank has none.
    ///
    /// # Errors
    /// Work beyond [`MAX_WORK`].
    pub fn facets(&self) -> Result<Vec<FacetN>, PolytopeError> {
        let n = self.dim;
        self.check_work(Work::Facets)?;
        let mut out = Vec::new();
        for (u, inplane) in self.planes() {
            let mut signs = vec![0i8; self.generators.len()];
            let mut hs = 0.0;
            for (k, g) in self.generators.iter().enumerate() {
                if inplane.contains(&k) {
                    continue;
                }
                let d = dot(&u, g, n);
                if d > 0.0 {
                    signs[k] = 1;
                } else if d < 0.0 {
                    signs[k] = -1;
                }
                hs += d.abs();
            }
            let uc = dot(&u, &self.center, n);
            let mut minus = [0.0; MAX_DIM];
            for (m, v) in minus.iter_mut().zip(&u).take(n) {
                *m = -v;
            }
            let neg: Vec<i8> = signs.iter().map(|s| -s).collect();
            out.push(FacetN {
                normal: u,
                offset: uc + hs,
                signs,
            });
            out.push(FacetN {
                normal: minus,
                offset: hs - uc,
                signs: neg,
            });
        }
        Ok(out)
    }

    /// The sign vectors of the vertices of the zonotope of generators
    /// `gens` (the generators' indices `ids`) in `n` dimensions, as bit
    /// masks over the generators (at most [`MAX_GENERATORS`] = 64): no
    /// allocation per sign vector (a 6×12 zonotope's facets hold 50 000 of
    /// them before they are merged into its 2 048 vertices).
    fn vertex_signs(n: usize, gens: &[PN], ids: &[usize], out: &mut HashSet<Signs>) {
        let lens: Vec<f64> = gens.iter().map(|v| norm(v, n)).collect();
        let live: Vec<usize> = (0..gens.len()).filter(|&k| lens[k] > 0.0).collect();
        if live.is_empty() {
            out.insert(Signs::default());
            return;
        }
        // The span's orthonormal basis, greedily (modified Gram–Schmidt).
        let mut basis: Vec<PN> = Vec::new();
        for &k in &live {
            let mut r = gens[k];
            for b in &basis {
                let d = dot(b, &r, n);
                for i in 0..n {
                    r[i] -= d * b[i];
                }
            }
            let l = norm(&r, n);
            if l > REL_TOL * lens[k] && basis.len() < n {
                for v in r.iter_mut().take(n) {
                    *v /= l;
                }
                basis.push(r);
            }
        }
        let rank = basis.len();
        if live.len() == rank {
            // A parallelotope (every facet in general position): each of
            // the 2^rank sign combinations is a vertex.
            let nonzero = live.iter().fold(0u64, |m, &k| m | 1 << ids[k]);
            for bits in 0u64..1 << rank {
                let plus = live
                    .iter()
                    .enumerate()
                    .filter(|(b, _)| bits >> b & 1 == 1)
                    .fold(0u64, |m, (_, &k)| m | 1 << ids[k]);
                out.insert(Signs { plus, nonzero });
            }
            return;
        }
        if rank < n {
            // Flat: the same zonotope in the coordinates of its span.
            let coords: Vec<PN> = gens
                .iter()
                .map(|g| {
                    let mut q = [0.0; MAX_DIM];
                    for (i, b) in basis.iter().enumerate() {
                        q[i] = dot(b, g, n);
                    }
                    q
                })
                .collect();
            Self::vertex_signs(rank, &coords, ids, out);
            return;
        }
        if n == 1 {
            let nonzero = (0..gens.len())
                .filter(|&k| gens[k][0] != 0.0)
                .fold(0u64, |m, k| m | 1 << ids[k]);
            let positive = (0..gens.len())
                .filter(|&k| gens[k][0] > 0.0)
                .fold(0u64, |m, k| m | 1 << ids[k]);
            out.insert(Signs {
                plus: positive,
                nonzero,
            });
            out.insert(Signs {
                plus: nonzero & !positive,
                nonzero,
            });
            return;
        }
        let z = Self {
            dim: n,
            center: [0.0; MAX_DIM],
            generators: gens.to_vec(),
        };
        let mut inner = HashSet::new();
        for (u, inplane) in z.planes() {
            // The facet: the in-plane generators in its coordinates, the
            // same for both sides.
            let sub: Vec<PN> = inplane.iter().map(|&k| in_plane(&u, n, &gens[k])).collect();
            let sub_ids: Vec<usize> = inplane.iter().map(|&k| ids[k]).collect();
            inner.clear();
            Self::vertex_signs(n - 1, &sub, &sub_ids, &mut inner);
            let (mut above, mut fixed) = (0u64, 0u64);
            for (k, g) in gens.iter().enumerate() {
                if inplane.contains(&k) {
                    continue;
                }
                let d = dot(&u, g, n);
                if d != 0.0 {
                    fixed |= 1 << ids[k];
                    if d > 0.0 {
                        above |= 1 << ids[k];
                    }
                }
            }
            for side in [above, fixed & !above] {
                for s in &inner {
                    out.insert(Signs {
                        plus: side | s.plus,
                        nonzero: fixed | s.nonzero,
                    });
                }
            }
        }
    }

    /// The vertices' sign vectors of a zonotope in general position, from
    /// its facet planes: each facet holds the generators off its plane at
    /// their signs along its normal and those in it (n − 1, independent)
    /// at all 2^(n−1) combinations. False (and nothing added) for any
    /// other zonotope.
    fn general_vertex_signs(&self, out: &mut HashSet<Signs>) -> bool {
        let n = self.dim;
        let g = &self.generators;
        let p = g.len();
        if n < 2 || p < n {
            return false;
        }
        let c = &self.center;
        let walked = match n {
            2 => general_walk::<2>(g, c, false, true),
            3 => general_walk::<3>(g, c, false, true),
            4 => general_walk::<4>(g, c, false, true),
            5 => general_walk::<5>(g, c, false, true),
            _ => general_walk::<6>(g, c, false, true),
        };
        let Some(planes) = walked.and_then(|w| w.planes) else {
            return false;
        };
        let nonzero = if p == 64 { u64::MAX } else { (1u64 << p) - 1 };
        for (u, subset) in &planes {
            let inside = subset.iter().fold(0u64, |m, &k| m | 1 << k);
            let above = (0..p)
                .filter(|&k| inside >> k & 1 == 0 && dot(u, &g[k], n) > 0.0)
                .fold(0u64, |m, k| m | 1 << k);
            let below = nonzero & !inside & !above;
            for bits in 0u64..1 << subset.len() {
                let plus = subset
                    .iter()
                    .enumerate()
                    .filter(|(b, _)| bits >> b & 1 == 1)
                    .fold(0u64, |m, (_, &k)| m | 1 << k);
                out.insert(Signs {
                    plus: above | plus,
                    nonzero,
                });
                out.insert(Signs {
                    plus: below | plus,
                    nonzero,
                });
            }
        }
        true
    }

    /// The vertices, each with its actuator signs, in the lexicographic
    /// order of their sign vectors.
    ///
    /// # Errors
    /// Work beyond [`MAX_WORK`].
    pub fn vertices(&self) -> Result<Vec<VertexN>, PolytopeError> {
        let n = self.dim;
        self.check_work(Work::Vertices)?;
        let p = self.generators.len();
        let ids: Vec<usize> = (0..p).collect();
        let mut set = HashSet::new();
        if !self.general_vertex_signs(&mut set) {
            Self::vertex_signs(n, &self.generators, &ids, &mut set);
        }
        let sign = |s: &Signs, k: u32| match (s.nonzero >> k & 1, s.plus >> k & 1) {
            (0, _) => 0i8,
            (_, 1) => 1,
            _ => -1,
        };
        // In the lexicographic order of the sign vectors: decided at the
        // first generator where two differ.
        let mut masks: Vec<Signs> = set.into_iter().collect();
        masks.sort_unstable_by(|a, b| {
            let diff = (a.plus ^ b.plus) | (a.nonzero ^ b.nonzero);
            if diff == 0 {
                return std::cmp::Ordering::Equal;
            }
            let k = diff.trailing_zeros();
            sign(a, k).cmp(&sign(b, k))
        });
        Ok(masks
            .iter()
            .map(|m| (0..p as u32).map(|k| sign(m, k)).collect::<Vec<i8>>())
            .map(|s| {
                let mut point = self.center;
                for (g, &sk) in self.generators.iter().zip(&s) {
                    for i in 0..n {
                        point[i] += f64::from(sk) * g[i];
                    }
                }
                VertexN { point, signs: s }
            })
            .collect())
    }

    /// The indices: `m`, `μmin`, `μmax`, `ζ` (eq. 3.1–3.5), the vertex
    /// and facet counts.
    ///
    /// # Errors
    /// Work beyond [`MAX_WORK`].
    pub fn summary(&self) -> Result<PolytopeIndices, PolytopeError> {
        let n = self.dim;
        if self.generators.len() > n
            && n >= 2
            && let Some(s) = self.general_summary()
        {
            return Ok(s);
        }
        let volume = self.volume()?;
        if let Some(s) = self.parallelotope_summary(volume) {
            return Ok(s);
        }
        self.summary_from_lists(volume)
    }

    /// [`Self::summary`] from the facet and vertex lists: any zonotope
    /// (the fast paths' reference in the tests).
    fn summary_from_lists(&self, volume: f64) -> Result<PolytopeIndices, PolytopeError> {
        let n = self.dim;
        let facets = self.facets()?;
        let vertices = self.vertices()?;
        let mu_max = vertices
            .iter()
            .map(|v| norm(&v.point, n))
            .fold(0.0, f64::max);
        let mut mu_min = f64::INFINITY;
        let mut inside = volume > 0.0 && !facets.is_empty();
        for f in &facets {
            mu_min = mu_min.min(f.offset);
            // The offset's rounding is relative to the support of its
            // plane's two sides (as the 3-D code's `support_positive`).
            let scale = self
                .generators
                .iter()
                .map(|g| dot(&f.normal, g, n).abs())
                .sum::<f64>()
                + dot(&f.normal, &self.center, n).abs();
            inside = inside && f.offset > REL_TOL * scale;
        }
        if !mu_min.is_finite() {
            mu_min = 0.0;
        }
        Ok(PolytopeIndices::new(
            n,
            volume,
            mu_min,
            mu_max,
            inside,
            vertices.len(),
            facets.len(),
        ))
    }

    /// [`Self::summary`] of a zonotope in general position (every
    /// n-subset of its generators independent, more than n of them: a
    /// mixed hexapod's 6 × 12), without the general path's facet and
    /// vertex lists. One walk over the (n−1)-subsets in lexicographic
    /// order keeps an orthonormal basis of each prefix's span (modified
    /// Gram–Schmidt, `|det|` of a subset the product of its residuals'
    /// lengths). At a full (n−1)-subset `S` the residual of any other
    /// generator is the facet's normal `u`; the dots `u·g_l` give the
    /// facet pair's offsets `Σ_{l∉S} |u·g_l| ± u·c` (μmin) and every
    /// n-subset `S ∪ {l}`, `l` after `S`'s last, its `|det|` (the volume,
    /// eq. 3.4). In general position every (n−1)-subset is its own facet
    /// pair and the counts are closed forms: `2·C(p, n−1)` facets and
    /// `2·Σ_{i<n} C(p−1, i)` vertices (the regions of the generators'
    /// hyperplane arrangement). μmax, the farthest vertex, is the farthest
    /// of the `2^p` box corners' images (every vertex is one, and every
    /// image is in the zonotope), walked in Gray-code order, or of each
    /// facet's `2^(n−1)` vertices, whichever is less work. `None` where
    /// any subset is degenerate (below `REL_TOL` of its lengths, as
    /// [`Self::volume`] judges it): the general path decides.
    fn general_summary(&self) -> Option<PolytopeIndices> {
        let n = self.dim;
        let g = &self.generators;
        let p = g.len();
        let lens: Vec<f64> = g.iter().map(|v| norm(v, n)).collect();
        if lens.iter().any(|&l| !(l > 0.0 && l.is_finite())) {
            return None;
        }
        let facet_pairs = choose(p, n - 1);
        // μmax's two ways, in multiply-adds.
        let corners_work = 2f64.powi(p as i32) * (2 * n) as f64;
        let facets_work = facet_pairs * (2.0 * 2f64.powi(n as i32 - 1) * (2 * n) as f64);
        let by_corners = corners_work <= facets_work && p < 40;
        // Beyond the work bound the general path's checks decide.
        if facet_pairs * (p * n) as f64 + corners_work.min(facets_work) > MAX_WORK {
            return None;
        }
        let (c, facet_vertices) = (&self.center, !by_corners);
        let walk = match n {
            2 => general_walk::<2>(g, c, facet_vertices, false),
            3 => general_walk::<3>(g, c, facet_vertices, false),
            4 => general_walk::<4>(g, c, facet_vertices, false),
            5 => general_walk::<5>(g, c, facet_vertices, false),
            6 => general_walk::<6>(g, c, facet_vertices, false),
            _ => None,
        }?;
        let mu_max = if by_corners {
            match n {
                2 => corners_max::<2>(g, c),
                3 => corners_max::<3>(g, c),
                4 => corners_max::<4>(g, c),
                5 => corners_max::<5>(g, c),
                _ => corners_max::<6>(g, c),
            }
        } else {
            walk.mu_max
        };
        let volume = 2f64.powi(n as i32) * walk.volume;
        let vertices = 2.0 * (0..n).map(|i| choose(p - 1, i)).sum::<f64>();
        let (vertices, facets) = (vertices as usize, 2 * facet_pairs as usize);
        let mu_min = if walk.mu_min.is_finite() {
            walk.mu_min
        } else {
            0.0
        };
        Some(PolytopeIndices::new(
            n,
            volume,
            mu_min,
            mu_max,
            walk.inside && volume > 0.0,
            vertices,
            facets,
        ))
    }

    /// [`Self::summary`] of a parallelotope (n generators spanning R^n: a
    /// Gough–Stewart platform's six legs), without the general path's
    /// subsets and sign vectors: facet `±k`'s normal is row k of `G⁻¹`
    /// (the dual basis: at right angles to every other generator),
    /// normalised, so its offsets are `u_k·c ± 1/|row_k|`; its 2^n
    /// vertices are points. The general path's numbers to 1e-12
    /// (`the_parallelotope_path_is_the_general_one`). `None` for any other
    /// zonotope, or where `G` is too close to singular for its inverse
    /// (the general path then decides).
    #[allow(clippy::needless_range_loop)] // two rows of `m` at once
    fn parallelotope_summary(&self, volume: f64) -> Option<PolytopeIndices> {
        let n = self.dim;
        let g = &self.generators;
        if n < 2 || g.len() != n || volume <= 0.0 {
            return None;
        }
        // G⁻¹ by Gauss–Jordan with partial pivoting on [G | I], G's
        // columns the generators.
        let mut m = [[0.0; 2 * MAX_DIM]; MAX_DIM];
        for (r, row) in m.iter_mut().enumerate().take(n) {
            for (c, gc) in g.iter().enumerate() {
                row[c] = gc[r];
            }
            row[n + r] = 1.0;
        }
        let scale = g.iter().map(|x| norm(x, n)).fold(0.0, f64::max);
        for c in 0..n {
            let p = (c..n).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
            if m[p][c].abs() <= REL_TOL * scale {
                return None;
            }
            m.swap(p, c);
            let d = m[c][c];
            for v in m[c].iter_mut().take(2 * n) {
                *v /= d;
            }
            for r in 0..n {
                if r != c {
                    let f = m[r][c];
                    if f != 0.0 {
                        for j in 0..2 * n {
                            m[r][j] -= f * m[c][j];
                        }
                    }
                }
            }
        }
        let mut mu_min = f64::INFINITY;
        let mut inside = true;
        for row in m.iter().take(n) {
            let mut u = [0.0; MAX_DIM];
            u[..n].copy_from_slice(&row[n..2 * n]);
            let l = norm(&u, n);
            if !l.is_finite() || l == 0.0 {
                return None;
            }
            for v in u.iter_mut().take(n) {
                *v /= l;
            }
            let hs = 1.0 / l;
            let uc = dot(&u, &self.center, n);
            for offset in [uc + hs, hs - uc] {
                mu_min = mu_min.min(offset);
                inside = inside && offset > REL_TOL * (hs + uc.abs());
            }
        }
        let mut mu_max = 0.0f64;
        for bits in 0u32..1 << n {
            let mut point = self.center;
            for (k, gk) in g.iter().enumerate() {
                let sk = if bits >> k & 1 == 1 { 1.0 } else { -1.0 };
                for i in 0..n {
                    point[i] += sk * gk[i];
                }
            }
            mu_max = mu_max.max(norm(&point, n));
        }
        mu_min
            .is_finite()
            .then(|| PolytopeIndices::new(n, volume, mu_min, mu_max, inside, 1 << n, 2 * n))
    }

    /// The ray from the origin along `u` (any non-zero length): where it
    /// leaves, `speed = min over facets with n·û > 0 of offset / (n·û)`.
    /// `None` for a zero or non-finite direction, a flat zonotope or an
    /// origin not strictly inside.
    ///
    /// # Errors
    /// Work beyond [`MAX_WORK`].
    pub fn ray_exit(&self, u: &[f64]) -> Result<Option<RayExitN>, PolytopeError> {
        let n = self.dim;
        if u.len() != n {
            return Err(InputError::WrongLength {
                what: "a direction",
                expected: n,
                got: u.len(),
            }
            .into());
        }
        let mut d = [0.0; MAX_DIM];
        d[..n].copy_from_slice(u);
        let l = norm(&d, n);
        if !l.is_finite() || l == 0.0 {
            return Ok(None);
        }
        for v in d.iter_mut().take(n) {
            *v /= l;
        }
        let facets = self.facets()?;
        if facets.is_empty() || facets.iter().any(|f| f.offset <= 0.0) || self.volume()? == 0.0 {
            return Ok(None);
        }
        Ok(facets
            .iter()
            .enumerate()
            .filter_map(|(k, f)| {
                let c = dot(&f.normal, &d, n);
                (c > 0.0).then(|| (k, f.offset / c))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(facet, speed)| RayExitN { speed, facet }))
    }
}

/// What [`ZonotopeN::general_summary`]'s walk gives: `Σ |det|` over the
/// n-subsets, μmin, whether the origin is inside, μmax (per facet, or 0
/// where the corners give it; squared during the walk), or `None` at a
/// degenerate subset.
struct Walked {
    volume: f64,
    mu_min: f64,
    inside: bool,
    mu_max: f64,
    /// The facet planes (unit normal, the subset in it), when asked for:
    /// [`ZonotopeN::planes`]'s, in its order and orientation.
    planes: Option<Vec<(PN, Vec<usize>)>>,
}

/// The walk of [`ZonotopeN::general_summary`] in `N` dimensions (a
/// constant, so that the short loops unroll).
fn general_walk<const N: usize>(
    g: &[PN],
    center: &PN,
    facet_vertices: bool,
    planes: bool,
) -> Option<Walked> {
    // Scaled by a power of two (exact) to unit size, so that squares
    // neither overflow nor underflow (a 2-D length is `√(a² + b²)`).
    let big = g.iter().map(|v| norm(v, N)).fold(0.0, f64::max);
    let e = big.log2().round().clamp(-1000.0, 1000.0) as i32;
    let down = 2f64.powi(-e);
    let take = |v: &PN| -> [f64; N] { std::array::from_fn(|i| v[i] * down) };
    let g: Vec<[f64; N]> = g.iter().map(take).collect();
    let lens: Vec<f64> = g.iter().map(|v| dot_n(v, v).sqrt()).collect();
    let mut w = GeneralWalk::<N> {
        g: &g,
        lens: &lens,
        center: take(center),
        basis: [[0.0; N]; N],
        prefix: [0; N],
        members: 0,
        out: Walked {
            volume: 0.0,
            mu_min: f64::INFINITY,
            inside: true,
            mu_max: 0.0,
            planes: planes.then(Vec::new),
        },
        facet_vertices,
        general: true,
    };
    w.visit(0, 0, 1.0, 1.0);
    let up = 2f64.powi(e);
    let mut out = w.out;
    for _ in 0..N {
        out.volume *= up;
    }
    out.mu_min *= up;
    out.mu_max = out.mu_max.sqrt() * up;
    w.general.then_some(out)
}

/// `a ≤ b` or either NaN: a check that fails closed.
fn not_above(a: f64, b: f64) -> bool {
    !matches!(a.partial_cmp(&b), Some(std::cmp::Ordering::Greater))
}

fn dot_n<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        s += a[i] * b[i];
    }
    s
}

/// The state of [`general_walk`] over the (n−1)-subsets.
struct GeneralWalk<'a, const N: usize> {
    g: &'a [[f64; N]],
    lens: &'a [f64],
    center: [f64; N],
    /// An orthonormal basis of the prefix's span, one vector per element.
    basis: [[f64; N]; N],
    prefix: [usize; N],
    /// The prefix as a bit mask over the generators.
    members: u64,
    out: Walked,
    facet_vertices: bool,
    /// No degenerate subset met so far.
    general: bool,
}

impl<const N: usize> GeneralWalk<'_, N> {
    /// The residual of generator `k` against the first `depth` basis
    /// vectors (modified Gram–Schmidt).
    fn residual(&self, k: usize, depth: usize) -> [f64; N] {
        let mut r = self.g[k];
        for b in &self.basis[..depth] {
            let d = dot_n(b, &r);
            for i in 0..N {
                r[i] -= d * b[i];
            }
        }
        r
    }

    /// Extends the prefix of `depth` elements (the last below `from`),
    /// whose `|det|` is `prod` and lengths' product `scale`.
    fn visit(&mut self, depth: usize, from: usize, prod: f64, scale: f64) {
        let p = self.g.len();
        if depth == N - 2 {
            self.pencil(prod, scale);
            return;
        }
        // Room for the rest of an (n−1)-subset after `k`.
        for k in from..=p - (N - 1 - depth) {
            if !self.general {
                return;
            }
            let r = self.residual(k, depth);
            let l = dot_n(&r, &r).sqrt();
            let (prod_k, scale_k) = (prod * l, scale * self.lens[k]);
            if not_above(prod_k, REL_TOL * scale_k) {
                self.general = false;
                return;
            }
            let mut b = r;
            for v in &mut b {
                *v /= l;
            }
            self.basis[depth] = b;
            self.prefix[depth] = k;
            self.members |= 1 << k;
            self.visit(depth + 1, k + 1, prod_k, scale_k);
            self.members &= !(1 << k);
        }
    }

    /// The unit vector along `e_i` off the first `depth` basis vectors
    /// for the `i` that leaves the most of it (`1 − Σ b_i²`), and its
    /// residual against them (modified Gram–Schmidt).
    fn off_basis(&self, depth: usize) -> [f64; N] {
        let mut left = [1.0; N];
        for b in &self.basis[..depth] {
            for i in 0..N {
                left[i] -= b[i] * b[i];
            }
        }
        let mut i = 0;
        for k in 1..N {
            if left[k] > left[i] {
                i = k;
            }
        }
        let mut w = [0.0; N];
        w[i] = 1.0;
        for b in &self.basis[..depth] {
            let d = dot_n(b, &w);
            for t in 0..N {
                w[t] -= d * b[t];
            }
        }
        let l = dot_n(&w, &w).sqrt();
        for v in &mut w {
            *v /= l;
        }
        w
    }

    /// An (n−2)-subset `T` (the prefix) and every facet pair through it:
    /// in the plane `(w1, w2)` at right angles to `T`'s span each
    /// generator is `(α_l, β_l)`, the facet of `T ∪ {k}` has the normal
    /// `(−β_k w1 + α_k w2)/r_k` (`r_k = |(α_k, β_k)|`), so `u·g_l` is the
    /// 2-D cross product `(α_k β_l − β_k α_l)/r_k` and the n-subset
    /// `T ∪ {k, l}`'s `|det|` is `|det T| · |α_k β_l − β_k α_l|`.
    #[allow(clippy::needless_range_loop)] // `ab` and the mask by generator
    fn pencil(&mut self, prod: f64, scale: f64) {
        let p = self.g.len();
        let t = N - 2;
        let members = self.members;
        // The plane from the residuals of two generators off `T` (in
        // general position neither is short; where one is, `T` with it
        // is degenerate and the general path decides).
        let mut off = (0..p).filter(|&l| members >> l & 1 == 0);
        let (Some(j1), Some(j2)) = (off.next(), off.next()) else {
            self.general = false;
            return;
        };
        let mut w = [[0.0; N]; 2];
        for (depth, (j, w)) in [j1, j2].into_iter().zip(w.iter_mut()).enumerate() {
            let mut r = self.residual(j, t + depth);
            let mut l = dot_n(&r, &r).sqrt();
            if l < 0.5 * self.lens[j] {
                // Twice is enough (Kahan–Parlett): orthogonal to the
                // rounding after a second pass.
                for b in &self.basis[..t + depth] {
                    let d = dot_n(b, &r);
                    for i in 0..N {
                        r[i] -= d * b[i];
                    }
                }
                l = dot_n(&r, &r).sqrt();
            }
            if not_above(l, 1e-6 * self.lens[j]) {
                // Nearly in `T`'s span: the unit vectors off it instead.
                *w = self.off_basis(t + depth);
            } else {
                *w = r.map(|v| v / l);
            }
            self.basis[t + depth] = *w;
        }
        let [w1, w2] = w;
        let mut ab = [[0.0; 2]; MAX_GENERATORS];
        for l in 0..p {
            if members >> l & 1 == 0 {
                ab[l] = [dot_n(&w1, &self.g[l]), dot_n(&w2, &self.g[l])];
            }
        }
        let abc = [dot_n(&w1, &self.center), dot_n(&w2, &self.center)];
        // The orientation of `normal_of`'s generalised cross product:
        // `det[G_S; u]` has the sign of (−1)^(n−1), and it is `|det G_S|`
        // times `det[B; w1; w2]` (B the prefix's basis) for the normal
        // below.
        let flip = if self.out.planes.is_some() {
            let mut m = [[0.0; MAX_DIM]; MAX_DIM];
            for (r, row) in self.basis[..t].iter().chain([&w1, &w2]).enumerate() {
                m[r][..N].copy_from_slice(row);
            }
            let sigma = det(&m[..N], N);
            let want = if N % 2 == 1 { 1.0 } else { -1.0 };
            if sigma * want > 0.0 { 1.0 } else { -1.0 }
        } else {
            1.0
        };
        let from = if t == 0 { 0 } else { self.prefix[t - 1] + 1 };
        for k in from..p {
            let [ak, bk] = ab[k];
            let r = (ak * ak + bk * bk).sqrt();
            let scale_k = scale * self.lens[k];
            if not_above(prod * r, REL_TOL * scale_k) {
                self.general = false;
                return;
            }
            let (mut h, mut volume) = (0.0, 0.0);
            for l in 0..p {
                if l == k || members >> l & 1 == 1 {
                    continue;
                }
                let cross = (ak * ab[l][1] - bk * ab[l][0]).abs();
                let det = prod * cross;
                if not_above(det, REL_TOL * scale_k * self.lens[l]) {
                    self.general = false;
                    return;
                }
                if l > k {
                    volume += det;
                }
                h += cross;
            }
            let h = h / r;
            self.out.volume += volume;
            let uc = (ak * abc[1] - bk * abc[0]) / r;
            for offset in [h + uc, h - uc] {
                self.out.mu_min = self.out.mu_min.min(offset);
                self.out.inside = self.out.inside && offset > REL_TOL * (h + uc.abs());
            }
            if let Some(planes) = self.out.planes.as_mut() {
                let mut u = [0.0; MAX_DIM];
                for i in 0..N {
                    u[i] = flip * (ak * w2[i] - bk * w1[i]) / r;
                }
                let mut subset: Vec<usize> = self.prefix[..t].to_vec();
                subset.push(k);
                planes.push((u, subset));
            }
            if self.facet_vertices {
                self.prefix[t] = k;
                let u: [f64; N] = std::array::from_fn(|i| (ak * w2[i] - bk * w1[i]) / r);
                self.facet_vertices_of(&u, members | 1 << k);
            }
        }
    }

    /// The farthest of both sides' `2^(n−1)` vertices of the facet of
    /// normal `u` over the prefix's `n − 1` generators (`members`): the
    /// others at their signs along `±u`, the prefix's in Gray-code order.
    #[allow(clippy::needless_range_loop)] // `v` and a generator at once
    fn facet_vertices_of(&mut self, u: &[f64; N], members: u64) {
        let p = self.g.len();
        for side in [1.0, -1.0] {
            let mut v = self.center;
            for k in 0..p {
                let sk = if members >> k & 1 == 1 {
                    -1.0
                } else if side * dot_n(u, &self.g[k]) > 0.0 {
                    1.0
                } else {
                    -1.0
                };
                for i in 0..N {
                    v[i] += sk * self.g[k][i];
                }
            }
            let mut best = dot_n(&v, &v);
            let mut mask = 0u32;
            for step in 1u32..1 << (N - 1) {
                let bit = step.trailing_zeros() as usize;
                mask ^= 1 << bit;
                let sign = if mask >> bit & 1 == 1 { 2.0 } else { -2.0 };
                let gk = &self.g[self.prefix[bit]];
                for i in 0..N {
                    v[i] += sign * gk[i];
                }
                best = best.max(dot_n(&v, &v));
            }
            self.out.mu_max = self.out.mu_max.max(best);
        }
    }
}

/// The farthest of the images `c + Σ ±g_k` of the box's `2^p` corners,
/// in Gray-code order (one generator flipped per step; the point summed
/// afresh every 256 steps and for the farthest, so rounding does not
/// build up), in `N` dimensions.
fn corners_max<const N: usize>(g: &[PN], center: &PN) -> f64 {
    let g: Vec<[f64; N]> = g.iter().map(|v| std::array::from_fn(|i| v[i])).collect();
    let c: [f64; N] = std::array::from_fn(|i| center[i]);
    let p = g.len();
    let at = |mask: u64| {
        let mut v = c;
        for (k, gk) in g.iter().enumerate() {
            let sk = if mask >> k & 1 == 1 { 1.0 } else { -1.0 };
            for i in 0..N {
                v[i] += sk * gk[i];
            }
        }
        v
    };
    let mut mask = 0u64;
    let mut v = at(mask);
    let (mut best, mut best_mask) = (dot_n(&v, &v), mask);
    for step in 1u64..1 << p {
        let bit = step.trailing_zeros() as usize;
        mask ^= 1 << bit;
        if step % 256 == 0 {
            v = at(mask);
        } else {
            let sign = if mask >> bit & 1 == 1 { 2.0 } else { -2.0 };
            for i in 0..N {
                v[i] += sign * g[bit][i];
            }
        }
        let d = dot_n(&v, &v);
        if d > best {
            (best, best_mask) = (d, mask);
        }
    }
    let v = at(best_mask);
    dot_n(&v, &v).sqrt()
}

#[cfg(test)]
mod tests {
    use super::super::Zonotope;
    use super::*;

    /// A small deterministic generator (xorshift64*), uniform in [−1, 1).
    struct Rng(u64);
    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
        fn vec(&mut self, n: usize) -> Vec<f64> {
            (0..n).map(|_| self.unit()).collect()
        }
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
    }

    /// The parallelotope's path of [`ZonotopeN::summary`] (n generators
    /// spanning R^n) against the general path's pieces: its volume and
    /// vertices to the bit, its facets' offsets to 1e-12 of its extent,
    /// the counts, the origin inside or outside.
    #[test]
    fn the_parallelotope_path_is_the_general_one() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        // Origins outside and inside, both.
        let mut seen = [0; 2];
        for case in 0..250 {
            let n = 2 + case % 5;
            let far = if case % 3 == 0 { 2.0 } else { 0.05 };
            let c: Vec<f64> = rng.vec(n).iter().map(|v| far * v).collect();
            let gens: Vec<Vec<f64>> = (0..n).map(|_| rng.vec(n)).collect();
            let z = ZonotopeN::new(n, &c, &gens).unwrap();
            let fast = z.summary().unwrap();
            let volume = z.volume().unwrap();
            assert!(volume > 0.0);
            let facets = z.facets().unwrap();
            let vertices = z.vertices().unwrap();
            let mu_max = vertices
                .iter()
                .map(|v| norm(&v.point, n))
                .fold(0.0, f64::max);
            let mu_min = facets
                .iter()
                .map(|f| f.offset)
                .fold(f64::INFINITY, f64::min);
            let inside = facets.iter().all(|f| {
                let scale = z
                    .generators
                    .iter()
                    .map(|g| dot(&f.normal, g, n).abs())
                    .sum::<f64>()
                    + dot(&f.normal, &z.center, n).abs();
                f.offset > REL_TOL * scale
            });
            let general = PolytopeIndices::new(
                n,
                volume,
                mu_min,
                mu_max,
                volume > 0.0 && inside,
                vertices.len(),
                facets.len(),
            );
            assert_eq!(fast.volume.to_bits(), general.volume.to_bits(), "{case}");
            assert_eq!(fast.mu_max.to_bits(), general.mu_max.to_bits(), "{case}");
            // The offsets from the dual basis, not the (n−1)-subsets'
            // cross products: equal to the rounding, relative to the
            // polytope's extent.
            let extent = general.mu_max;
            assert!(
                (fast.mu_min - general.mu_min).abs() <= 1e-12 * extent,
                "{case}: {fast:?} {general:?}"
            );
            assert!(
                (fast.dexterity - general.dexterity).abs() <= 1e-12,
                "{case}"
            );
            assert_eq!(fast.origin_inside, general.origin_inside, "{case}");
            seen[usize::from(fast.origin_inside)] += 1;
            assert_eq!((fast.vertices, fast.facets), (vertices.len(), facets.len()));
            assert_eq!((fast.vertices, fast.facets), (1 << n, 2 * n));
        }
        assert!(seen[0] > 20 && seen[1] > 20, "{seen:?}");
    }

    /// The general-position path (one walk over the (n−1)-subsets, the
    /// counts in closed form, μmax over the box's corners or per facet) is
    /// the facet and vertex lists' summary: in 2 to 6 dimensions with up
    /// to 14 generators, the origin inside and outside, both ways of μmax
    /// taken; degenerate sets (a parallel pair, a zero generator, n in one
    /// hyperplane) leave it for the lists.
    #[test]
    fn the_general_position_path_is_the_lists() {
        let mut rng = Rng(0x1f83_d9ab_fb41_bd6b);
        let (mut seen, mut corners, mut facets) = ([0; 2], 0, 0);
        for case in 0..300 {
            let n = 2 + case % 5;
            let p = n + 1 + (case / 5) % (15 - n);
            let far = if case % 3 == 0 { 2.5 } else { 0.05 };
            let c: Vec<f64> = rng.vec(n).iter().map(|v| far * v).collect();
            let mut gens: Vec<Vec<f64>> = (0..p).map(|_| rng.vec(n)).collect();
            let degenerate = case % 11 == 0;
            if degenerate {
                match case % 3 {
                    0 => gens[1] = gens[0].iter().map(|v| -0.5 * v).collect(),
                    1 => gens[p - 1] = vec![0.0; n],
                    _ => {
                        for g in gens.iter_mut().take(n) {
                            g[n - 1] = 0.0;
                        }
                    }
                }
            }
            let z = ZonotopeN::new(n, &c, &gens).unwrap();
            let fast = z.general_summary();
            assert_eq!(fast.is_none(), degenerate, "{case}");
            let Some(fast) = fast else { continue };
            let lists = z.summary_from_lists(z.volume().unwrap()).unwrap();
            assert_eq!(z.summary().unwrap(), fast);
            let rel = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
            assert!(rel(fast.volume, lists.volume), "{case}: {fast:?} {lists:?}");
            assert!(rel(fast.mu_max, lists.mu_max), "{case}: {fast:?} {lists:?}");
            assert!(
                (fast.mu_min - lists.mu_min).abs() <= 1e-12 * lists.mu_max,
                "{case}: {fast:?} {lists:?}"
            );
            assert_eq!(fast.origin_inside, lists.origin_inside, "{case}");
            assert_eq!(
                (fast.vertices, fast.facets),
                (lists.vertices, lists.facets),
                "{case}"
            );
            seen[usize::from(fast.origin_inside)] += 1;
            let corner_work = 2f64.powi(p as i32) * (2 * n) as f64;
            let facet_work = choose(p, n - 1) * 2f64.powi(n as i32) * (2 * n) as f64;
            if corner_work <= facet_work {
                corners += 1;
            } else {
                facets += 1;
            }
        }
        assert!(seen[0] > 20 && seen[1] > 20, "{seen:?}");
        assert!(corners > 20 && facets > 20, "{corners} {facets}");
    }

    /// The facet planes from the general-position walk are the search's:
    /// the same subsets in the same order, the same orientation, the
    /// normals equal to 1e-12, and the same vertex sign vectors from
    /// them as the recursion's.
    #[test]
    fn the_walks_planes_are_the_searchs() {
        let mut rng = Rng(0x3c6e_f372_fe94_f82b);
        for case in 0..200 {
            let n = 2 + case % 5;
            let p = n + (case / 5) % 8;
            let gens: Vec<Vec<f64>> = (0..p).map(|_| rng.vec(n)).collect();
            let z = ZonotopeN::new(n, &vec![0.0; n], &gens).unwrap();
            let (fast, slow) = (z.planes(), z.planes_by_search());
            assert_eq!(fast.len(), slow.len(), "{case}");
            // The vertices' sign vectors from the planes, as the recursion
            // over the facets gives them.
            let (mut a, mut b) = (HashSet::new(), HashSet::new());
            let ids: Vec<usize> = (0..p).collect();
            ZonotopeN::vertex_signs(n, &z.generators, &ids, &mut a);
            assert!(z.general_vertex_signs(&mut b), "{case}");
            assert_eq!(a, b, "{case}");
            for ((u, a), (v, b)) in fast.iter().zip(&slow) {
                assert_eq!(a, b, "{case}");
                let d: f64 = (0..n).map(|i| (u[i] - v[i]).abs()).fold(0.0, f64::max);
                assert!(d <= 1e-12, "{case}: {u:?} {v:?}");
            }
        }
    }

    /// For n ≤ 3 the n-D code is the 3-D code's: volume, μmin, μmax, ζ,
    /// the vertex and facet counts, the vertices' points and signs, on
    /// random zonotopes in general position and on degenerate ones
    /// (parallel generators, three in one plane, a zero generator, the
    /// origin outside).
    #[test]
    fn up_to_three_dimensions_it_is_the_3d_code() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut compared = 0;
        for case in 0..300 {
            let dim = 1 + case % 3;
            let p = 1 + (case / 3) % 7;
            let mut gens: Vec<[f64; 3]> = (0..p)
                .map(|_| {
                    let v = rng.vec(3);
                    [v[0], v[1], v[2]]
                })
                .collect();
            match case % 5 {
                // Two parallel generators.
                1 if p >= 2 => gens[1] = gens[0].map(|v| -0.5 * v),
                // Three in one plane.
                2 if p >= 3 => {
                    gens[2] = [0, 1, 2].map(|i| 0.3 * gens[0][i] + 0.7 * gens[1][i]);
                }
                // A zero generator.
                3 => gens[p - 1] = [0.0; 3],
                _ => {}
            }
            let far = if case % 4 == 0 { 3.0 } else { 0.1 };
            let c = rng.vec(3).iter().map(|v| far * v).collect::<Vec<_>>();
            let z3 = Zonotope::new(dim, [c[0], c[1], c[2]], gens.clone()).unwrap();
            let zn = ZonotopeN::from_zonotope(&z3);
            let (a, b) = (z3.summary(), zn.summary().unwrap());
            assert!(
                close(a.volume, b.volume, 1e-12),
                "{case}: volume {a:?} {b:?}"
            );
            assert_eq!(a.origin_inside, b.origin_inside, "{case}: {a:?} {b:?}");
            assert!(close(a.mu_min, b.mu_min, 1e-12), "{case}: μmin {a:?} {b:?}");
            assert!(close(a.mu_max, b.mu_max, 1e-12), "{case}: μmax {a:?} {b:?}");
            if a.volume > 0.0 {
                assert_eq!(
                    (a.vertices, a.facets),
                    (b.vertices, b.facets),
                    "{case}: {a:?} {b:?}"
                );
                let mut va: Vec<Vec<i8>> = z3
                    .boundary()
                    .vertices
                    .iter()
                    .map(|v| v.signs.to_vec())
                    .collect();
                va.sort_unstable();
                let vb = zn.vertices().unwrap();
                let vbs: Vec<Vec<i8>> = vb.iter().map(|v| v.signs.clone()).collect();
                assert_eq!(va, vbs, "{case}: the vertices' signs");
                compared += 1;
            }
        }
        assert!(compared > 150, "{compared}");
    }

    /// A mechanism's mixed polytope (eq. 3.4–3.5: its groups' zonotopes
    /// summed) made from its velocity model's Jacobians in n-D is the one
    /// the per-pose path measures: the 3-RPC (mixed) and the PU-3RPR at
    /// poses across their workspaces, m, μ and ζ to 1e-12.
    #[test]
    fn the_robots_mixed_polytopes_from_their_jacobians() {
        use crate::mechanism::Mechanism;
        use crate::robots::{pu3rpr::Pu3rprMechanism, rpc3::Rpc3Mechanism};
        type Case = (Box<dyn Mechanism>, [f64; 3], [f64; 3]);
        let robots: [Case; 2] = [
            (
                Box::new(Rpc3Mechanism::default()),
                [-0.07, -0.07, 0.42],
                [0.07, 0.07, 0.58],
            ),
            (
                Box::new(Pu3rprMechanism::default()),
                [0.42, -0.3, -0.3],
                [0.68, 0.3, 0.3],
            ),
        ];
        let mut compared = 0;
        for (m, lo, hi) in &robots {
            let limits = m.default_limits();
            for k in 0..27 {
                let t = [k % 3, (k / 3) % 3, k / 9].map(|i| i as f64 / 2.0);
                let pose: [f64; 3] = std::array::from_fn(|i| lo[i] + t[i] * (hi[i] - lo[i]));
                let Ok(model) = m.velocity_model(&pose, &limits) else {
                    continue;
                };
                let mut sum = ZonotopeN::new(3, &[0.0; 3], &[]).unwrap();
                for g in &model.groups {
                    sum = sum
                        .minkowski_sum(&ZonotopeN::from_jacobian(&g.jacobian, &g.limits).unwrap())
                        .unwrap();
                }
                let (a, b) = (
                    model.mixed_polytope().unwrap().summary(),
                    sum.summary().unwrap(),
                );
                assert!(
                    close(a.volume, b.volume, 1e-12),
                    "{} {pose:?}: {a:?} {b:?}",
                    m.id()
                );
                assert!(close(a.mu_min, b.mu_min, 1e-12) && close(a.mu_max, b.mu_max, 1e-12));
                assert!(close(a.dexterity, b.dexterity, 1e-12));
                compared += 1;
            }
        }
        assert!(compared > 40, "{compared}");
    }

    /// The unit cube in n dimensions: volume 2^n, μmin 1, μmax √n, 2^n
    /// vertices, 2n facets; a random linear map multiplies the volume by
    /// |det A| (an independent check of the determinant sum).
    #[test]
    fn the_cube_and_a_linear_map_in_every_dimension() {
        let mut rng = Rng(7);
        for n in 1..=MAX_DIM {
            let eye: Vec<Vec<f64>> = (0..n)
                .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
                .collect();
            let cube = ZonotopeN::new(n, &vec![0.0; n], &eye).unwrap();
            let s = cube.summary().unwrap();
            assert!(close(s.volume, 2f64.powi(n as i32), 1e-15), "{n}: {s:?}");
            assert!(close(s.mu_min, 1.0, 1e-15) && close(s.mu_max, (n as f64).sqrt(), 1e-15));
            assert_eq!((s.vertices, s.facets), (1 << n, 2 * n), "{n}");
            // A·cube with more generators: A Z's volume is |det A| vol Z.
            let p = n + 3;
            let gens: Vec<Vec<f64>> = (0..p).map(|_| rng.vec(n)).collect();
            let z = ZonotopeN::new(n, &vec![0.0; n], &gens).unwrap();
            let a: Vec<Vec<f64>> = (0..n).map(|_| rng.vec(n)).collect();
            let mapped: Vec<Vec<f64>> = gens
                .iter()
                .map(|g| {
                    (0..n)
                        .map(|i| (0..n).map(|j| a[i][j] * g[j]).sum())
                        .collect()
                })
                .collect();
            let za = ZonotopeN::new(n, &vec![0.0; n], &mapped).unwrap();
            let mut rows = [[0.0; MAX_DIM]; MAX_DIM];
            for i in 0..n {
                rows[i][..n].copy_from_slice(&a[i]);
            }
            let d = det(&rows[..n], n).abs();
            let (v, va) = (z.volume().unwrap(), za.volume().unwrap());
            assert!(close(va, d * v, 1e-10), "{n}: {va} against {d} × {v}");
        }
    }

    /// In general position a zonotope of p generators in n dimensions has
    /// `2 C(p, n−1)` facets and `2 Σ_{i<n} C(p−1, i)` vertices; each
    /// vertex's support is attained (it is `c + Σ s_k g_k` and lies on the
    /// boundary: some facet holds it), and the ray exit along a vertex's
    /// direction is no farther than the vertex.
    #[test]
    fn counts_in_general_position_and_the_ray_exit() {
        let mut rng = Rng(11);
        for n in 2..=MAX_DIM {
            for p in [n, n + 2, n + 4] {
                let gens: Vec<Vec<f64>> = (0..p).map(|_| rng.vec(n)).collect();
                let center: Vec<f64> = rng.vec(n).iter().map(|v| 0.05 * v).collect();
                let z = ZonotopeN::new(n, &center, &gens).unwrap();
                let facets = z.facets().unwrap();
                let vertices = z.vertices().unwrap();
                assert_eq!(facets.len() as f64, 2.0 * choose(p, n - 1), "{n} {p}");
                let want: f64 = 2.0 * (0..n).map(|i| choose(p - 1, i)).sum::<f64>();
                assert_eq!(vertices.len() as f64, want, "{n} {p}");
                let scale: f64 = gens.iter().flatten().map(|v| v.abs()).sum();
                for v in &vertices {
                    let on = facets
                        .iter()
                        .any(|f| (dot(&f.normal, &v.point, n) - f.offset).abs() <= 1e-12 * scale);
                    assert!(on, "{n} {p}: a vertex on no facet");
                    for f in &facets {
                        assert!(dot(&f.normal, &v.point, n) <= f.offset + 1e-12 * scale);
                    }
                    let exit = z.ray_exit(&v.point[..n]).unwrap().unwrap();
                    assert!(exit.speed <= norm(&v.point, n) * (1.0 + 1e-12));
                }
                // μmax is the farthest vertex; μmin the nearest facet.
                let s = z.summary().unwrap();
                assert!(s.origin_inside && s.mu_min > 0.0 && s.mu_max >= s.mu_min);
            }
        }
    }

    /// Bad input is one line; work beyond the bound is refused before it
    /// starts.
    #[test]
    fn bad_input_and_too_much_work_are_errors() {
        let e = ZonotopeN::new(7, &[0.0; 7], &[]).unwrap_err().to_string();
        assert!(e.contains("1 to 6"), "{e}");
        let e = ZonotopeN::new(2, &[0.0, f64::NAN], &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("finite"), "{e}");
        let e = ZonotopeN::new(2, &[0.0, 0.0], &[vec![1.0]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("needs 2 values, got 1"), "{e}");
        let many: Vec<Vec<f64>> = (0..65).map(|_| vec![1.0; 3]).collect();
        assert!(ZonotopeN::new(3, &[0.0; 3], &many).is_err());
        let mut rng = Rng(3);
        let big: Vec<Vec<f64>> = (0..64).map(|_| rng.vec(6)).collect();
        let z = ZonotopeN::new(6, &[0.0; 6], &big).unwrap();
        for e in [
            z.volume().unwrap_err(),
            z.facets().unwrap_err(),
            z.vertices().unwrap_err(),
            z.summary().unwrap_err(),
        ] {
            let e = e.to_string();
            assert!(e.contains("operations") && e.contains("at most 3e8"), "{e}");
        }
        // What a 6-DOF mechanism of 24 actuators needs is admitted.
        let gens: Vec<Vec<f64>> = (0..24).map(|_| rng.vec(6)).collect();
        let z = ZonotopeN::new(6, &[0.0; 6], &gens).unwrap();
        assert!(z.volume().is_ok() && z.facets().is_ok());
        // A point: volume 0, one vertex, nothing inside.
        let p = ZonotopeN::new(4, &[0.0; 4], &[])
            .unwrap()
            .summary()
            .unwrap();
        assert_eq!(
            (p.volume, p.vertices, p.facets, p.origin_inside),
            (0.0, 1, 0, false)
        );
        assert_eq!(
            z.project(&[0, 0]).unwrap_err().to_string(),
            "a part names a task row twice"
        );
    }
}
