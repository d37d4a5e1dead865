//! The 3-RPC translational parallel manipulator (paper sec. 4, Table 1).
//!
//! Frame: base in the plane z = 0, z up, metres. Limb i has its revolute
//! joint at `a_i = r_a (cos α_i, sin α_i, 0)` with the horizontal, tangential
//! axis `e_i = (−sin α_i, cos α_i, 0)` ("triangular" frame); the
//! cylindrical joint at the platform point `b_i = r_b (cos α_i, sin α_i, 0)`
//! slides along an axis parallel to `e_i`. For the platform position `p`,
//! `w_i = p + b_i − a_i`, the C-joint slide is `s_i = −e_i·w_i`, and the
//! leg `d_i d_i0 = w_i − (e_i·w_i) e_i` lies in limb i's vertical plane.

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

use nalgebra::{DMatrix, Matrix3};
use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::indices::{ActuatorGroup, ActuatorKind, PolytopeKind, TaskRow, VelocityModel};
use crate::interference::{Body, BodyScene, BodySize, MARGIN, Sizes, by_end, disc, link};
use crate::limits::Limit;
use crate::mechanism::{
    Actuator, Builtin, CoordKind, Design, Drawing, Kinematics, Measure, Mechanism, Role, Stroke,
    TaskCoord, design_field,
};
use crate::name::{Name, Shared};
use crate::polytope::{P3, Zonotope};
use crate::robots::KinematicsError;
use crate::vec3::{cross, dot};

/// The 3-RPC's workspace (docs/MODEL.md, *Mechanisms*: a 0.15 m square
/// around the axis, z ∈ [0.4, 0.6] m), its GMI's and atlas's default.
pub const WORKSPACE: Workspace = Workspace {
    min: crate::pose::Pose::of([-0.075, -0.075, 0.4]),
    max: crate::pose::Pose::of([0.075, 0.075, 0.6]),
};

/// Geometry of the 3-RPC (defaults: paper sec. 4.1, docs/MODEL.md, *Mechanisms*).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Rpc3Geometry {
    /// Base radius `r_a`, m.
    pub r_a: f64,
    /// Platform radius `r_b`, m.
    pub r_b: f64,
    /// Limb angles `α_i`, rad.
    pub alpha: [f64; 3],
    /// Shortest leg length `d_min`, m.
    pub leg_min: f64,
    /// Longest leg length `d_max`, m (stroke `d_max − d_min`).
    pub leg_max: f64,
}

impl Default for Rpc3Geometry {
    fn default() -> Self {
        Self {
            r_a: 0.5,
            r_b: 0.2,
            alpha: [0.0, 2.0 * PI / 3.0, 4.0 * PI / 3.0],
            leg_min: 0.4,
            leg_max: 0.8,
        }
    }
}

impl Rpc3Geometry {
    /// The parameters a design study may set by name (`--geometry`,
    /// `atlas --vary`), in m: base radius `r_a`, platform radius `r_b`, and
    /// the leg length limits `leg_min`, `leg_max`.
    pub const PARAMS: [&'static str; 4] = ["r_a", "r_b", "leg_min", "leg_max"];

    /// The value of parameter `name` (one of [`Self::PARAMS`]).
    pub fn get(&self, name: &str) -> Option<f64> {
        match name {
            "r_a" => Some(self.r_a),
            "r_b" => Some(self.r_b),
            "leg_min" => Some(self.leg_min),
            "leg_max" => Some(self.leg_max),
            _ => None,
        }
    }

    /// Set parameter `name` (one of [`Self::PARAMS`]) to `value`. The
    /// geometry as a whole is checked by [`Rpc3::new`].
    ///
    /// # Errors
    /// An unknown name, in words with the known ones.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), InputError> {
        let slot = match name {
            "r_a" => &mut self.r_a,
            "r_b" => &mut self.r_b,
            "leg_min" => &mut self.leg_min,
            "leg_max" => &mut self.leg_max,
            _ => {
                return Err(InputError::UnknownParameter {
                    name: name.chars().take(40).collect(),
                    known: Name::new("r_a, r_b, leg_min, leg_max"),
                });
            }
        };
        *slot = value;
        Ok(())
    }
}

/// Which joints are actuated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Actuation {
    /// The three prismatic leg joints (3-RPC), speeds `ḋ_i` in m/s.
    Prismatic,
    /// The three revolute base joints (3-RPC), speeds `θ̇_i` in rad/s.
    Revolute,
    /// All six (redundant): prismatic first, then revolute. The default.
    #[default]
    Mixed,
}

impl Actuation {
    /// All variants, for menus and tables.
    pub const ALL: [Self; 3] = [Self::Prismatic, Self::Revolute, Self::Mixed];

    /// Number of actuators.
    pub fn count(self) -> usize {
        match self {
            Self::Mixed => 6,
            _ => 3,
        }
    }

    /// One limit per actuator, or an error that says how many.
    ///
    /// # Errors
    /// [`InputError::WrongLength`].
    pub fn check_limits(self, limits: &[Limit]) -> Result<(), InputError> {
        if limits.len() == self.count() {
            return Ok(());
        }
        Err(InputError::WrongLength {
            what: "limits",
            expected: self.count(),
            got: limits.len(),
        })
    }

