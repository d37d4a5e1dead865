//! Performance indices of a velocity model: the conventional ones
//! (eq. 2.1–2.3) next to the paper's (eq. 3.1–3.5), in one result type.

use std::fmt;
use std::str::FromStr;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::limits::Limit;
use crate::polytope::{PolytopeError, SlabPolytope, Summary, Zonotope};

/// The physical type of an actuator, which fixes the unit of its speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ActuatorKind {
    /// Linear actuator, speed in m/s.
    Prismatic,
    /// Rotary actuator, speed in rad/s.
    Revolute,
}

impl ActuatorKind {
    /// Unit of the actuator speed.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Prismatic => "m/s",
            Self::Revolute => "rad/s",
        }
    }
}

/// One row of task space: its symbol and unit, e.g. `("ż", "m/s")`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskRow {
    /// Symbol of the task velocity component.
    pub name: String,
    /// Unit of the component.
    pub unit: String,
}

impl TaskRow {
    /// A row from its symbol and unit.
    pub fn new(name: &str, unit: &str) -> Self {
        Self {
            name: name.to_owned(),
            unit: unit.to_owned(),
        }
    }
}

/// A group of actuators of one kind: its forward Jacobian block
/// (`ẋ = J_g q̇_g`, d × n_g), optionally its inverse Jacobian
/// (`q̇_g = A_g ẋ`, n_g × d, needed for the consistent polytope), and one
/// limit per actuator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActuatorGroup {
    /// Display name ("prismatic", "revolute", "cables", …).
    pub name: String,
    /// Actuator type of every member.
    pub kind: ActuatorKind,
    /// Forward Jacobian block, task units per actuator unit.
    pub jacobian: DMatrix<f64>,
    /// Inverse Jacobian block, if the group alone determines `q̇_g` from `ẋ`.
    pub inverse: Option<DMatrix<f64>>,
    /// Speed limits, one per column of `jacobian`.
    pub limits: Vec<Limit>,
}

/// Which polytope the indices describe.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PolytopeKind {
    /// The paper's mixed manipulability polytope: the Minkowski sum of the
    /// groups' zonotopes (eq. 3.4–3.5). The default.
    #[default]
    Sum,
    /// The kinematically consistent polytope: the intersection of the
    /// groups' slabs (beyond the paper).
    Consistent,
}

impl FromStr for PolytopeKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "sum" => Ok(Self::Sum),
            "consistent" => Ok(Self::Consistent),
            _ => Err(format!(
                "unknown polytope '{s}' (expected sum or consistent)"
            )),
        }
    }
}

impl fmt::Display for PolytopeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Sum => "sum",
            Self::Consistent => "consistent",
        })
    }
}

/// Task rows plus actuator groups: everything the indices need at a pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VelocityModel {
    /// Task-space rows (d of them).
    pub task_rows: Vec<TaskRow>,
    /// Actuator groups in order; limits and generators follow this order.
    pub groups: Vec<ActuatorGroup>,
}

/// The volume of one group's zonotope.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupVolume {
    /// Group name.
    pub name: String,
    /// Actuator type.
    pub kind: ActuatorKind,
    /// Volume of the group's zonotope, task-unit^d.
    pub volume: f64,
}

/// Conventional and new indices at one pose.
///
/// Units (d = task dimension, `u` = task unit, m/s for the 3-RPC):
/// `yoshikawa` u^d, `inv_condition` 1, `volume` u^d, `mu_min`/`mu_max` u,
/// `dexterity` 1, group volumes u^d.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Indices {
    /// Which polytope `volume`, `mu_*` and `dexterity` describe.
    pub polytope: PolytopeKind,
    /// Yoshikawa manipulability `w = √det(J_s J_sᵀ)` of the limit-scaled
    /// Jacobian (eq. 2.1).
    pub yoshikawa: f64,
    /// Inverse condition number `κ⁻¹ = σmin/σmax` of `J_s` (eq. 2.3).
    pub inv_condition: f64,
    /// Volume, μmin, μmax, dexterity, counts (eq. 3.1–3.5).
    #[serde(flatten)]
    pub summary: Summary,
    /// Volume of each group's own zonotope.
    pub group_volumes: Vec<GroupVolume>,
}

