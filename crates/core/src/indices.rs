//! Performance indices of a velocity model: the conventional ones
//! (eq. 2.1–2.3) next to the paper's (eq. 3.1–3.5), in one result type.

use std::fmt;
use std::str::FromStr;

use nalgebra::{DMatrix, Matrix3};
use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::limits::Limit;
use crate::polytope::nd::ZonotopeN;
use crate::polytope::{P3, PolytopeError, PolytopeIndices, SlabPolytope, Zonotope};

/// Iteration limit of every SVD of a limit-scaled Jacobian (at most 3 × 6:
/// it converges in a few dozen sweeps); beyond it the SVD reports failure
/// instead of looping.
const SVD_ITERATIONS: usize = 1000;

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

    /// Unit of the actuator coordinate.
    pub fn coordinate_unit(self) -> &'static str {
        match self {
            Self::Prismatic => "m",
            Self::Revolute => "rad",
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
    pub summary: PolytopeIndices,
    /// Volume of each group's own zonotope.
    pub group_volumes: Vec<GroupVolume>,
}

/// The 2-norm manipulability ellipsoid `{c + A u : |u| ≤ 1}` of the
/// limit-scaled Jacobian (the conventional picture behind eq. 2.1–2.3),
/// centred where the mixed polytope is: `A = U Σ` from the SVD
/// `J_s = U Σ Vᵀ`, so its columns are the semi-axes (task units). It is
/// inscribed in the box image `M` (the unit ball lies in the box of the
/// limits' half-widths). Rows and columns beyond d are zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    /// Centre `c = Σ_g J_g (q̇max + q̇min)/2`, task units.
    pub center: P3,
    /// The map of the unit ball, `A = U Σ`: column k is the k-th semi-axis.
    pub axes: Matrix3<f64>,
}

/// The polytopes of one pose, built once: each group's zonotope and their
/// Minkowski sum (eq. 3.4–3.5).
#[derive(Clone, Debug, PartialEq)]
pub struct SumPolytopes {
    /// `Z_g` per group, in the model's order.
    pub groups: Vec<Zonotope>,
    /// `M = Z_1 ⊕ Z_2 ⊕ …`.
    pub mixed: Zonotope,
}