    /// Default limits (sec. 4.1): 0.25 m/s prismatic, 0.5 rad/s revolute.
    pub fn default_limits(self) -> Vec<Limit> {
        let p = Limit {
            min: -0.25,
            max: 0.25,
        };
        let r = Limit {
            min: -0.5,
            max: 0.5,
        };
        match self {
            Self::Prismatic => vec![p; 3],
            Self::Revolute => vec![r; 3],
            Self::Mixed => vec![p, p, p, r, r, r],
        }
    }
}

impl FromStr for Actuation {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "prismatic" => Ok(Self::Prismatic),
            "revolute" => Ok(Self::Revolute),
            "mixed" => Ok(Self::Mixed),
            _ => Err(format!(
                "unknown actuation '{s}' (expected prismatic, revolute or mixed)"
            )),
        }
    }
}

impl fmt::Display for Actuation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Prismatic => "prismatic",
            Self::Revolute => "revolute",
            Self::Mixed => "mixed",
        })
    }
}

/// The state of one limb at a platform position.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Leg {
    /// Revolute joint centre `a_i`, m.
    pub base: P3,
    /// Revolute (and cylindrical) joint axis `e_i`, unit.
    pub axis: P3,
    /// Platform attachment point `p + b_i`, m.
    pub platform_point: P3,
    /// End of the leg `a_i + d_i d_i0`, where it enters the C joint, m.
    pub leg_end: P3,
    /// Leg length `d_i`, m.
    pub length: f64,
    /// Leg unit vector `d_i0`.
    pub direction: P3,
    /// C-joint slide `s_i` along `e_i`, m.
    pub slide: f64,
    /// The limb's outward radial direction `u_i = (cos α_i, sin α_i, 0)`.
    pub radial: P3,
}

impl Leg {
    /// Revolute joint angle `θ_i`, rad: the leg's elevation from the base
    /// plane, measured about `e_i` from the inward horizontal `−u_i`.
    /// Computed when asked (an `atan2`), since the velocity model and the
    /// bodies do not need it.
    pub fn angle(&self) -> f64 {
        self.direction[2].atan2(-dot(self.direction, self.radial))
    }
}

pub use crate::mechanism::Workspace;

/// The 3-RPC manipulator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "Rpc3Fields", into = "Rpc3Fields")]
pub struct Rpc3 {
    geometry: Rpc3Geometry,
    /// `(sin α_i, cos α_i)` per limb, computed once with the geometry
    /// rather than at every pose.
    frames: [(f64, f64); 3],
}

/// The 3-RPC as it is serialised: its geometry.
#[derive(Serialize, Deserialize)]
struct Rpc3Fields {
    geometry: Rpc3Geometry,
}

impl From<Rpc3Fields> for Rpc3 {
    fn from(f: Rpc3Fields) -> Self {
        Self::with_frames(f.geometry)
    }
}

impl From<Rpc3> for Rpc3Fields {
    fn from(r: Rpc3) -> Self {
        Self {
            geometry: r.geometry,
        }
    }
}

impl Default for Rpc3 {
    fn default() -> Self {
        Self::with_frames(Rpc3Geometry::default())
    }
}

impl Rpc3 {
    /// A manipulator, checked: `0 < r_a ≤ 1e3` m, `0 ≤ r_b ≤ 1e3` m,
    /// `0 ≤ d_min < d_max ≤ 1e3` m, angles within ±1e3 rad.
    pub fn new(geometry: Rpc3Geometry) -> Result<Self, InputError> {
        use crate::error::{check_angle, check_length};
        let g = &geometry;
        check_length("base radius r_a", g.r_a, false)?;
        check_length("platform radius r_b", g.r_b, true)?;
        check_length("leg_min", g.leg_min, true)?;
        check_length("leg_max", g.leg_max, true)?;
        for &a in &g.alpha {
            check_angle("alpha", a)?;
        }
        if g.leg_min >= g.leg_max {
            return Err(InputError::OutOfRange {
                what: "leg_min",
                value: g.leg_min,
                range: "leg_min < leg_max (the leg's stroke)",
            });
        }
        Ok(Self::with_frames(geometry))
    }

    /// The geometry with its limbs' frames, unchecked.
    fn with_frames(geometry: Rpc3Geometry) -> Self {
        let frames = geometry.alpha.map(f64::sin_cos);
        Self { geometry, frames }
    }

    /// The geometry.
    pub fn geometry(&self) -> &Rpc3Geometry {
        &self.geometry
    }

    /// Limb states at platform position `p` (m), without limit checks —
    /// for drawing a pose that is out of reach. Legs of zero length get a
    /// vertical direction.
    pub fn legs(&self, p: P3) -> [Leg; 3] {
        let g = &self.geometry;
        std::array::from_fn(|i| {
            let (s, c) = self.frames[i];
            let u = [c, s, 0.0];
            let e = [-s, c, 0.0];
            let base = [g.r_a * c, g.r_a * s, 0.0];
            let platform_point = [p[0] + g.r_b * c, p[1] + g.r_b * s, p[2]];
            let w = [
                platform_point[0] - base[0],
                platform_point[1] - base[1],
                platform_point[2] - base[2],
            ];
            let ew = dot(e, w);
            let leg = [w[0] - ew * e[0], w[1] - ew * e[1], w[2] - ew * e[2]];
            let length = dot(leg, leg).sqrt();
            let direction = if length > 0.0 {
                [leg[0] / length, leg[1] / length, leg[2] / length]
            } else {
                [0.0, 0.0, 1.0]
            };
            Leg {
                base,
                axis: e,
                platform_point,
                leg_end: [base[0] + leg[0], base[1] + leg[1], base[2] + leg[2]],
                length,
                direction,
                slide: -ew,
                radial: u,
            }
        })
    }