impl VelocityModel {
    /// A model, checked: 1 ≤ d ≤ 3, every group's Jacobian has d rows and
    /// one limit per column, every inverse is n_g × d.
    pub fn new(task_rows: Vec<TaskRow>, groups: Vec<ActuatorGroup>) -> Result<Self, InputError> {
        let d = task_rows.len();
        if !(1..=3).contains(&d) {
            return Err(InputError::Dimension(d));
        }
        for g in &groups {
            if g.jacobian.nrows() != d {
                return Err(InputError::WrongLength {
                    what: "Jacobian rows",
                    expected: d,
                    got: g.jacobian.nrows(),
                });
            }
            if g.limits.len() != g.jacobian.ncols() {
                return Err(InputError::WrongLength {
                    what: "limits",
                    expected: g.jacobian.ncols(),
                    got: g.limits.len(),
                });
            }
            if let Some(a) = &g.inverse
                && (a.nrows() != g.limits.len() || a.ncols() != d)
            {
                return Err(InputError::WrongLength {
                    what: "inverse Jacobian entries",
                    expected: g.limits.len() * d,
                    got: a.nrows() * a.ncols(),
                });
            }
            for l in &g.limits {
                l.validate()?;
            }
        }
        Ok(Self { task_rows, groups })
    }

    /// Task-space dimension d.
    pub fn dim(&self) -> usize {
        self.task_rows.len()
    }

    /// Each group's zonotope `Z_g = J_g · box_g`.
    pub fn group_zonotopes(&self) -> Result<Vec<Zonotope>, PolytopeError> {
        self.groups
            .iter()
            .map(|g| Zonotope::from_jacobian(&g.jacobian, &g.limits))
            .collect()
    }

    /// The mixed manipulability polytope `M = Z_1 ⊕ Z_2 ⊕ …` (eq. 3.4–3.5).
    pub fn mixed_polytope(&self) -> Result<Zonotope, PolytopeError> {
        let mut acc = Zonotope::new(self.dim(), [0.0; 3], Vec::new())?;
        for z in self.group_zonotopes()? {
            acc = acc.minkowski_sum(&z)?;
        }
        Ok(acc)
    }

    /// The kinematically consistent polytope `∩_g {ẋ : A_g ẋ ∈ box_g}`.
    ///
    /// # Errors
    /// A group without an inverse Jacobian, or an unbounded intersection.
    pub fn consistent_polytope(&self) -> Result<SlabPolytope, PolytopeError> {
        let mut acc: Option<SlabPolytope> = None;
        for g in &self.groups {
            let a = g
                .inverse
                .as_ref()
                .ok_or_else(|| PolytopeError::MissingInverse(g.name.clone()))?;
            let s = SlabPolytope::from_inverse_jacobian(a, &g.limits)?;
            acc = Some(match acc {
                None => s,
                Some(p) => p.intersect(&s)?,
            });
        }
        acc.ok_or(PolytopeError::Unbounded {
            rank: 0,
            dim: self.dim(),
        })
    }

    /// The limit-scaled Jacobian `J_s = [J_g diag(h_g)]`, `h` the limits'
    /// half-widths: its columns are the zonotope's generators, so the 2-norm
    /// ellipsoid `{J_s u : |u| ≤ 1}` is inscribed in the same box image.
    /// For symmetric limits `h = q̇max`, as in DESIGN §2.
    pub fn scaled_jacobian(&self) -> DMatrix<f64> {
        let n: usize = self.groups.iter().map(|g| g.limits.len()).sum();
        let mut js = DMatrix::zeros(self.dim(), n);
        let mut col = 0;
        for g in &self.groups {
            for (k, l) in g.limits.iter().enumerate() {
                for r in 0..self.dim() {
                    js[(r, col)] = g.jacobian[(r, k)] * l.half_width();
                }
                col += 1;
            }
        }
        js
    }

    /// `(w, κ⁻¹)` of the limit-scaled Jacobian (eq. 2.1, 2.3), from its
    /// singular values: `w = Π σ_i`, `κ⁻¹ = σmin/σmax`. Both 0 when
    /// `J_s` has fewer columns than rows or is zero.
    pub fn conventional(&self) -> (f64, f64) {
        let js = self.scaled_jacobian();
        if js.ncols() < js.nrows() {
            return (0.0, 0.0);
        }
        let sv = js.singular_values();
        let max = sv.iter().copied().fold(0.0, f64::max);
        let min = sv.iter().copied().fold(f64::INFINITY, f64::min);
        if max.is_nan() || max <= 0.0 || !sv.iter().all(|s| s.is_finite()) {
            return (0.0, 0.0);
        }
        (sv.iter().product(), min / max)
    }

