//! Velocity polytopes in task space (paper sec. 3).
//!
//! * [`Zonotope`]: the image `{J q̇ : q̇ in its box}` of an actuator box under
//!   a Jacobian block — one group's polytope, or the paper's *mixed
//!   manipulability polytope* (eq. 3.4–3.5) as the Minkowski sum of groups.
//! * [`SlabPolytope`]: the *kinematically consistent* polytope
//!   `{ẋ : q̇min ≤ J⁻¹ ẋ ≤ q̇max}` for redundant actuation (beyond the paper):
//!   every actuator must follow the platform, so the groups intersect.
//! * [`PolytopeIndices`]: the scalar indices of either — volume `m`, `μmin`,
//!   `μmax`, dexterity `ι = μmin/μmax` (eq. 3.1–3.3, 3.5).
//! * [`Mesh`]: a triangle mesh of the boundary for a renderer.
//!
//! Points are `[f64; 3]`; in 1-D and 2-D the unused trailing coordinates are
//! zero. Task units are those of the Jacobian's rows (m/s for the 3-RPC).

#[cfg(test)]
mod golden;
mod halfspace;
mod hull;
mod mesh;
pub mod nd;
pub mod slabs_nd;
mod zonotope;

pub use halfspace::{SlabExit, SlabPolytope};
pub use mesh::Mesh;
pub use zonotope::{
    Bound, Boundary, Facet, FacetLoop, Generators, RayExit, Signs, Vertex, Zonotope,
};

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A point or direction in task space, trailing coordinates zero below 3-D.
pub type P3 = [f64; 3];

/// Relative tolerance for "parallel", "in the plane" and "on the facet".
pub(crate) const REL_TOL: f64 = 1e-10;
/// Relative volume below which the consistent polytope counts as flat (volume 0):
/// `vol ≤ FLAT_TOL · (2L)^d`, `L` the polytope's extent.
pub(crate) const FLAT_TOL: f64 = 1e-12;

/// The scalar indices of a velocity polytope (paper eq. 3.1–3.5).
///
/// Units: `volume` is in task-unit^d (e.g. (m/s)³ for the 3-RPC, an area for
/// d = 2, a length for d = 1); `mu_min` and `mu_max` are in the task unit
/// (Euclidean norm); `dexterity` is dimensionless in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolytopeIndices {
    /// Task-space dimension d.
    pub dim: usize,
    /// Manipulability `m`: the d-volume of the polytope. 0 when flat.
    pub volume: f64,
    /// Distance from the origin to the boundary (eq. 3.1 read as a
    /// boundary distance). 0 when the origin is not strictly inside.
    pub mu_min: f64,
    /// Largest distance from the origin to a point of the polytope (eq. 3.2).
    pub mu_max: f64,
    /// `ι = μmin/μmax` (eq. 3.3), called ζ for the mixed polytope (eq. 3.5).
    pub dexterity: f64,
    /// Whether the origin lies strictly inside the polytope. When false,
    /// `mu_min` and `dexterity` are 0 by definition.
    pub origin_inside: bool,
    /// Number of vertices.
    pub vertices: usize,
    /// Number of facets ((d−1)-faces). A flat zonotope reports its two
    /// sides; a flat consistent polytope reports none.
    pub facets: usize,
}

impl PolytopeIndices {
    pub(crate) fn new(
        dim: usize,
        volume: f64,
        mu_min: f64,
        mu_max: f64,
        origin_inside: bool,
        vertices: usize,
        facets: usize,
    ) -> Self {
        let mu_min = if origin_inside { mu_min } else { 0.0 };
        let dexterity = if mu_max > 0.0 && origin_inside {
            (mu_min / mu_max).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Self {
            dim,
            volume,
            mu_min,
            mu_max,
            dexterity,
            origin_inside,
            vertices,
            facets,
        }
    }
}

/// Errors of polytope construction and queries.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PolytopeError {
    /// Bad numbers or shapes.
    #[error(transparent)]
    Input(#[from] crate::error::InputError),
    /// Polytopes of different dimension cannot be summed or intersected.
    #[error("dimension mismatch: {0}-D and {1}-D")]
    DimensionMismatch(usize, usize),
    /// The consistent polytope needs every group's inverse Jacobian.
    #[error(
        "the consistent polytope needs the inverse Jacobian of group '{0}', which is not given"
    )]
    MissingInverse(String),
    /// The slab rows do not span task space, so the intersection is unbounded.
    #[error("the consistent polytope is unbounded: its constraint rows have rank {rank} < {dim}")]
    Unbounded {
        /// Rank of the stacked constraint rows.
        rank: usize,
        /// Task dimension.
        dim: usize,
    },
}

pub(crate) use crate::vec3::{add, cross, dot, norm, scale, sub};
#[cfg(test)]
pub(crate) fn det3(a: P3, b: P3, c: P3) -> f64 {
    dot(a, cross(b, c))
}