    /// Inverse kinematics: the limbs at `p`, checked against the leg-length
    /// limits.
    ///
    /// # Errors
    /// A non-finite coordinate, or [`KinematicsError::OutOfReach`] naming the
    /// first leg outside `[d_min, d_max]`.
    pub fn inverse_kinematics(&self, p: P3) -> Result<[Leg; 3], KinematicsError> {
        crate::error::check_pose(&p, 3)?;
        let legs = self.legs(p);
        let g = &self.geometry;
        for (i, l) in legs.iter().enumerate() {
            if l.length < g.leg_min || l.length > g.leg_max {
                return Err(KinematicsError::OutOfReach {
                    joint: format!("leg {}", i + 1),
                    length: l.length,
                    min: g.leg_min,
                    max: g.leg_max,
                });
            }
        }
        Ok(legs)
    }

    /// Inverse Jacobians `(A_d, A_θ)`: `ḋ = A_d ṗ` with rows `d_i0ᵀ`, and
    /// `θ̇ = A_θ ṗ` with rows `(e_i × d_i0)ᵀ / d_i` (eq. 4.2–4.3).
    pub fn inverse_jacobians(
        &self,
        p: P3,
    ) -> Result<(Matrix3<f64>, Matrix3<f64>), KinematicsError> {
        let legs = self.inverse_kinematics(p)?;
        Ok(Self::jacobians_of(&legs))
    }

    /// `(A_d, A_θ)` of limbs already solved ([`Self::inverse_kinematics`]).
    pub fn jacobians_of(legs: &[Leg; 3]) -> (Matrix3<f64>, Matrix3<f64>) {
        let mut ad = Matrix3::zeros();
        let mut at = Matrix3::zeros();
        for (i, l) in legs.iter().enumerate() {
            let r = cross(l.axis, l.direction);
            for c in 0..3 {
                ad[(i, c)] = l.direction[c];
                at[(i, c)] = r[c] / l.length;
            }
        }
        (ad, at)
    }

    /// The velocity model at `p` for an actuation variant: one group per
    /// actuator type, forward and inverse Jacobians, the given limits
    /// (prismatic first). Task rows `(ẋ, ẏ, ż)` in m/s.
    ///
    /// # Errors
    /// Out of reach, a wrong number of limits, or
    /// [`KinematicsError::Singular`] when a used group cannot control the
    /// platform.
    pub fn velocity_model(
        &self,
        p: P3,
        actuation: Actuation,
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        actuation.check_limits(limits)?;
        let legs = self.inverse_kinematics(p)?;
        Self::velocity_model_of(&legs, actuation, limits)
    }

