//! The convex hull of points in 1 to 3 dimensions: the projection of a
//! polytope known by its vertices on a part of the task space (sec. 3.3),
//! for the consistent polytope, whose projection is no zonotope. An
//! interval in 1-D, a polygon in 2-D (Andrew's monotone chain), a
//! polyhedron in 3-D (gift wrapping over facet polygons: every facet is
//! the hull of all the points on its plane, so coplanar points make one
//! facet, not a fan of triangles).

use std::collections::HashSet;

use super::{FLAT_TOL, P3, PolytopeError, PolytopeIndices, cross, dot, norm, scale, sub};
use crate::error::InputError;

fn full_norm<const N: usize>(p: &[f64; N]) -> f64 {
    p.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The indices of the convex hull of `verts` projected on `rows` (1 to 3
/// distinct rows, in range): its length, area or volume, `μmin` the
/// distance from the origin to its boundary (0 where the origin is not
/// inside), `μmax` its farthest point, its vertex and facet counts.
///
/// # Errors
/// Rows out of range or repeated, more than 3 of them, or a 3-D hull
/// that does not close within its bound (a tolerance failure: more facets
/// than `2·V` for `V` points).
pub(crate) fn points_summary<const N: usize>(
    verts: &[[f64; N]],
    rows: &[usize],
) -> Result<PolytopeIndices, PolytopeError> {
    check_rows(rows, N)?;
    let ext = verts.iter().map(full_norm).fold(0.0, f64::max);
    let tol = 1e-12 * ext;
    if rows.len() == 1 {
        let r = rows[0];
        let (lo, hi) = verts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p[r]), h.max(p[r]))
            });
        if verts.is_empty() {
            return Ok(PolytopeIndices::new(1, 0.0, 0.0, 0.0, false, 0, 0));
        }
        let length = hi - lo;
        let inside = lo < -tol && hi > tol;
        let ends = if length > tol { 2 } else { 1 };
        return Ok(PolytopeIndices::new(
            1,
            length.max(0.0),
            (-lo).min(hi),
            lo.abs().max(hi.abs()),
            inside,
            ends,
            if ends == 2 { 2 } else { 0 },
        ));
    }
    if rows.len() == 3 {
        let pts: Vec<P3> = verts
            .iter()
            .map(|p| [p[rows[0]], p[rows[1]], p[rows[2]]])
            .collect();
        return summary_3d(&pts);
    }
    let pts: Vec<[f64; 2]> = verts.iter().map(|p| [p[rows[0]], p[rows[1]]]).collect();
    let hull = hull_2d(&pts, tol);
    let n = hull.len();
    let area = if n < 3 {
        0.0
    } else {
        0.5 * (0..n)
            .map(|i| {
                let (a, b) = (hull[i], hull[(i + 1) % n]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
    };
    let mu_max = hull.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    // The origin's distance to each edge's line, positive inside (the
    // hull is counter-clockwise).
    let mut mu_min = f64::INFINITY;
    let mut inside = n >= 3 && area > 0.0;
    for i in 0..n {
        let (a, b) = (hull[i], hull[(i + 1) % n]);
        let e = [b[0] - a[0], b[1] - a[1]];
        let len = e[0].hypot(e[1]);
        if len == 0.0 {
            continue;
        }
        let d = (e[1] * a[0] - e[0] * a[1]) / len;
        if d <= tol {
            inside = false;
        }
        mu_min = mu_min.min(d);
    }
    Ok(PolytopeIndices::new(
        2,
        area.max(0.0),
        mu_min,
        mu_max,
        inside,
        n,
        if n >= 3 { n } else { 0 },
    ))
}

/// The convex hull of points in the plane, counter-clockwise without
/// collinear points (Andrew's monotone chain); points closer than `tol`
/// count as one.
fn hull_2d(pts: &[[f64; 2]], tol: f64) -> Vec<[f64; 2]> {
    hull_2d_indices(pts, tol)
        .into_iter()
        .map(|i| pts[i])
        .collect()
}

/// [`hull_2d`] as indices into `pts`.
fn hull_2d_indices(pts: &[[f64; 2]], tol: f64) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..pts.len()).collect();
    idx.sort_by(|&a, &b| {
        let (a, b) = (pts[a], pts[b]);
        a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1]))
    });
    idx.dedup_by(|a, b| (pts[*a][0] - pts[*b][0]).hypot(pts[*a][1] - pts[*b][1]) <= tol);
    if idx.len() < 3 {
        return idx;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        let c = (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
        let s = (a[0] - o[0]).hypot(a[1] - o[1]) * (b[0] - o[0]).hypot(b[1] - o[1]);
        (c, s)
    };
    // The chain keeps every strict left turn: with a tolerance here, the
    // points of a nearly vertical edge, sorted by the rounding of their
    // x, would go back and forth along it, and a "nearly collinear" end
    // of it would be dropped (a sliver's area halved).
    let mut hull: Vec<usize> = Vec::with_capacity(2 * idx.len());
    for pass in 0..2 {
        let start = hull.len();
        let it: Box<dyn Iterator<Item = &usize>> = if pass == 0 {
            Box::new(idx.iter())
        } else {
            Box::new(idx.iter().rev())
        };
        for &p in it {
            while hull.len() >= start + 2
                && cross(pts[hull[hull.len() - 2]], pts[hull[hull.len() - 1]], pts[p]).0 <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    // Then, on the convex polygon, the nearly collinear vertices go
    // (relative to the lengths): each lies between its neighbours there.
    let mut k = 0;
    while hull.len() > 3 && k < hull.len() {
        let m = hull.len();
        let (o, a, b) = (
            pts[hull[(k + m - 1) % m]],
            pts[hull[k]],
            pts[hull[(k + 1) % m]],
        );
        let (c, s) = cross(o, a, b);
        if c <= 1e-12 * s {
            hull.remove(k);
            k = k.saturating_sub(1);
        } else {
            k += 1;
        }
    }
    hull
}

/// One facet of a 3-D hull: its outward unit normal, its offset
/// `n · x` on its plane, its polygon (indices, counter-clockwise seen
/// from outside) and its area.
struct Facet3 {
    normal: P3,
    offset: f64,
    polygon: Vec<usize>,
    area: f64,
}

/// The facet on the plane of unit normal `n` through `a`: every point
/// within `tol` of the plane, its polygon their 2-D hull. `None` where
/// they span no polygon.
fn facet_on(pts: &[P3], n: P3, a: P3, tol: f64) -> Option<(Vec<usize>, Facet3)> {
    let offset = dot(n, a);
    let on: Vec<usize> = (0..pts.len())
        .filter(|&i| (dot(n, pts[i]) - offset).abs() <= tol)
        .collect();
    // (u1, u2, n) right-handed: counter-clockwise in (u1, u2) is
    // counter-clockwise seen from outside.
    let axis = if n[0].abs() <= n[1].abs() && n[0].abs() <= n[2].abs() {
        [1.0, 0.0, 0.0]
    } else if n[1].abs() <= n[2].abs() {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let u1 = cross(n, axis);
    let u1 = scale(u1, 1.0 / norm(u1));
    let u2 = cross(n, u1);
    let flat: Vec<[f64; 2]> = on
        .iter()
        .map(|&i| {
            let w = sub(pts[i], a);
            [dot(w, u1), dot(w, u2)]
        })
        .collect();
    let poly = hull_2d_indices(&flat, tol);
    if poly.len() < 3 {
        return None;
    }
    let k = poly.len();
    let area = 0.5
        * (0..k)
            .map(|i| {
                let (p, q) = (flat[poly[i]], flat[poly[(i + 1) % k]]);
                p[0] * q[1] - p[1] * q[0]
            })
            .sum::<f64>();
    let polygon = poly.iter().map(|&i| on[i]).collect();
    Some((
        on,
        Facet3 {
            normal: n,
            offset,
            polygon,
            area,
        },
    ))
}

/// The supporting plane through the line `a + t·e` (`e` a unit vector)
/// next to the supporting plane of outward normal `nf` through it,
/// turned over the line: of the points' directions from the line (in the
/// plane across it, `X` away from the current plane's side of the line,
/// `Y = nf` out of it; every point has `Y ≤ 0`), the one of largest angle
/// from the current plane. Its outward unit normal, `None` where every
/// point is on the current plane or the line.
fn turn_over(pts: &[P3], a: P3, e: P3, nf: P3, tol: f64) -> Option<P3> {
    let x_axis = cross(e, nf);
    // The best ray so far, (x, y) and its length.
    let mut best: Option<(f64, f64, f64)> = None;
    for p in pts {
        let w = sub(*p, a);
        let (x, y) = (dot(w, x_axis), dot(w, nf).min(0.0));
        let r = x.hypot(y);
        // On the line, or on the current plane behind the line.
        if r <= tol || (y >= -tol && x < 0.0) {
            continue;
        }
        // Above the best ray's plane by more than `tol` (a distance, not
        // an angle: a point near the line has a poorly known angle), or
        // on it and farther from the line (its plane better known).
        let better = match best {
            None => true,
            Some((bx, by, br)) => {
                let d = (bx * y - by * x) / br;
                d > tol || (d >= -tol && r > br)
            }
        };
        if better {
            best = Some((x, y, r));
        }
    }
    // The plane of the ray at angle θ, its outward normal at θ + π/2.
    best.map(|(x, y, r)| {
        let (c, s) = (x / r, y / r);
        let n = [
            -s * x_axis[0] + c * nf[0],
            -s * x_axis[1] + c * nf[1],
            -s * x_axis[2] + c * nf[2],
        ];
        scale(n, 1.0 / norm(n))
    })
}

/// The facets of the 3-D convex hull of `pts`, points within `tol` of a
/// plane on it (none for a flat set).
///
/// # Errors
/// A hull that does not close within `2·V + 8` facets.
fn facets_3d(pts: &[P3], tol: f64) -> Result<Vec<Facet3>, PolytopeError> {
    // The first facet: from the lowest point (z, then y, then x), the
    // plane z = const turned over the x axis through it, then over the
    // edge that gives.
    let low = (0..pts.len())
        .min_by(|&i, &j| {
            let (p, q) = (pts[i], pts[j]);
            p[2].total_cmp(&q[2])
                .then(p[1].total_cmp(&q[1]))
                .then(p[0].total_cmp(&q[0]))
        })
        .unwrap_or(0);
    let a = pts[low];
    let Some(n1) = turn_over(pts, a, [1.0, 0.0, 0.0], [0.0, 0.0, -1.0], tol) else {
        return Ok(Vec::new());
    };
    let first = match facet_on(pts, n1, a, tol) {
        Some(f) => f,
        None => {
            // The plane holds a segment from `a`: turn over it.
            let far = (0..pts.len())
                .filter(|&i| (dot(n1, pts[i]) - dot(n1, a)).abs() <= tol)
                .max_by(|&i, &j| norm(sub(pts[i], a)).total_cmp(&norm(sub(pts[j], a))))
                .unwrap_or(low);
            let e = sub(pts[far], a);
            if norm(e) <= tol {
                return Ok(Vec::new());
            }
            let e = scale(e, 1.0 / norm(e));
            let Some(n2) = turn_over(pts, a, e, n1, tol) else {
                return Ok(Vec::new());
            };
            match facet_on(pts, n2, a, tol) {
                Some(f) => f,
                None => return Ok(Vec::new()),
            }
        }
    };
    let bound = 2 * pts.len() + 8;
    let mut seen: HashSet<Vec<usize>> = HashSet::new();
    let mut facets: Vec<Facet3> = Vec::new();
    let mut done: HashSet<(usize, usize)> = HashSet::new();
    let mut edges: Vec<(usize, usize, usize)> = Vec::new();
    let mut add = |(on, f): (Vec<usize>, Facet3),
                   facets: &mut Vec<Facet3>,
                   edges: &mut Vec<(usize, usize, usize)>| {
        if seen.insert(on) {
            let k = f.polygon.len();
            for i in 0..k {
                edges.push((facets.len(), f.polygon[i], f.polygon[(i + 1) % k]));
            }
            facets.push(f);
        }
    };
    add(first, &mut facets, &mut edges);
    while let Some((f, i, j)) = edges.pop() {
        if !done.insert((i, j)) {
            continue;
        }
        if facets.len() > bound {
            return Err(InputError::Unsupported(
                "the hull of a part's points did not close (its points are too close to coplanar for the tolerance)",
            )
            .into());
        }
        let e = sub(pts[j], pts[i]);
        let e = scale(e, 1.0 / norm(e));
        let Some(n) = turn_over(pts, pts[i], e, facets[f].normal, tol) else {
            continue;
        };
        // The neighbour holds the edge the other way round.
        done.insert((j, i));
        if let Some(g) = facet_on(pts, n, pts[i], tol) {
            add(g, &mut facets, &mut edges);
        }
    }
    Ok(facets)
}

/// The indices of the 3-D convex hull of `pts`: volume, μmin (the origin's
/// distance to its nearest facet plane, 0 where it is not inside), μmax
/// (its farthest point), vertex and facet counts. A flat set (spanning
/// fewer than 3 dimensions) has volume 0.
///
/// # Errors
/// A hull that does not close within `2·V + 8` facets.
fn summary_3d(pts: &[P3]) -> Result<PolytopeIndices, PolytopeError> {
    let mu_max = pts.iter().map(|p| norm(*p)).fold(0.0, f64::max);
    let nv = pts.len().max(1) as f64;
    let c = pts
        .iter()
        .fold([0.0; 3], |s, p| [s[0] + p[0], s[1] + p[1], s[2] + p[2]]);
    let c = scale(c, 1.0 / nv);
    let extent = pts.iter().map(|p| norm(sub(*p, c))).fold(0.0, f64::max);
    let tol = 1e-9 * extent;
    let flat = PolytopeIndices::new(3, 0.0, 0.0, mu_max, false, pts.len(), 0);
    if pts.len() < 4 || extent.is_nan() || extent <= 0.0 || !extent.is_finite() {
        return Ok(flat);
    }
    let facets = facets_3d(pts, tol)?;
    let volume: f64 = facets
        .iter()
        .map(|f| f.area * (f.offset - dot(f.normal, c)) / 3.0)
        .sum();
    if volume <= FLAT_TOL * (2.0 * extent).powi(3) {
        return Ok(flat);
    }
    let mut mu_min = f64::INFINITY;
    let mut inside = true;
    for f in &facets {
        if f.offset <= tol {
            inside = false;
        }
        mu_min = mu_min.min(f.offset);
    }
    let vertices: HashSet<usize> = facets
        .iter()
        .flat_map(|f| f.polygon.iter().copied())
        .collect();
    Ok(PolytopeIndices::new(
        3,
        volume.max(0.0),
        if mu_min.is_finite() { mu_min } else { 0.0 },
        mu_max,
        inside,
        vertices.len(),
        facets.len(),
    ))
}

/// 1 to 3 distinct rows of `n`.
fn check_rows(rows: &[usize], n: usize) -> Result<(), PolytopeError> {
    if rows.is_empty() || rows.len() > 3 {
        return Err(InputError::Dimension(rows.len()).into());
    }
    if let Some(&row) = rows.iter().find(|&&r| r >= n) {
        return Err(InputError::Row { row, dim: n }.into());
    }
    if (1..rows.len()).any(|i| rows[..i].contains(&rows[i])) {
        return Err(InputError::Unsupported("a part names a task row twice").into());
    }
    Ok(())
}

/// The convex hull of `verts` projected on `rows` (1 to 3 distinct rows)
/// as a flat-shaded mesh for the views: in 3-D one fan per facet polygon,
/// in 2-D the polygon in the z = 0 plane, in 1-D its segment on the x
/// axis. Empty for a flat 3-D set.
///
/// # Errors
/// As [`points_summary`].
pub(crate) fn points_mesh<const N: usize>(
    verts: &[[f64; N]],
    rows: &[usize],
) -> Result<super::Mesh, PolytopeError> {
    check_rows(rows, N)?;
    let mut m = super::Mesh::default();
    let ext = verts.iter().map(full_norm).fold(0.0, f64::max);
    match rows.len() {
        1 => {
            let (lo, hi) = verts
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                    (l.min(p[rows[0]]), h.max(p[rows[0]]))
                });
            if lo < hi {
                m.edges.push([[lo, 0.0, 0.0], [hi, 0.0, 0.0]]);
            }
        }
        2 => {
            let pts: Vec<[f64; 2]> = verts.iter().map(|p| [p[rows[0]], p[rows[1]]]).collect();
            let poly: Vec<P3> = hull_2d(&pts, 1e-12 * ext)
                .into_iter()
                .map(|q| [q[0], q[1], 0.0])
                .collect();
            if poly.len() >= 3 {
                m.push_polygon(&poly, [0.0, 0.0, 1.0]);
            }
        }
        _ => {
            let pts: Vec<P3> = verts
                .iter()
                .map(|p| [p[rows[0]], p[rows[1]], p[rows[2]]])
                .collect();
            if summary_3d(&pts)?.volume > 0.0 {
                let c = pts
                    .iter()
                    .fold([0.0; 3], |s, p| [s[0] + p[0], s[1] + p[1], s[2] + p[2]]);
                let c = scale(c, 1.0 / pts.len() as f64);
                let extent = pts.iter().map(|p| norm(sub(*p, c))).fold(0.0, f64::max);
                for f in facets_3d(&pts, 1e-9 * extent)? {
                    let poly: Vec<P3> = f.polygon.iter().map(|&i| pts[i]).collect();
                    m.push_polygon(&poly, f.normal);
                }
            }
        }
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A projected cube's mesh: the hull's facets, its enclosed volume the
    /// hull's; the square and the segment of fewer rows.
    #[test]
    fn a_hulls_mesh_encloses_its_volume() {
        let mut cube: Vec<[f64; 4]> = Vec::new();
        for k in 0..16u32 {
            let b = |i: u32| if k >> i & 1 == 1 { 1.0 } else { -1.0 };
            cube.push([b(0), 2.0 * b(1), b(2), b(3)]);
        }
        let m = points_mesh(&cube, &[0, 1, 3]).unwrap();
        assert!(
            (m.enclosed_volume() - 16.0).abs() < 1e-12,
            "{}",
            m.enclosed_volume()
        );
        assert_eq!(m.triangles.len(), 12);
        let sq = points_mesh(&cube, &[1, 2]).unwrap();
        assert!((sq.area() - 8.0).abs() < 1e-12, "{}", sq.area());
        let seg = points_mesh(&cube, &[2]).unwrap();
        assert_eq!(seg.edges, vec![[[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]]);
        assert!(points_mesh(&cube, &[0, 0]).is_err());
    }

    /// A small deterministic generator (xorshift64*), uniform in [−1, 1).
    fn facets_of(pts: &[P3]) -> Vec<Facet3> {
        let c = pts
            .iter()
            .fold([0.0; 3], |s, p| [s[0] + p[0], s[1] + p[1], s[2] + p[2]]);
        let c = scale(c, 1.0 / pts.len() as f64);
        let extent = pts.iter().map(|p| norm(sub(*p, c))).fold(0.0, f64::max);
        facets_3d(pts, 1e-9 * extent).unwrap()
    }

    struct Rng(u64);
    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    fn parry_volume(pts: &[P3]) -> f64 {
        use parry3d_f64::math::Point;
        let p: Vec<Point<f64>> = pts.iter().map(|q| Point::new(q[0], q[1], q[2])).collect();
        let (v, t) = parry3d_f64::transformation::convex_hull(&p);
        t.iter()
            .map(|f| {
                let (a, b, c) = (v[f[0] as usize], v[f[1] as usize], v[f[2] as usize]);
                a.coords.dot(&b.coords.cross(&c.coords))
            })
            .sum::<f64>()
            / 6.0
    }

    /// Random clouds (in a ball, and on a cube's faces so that many points
    /// are coplanar): parry3d's hull volume (independent code), Euler's
    /// V − E + F = 2 over the facet polygons, every point inside every
    /// facet's plane, and the volume scaling as s³ from 1e-100 to 1e100.
    #[test]
    fn hulls_are_parrys_and_closed() {
        let mut rng = Rng(0x0123_4567_89ab_cdef);
        for case in 0..120 {
            let n = 5 + case % 60;
            let pts: Vec<P3> = (0..n)
                .map(|_| {
                    let mut p = [rng.unit(), rng.unit(), rng.unit()];
                    if case % 2 == 1 {
                        // Snap one coordinate to a face of the cube.
                        let k = ((rng.unit() + 1.0) * 1.5) as usize % 3;
                        p[k] = p[k].signum();
                    }
                    [p[0] + 0.3, p[1] - 0.2, p[2]]
                })
                .collect();
            let s = summary_3d(&pts).unwrap();
            let v = parry_volume(&pts);
            let f = facets_of(&pts);
            let edges: usize = f.iter().map(|f| f.polygon.len()).sum::<usize>() / 2;
            assert_eq!(s.vertices + s.facets, edges + 2, "{case}: Euler");
            for f in &f {
                assert!(
                    pts.iter().all(|p| dot(f.normal, *p) <= f.offset + 1e-9),
                    "{case}"
                );
            }
            assert!(
                (s.volume - v).abs() <= 1e-9 * v,
                "{case}: {} vs {v}",
                s.volume
            );
            for scale_by in [1e-100, 1e100] {
                let q: Vec<P3> = pts.iter().map(|p| scale(*p, scale_by)).collect();
                let t = summary_3d(&q).unwrap();
                let want = s.volume * scale_by.powi(3);
                assert!((t.volume - want).abs() <= 1e-9 * want, "{case} ×{scale_by}");
                assert_eq!(
                    (t.vertices, t.facets),
                    (s.vertices, s.facets),
                    "{case} ×{scale_by}"
                );
            }
        }
        // The cube's 8 corners with its face centres and its centre: one
        // facet per face, not a fan of triangles.
        let mut cube: Vec<P3> = (0..8)
            .map(|i| {
                [
                    (i & 1) as f64 * 2.0 - 1.0,
                    (i >> 1 & 1) as f64 * 2.0 - 1.0,
                    (i >> 2 & 1) as f64 * 2.0 - 1.0,
                ]
            })
            .collect();
        for k in 0..3 {
            for s in [-1.0, 1.0] {
                let mut p = [0.0; 3];
                p[k] = s;
                cube.push(p);
            }
        }
        cube.push([0.0; 3]);
        let s = summary_3d(&cube).unwrap();
        assert!((s.volume - 8.0).abs() <= 1e-12, "{s:?}");
        assert_eq!((s.vertices, s.facets), (8, 6));
        assert!((s.mu_min - 1.0).abs() <= 1e-12 && (s.mu_max - 3f64.sqrt()).abs() <= 1e-12);
        assert!(s.origin_inside);
        // Shifted so that the origin is outside: μmin and ι 0.
        let out: Vec<P3> = cube.iter().map(|p| [p[0] + 2.5, p[1], p[2]]).collect();
        let s = summary_3d(&out).unwrap();
        assert!(!s.origin_inside && s.mu_min == 0.0 && s.dexterity == 0.0);
    }

    /// A sliver (a parallelogram 2w wide and L long, w/L ~ 1e-7) whose
    /// long edges hold points with x off by the rounding: its area 2wL and
    /// its 4 corners, however the noise sorts them (found by the fuzz:
    /// a tolerance in the chain had dropped an end and halved the area).
    #[test]
    fn a_slivers_hull_keeps_its_ends() {
        let (w, l, d) = (2e-6, 6.6, 3.1);
        let mut rng = Rng(0x2718_2818_2845_9045);
        for _ in 0..50 {
            let mut pts = Vec::new();
            for k in 0..=8 {
                let t = f64::from(k) / 8.0;
                let noise = |r: &mut Rng| w * 1e-10 * r.unit();
                pts.push([-w + noise(&mut rng), t * l]);
                pts.push([w + noise(&mut rng), d + t * l]);
            }
            let hull = hull_2d(&pts, 1e-12 * 10.0);
            let n = hull.len();
            let area = 0.5
                * (0..n)
                    .map(|i| hull[i][0] * hull[(i + 1) % n][1] - hull[i][1] * hull[(i + 1) % n][0])
                    .sum::<f64>();
            assert_eq!(n, 4, "{hull:?}");
            assert!(
                (area - 2.0 * w * l).abs() <= 1e-8 * 2.0 * w * l,
                "{area} vs {}",
                2.0 * w * l
            );
        }
    }

    /// Flat sets have volume 0 and no facets; fewer than 4 points too.
    #[test]
    fn flat_sets_have_no_volume() {
        let square = [
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
            [1.0, 1.0, 1.0],
            [0.5, 0.5, 1.0],
        ];
        let s = summary_3d(&square).unwrap();
        assert_eq!((s.volume, s.facets), (0.0, 0));
        let line = [[0.0; 3], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0], [3.0, 3.0, 3.0]];
        assert_eq!(summary_3d(&line).unwrap().volume, 0.0);
        assert_eq!(summary_3d(&[[1.0; 3]; 5]).unwrap().volume, 0.0);
        assert_eq!(summary_3d(&[]).unwrap().volume, 0.0);
    }
}
