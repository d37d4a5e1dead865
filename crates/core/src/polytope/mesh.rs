//! Triangle meshes of polytope boundaries, for the renderer.

use serde::{Deserialize, Serialize};

use super::{Boundary, P3, PolytopeError, SlabPolytope, Zonotope, cross, dot, norm, sub};

/// A triangle mesh with flat shading: every facet gets its own copies of
/// its vertices so each carries the facet's outward normal. Triangles are
/// counter-clockwise seen from outside. `edges` are the facet outlines
/// (pairs of positions), for drawing visible edges.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    /// Vertex positions, task units.
    pub positions: Vec<P3>,
    /// Per-vertex unit normals (the facet's normal).
    pub normals: Vec<P3>,
    /// Triangles as index triples into `positions`.
    pub triangles: Vec<[u32; 3]>,
    /// Facet outline segments as position pairs.
    pub edges: Vec<[P3; 2]>,
}

impl Mesh {
    pub(crate) fn push_polygon(&mut self, poly: &[P3], normal: P3) {
        if poly.len() < 3 {
            return;
        }
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(poly);
        self.normals.extend(std::iter::repeat_n(normal, poly.len()));
        for k in 1..poly.len() as u32 - 1 {
            self.triangles.push([base, base + k, base + k + 1]);
        }
        for a in 0..poly.len() {
            self.edges.push([poly[a], poly[(a + 1) % poly.len()]]);
        }
    }

    /// Total area of the triangles (a check, and the surface area).
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                0.5 * norm(cross(sub(b, a), sub(c, a)))
            })
            .sum()
    }

    /// Volume enclosed by the triangles (divergence theorem); for a closed
    /// outward mesh it equals the polytope's volume.
    pub fn enclosed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                dot(a, cross(b, c)) / 6.0
            })
            .sum()
    }
}

impl Zonotope {
    /// The boundary as a flat-shaded triangle mesh. 3-D: one fan per facet.
    /// 2-D: the polygon in the z = 0 plane, normal +z. Lower-dimensional
    /// shapes give an empty triangle list but their outline in `edges`.
    pub fn mesh(&self) -> Mesh {
        self.mesh_of(&self.boundary())
    }

    /// [`Self::mesh`] from a boundary already computed ([`Self::boundary`]
    /// of this zonotope).
    pub fn mesh_of(&self, b: &Boundary) -> Mesh {
        let mut m = Mesh::default();
        match self.dim() {
            3 => {
                for f in &b.facets {
                    let poly: Vec<P3> = f.vertices.iter().map(|&i| b.vertices[i].point).collect();
                    m.push_polygon(&poly, f.normal);
                }
                if b.facets.is_empty() && b.vertices.len() == 2 {
                    m.edges.push([b.vertices[0].point, b.vertices[1].point]);
                }
            }
            2 => {
                let poly: Vec<P3> = b.vertices.iter().map(|v| v.point).collect();
                if poly.len() >= 3 {
                    m.push_polygon(&poly, [0.0, 0.0, 1.0]);
                } else if poly.len() == 2 {
                    m.edges.push([poly[0], poly[1]]);
                }
            }
            _ => {
                if b.vertices.len() == 2 {
                    m.edges.push([b.vertices[0].point, b.vertices[1].point]);
                }
            }
        }
        m
    }
}

impl SlabPolytope {
    /// The boundary of a 3-D consistent polytope as a flat-shaded triangle
    /// mesh, one fan per facet polygon, with the facet outlines as edges.
    /// Empty when the polytope is empty, flat or not 3-D.
    pub fn mesh(&self) -> Result<Mesh, PolytopeError> {
        let mut m = Mesh::default();
        for (normal, _, poly) in self.facets()? {
            m.push_polygon(&poly, normal);
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn zonotope_mesh_encloses_its_volume() {
        let z = Zonotope::new(
            3,
            [0.1, 0.0, 0.0],
            vec![
                [1.0, 0.2, 0.0],
                [0.0, 1.0, 0.3],
                [0.2, 0.1, 1.0],
                [0.5, -0.5, 0.5],
            ],
        )
        .unwrap();
        let m = z.mesh();
        assert_relative_eq!(m.enclosed_volume(), z.volume(), max_relative = 1e-12);
        assert!(m.area() > 0.0);
        // Each zonotope edge bounds two facets and is drawn once per facet.
        assert_eq!(m.edges.len() % 2, 0);
    }

    #[test]
    fn planar_and_degenerate_meshes() {
        let sq = Zonotope::new(2, [0.0; 3], vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]).unwrap();
        let m = sq.mesh();
        assert_eq!(m.triangles.len(), 2);
        assert_relative_eq!(m.area(), 4.0);
        let seg = Zonotope::new(3, [0.0; 3], vec![[1.0, 0.0, 0.0]]).unwrap();
        let m = seg.mesh();
        assert!(m.triangles.is_empty());
        assert_eq!(m.edges.len(), 1);
    }
}