    /// [`Self::velocity_model`] of legs solved at a pose (the one
    /// evaluation's: its legs solved once).
    ///
    /// # Errors
    /// Wrong limits, or a singular group.
    pub fn velocity_model_of(
        legs: &[Leg; 3],
        actuation: Actuation,
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        actuation.check_limits(limits)?;
        let (ad, at) = Self::jacobians_of(legs);
        let group = |name: &'static str, kind, a: &Matrix3<f64>, lim: &[Limit]| {
            let j = crate::indices::forward3(a).map_err(|det| KinematicsError::Singular {
                group: Name::new(name),
                det,
            })?;
            Ok::<_, KinematicsError>(ActuatorGroup {
                name: name.to_owned(),
                kind,
                jacobian: DMatrix::from_iterator(3, 3, j.iter().copied()),
                inverse: Some(DMatrix::from_iterator(3, 3, a.iter().copied())),
                limits: lim.to_vec(),
            })
        };
        let groups = match actuation {
            Actuation::Prismatic => vec![group("prismatic", ActuatorKind::Prismatic, &ad, limits)?],
            Actuation::Revolute => vec![group("revolute", ActuatorKind::Revolute, &at, limits)?],
            Actuation::Mixed => vec![
                group("prismatic", ActuatorKind::Prismatic, &ad, &limits[..3])?,
                group("revolute", ActuatorKind::Revolute, &at, &limits[3..])?,
            ],
        };
        let rows = ["ẋ", "ẏ", "ż"].map(|n| TaskRow::new(n, "m/s")).to_vec();
        Ok(VelocityModel::new(rows, groups)?)
    }

    /// The mixed polytope `M = Z_d ⊕ Z_θ` at `p` (eq. 3.4–3.5) straight from
    /// the groups' 3×3 Jacobians, without building the [`VelocityModel`]
    /// (its names, matrices and checks on the heap): the per-pose path of
    /// `gmi` and the atlas. The same zonotope as
    /// `velocity_model(p, actuation, limits)?.mixed_polytope()`, to the last
    /// bit (the same operations in the same order; tested), and the same
    /// errors where that one fails.
    ///
    /// # Errors
    /// As [`Self::velocity_model`].
    pub fn mixed_zonotope(
        &self,
        p: P3,
        actuation: Actuation,
        limits: &[Limit],
    ) -> Result<Zonotope, KinematicsError> {
        let legs = self.inverse_kinematics(p)?;
        Self::mixed_zonotope_of(&legs, actuation, limits)
    }

    /// [`Self::mixed_zonotope`] of limbs already solved.
    ///
    /// # Errors
    /// As [`Self::mixed_zonotope`], but for the reach.
    // Inlined: see `mechanism::polytope` (a returned zonotope is a copy).
    #[inline(always)]
    pub fn mixed_zonotope_of(
        legs: &[Leg; 3],
        actuation: Actuation,
        limits: &[Limit],
    ) -> Result<Zonotope, KinematicsError> {
        use crate::polytope::{add, scale};
        actuation.check_limits(limits)?;
        let (ad, at) = Self::jacobians_of(legs);
        type Group<'a> = Option<(&'static str, &'a Matrix3<f64>, &'a [Limit])>;
        let mut groups: [Group<'_>; 2] = [None, None];
        match actuation {
            Actuation::Prismatic => groups[0] = Some(("prismatic", &ad, limits)),
            Actuation::Revolute => groups[0] = Some(("revolute", &at, limits)),
            Actuation::Mixed => {
                groups[0] = Some(("prismatic", &ad, &limits[..3]));
                groups[1] = Some(("revolute", &at, &limits[3..]));
            }
        }
        // The Jacobians first (a singular group fails before any polytope,
        // as in `velocity_model`), then each group's zonotope
        // (`Zonotope::from_jacobian`) and their sum from the origin.
        let mut jacobians: [Option<(Matrix3<f64>, &[Limit])>; 2] = [None, None];
        for (slot, g) in jacobians.iter_mut().zip(groups) {
            if let Some((name, a, lim)) = g {
                let j = crate::indices::forward3(a).map_err(|det| KinematicsError::Singular {
                    group: Name::new(name),
                    det,
                })?;
                *slot = Some((j, lim));
            }
        }
        let mut center = [0.0; 3];
        let mut generators = crate::polytope::Generators::with_capacity(limits.len());
        for (j, lim) in jacobians.into_iter().flatten() {
            let mut c = [0.0; 3];
            for (k, l) in lim.iter().enumerate() {
                l.validate().map_err(crate::polytope::PolytopeError::from)?;
                let col = [j[(0, k)], j[(1, k)], j[(2, k)]];
                if let Some(&v) = col.iter().find(|v| !v.is_finite()) {
                    return Err(crate::polytope::PolytopeError::from(InputError::NonFinite {
                        what: "Jacobian entry",
                        value: v,
                    })
                    .into());
                }
                c = add(c, scale(col, l.mid()));
                generators.push(scale(col, l.half_width()));
            }
            center = add(center, c);
        }
        Ok(Zonotope::new(3, center, generators)?)
    }

    /// All indices at `p` (the mechanism's [`Mechanism::indices`] without
    /// bodies; for this file's tests).
    #[cfg(test)]
    fn indices(
        &self,
        p: P3,
        actuation: Actuation,
        limits: &[Limit],
        kind: PolytopeKind,
    ) -> Result<crate::indices::Indices, KinematicsError> {
        let model = self.velocity_model(p, actuation, limits)?;
        Ok(model.indices(kind)?)
    }
}

static LEG: [Name; 3] = [Name::new("leg 1"), Name::new("leg 2"), Name::new("leg 3")];

/// The pairs checked: 0–2 legs, 3–5 legs without the platform joint, 6–8
/// legs without the base joint, 9 platform, 10 base.
pub(crate) const PAIRS: [(u8, u8); 10] = [
    (0, 1),
    (0, 2),
    (1, 2),
    (3, 9),
    (4, 9),
    (5, 9),
    (6, 10),
    (7, 10),
    (8, 10),
    (9, 10),
];

/// The 3-RPC's bodies at platform position `p` (drawn as it stands, also
/// out of reach): three legs from the revolute joints to the C joints,
/// the platform plate (radius `r_b`) and the base plate (radius `r_a`).
/// Pairs checked ([`PAIRS`]): leg–leg, leg–platform, leg–base,
/// platform–base.
fn body_scene(robot: &Rpc3, p: P3, sizes: &Sizes) -> BodyScene {
    body_scene_of(robot, &robot.legs(p), p, sizes)
}

/// [`body_scene`] of limbs already solved at `p`.
fn body_scene_of(robot: &Rpc3, legs: &[Leg; 3], p: P3, sizes: &Sizes) -> BodyScene {
    BodyScene {
        // One allocation.
        bodies: Vec::from(bodies_of(robot, legs, p, sizes)),
        pairs: Shared::new(&PAIRS),
        drawn: 3,
    }
}