    /// All indices for the chosen polytope.
    pub fn indices(&self, kind: PolytopeKind) -> Result<Indices, PolytopeError> {
        let zs = self.group_zonotopes()?;
        let group_volumes = self
            .groups
            .iter()
            .zip(&zs)
            .map(|(g, z)| GroupVolume {
                name: g.name.clone(),
                kind: g.kind,
                volume: z.volume(),
            })
            .collect();
        let summary = match kind {
            PolytopeKind::Sum => self.mixed_polytope()?.summary(),
            PolytopeKind::Consistent => self.consistent_polytope()?.summary()?,
        };
        let (yoshikawa, inv_condition) = self.conventional();
        Ok(Indices {
            polytope: kind,
            yoshikawa,
            inv_condition,
            summary,
            group_volumes,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The orthogonal 2-DOF Cartesian robot, J = I (paper sec. 3.2).
    fn cartesian() -> VelocityModel {
        VelocityModel::new(
            vec![TaskRow::new("ẋ", "m/s"), TaskRow::new("ẏ", "m/s")],
            vec![ActuatorGroup {
                name: "prismatic".into(),
                kind: ActuatorKind::Prismatic,
                jacobian: DMatrix::identity(2, 2),
                inverse: Some(DMatrix::identity(2, 2)),
                limits: vec![Limit::symmetric(1.0).unwrap(); 2],
            }],
        )
        .unwrap()
    }

    #[test]
    fn cartesian_robot_infinity_norm() {
        let i = cartesian().indices(PolytopeKind::Sum).unwrap();
        assert_relative_eq!(i.summary.mu_min, 1.0);
        assert_relative_eq!(i.summary.mu_max, 2f64.sqrt());
        assert_relative_eq!(i.summary.dexterity, 0.5f64.sqrt());
        assert_relative_eq!(i.summary.volume, 4.0);
        // The 2-norm indices call it isotropic.
        assert_relative_eq!(i.inv_condition, 1.0);
        assert_relative_eq!(i.yoshikawa, 1.0);
        let c = cartesian().indices(PolytopeKind::Consistent).unwrap();
        assert_relative_eq!(c.summary.volume, 4.0, epsilon = 1e-12);
        assert_relative_eq!(c.summary.mu_min, 1.0, epsilon = 1e-12);
    }

    #[test]
    fn mixed_two_linear_two_rotary() {
        // Eq. 3.4: two linear and two rotary actuators on a 2-D task.
        let jq = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]);
        let jt = DMatrix::from_row_slice(2, 2, &[0.3, -0.3, 0.3, 0.3]);
        let m = VelocityModel::new(
            vec![TaskRow::new("ẋ", "m/s"), TaskRow::new("ẏ", "m/s")],
            vec![
                ActuatorGroup {
                    name: "linear".into(),
                    kind: ActuatorKind::Prismatic,
                    jacobian: jq,
                    inverse: None,
                    limits: vec![Limit::symmetric(1.0).unwrap(); 2],
                },
                ActuatorGroup {
                    name: "rotary".into(),
                    kind: ActuatorKind::Revolute,
                    jacobian: jt,
                    inverse: None,
                    limits: vec![Limit::symmetric(1.0).unwrap(); 2],
                },
            ],
        )
        .unwrap();
        let i = m.indices(PolytopeKind::Sum).unwrap();
        // Square (side 2) ⊕ rotated square (side 2·0.3√2): an octagon with
        // area 4 + 0.72 + 4 · 2 · 0.3 · 2 = 4 + 0.72 + 4.8.
        assert_relative_eq!(i.summary.volume, 4.0 + 0.72 + 4.8, epsilon = 1e-12);
        assert_eq!(i.summary.vertices, 8);
        assert_relative_eq!(i.group_volumes[0].volume, 4.0);
        assert_relative_eq!(i.group_volumes[1].volume, 0.72, epsilon = 1e-12);
        assert!(i.summary.volume > i.group_volumes[0].volume);
        // Without inverse Jacobians the consistent polytope is undefined.
        assert_eq!(
            m.indices(PolytopeKind::Consistent).unwrap_err(),
            PolytopeError::MissingInverse("linear".into())
        );
    }

    #[test]
    fn rank_deficient_jacobian_is_flat_not_nan() {
        let mut m = cartesian();
        m.groups[0].jacobian = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 0.5, 1.0]);
        m.groups[0].inverse = None;
        let i = m.indices(PolytopeKind::Sum).unwrap();
        assert_eq!(i.summary.volume, 0.0);
        assert_eq!(i.summary.dexterity, 0.0);
        assert_eq!(i.inv_condition, 0.0);
        assert!(i.yoshikawa.abs() < 1e-15);
        assert!(!i.summary.origin_inside);
    }

    #[test]
    fn model_validation() {
        let mut m = cartesian();
        m.groups[0].limits.pop();
        assert!(VelocityModel::new(m.task_rows.clone(), m.groups.clone()).is_err());
        assert!(VelocityModel::new(vec![], vec![]).is_err());
    }
}