impl VelocityModel {
    /// A model, checked: 1 ≤ d ≤ 6, every group's Jacobian has d rows and
    /// one limit per column, every inverse is n_g × d.
    pub fn new(task_rows: Vec<TaskRow>, groups: Vec<ActuatorGroup>) -> Result<Self, InputError> {
        let d = task_rows.len();
        if !(1..=crate::pose::MAX_TASK).contains(&d) {
            return Err(InputError::TaskCount(d));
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

    /// The model of the projection on task `rows` (a part of the task
    /// space, sec. 3.3): each group's Jacobian keeps those rows, so its
    /// zonotopes, their sum and its ellipsoid are the projections of this
    /// model's (`P · J · box = (P J) · box`). Without inverse Jacobians:
    /// the consistent polytope's projection is not the slabs of fewer rows.
    ///
    /// # Errors
    /// No rows, a row out of range or repeated.
    pub fn project(&self, rows: &[usize]) -> Result<Self, InputError> {
        let d = self.dim();
        if rows.is_empty() {
            return Err(InputError::TaskCount(0));
        }
        for (k, &r) in rows.iter().enumerate() {
            if r >= d || rows[..k].contains(&r) {
                return Err(InputError::Row { row: r, dim: d });
            }
        }
        Ok(Self {
            task_rows: rows.iter().map(|&r| self.task_rows[r].clone()).collect(),
            groups: self
                .groups
                .iter()
                .map(|g| ActuatorGroup {
                    name: g.name.clone(),
                    kind: g.kind,
                    jacobian: g.jacobian.select_rows(rows),
                    inverse: None,
                    limits: g.limits.clone(),
                })
                .collect(),
        })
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
        Ok(self.sum_polytopes()?.mixed)
    }

    /// The groups' zonotopes and their sum, each built once.
    pub fn sum_polytopes(&self) -> Result<SumPolytopes, PolytopeError> {
        let groups = self.group_zonotopes()?;
        let mut mixed = Zonotope::new(self.dim(), [0.0; 3], crate::polytope::Generators::new())?;
        for z in &groups {
            mixed = mixed.minkowski_sum(z)?;
        }
        Ok(SumPolytopes { groups, mixed })
    }

    /// The 2-norm ellipsoid of the limit-scaled Jacobian [`Self::scaled_jacobian`].
    /// A rank-deficient `J_s` gives a flat ellipsoid (zero semi-axes), a
    /// non-finite one (an SVD that fails) the point at the centre.
    pub fn ellipsoid(&self) -> Ellipsoid {
        let mut center = [0.0; 3];
        for g in &self.groups {
            for (k, l) in g.limits.iter().enumerate() {
                let mid = 0.5 * (l.min + l.max);
                for (r, c) in center.iter_mut().enumerate().take(self.dim()) {
                    *c += g.jacobian[(r, k)] * mid;
                }
            }
        }
        let js = self.scaled_jacobian();
        let mut axes = Matrix3::zeros();
        let scale = js.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if js.iter().all(|v| v.is_finite()) && js.ncols() > 0 && scale > 0.0 {
            // Scaled to entries ≤ 1 and bounded like `conventional`'s: an
            // unbounded SVD looped for ever on limits of 1e308.
            if let Some(svd) = (&js / scale).try_svd(true, false, f64::EPSILON, SVD_ITERATIONS)
                && let Some(u) = svd.u
            {
                for k in 0..svd.singular_values.len().min(3) {
                    for r in 0..u.nrows().min(3) {
                        axes[(r, k)] = u[(r, k)] * svd.singular_values[k] * scale;
                    }
                }
            }
        }
        if !axes.iter().all(|v| v.is_finite()) {
            axes = Matrix3::zeros();
        }
        Ellipsoid { center, axes }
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
    /// For symmetric limits `h = q̇max`, as in docs/MODEL.md, *Definitions*.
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
    ///
    /// The SVD runs on `J_s` divided by its largest entry (the singular
    /// values scale back linearly), so huge or tiny entries neither
    /// overflow nor stall it, and it stops after a bounded number of
    /// sweeps; a matrix with a non-finite entry, or one whose SVD does not
    /// converge, gives 0 for both.
    pub fn conventional(&self) -> (f64, f64) {
        let js = self.scaled_jacobian();
        if js.ncols() < js.nrows() {
            return (0.0, 0.0);
        }
        let scale = js.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !scale.is_finite() || scale == 0.0 {
            return (0.0, 0.0);
        }
        let Some(svd) = (js / scale).try_svd(false, false, f64::EPSILON, SVD_ITERATIONS) else {
            return (0.0, 0.0);
        };
        let sv = svd.singular_values * scale;
        let max = sv.iter().copied().fold(0.0, f64::max);
        let min = sv.iter().copied().fold(f64::INFINITY, f64::min);
        if max.is_nan() || max <= 0.0 || !sv.iter().all(|s| s.is_finite()) {
            return (0.0, 0.0);
        }
        (sv.iter().product(), min / max)
    }

    /// The kinematically consistent polytope in the n-D code (any d; the
    /// 3-D code's [`Self::consistent_polytope`] is the one for d ≤ 3).
    ///
    /// # Errors
    /// A group without an inverse Jacobian, a bad limit or entry, or more
    /// slabs than the n-D code takes.
    pub fn consistent_polytope_n(
        &self,
    ) -> Result<crate::polytope::slabs_nd::SlabPolytopeN, PolytopeError> {
        let mut acc: Option<crate::polytope::slabs_nd::SlabPolytopeN> = None;
        for g in &self.groups {
            let a = g
                .inverse
                .as_ref()
                .ok_or_else(|| PolytopeError::MissingInverse(g.name.clone()))?;
            let s = crate::polytope::slabs_nd::SlabPolytopeN::from_inverse_jacobian(a, &g.limits)?;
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

    /// Each group's zonotope and their sum in the n-D code (any d; the
    /// 3-D code's [`Self::sum_polytopes`] is the one for d ≤ 3).
    ///
    /// # Errors
    /// A bad limit or entry, or more generators than the n-D code takes.
    pub fn sum_polytopes_n(&self) -> Result<(Vec<ZonotopeN>, ZonotopeN), PolytopeError> {
        let groups = self
            .groups
            .iter()
            .map(|g| ZonotopeN::from_jacobian(&g.jacobian, &g.limits))
            .collect::<Result<Vec<_>, _>>()?;
        let mut mixed = ZonotopeN::new(self.dim(), &vec![0.0; self.dim()], &[])?;
        for z in &groups {
            mixed = mixed.minkowski_sum(z)?;
        }
        Ok((groups, mixed))
    }

    /// The indices of the chosen polytope's projection on task `rows` (a
    /// part of the task space, sec. 3.3), or of the whole where `rows` is
    /// `None`: the n-D code above 3 dimensions, its projection on at most
    /// 3 rows measured by the 3-D code (the same numbers as a 3-D model's).
    ///
    /// # Errors
    /// Rows out of range or repeated, a singular or unbounded polytope,
    /// or more work than the n-D code takes.
    pub fn part_summary(
        &self,
        kind: PolytopeKind,
        rows: Option<&[usize]>,
    ) -> Result<PolytopeIndices, PolytopeError> {
        match (kind, rows) {
            (PolytopeKind::Sum, rows) if self.dim() > 3 => {
                let (_, z) = self.sum_polytopes_n()?;
                let z = match rows {
                    Some(rows) => z.project(rows)?,
                    None => z,
                };
                match z.to_zonotope() {
                    Some(low) => Ok(low.summary()),
                    None => z.summary(),
                }
            }
            (PolytopeKind::Consistent, None) if self.dim() > 3 => {
                self.consistent_polytope_n()?.summary()
            }
            (PolytopeKind::Consistent, Some(rows)) if self.dim() > 3 => {
                self.consistent_polytope_n()?.project_summary(rows)
            }
            (PolytopeKind::Sum, None) => Ok(self.mixed_polytope()?.summary()),
            (PolytopeKind::Sum, Some(rows)) => Ok(self.mixed_polytope()?.project(rows)?.summary()),
            (PolytopeKind::Consistent, None) => self.consistent_polytope()?.summary(),
            (PolytopeKind::Consistent, Some(rows)) => {
                self.consistent_polytope()?.project_summary(rows)
            }
        }
    }

    /// All indices for the chosen polytope.
    pub fn indices(&self, kind: PolytopeKind) -> Result<Indices, PolytopeError> {
        if self.dim() > 3 {
            let (groups, mixed) = self.sum_polytopes_n()?;
            let summary = match kind {
                PolytopeKind::Sum => mixed.summary()?,
                PolytopeKind::Consistent => self.consistent_polytope_n()?.summary()?,
            };
            let group_volumes = self
                .groups
                .iter()
                .zip(&groups)
                .map(|(g, z)| {
                    Ok(GroupVolume {
                        name: g.name.clone(),
                        kind: g.kind,
                        volume: z.volume()?,
                    })
                })
                .collect::<Result<Vec<_>, PolytopeError>>()?;
            let (yoshikawa, inv_condition) = self.conventional();
            return Ok(Indices {
                polytope: kind,
                yoshikawa,
                inv_condition,
                summary,
                group_volumes,
            });
        }
        let p = self.sum_polytopes()?;
        let summary = match kind {
            PolytopeKind::Sum => p.mixed.summary(),
            PolytopeKind::Consistent => self.consistent_polytope()?.summary()?,
        };
        Ok(self.indices_of(kind, &p.groups, summary))
    }

    /// The indices with the polytope's `summary` already computed (from
    /// [`Self::sum_polytopes`], whose `groups` give the per-group volumes).
    pub fn indices_of(
        &self,
        kind: PolytopeKind,
        groups: &[Zonotope],
        summary: PolytopeIndices,
    ) -> Indices {
        let group_volumes = self
            .groups
            .iter()
            .zip(groups)
            .map(|(g, z)| GroupVolume {
                name: g.name.clone(),
                kind: g.kind,
                volume: z.volume(),
            })
            .collect();
        let (yoshikawa, inv_condition) = self.conventional();
        Indices {
            polytope: kind,
            yoshikawa,
            inv_condition,
            summary,
            group_volumes,
        }
    }
}

/// A square group's forward Jacobian `J = A⁻¹` from its inverse Jacobian
/// `A` (`J_d`, `J_θ` of eq. 4.2–4.5); `Err(det)` when `A` is singular
/// relative to its row norms (`|det A| ≤ 1e-9 ∏ |a_r|`).
pub(crate) fn forward3(a: &Matrix3<f64>) -> Result<Matrix3<f64>, f64> {
    let det = a.determinant();
    let scale: f64 = (0..3).map(|r| a.row(r).norm()).product();
    if det.is_nan() || det.abs() <= 1e-9 * scale {
        return Err(det);
    }
    a.try_inverse().ok_or(det)
}

/// [`forward3`] for a square group of any size n (a task of n ≠ 3
/// coordinates): `Err(det)` when `|det A| ≤ 1e-9 ∏ |a_r|`.
pub(crate) fn forward_n(a: &DMatrix<f64>) -> Result<DMatrix<f64>, f64> {
    let n = a.nrows();
    let scale: f64 = (0..n).map(|r| a.row(r).norm()).product();
    // One factorisation for the test and the inverse.
    let lu = a.clone().lu();
    let det = lu.determinant();
    if det.is_nan() || det.abs() <= 1e-9 * scale {
        return Err(det);
    }
    lu.try_inverse().ok_or(det)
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
    fn the_ellipsoid_of_the_cartesian_robot_is_the_unit_circle() {
        // J = I, limits ±1: J_s = I, so A = U Σ is orthogonal with unit
        // semi-axes (the circle inscribed in the square M), centre 0.
        let e = cartesian().ellipsoid();
        assert_eq!(e.center, [0.0; 3]);
        let a = e.axes;
        let aat = a * a.transpose();
        for r in 0..3 {
            for c in 0..3 {
                let want = if r == c && r < 2 { 1.0 } else { 0.0 };
                assert_relative_eq!(aat[(r, c)], want, epsilon = 1e-12);
            }
        }
        // Limits [0, 2] on ẋ and [-3, 1] on ẏ: centre (1, -1), semi-axes 1 and 2.
        let mut m = cartesian();
        m.groups[0].limits = vec![
            Limit::new(0.0, 2.0).unwrap(),
            Limit::new(-3.0, 1.0).unwrap(),
        ];
        let e = m.ellipsoid();
        assert_relative_eq!(e.center[0], 1.0);
        assert_relative_eq!(e.center[1], -1.0);
        let aat = e.axes * e.axes.transpose();
        assert_relative_eq!(aat[(0, 0)], 1.0, epsilon = 1e-12);
        assert_relative_eq!(aat[(1, 1)], 4.0, epsilon = 1e-12);
        assert_relative_eq!(aat[(0, 1)], 0.0, epsilon = 1e-12);
        // A zero Jacobian: a point, no NaN.
        m.groups[0].jacobian = DMatrix::zeros(2, 2);
        let e = m.ellipsoid();
        assert!(e.axes.iter().all(|v| *v == 0.0));
    }

    /// The indices of a two-group model against values computed apart: a
    /// group's area is 4·|det J_g| (its zonotope is `J_g` times the unit
    /// box), the mixed polygon's is 4·Σ_{i<j} |g_i × g_j| over all the
    /// generators (the area of a planar zonotope), and Yoshikawa's `w` is
    /// √det(J_s J_sᵀ) of the stacked, limit-scaled Jacobian.
    #[test]
    fn the_indices_are_the_groups_and_their_sum_computed_apart() {
        let jb = DMatrix::from_row_slice(2, 2, &[0.3, -0.3, 0.3, 0.3]);
        let mut m = cartesian();
        m.groups.push(ActuatorGroup {
            name: "revolute".into(),
            kind: ActuatorKind::Revolute,
            jacobian: jb.clone(),
            inverse: jb.clone().try_inverse(),
            limits: vec![Limit::symmetric(0.5).unwrap(); 2],
        });
        let i = m.indices(PolytopeKind::Sum).unwrap();
        assert_relative_eq!(i.group_volumes[0].volume, 4.0, epsilon = 1e-12);
        // Half-widths 0.5: J_b · diag(0.5), |det| = 0.18 · 0.25.
        assert_relative_eq!(i.group_volumes[1].volume, 4.0 * 0.045, epsilon = 1e-12);
        let g = [[1.0, 0.0], [0.0, 1.0], [0.15, 0.15], [-0.15, 0.15]];
        let mut area = 0.0;
        for a in 0..4 {
            for b in a + 1..4 {
                let (u, v): ([f64; 2], [f64; 2]) = (g[a], g[b]);
                area += 4.0 * (u[0] * v[1] - u[1] * v[0]).abs();
            }
        }
        assert_relative_eq!(i.summary.volume, area, epsilon = 1e-12);
        let js: DMatrix<f64> =
            DMatrix::from_row_slice(2, 4, &[1.0, 0.0, 0.15, -0.15, 0.0, 1.0, 0.15, 0.15]);
        let w = (&js * js.transpose()).determinant().sqrt();
        assert_relative_eq!(i.yoshikawa, w, epsilon = 1e-12);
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