/// The bodies of [`body_scene_of`], on the stack: nine link bodies (each
/// leg whole, then without its platform end, then without its base end),
/// the platform and the base.
#[cfg_attr(not(target_arch = "wasm32"), inline(always))]
fn bodies_of(robot: &Rpc3, legs: &[Leg; 3], p: P3, sizes: &Sizes) -> [Body; 11] {
    let g = robot.geometry();
    let link = |i: usize| {
        link(
            &LEG[i],
            legs[i].base,
            legs[i].leg_end,
            sizes[LEG_RADIUS],
            sizes[JOINT_LENGTH],
        )
    };
    let [l0, l1, l2, l3, l4, l5, l6, l7, l8] = by_end([link(0), link(1), link(2)]);
    let up = [0.0, 0.0, 1.0];
    [
        l0,
        l1,
        l2,
        l3,
        l4,
        l5,
        l6,
        l7,
        l8,
        disc(
            Name::new("platform"),
            p,
            up,
            g.r_b,
            0.5 * sizes[PLATFORM_THICKNESS],
        ),
        disc(
            Name::new("base"),
            [0.0; 3],
            up,
            g.r_a,
            0.5 * sizes[BASE_THICKNESS],
        ),
    ]
}

/// The 3-RPC as a [`Mechanism`]: the manipulator and its actuated joints.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rpc3Mechanism {
    /// The manipulator.
    pub robot: Rpc3,
    /// Its actuated joints.
    pub actuation: Actuation,
}

impl Rpc3Mechanism {
    /// The 3-RPC with `geometry`, checked, and `actuation`.
    ///
    /// # Errors
    /// As [`Rpc3::new`].
    pub fn new(geometry: Rpc3Geometry, actuation: Actuation) -> Result<Self, InputError> {
        Ok(Self {
            robot: Rpc3::new(geometry)?,
            actuation,
        })
    }

    /// The geometry with parameters set by name (not checked as a whole).
    fn geometry_with(&self, values: &[(&str, f64)]) -> Result<Rpc3Geometry, InputError> {
        let mut g = self.robot.geometry.clone();
        for &(name, v) in values {
            g.set(name, v)?;
        }
        Ok(g)
    }

    fn from_design(v: &serde_json::Value) -> Result<Box<dyn Mechanism>, InputError> {
        Ok(Box::new(Self::new(
            design_field(v, "geometry")?,
            design_field(v, "actuation")?,
        )?))
    }
}

/// The registry's entry ([`crate::robots::BUILTINS`]).
pub const BUILTIN: Builtin = Builtin {
    id: "rpc3",
    default: || Box::new(Rpc3Mechanism::default()),
    from_design: Rpc3Mechanism::from_design,
};

static TASK: [TaskCoord; 3] = [
    TaskCoord {
        name: Name::new("x"),
        unit: Name::new("m"),
        kind: CoordKind::Axial,
        range: (-0.15, 0.15),
    },
    TaskCoord {
        name: Name::new("y"),
        unit: Name::new("m"),
        kind: CoordKind::Axial,
        range: (-0.15, 0.15),
    },
    TaskCoord {
        name: Name::new("z"),
        unit: Name::new("m"),
        kind: CoordKind::Axial,
        range: (0.3, 0.8),
    },
];

/// The body sizes its bodies use (`Mechanism::body_sizes`), m; the
/// defaults leave the paper's workspace free of interference (tested), so
/// that the paper's GMI values (Table 2) are unchanged.
pub static BODY_SIZES: [BodySize; 5] = [
    BodySize::new("leg_radius", 0.015, "radius of a leg"),
    BodySize::new(
        "base_thickness",
        0.01,
        "thickness of the base plate (a disc of radius r_a on the base joints' plane)",
    ),
    BodySize::new(
        "platform_thickness",
        0.01,
        "thickness of the platform plate (a disc of radius r_b on the platform joints' plane)",
    ),
    BodySize::new(
        "joint_length",
        0.05,
        "length of a leg at a joint that belongs to the joint (not checked against its plate)",
    ),
    MARGIN,
];
/// Indices into [`BODY_SIZES`] (and the [`Sizes`] resolved from it).
const LEG_RADIUS: usize = 0;
const BASE_THICKNESS: usize = 1;
const PLATFORM_THICKNESS: usize = 2;
const JOINT_LENGTH: usize = 3;

/// [`Rpc3Geometry::PARAMS`] as names (`Mechanism::params`).
static PARAM_NAMES: [Name; 4] = crate::names!(Rpc3Geometry::PARAMS; 0, 1, 2, 3);

impl Kinematics for Rpc3Mechanism {
    type Solved = [Leg; 3];
    type Data = ();
    fn solve(&self, _: &mut (), pose: &[f64]) -> Result<[Leg; 3], KinematicsError> {
        // The values are checked by the closed form's own entry.
        let pose = crate::pose::three_of(pose)?;
        self.robot.inverse_kinematics(pose)
    }
    fn scene(
        &self,
        _: &mut (),
        legs: &[Leg; 3],
        pose: &[f64],
        sizes: &Sizes,
    ) -> Result<BodyScene, KinematicsError> {
        let pose = crate::pose::three(pose);
        Ok(body_scene_of(&self.robot, legs, pose, sizes))
    }
    // The bodies on the stack: no allocation per pose (the GMI's check).
    // Not in the browser's build, whose size has a budget: there the
    // check is the scene's (the default), the same classification.
    #[cfg(not(target_arch = "wasm32"))]
    #[inline(always)]
    fn check_bodies(
        &self,
        _: &mut (),
        legs: &[Leg; 3],
        pose: &[f64],
        sizes: &Sizes,
    ) -> Result<(), KinematicsError> {
        let pose = crate::pose::three(pose);
        let bodies = bodies_of(&self.robot, legs, pose, sizes);
        crate::mechanism::check_bodies_of(&bodies, &PAIRS, sizes.margin)
    }
    // Inlined: see `mechanism::polytope` (a returned zonotope is a copy).
    #[inline(always)]
    fn mixed(
        &self,
        _: &mut (),
        legs: &[Leg; 3],
        _: &[f64],
        limits: &[Limit],
    ) -> Result<Zonotope, KinematicsError> {
        Rpc3::mixed_zonotope_of(legs, self.actuation, limits)
    }
    fn model(
        &self,
        _: &mut (),
        legs: &[Leg; 3],
        _: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        Rpc3::velocity_model_of(legs, self.actuation, limits)
    }
}

impl Mechanism for Rpc3Mechanism {
    fn variants(&self) -> &'static [crate::mechanism::Variant] {
        &[crate::mechanism::Variant {
            name: "actuation",
            values: &["prismatic", "revolute", "mixed"],
        }]
    }
    fn id(&self) -> &str {
        "rpc3"
    }
    fn title(&self) -> &str {
        "3-RPC"
    }
    fn task(&self) -> &[TaskCoord] {
        &TASK
    }
    fn volume_unit(&self) -> &str {
        "(m/s)^3"
    }
    fn workspace(&self) -> Workspace {
        WORKSPACE
    }
    fn params(&self) -> &[Name] {
        &PARAM_NAMES
    }
    fn param_spec(&self, name: &str) -> Option<crate::mechanism::ParamSpec> {
        let label = match name {
            "r_a" => "base radius r_a",
            "r_b" => "platform radius r_b",
            "leg_min" => "leg min",
            "leg_max" => "leg max",
            _ => return None,
        };
        Some(crate::mechanism::ParamSpec::new(
            label,
            "m",
            crate::mechanism::ParamKind::Length,
        ))
    }
    fn param(&self, name: &str) -> Option<f64> {
        self.robot.geometry.get(name)
    }
    fn with_params(&self, values: &[(&str, f64)]) -> Result<Box<dyn Mechanism>, InputError> {
        Ok(Box::new(Self::new(
            self.geometry_with(values)?,
            self.actuation,
        )?))
    }
    fn design_with(&self, values: &[(&str, f64)]) -> Result<Design, InputError> {
        let g = self.geometry_with(values)?;
        Ok(Design {
            id: self.id().into(),
            value: serde_json::json!({ "geometry": g, "actuation": self.actuation, }),
        })
    }
    fn design(&self) -> Design {
        Design {
            id: "rpc3".into(),
            value: serde_json::json!({
                "geometry": &self.robot.geometry,
                "actuation": self.actuation,
            }),
        }
    }
    fn actuators(&self) -> Vec<Actuator> {
        let limits = self.actuation.default_limits();
        let p = (0..3).map(|i| (format!("ḋ{}", i + 1), "prismatic", ActuatorKind::Prismatic));
        let r = (0..3).map(|i| (format!("θ̇{}", i + 1), "revolute", ActuatorKind::Revolute));
        let names: Vec<_> = match self.actuation {
            Actuation::Prismatic => p.collect(),
            Actuation::Revolute => r.collect(),
            Actuation::Mixed => p.chain(r).collect(),
        };
        names
            .into_iter()
            .zip(limits)
            .map(|((name, group, kind), limit)| Actuator {
                name,
                group: Name::new(group),
                kind,
                limit,
            })
            .collect()
    }
    fn body_sizes(&self) -> &[BodySize] {
        &BODY_SIZES
    }
    fn joints(&self, pose: &[f64]) -> Vec<f64> {
        let pose = crate::pose::three(pose);
        let legs = self.robot.legs(pose);
        let (d, t) = (legs.map(|l| l.length), legs.map(|l| l.angle()));
        match self.actuation {
            Actuation::Prismatic => d.to_vec(),
            Actuation::Revolute => t.to_vec(),
            Actuation::Mixed => d.into_iter().chain(t).collect(),
        }
    }
    fn velocity_model(
        &self,
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        let pose = crate::pose::three(pose);
        self.robot.velocity_model(pose, self.actuation, limits)
    }
    fn bodies(&self, pose: &[f64], sizes: &Sizes) -> BodyScene {
        let pose = crate::pose::three(pose);
        body_scene(&self.robot, pose, sizes)
    }
    fn drawing(&self, p: &[f64], bodies: &Sizes) -> Drawing {
        let p = crate::pose::three(p);
        let mut d = Drawing::default();
        if p.iter().any(|v| !v.is_finite()) {
            return d;
        }
        let g = self.robot.geometry();
        let legs = self.robot.legs(p);
        let prismatic = matches!(self.actuation, Actuation::Prismatic | Actuation::Mixed);
        let revolute = matches!(self.actuation, Actuation::Revolute | Actuation::Mixed);
        let base: Vec<P3> = legs
            .iter()
            .map(|l| [l.base[0], l.base[1], -0.004])
            .collect();
        d.plate(base, Role::Plate);
        for l in &legs {
            let bad = l.length < g.leg_min || l.length > g.leg_max;
            d.faults.push(bad);
            // Revolute joint at a_i with its axis e_i (group colour when actuated).
            let rev = if revolute {
                Role::Group(usize::from(prismatic))
            } else {
                Role::Link
            };
            d.sphere(l.base, 0.022, rev);
            let e = l.axis;
            let h = 0.06;
            d.cylinder(
                [
                    l.base[0] - h * e[0],
                    l.base[1] - h * e[1],
                    l.base[2] - h * e[2],
                ],
                [
                    l.base[0] + h * e[0],
                    l.base[1] + h * e[1],
                    l.base[2] + h * e[2],
                ],
                0.008,
                rev,
            );
            // The prismatic leg a_i → leg end (group colour when actuated).
            let leg = if bad {
                Role::Fault
            } else if prismatic {
                Role::Group(0)
            } else {
                Role::Link
            };
            // Drawn at the size the interference check uses.
            #[allow(clippy::cast_possible_truncation)]
            d.cylinder(l.base, l.leg_end, bodies[LEG_RADIUS].max(0.004) as f32, leg);
            // The cylindrical joint: a slide along e_i to the platform point.
            d.sphere(l.leg_end, 0.016, Role::Link);
            d.cylinder(l.leg_end, l.platform_point, 0.006, Role::Link);
        }
        d.plate(legs.iter().map(|l| l.platform_point).collect(), Role::Plate);
        d.strokes.push(Stroke::Axes {
            origin: p,
            length: 0.08,
        });
        d
    }
    fn evaluate(
        &self,
        _: &mut crate::mechanism::Data,
        pose: &[f64],
        m: &Measure<'_>,
        want: crate::mechanism::Want<'_>,
    ) -> Result<crate::mechanism::Evaluated, KinematicsError> {
        // A closed form: its workspace is `()`, nothing to look up.
        crate::mechanism::evaluate(self, &mut (), pose, m, want)
    }
    fn cost(&self, polytope: PolytopeKind) -> crate::mechanism::Cost {
        // Closed-form legs and their capsules: the polytope is most of a
        // pose (0.46–0.52 µs for the mixed sum polytope, measured).
        crate::mechanism::Cost {
            pose_ns: 150.0 + crate::mechanism::Cost::polytope_ns(self.actuators().len(), polytope),
            build_ns: 1000.0,
        }
    }
}

/// The global manipulability index of the 3-RPC (paper Table 2), in the
/// paper's model (joint limits only): [`crate::analysis::gmi`] of an
/// [`Rpc3Mechanism`].
///
/// # Errors
/// A wrong number of limits, a bad grid, or nothing reachable.
pub fn gmi(
    robot: &Rpc3,
    actuation: Actuation,
    limits: &[Limit],
    kind: PolytopeKind,
    workspace: Workspace,
    grid: [usize; 3],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<crate::analysis::Gmi, crate::analysis::AnalysisError> {
    let m = Rpc3Mechanism {
        robot: robot.clone(),
        actuation,
    };
    let measure = Measure::new(&m, limits, kind, None)?;
    crate::analysis::gmi(&m, &measure, workspace, &grid, progress)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn robot() -> Rpc3 {
        Rpc3::default()
    }

    /// The fast per-pose path is the velocity model's mixed polytope to
    /// the last bit, and fails where it fails, with the same kind of error.
    #[test]
    fn the_mixed_zonotope_is_the_models_bit_for_bit() {
        let r = robot();
        let mut seed = 11u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut reached = 0;
        for _ in 0..400 {
            let p = [0.4 * next() - 0.2, 0.4 * next() - 0.2, 0.2 + 0.8 * next()];
            for act in Actuation::ALL {
                let mut limits = act.default_limits();
                limits[0] = Limit::new(-0.1, 0.3).unwrap();
                let fast = r.mixed_zonotope(p, act, &limits);
                let model = r
                    .velocity_model(p, act, &limits)
                    .and_then(|m| Ok(m.mixed_polytope()?));
                match (fast, model) {
                    (Ok(a), Ok(b)) => {
                        assert_eq!(a, b, "{p:?} {act}");
                        assert_eq!(a.volume().to_bits(), b.volume().to_bits());
                        reached += 1;
                    }
                    (Err(a), Err(b)) => assert_eq!(
                        std::mem::discriminant(&a),
                        std::mem::discriminant(&b),
                        "{a} / {b}"
                    ),
                    (a, b) => panic!("{p:?} {act}: {a:?} against {b:?}"),
                }
            }
        }
        assert!(reached > 200, "{reached}");
        assert!(
            r.mixed_zonotope([0.0, 0.0, 0.5], Actuation::Mixed, &[])
                .is_err()
        );
    }

    #[test]
    fn on_axis_legs_are_symmetric() {
        let legs = robot().inverse_kinematics([0.0, 0.0, 0.4]).unwrap();
        for l in &legs {
            assert_relative_eq!(l.length, 0.5, epsilon = 1e-15);
            assert_relative_eq!(l.slide, 0.0, epsilon = 1e-15);
            assert_relative_eq!(l.angle(), 0.8f64.atan2(0.6), epsilon = 1e-15);
            // The leg ends at the platform point when the slide is zero.
            for c in 0..3 {
                assert_relative_eq!(l.leg_end[c], l.platform_point[c], epsilon = 1e-15);
            }
        }
    }

    #[test]
    fn closure_equation_holds_off_axis() {
        // p = a_i + d_i d_i0 − b_i − s_i e_i (eq. 4.1).
        let p = [0.06, -0.05, 0.47];
        let g = Rpc3Geometry::default();
        for (i, l) in robot().inverse_kinematics(p).unwrap().iter().enumerate() {
            let (s, c) = g.alpha[i].sin_cos();
            for k in 0..3 {
                let b = [g.r_b * c, g.r_b * s, 0.0][k];
                let q = l.base[k] + l.length * l.direction[k] - b - l.slide * l.axis[k];
                assert_relative_eq!(q, p[k], epsilon = 1e-14);
            }
        }
    }

    #[test]
    fn jacobians_match_finite_differences() {
        let r = robot();
        let h = 1e-6;
        for p in [[0.0, 0.0, 0.5], [0.07, -0.03, 0.42], [-0.05, 0.06, 0.58]] {
            let (ad, at) = r.inverse_jacobians(p).unwrap();
            for c in 0..3 {
                let mut pp = p;
                let mut pm = p;
                pp[c] += h;
                pm[c] -= h;
                let (lp, lm) = (r.legs(pp), r.legs(pm));
                for i in 0..3 {
                    let dd = (lp[i].length - lm[i].length) / (2.0 * h);
                    let dt = (lp[i].angle() - lm[i].angle()) / (2.0 * h);
                    assert_relative_eq!(ad[(i, c)], dd, epsilon = 1e-8);
                    assert_relative_eq!(at[(i, c)], dt, epsilon = 1e-8);
                }
            }
            // Forward Jacobians invert them.
            let m = r
                .velocity_model(p, Actuation::Mixed, &Actuation::Mixed.default_limits())
                .unwrap();
            let jd = &m.groups[0].jacobian;
            let prod = DMatrix::from_iterator(3, 3, ad.iter().copied()) * jd;
            assert_relative_eq!(prod, DMatrix::identity(3, 3), epsilon = 1e-12);
        }
    }

    #[test]
    fn out_of_reach_and_bad_input() {
        let r = robot();
        let e = r.inverse_kinematics([0.0, 0.0, 0.9]).unwrap_err();
        assert!(matches!(e, KinematicsError::OutOfReach { .. }), "{e}");
        assert!(e.to_string().contains("leg 1"), "{e}");
        assert!(r.inverse_kinematics([f64::NAN, 0.0, 0.5]).is_err());
        assert!(
            r.velocity_model([0.0, 0.0, 0.5], Actuation::Mixed, &[])
                .is_err()
        );
        let g = Rpc3Geometry {
            leg_min: 0.9,
            ..Rpc3Geometry::default()
        };
        assert!(Rpc3::new(g).is_err());
    }

    #[test]
    fn singular_group_is_an_error_not_nan() {
        // Legs horizontal (z = 0) at leg length 0.3 (limits relaxed): every
        // d_i0 is horizontal, A_d has rank 2.
        let r = Rpc3::new(Rpc3Geometry {
            leg_min: 0.0,
            ..Rpc3Geometry::default()
        })
        .unwrap();
        let e = r
            .indices(
                [0.0, 0.0, 0.0],
                Actuation::Prismatic,
                &Actuation::Prismatic.default_limits(),
                PolytopeKind::Sum,
            )
            .unwrap_err();
        assert!(
            matches!(
                e,
                KinematicsError::Singular { ref group, .. } if *group == "prismatic"
            ),
            "{e}"
        );
    }

    #[test]
    fn mixed_beats_each_group() {
        let r = robot();
        let p = [0.02, 0.01, 0.5];
        let i = r
            .indices(
                p,
                Actuation::Mixed,
                &Actuation::Mixed.default_limits(),
                PolytopeKind::Sum,
            )
            .unwrap();
        let vp = r
            .indices(
                p,
                Actuation::Prismatic,
                &Actuation::Prismatic.default_limits(),
                PolytopeKind::Sum,
            )
            .unwrap()
            .summary
            .volume;
        let vr = r
            .indices(
                p,
                Actuation::Revolute,
                &Actuation::Revolute.default_limits(),
                PolytopeKind::Sum,
            )
            .unwrap()
            .summary
            .volume;
        assert_relative_eq!(i.group_volumes[0].volume, vp, max_relative = 1e-12);
        assert_relative_eq!(i.group_volumes[1].volume, vr, max_relative = 1e-12);
        assert!(i.summary.volume > vp + vr);
        let c = r
            .indices(
                p,
                Actuation::Mixed,
                &Actuation::Mixed.default_limits(),
                PolytopeKind::Consistent,
            )
            .unwrap();
        assert!(c.summary.volume < vp.min(vr));
        assert!(c.summary.volume > 0.0);
    }
}
