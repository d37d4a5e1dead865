//! The PU-3RPR redundant cable platform (paper sec. 8, docs/MODEL.md, *Mechanisms*).
//!
//! A vertical cylinder on the base's z axis carries the platform centre
//! `P_m = (0, 0, z)` through a universal joint; three cables run from base
//! anchors `S_i` to platform points `P_i`. Pose `x = (z, α, β)` with
//! `R = R_y(β) R_x(α)`; joints `l = (l_1, l_2, l_3, d)`, `d = z`,
//! `l_i = |P_m + R P_i − S_i|` (eq. 8.1–8.2). Metres and radians.
//!
//! Four actuators drive three degrees of freedom: the inverse Jacobian
//! `l̇ = J ẋ` is 4×3, and the forward map is its pseudo-inverse
//! `J_f = J⁺` (3×4). The task rows mix units — `ż` in m/s, `α̇`, `β̇` in
//! rad/s — so the polytope's volume is in m·rad²/s³ and its axial (`ż`)
//! and angular (`α̇, β̇`) projections are reported apart (sec. 3.3).

use nalgebra::{DMatrix, Matrix2, Matrix3, SMatrix, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::indices::{ActuatorGroup, ActuatorKind, PolytopeKind, TaskRow, VelocityModel};
use crate::interference::{
    Body, BodyScene, BodyShape, BodySize, MARGIN, Sizes, by_end, disc, link,
};
use crate::limits::Limit;
use crate::mechanism::{
    Actuator, Builtin, CoordKind, Design, Drawing, Kinematics, Measure, Mechanism, Part, Role,
    TaskCoord, Workspace, design_field,
};
use crate::name::{Name, Shared};
use crate::polytope::{P3, Zonotope};
use crate::robots::KinematicsError;

/// The 4×3 inverse Jacobian `l̇ = J ẋ`.
pub type InverseJacobian = SMatrix<f64, 4, 3>;
/// The 3×4 forward map `ẋ = J_f l̇`, `J_f = J⁺`.
pub type ForwardJacobian = SMatrix<f64, 3, 4>;

/// Geometry and limits of the PU-3RPR. The paper gives no dimensions; the
/// defaults (docs/MODEL.md, *Mechanisms*) are inspired by its ref. 31.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Pu3rprGeometry {
    /// Base anchor radius, m.
    pub base_radius: f64,
    /// Platform point radius, m.
    pub platform_radius: f64,
    /// Anchor angles `γ_i`, rad.
    pub gamma: [f64; 3],
    /// Cable length limits `[l_min, l_max]`, m.
    pub cable_length: [f64; 2],
    /// Cylinder stroke limits `[d_min, d_max]`, m.
    pub cylinder_length: [f64; 2],
    /// Cable speed limit (symmetric), m/s.
    pub cable_speed: f64,
    /// Cylinder speed limit (symmetric), m/s.
    pub cylinder_speed: f64,
}

impl Default for Pu3rprGeometry {
    fn default() -> Self {
        Self {
            base_radius: 0.5,
            platform_radius: 0.2,
            gamma: [90f64.to_radians(), 210f64.to_radians(), 330f64.to_radians()],
            cable_length: [0.2, 1.2],
            cylinder_length: [0.3, 0.8],
            cable_speed: 0.5,
            cylinder_speed: 0.25,
        }
    }
}

impl Pu3rprGeometry {
    /// The parameters a design study may set by name (`--geometry`), in m
    /// and m/s: anchor and platform radii, cable and cylinder length
    /// limits, cable and cylinder speed limits.
    pub const PARAMS: [&'static str; 8] = [
        "base_radius",
        "platform_radius",
        "cable_min",
        "cable_max",
        "cylinder_min",
        "cylinder_max",
        "cable_speed",
        "cylinder_speed",
    ];

    /// The value of parameter `name` (one of [`Self::PARAMS`]).
    pub fn get(&self, name: &str) -> Option<f64> {
        match name {
            "base_radius" => Some(self.base_radius),
            "platform_radius" => Some(self.platform_radius),
            "cable_min" => Some(self.cable_length[0]),
            "cable_max" => Some(self.cable_length[1]),
            "cylinder_min" => Some(self.cylinder_length[0]),
            "cylinder_max" => Some(self.cylinder_length[1]),
            "cable_speed" => Some(self.cable_speed),
            "cylinder_speed" => Some(self.cylinder_speed),
            _ => None,
        }
    }

    /// Set parameter `name` (one of [`Self::PARAMS`]) to `value`. The
    /// geometry as a whole is checked by [`Pu3rpr::new`].
    ///
    /// # Errors
    /// An unknown name, in words with the known ones.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), InputError> {
        let slot = match name {
            "base_radius" => &mut self.base_radius,
            "platform_radius" => &mut self.platform_radius,
            "cable_min" => &mut self.cable_length[0],
            "cable_max" => &mut self.cable_length[1],
            "cylinder_min" => &mut self.cylinder_length[0],
            "cylinder_max" => &mut self.cylinder_length[1],
            "cable_speed" => &mut self.cable_speed,
            "cylinder_speed" => &mut self.cylinder_speed,
            _ => {
                return Err(InputError::UnknownParameter {
                    name: name.chars().take(40).collect(),
                    known: Name::new(
                        "base_radius, platform_radius, cable_min, cable_max, cylinder_min, cylinder_max, cable_speed, cylinder_speed",
                    ),
                });
            }
        };
        *slot = value;
        Ok(())
    }
}

/// Which part of the task-velocity polytope an index uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TaskPart {
    /// The whole polytope in (ż, α̇, β̇): volume in m·rad²/s³. The default.
    #[default]
    Volume,
    /// The projection on ż: a length in m/s.
    Axial,
    /// The projection on (α̇, β̇): an area in rad²/s².
    Angular,
}

impl std::str::FromStr for TaskPart {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "volume" => Ok(Self::Volume),
            "axial" => Ok(Self::Axial),
            "angular" => Ok(Self::Angular),
            _ => Err(format!(
                "unknown index '{s}' (expected volume, axial or angular)"
            )),
        }
    }
}

impl std::fmt::Display for TaskPart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Volume => "volume",
            Self::Axial => "axial",
            Self::Angular => "angular",
        })
    }
}

/// The platform solved at a pose (the inverse kinematics' by-products):
/// its orientation `R`, the vectors `E_i = R P_i` and the points
/// `P_m + E_i`, which the joints, the Jacobian and the bodies share.
#[derive(Clone, Copy, Debug)]
pub struct Limbs {
    r: Matrix3<f64>,
    e: [nalgebra::Vector3<f64>; 3],
    points: [P3; 3],
}

/// The PU-3RPR platform.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pu3rpr {
    geometry: Pu3rprGeometry,
}

/// Iteration limit of the forward kinematics' Gauss–Newton solve (it
/// converges in 3–6 from a nearby guess).
const FK_ITERATIONS: usize = 50;

fn rot(alpha: f64, beta: f64) -> Matrix3<f64> {
    Pu3rpr::rotation(alpha, beta)
}

impl Pu3rpr {
    /// The platform's orientation `R = R_y(β) R_x(α)` (eq. 8.1).
    pub fn rotation(alpha: f64, beta: f64) -> Matrix3<f64> {
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca);
        let ry = Matrix3::new(cb, 0.0, sb, 0.0, 1.0, 0.0, -sb, 0.0, cb);
        ry * rx
    }
}

impl Pu3rpr {
    /// A platform, checked: radii in `(0, 1e3]` m, ordered joint ranges in
    /// `[0, 1e3]` m, speeds in `(0, 1e9]` m/s, angles within ±1e3 rad.
    pub fn new(geometry: Pu3rprGeometry) -> Result<Self, InputError> {
        use crate::error::{check_angle, check_length};
        let g = &geometry;
        check_length("base radius", g.base_radius, false)?;
        check_length("platform radius", g.platform_radius, false)?;
        for (what, [lo, hi]) in [
            ("cable length", g.cable_length),
            ("cylinder length", g.cylinder_length),
        ] {
            check_length(what, lo, true)?;
            check_length(what, hi, true)?;
            if lo > hi {
                return Err(InputError::OutOfRange {
                    what,
                    value: lo,
                    range: "minimum ≤ maximum",
                });
            }
        }
        for (what, v) in [
            ("cable speed limit", g.cable_speed),
            ("cylinder speed limit", g.cylinder_speed),
        ] {
            Limit::symmetric(v)?;
            if v <= 0.0 {
                return Err(InputError::OutOfRange {
                    what,
                    value: v,
                    range: "0 < speed ≤ 1e9 m/s",
                });
            }
        }
        for &a in &g.gamma {
            check_angle("anchor angle gamma", a)?;
        }
        Ok(Self { geometry })
    }

    /// The geometry.
    pub fn geometry(&self) -> &Pu3rprGeometry {
        &self.geometry
    }

    /// Base anchor `S_i`, m.
    pub fn anchor(&self, i: usize) -> P3 {
        let (s, c) = self.geometry.gamma[i].sin_cos();
        [
            self.geometry.base_radius * c,
            self.geometry.base_radius * s,
            0.0,
        ]
    }

    /// Platform point `P_i` in the platform frame, m.
    pub fn platform_point(&self, i: usize) -> P3 {
        let (s, c) = self.geometry.gamma[i].sin_cos();
        [
            self.geometry.platform_radius * c,
            self.geometry.platform_radius * s,
            0.0,
        ]
    }

    /// The platform at pose `x` (its orientation and points), without
    /// limit checks: what the joints, the Jacobian and the bodies share.
    fn limbs(&self, x: P3) -> Limbs {
        let r = rot(x[1], x[2]);
        let e: [nalgebra::Vector3<f64>; 3] = std::array::from_fn(|i| {
            let p = self.platform_point(i);
            r * nalgebra::Vector3::new(p[0], p[1], p[2])
        });
        let points = std::array::from_fn(|i| [e[i].x, e[i].y, x[0] + e[i].z]);
        Limbs { r, e, points }
    }

    /// World positions of the platform points `P_m + R P_i` at pose `x`.
    pub fn platform_points(&self, x: P3) -> [P3; 3] {
        self.limbs(x).points
    }

    /// Cable vectors `c_i = P_m + R P_i − S_i`.
    fn cables(&self, limbs: &Limbs) -> [nalgebra::Vector3<f64>; 3] {
        let pts = &limbs.points;
        std::array::from_fn(|i| {
            let s = self.anchor(i);
            nalgebra::Vector3::new(pts[i][0] - s[0], pts[i][1] - s[1], pts[i][2] - s[2])
        })
    }

    /// Joint values `(l_1, l_2, l_3, d)` at pose `x = (z, α, β)`, without
    /// limit checks (eq. 8.2).
    pub fn joints(&self, x: P3) -> [f64; 4] {
        self.joints_of(&self.limbs(x), x)
    }

    fn joints_of(&self, limbs: &Limbs, x: P3) -> [f64; 4] {
        let c = self.cables(limbs);
        [c[0].norm(), c[1].norm(), c[2].norm(), x[0]]
    }

    /// The platform at `x` within the joint limits.
    fn solve(&self, x: P3) -> Result<Limbs, KinematicsError> {
        crate::error::check_pose(&x, 3)?;
        let limbs = self.limbs(x);
        self.check_joints(&self.joints_of(&limbs, x))?;
        Ok(limbs)
    }

    /// Inverse kinematics checked against the joint limits.
    ///
    /// # Errors
    /// A non-finite coordinate, or [`KinematicsError::OutOfReach`] naming
    /// the first joint outside its limits.
    pub fn inverse_kinematics(&self, x: P3) -> Result<[f64; 4], KinematicsError> {
        let limbs = self.solve(x)?;
        Ok(self.joints_of(&limbs, x))
    }

    /// Whether joint values are inside their limits.
    pub fn check_joints(&self, l: &[f64; 4]) -> Result<(), KinematicsError> {
        let g = &self.geometry;
        for (i, &v) in l.iter().enumerate() {
            let ([lo, hi], name) = if i < 3 {
                (g.cable_length, format!("cable {}", i + 1))
            } else {
                (g.cylinder_length, "cylinder".to_owned())
            };
            if !(lo..=hi).contains(&v) {
                return Err(KinematicsError::OutOfReach {
                    joint: name,
                    length: v,
                    min: lo,
                    max: hi,
                });
            }
        }
        Ok(())
    }

    /// The exact inverse Jacobian `l̇ = J ẋ` (4×3) at any `(z, α, β)`:
    /// cable row `[K·s_i, (ω_α × E_i)·s_i, (ω_β × E_i)·s_i]` with
    /// `E_i = R P_i`, `s_i` the unit cable vector, `ω_α = R_y(β) I` and
    /// `ω_β = J` the angular-velocity directions of `α̇` and `β̇` for
    /// `R = R_y(β) R_x(α)` (eq. 8.12 is the case β = 0); row 4 is `[1, 0, 0]`.
    pub fn inverse_jacobian(&self, x: P3) -> InverseJacobian {
        self.inverse_jacobian_of(&self.limbs(x), x)
    }

    fn inverse_jacobian_of(&self, limbs: &Limbs, x: P3) -> InverseJacobian {
        let (sb, cb) = x[2].sin_cos();
        let w_alpha = nalgebra::Vector3::new(cb, 0.0, -sb);
        let w_beta = nalgebra::Vector3::new(0.0, 1.0, 0.0);
        let cables = self.cables(limbs);
        let mut j = InverseJacobian::zeros();
        for i in 0..3 {
            let e = limbs.e[i];
            let n = cables[i].norm();
            let s = if n > 0.0 {
                cables[i] / n
            } else {
                nalgebra::Vector3::zeros()
            };
            j[(i, 0)] = s.z;
            j[(i, 1)] = w_alpha.cross(&e).dot(&s);
            j[(i, 2)] = w_beta.cross(&e).dot(&s);
        }
        j[(3, 0)] = 1.0;
        j
    }

    /// The forward map `J_f = J⁺ = (JᵀJ)⁻¹Jᵀ` (3×4).
    ///
    /// # Errors
    /// [`KinematicsError::Singular`] when `J` loses rank.
    pub fn forward_jacobian(&self, x: P3) -> Result<ForwardJacobian, KinematicsError> {
        Self::forward_of(self.inverse_jacobian(x))
    }

    fn forward_of(j: InverseJacobian) -> Result<ForwardJacobian, KinematicsError> {
        let jtj = j.transpose() * j;
        let det = jtj.determinant();
        let scale: f64 = (0..3).map(|c| jtj[(c, c)]).product();
        if det.is_nan() || det.abs() <= 1e-12 * scale {
            return Err(KinematicsError::Singular {
                group: Name::new("cable"),
                det,
            });
        }
        let inv = jtj.try_inverse().ok_or(KinematicsError::Singular {
            group: Name::new("cable"),
            det,
        })?;
        Ok(inv * j.transpose())
    }

    /// Forward kinematics: `z = d`; `(α, β)` by Gauss–Newton least squares
    /// on the three cable lengths, warm-started at `guess = (α, β)`.
    /// Consistent joints are matched exactly; inconsistent ones (e.g. after
    /// a null-space step) give the least-squares pose.
    ///
    /// # Errors
    /// Non-finite input or no convergence in 50 iterations.
    pub fn forward_kinematics(&self, l: &[f64; 4], guess: [f64; 2]) -> Result<P3, KinematicsError> {
        for &v in l.iter().chain(&guess) {
            if !v.is_finite() {
                return Err(InputError::NonFinite {
                    what: "joint value",
                    value: v,
                }
                .into());
            }
        }
        let z = l[3];
        let mut ab = Vector2::new(guess[0], guess[1]);
        for _ in 0..FK_ITERATIONS {
            let x = [z, ab.x, ab.y];
            let q = self.joints(x);
            let j = self.inverse_jacobian(x);
            let mut jtj = Matrix2::zeros();
            let mut jtr = Vector2::zeros();
            for i in 0..3 {
                let row = Vector2::new(j[(i, 1)], j[(i, 2)]);
                let r = q[i] - l[i];
                jtj += row * row.transpose();
                jtr += row * r;
            }
            let step = jtj.lu().solve(&jtr).ok_or(KinematicsError::Singular {
                group: Name::new("cable"),
                det: 0.0,
            })?;
            ab -= step;
            if step.norm() < 1e-14 {
                return Ok([z, ab.x, ab.y]);
            }
        }
        Err(KinematicsError::NoConvergence {
            what: "the PU-3RPR's forward kinematics (Gauss–Newton on α, β)",
            iterations: FK_ITERATIONS,
        })
    }

    /// Joint speed limits, cables first then the cylinder.
    pub fn default_limits(&self) -> Vec<Limit> {
        let g = &self.geometry;
        let c = Limit {
            min: -g.cable_speed,
            max: g.cable_speed,
        };
        let d = Limit {
            min: -g.cylinder_speed,
            max: g.cylinder_speed,
        };
        vec![c, c, c, d]
    }

    /// The velocity model at `x`: task rows `(ż, α̇, β̇)`; groups "cables"
    /// (3, m/s) and "cylinder" (1, m/s) with forward blocks of `J_f` and
    /// inverse rows of `J` (for the consistent polytope).
    pub fn velocity_model(
        &self,
        x: P3,
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        if limits.len() != 4 {
            return Err(InputError::WrongLength {
                what: "limits",
                expected: 4,
                got: limits.len(),
            }
            .into());
        }
        let limbs = self.solve(x)?;
        self.model_of(&limbs, x, limits)
    }

    /// [`Self::velocity_model`] of the platform solved at `x`.
    fn model_of(
        &self,
        limbs: &Limbs,
        x: P3,
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        Self::check_limit_count(limits)?;
        let j = self.inverse_jacobian_of(limbs, x);
        let jf = Self::forward_of(j)?;
        let rows = vec![
            TaskRow::new("ż", "m/s"),
            TaskRow::new("α̇", "rad/s"),
            TaskRow::new("β̇", "rad/s"),
        ];
        let groups = vec![
            ActuatorGroup {
                name: "cables".into(),
                kind: ActuatorKind::Prismatic,
                jacobian: DMatrix::from_fn(3, 3, |r, c| jf[(r, c)]),
                inverse: Some(DMatrix::from_fn(3, 3, |r, c| j[(r, c)])),
                limits: limits[..3].to_vec(),
            },
            ActuatorGroup {
                name: "cylinder".into(),
                kind: ActuatorKind::Prismatic,
                jacobian: DMatrix::from_fn(3, 1, |r, _| jf[(r, 3)]),
                inverse: Some(DMatrix::from_fn(1, 3, |_, c| j[(3, c)])),
                limits: limits[3..].to_vec(),
            },
        ];
        Ok(VelocityModel::new(rows, groups)?)
    }

    /// The task-velocity polytope `J_f · box(l̇)`: 4 generators in (ż, α̇, β̇).
    pub fn polytope(&self, x: P3, limits: &[Limit]) -> Result<Zonotope, KinematicsError> {
        Self::check_limit_count(limits)?;
        let limbs = self.solve(x)?;
        self.polytope_of(&limbs, x, limits)
    }

    fn check_limit_count(limits: &[Limit]) -> Result<(), KinematicsError> {
        if limits.len() == 4 {
            return Ok(());
        }
        Err(InputError::WrongLength {
            what: "limits",
            expected: 4,
            got: limits.len(),
        }
        .into())
    }

    /// [`Self::polytope`] at a pose already solved (within the joint
    /// limits): the groups' zonotopes (the cables', the cylinder's) and
    /// their sum built on the stack, with [`Self::velocity_model`]'s
    /// checks in its order, so the same zonotope and the same errors
    /// without the model's matrices (a GMI sample allocated one).
    fn polytope_of(
        &self,
        limbs: &Limbs,
        x: P3,
        limits: &[Limit],
    ) -> Result<Zonotope, KinematicsError> {
        use crate::polytope::{Generators, PolytopeError, add, scale};
        Self::check_limit_count(limits)?;
        let jf = Self::forward_of(self.inverse_jacobian_of(limbs, x))?;
        for l in limits {
            l.validate()?;
        }
        let mut center = [0.0; 3];
        let mut generators = Generators::with_capacity(4);
        for cols in [0..3, 3..4] {
            let column = |k: usize| [jf[(0, k)], jf[(1, k)], jf[(2, k)]];
            if let Some(v) = cols.clone().flat_map(&column).find(|v| !v.is_finite()) {
                return Err(PolytopeError::from(InputError::NonFinite {
                    what: "Jacobian entry",
                    value: v,
                })
                .into());
            }
            let mut c = [0.0; 3];
            for k in cols {
                let l = limits[k];
                c = add(c, scale(column(k), l.mid()));
                generators.push(scale(column(k), l.half_width()));
            }
            center = add(center, c);
        }
        Ok(Zonotope::from_columns_unchecked(center, generators))
    }
}

static CABLE: [Name; 3] = [
    Name::new("cable 1"),
    Name::new("cable 2"),
    Name::new("cable 3"),
];

/// The pairs checked: 0–2 cables, 3–5 without the platform joint, 6–8
/// without the base joint, 9 barrel, 10 rod, 11 platform, 12 base.
pub(crate) const PAIRS: [(u8, u8); 17] = [
    (0, 1),
    (0, 2),
    (1, 2),
    (0, 9),
    (1, 9),
    (2, 9),
    (0, 10),
    (1, 10),
    (2, 10),
    (3, 11),
    (4, 11),
    (5, 11),
    (6, 12),
    (7, 12),
    (8, 12),
    (11, 9),
    (11, 12),
];

/// The PU-3RPR's bodies at pose `x = (z, α, β)`: three cables, the
/// cylinder's barrel (from the base to `barrel_length`) and its rod (from
/// the barrel's top to the platform centre), the platform plate and the
/// base plate. Pairs checked ([`PAIRS`]): cable–cable, cable–barrel,
/// cable–rod, cable–platform, cable–base, platform–barrel, platform–base.
/// The rod is joined to the platform at its centre and rides in the
/// barrel, so those two pairs always touch and are not checked.
fn body_scene(robot: &Pu3rpr, limbs: &Limbs, x: P3, sizes: &Sizes) -> BodyScene {
    BodyScene {
        // One allocation.
        bodies: Vec::from(bodies_of(robot, limbs, x, sizes)),
        pairs: Shared::new(&PAIRS),
        drawn: 3,
    }
}

/// The bodies of [`body_scene`], on the stack: nine cable bodies (each
/// cable whole, then without its platform end, then without its base
/// end), the barrel, the rod, the platform and the base.
#[cfg_attr(not(target_arch = "wasm32"), inline(always))]
fn bodies_of(robot: &Pu3rpr, limbs: &Limbs, x: P3, sizes: &Sizes) -> [Body; 13] {
    let g = robot.geometry();
    let pts = limbs.points;
    let link = |i: usize| {
        link(
            &CABLE[i],
            robot.anchor(i),
            pts[i],
            sizes[CABLE_RADIUS],
            sizes[JOINT_LENGTH],
        )
    };
    let [l0, l1, l2, l3, l4, l5, l6, l7, l8] = by_end([link(0), link(1), link(2)]);
    let top = sizes[BARREL_LENGTH];
    let n = limbs.r * nalgebra::Vector3::z();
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
            Name::new("barrel"),
            [0.0, 0.0, 0.5 * top],
            [0.0, 0.0, 1.0],
            sizes[BARREL_RADIUS],
            0.5 * top,
        ),
        Body {
            name: Name::new("rod"),
            shape: BodyShape::Capsule {
                a: [0.0, 0.0, top.min(x[0])],
                b: [0.0, 0.0, x[0]],
                radius: sizes[ROD_RADIUS],
            },
        },
        disc(
            Name::new("platform"),
            [0.0, 0.0, x[0]],
            [n.x, n.y, n.z],
            g.platform_radius,
            0.5 * sizes[PLATFORM_THICKNESS],
        ),
        disc(
            Name::new("base"),
            [0.0; 3],
            [0.0, 0.0, 1.0],
            g.base_radius,
            0.5 * sizes[BASE_THICKNESS],
        ),
    ]
}

/// The PU-3RPR as a [`Mechanism`]: the platform and the part of its task
/// polytope that `m` measures.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pu3rprMechanism {
    /// The platform.
    pub robot: Pu3rpr,
    /// The whole polytope, or its axial or angular part.
    pub part: TaskPart,
}

impl Pu3rprMechanism {
    /// The PU-3RPR with `geometry`, checked, measuring `part`.
    ///
    /// # Errors
    /// As [`Pu3rpr::new`].
    pub fn new(geometry: Pu3rprGeometry, part: TaskPart) -> Result<Self, InputError> {
        Ok(Self {
            robot: Pu3rpr::new(geometry)?,
            part,
        })
    }

    /// The geometry with parameters set by name (not checked as a whole).
    fn geometry_with(&self, values: &[(&str, f64)]) -> Result<Pu3rprGeometry, InputError> {
        let mut g = self.robot.geometry.clone();
        for &(name, v) in values {
            g.set(name, v)?;
        }
        Ok(g)
    }

    fn from_design(v: &serde_json::Value) -> Result<Box<dyn Mechanism>, InputError> {
        Ok(Box::new(Self::new(
            design_field(v, "geometry")?,
            design_field(v, "part")?,
        )?))
    }
}

/// The registry's entry ([`crate::robots::BUILTINS`]).
pub const BUILTIN: Builtin = Builtin {
    id: "pu3rpr",
    default: || Box::new(Pu3rprMechanism::default()),
    from_design: Pu3rprMechanism::from_design,
};

static TASK: [TaskCoord; 3] = [
    TaskCoord {
        name: Name::new("z"),
        unit: Name::new("m"),
        kind: CoordKind::Axial,
        range: (0.25, 0.85),
    },
    TaskCoord {
        name: Name::new("α"),
        unit: Name::new("rad"),
        kind: CoordKind::Angular,
        range: (-std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4),
    },
    TaskCoord {
        name: Name::new("β"),
        unit: Name::new("rad"),
        kind: CoordKind::Angular,
        range: (-std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4),
    },
];

/// The axial (ż) and angular (α̇, β̇) parts (sec. 3.3).
static PARTS: [Part; 2] = [
    Part {
        name: Name::new("axial"),
        rows: Shared::new(&[0]),
        unit: Name::new("m/s"),
    },
    Part {
        name: Name::new("angular"),
        rows: Shared::new(&[1, 2]),
        unit: Name::new("rad^2/s^2"),
    },
];

/// The body sizes its bodies use (`Mechanism::body_sizes`), m; the
/// defaults leave the paper's workspace free of interference (tested), so
/// that the paper's GMI values (Table 2) are unchanged.
pub static BODY_SIZES: [BodySize; 8] = [
    BodySize::new("cable_radius", 0.003, "radius of a cable"),
    BodySize::new("barrel_radius", 0.03, "radius of the cylinder's barrel"),
    BodySize::new(
        "barrel_length",
        0.2,
        "height of the barrel above the base (the rod runs from its top to the platform centre)",
    ),
    BodySize::new("rod_radius", 0.012, "radius of the cylinder's rod"),
    BodySize::new(
        "base_thickness",
        0.01,
        "thickness of the base plate (a disc of the anchor radius on the base joints' plane)",
    ),
    BodySize::new(
        "platform_thickness",
        0.01,
        "thickness of the platform plate (a disc of the platform radius on its joints' plane)",
    ),
    BodySize::new(
        "joint_length",
        0.05,
        "length of a cable at a joint that belongs to the joint (not checked against its plate)",
    ),
    MARGIN,
];
/// Indices into [`BODY_SIZES`] (and the [`Sizes`] resolved from it).
const CABLE_RADIUS: usize = 0;
const BARREL_RADIUS: usize = 1;
const BARREL_LENGTH: usize = 2;
const ROD_RADIUS: usize = 3;
const BASE_THICKNESS: usize = 4;
const PLATFORM_THICKNESS: usize = 5;
const JOINT_LENGTH: usize = 6;

/// [`Pu3rprGeometry::PARAMS`] as names (`Mechanism::params`).
static PARAM_NAMES: [Name; 8] = crate::names!(Pu3rprGeometry::PARAMS; 0, 1, 2, 3, 4, 5, 6, 7);

impl Kinematics for Pu3rprMechanism {
    type Solved = Limbs;
    type Data = ();
    fn solve(&self, _: &mut (), pose: &[f64]) -> Result<Limbs, KinematicsError> {
        // The values are checked by the closed form's own entry.
        let pose = crate::pose::three_of(pose)?;
        self.robot.solve(pose)
    }
    fn scene(
        &self,
        _: &mut (),
        limbs: &Limbs,
        pose: &[f64],
        sizes: &Sizes,
    ) -> Result<BodyScene, KinematicsError> {
        let pose = crate::pose::three(pose);
        Ok(body_scene(&self.robot, limbs, pose, sizes))
    }
    // The bodies on the stack: no allocation per pose (the GMI's check).
    // Not in the browser's build, whose size has a budget: there the
    // check is the scene's (the default), the same classification.
    #[cfg(not(target_arch = "wasm32"))]
    #[inline(always)]
    fn check_bodies(
        &self,
        _: &mut (),
        limbs: &Limbs,
        pose: &[f64],
        sizes: &Sizes,
    ) -> Result<(), KinematicsError> {
        let pose = crate::pose::three(pose);
        let bodies = bodies_of(&self.robot, limbs, pose, sizes);
        crate::mechanism::check_bodies_of(&bodies, &PAIRS, sizes.margin)
    }
    fn mixed(
        &self,
        _: &mut (),
        limbs: &Limbs,
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<Zonotope, KinematicsError> {
        let pose = crate::pose::three(pose);
        // The polytope of the solved platform, without the model's
        // matrices.
        self.robot.polytope_of(limbs, pose, limits)
    }
    fn model(
        &self,
        _: &mut (),
        limbs: &Limbs,
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        let pose = crate::pose::three(pose);
        self.robot.model_of(limbs, pose, limits)
    }
}

impl Mechanism for Pu3rprMechanism {
    fn id(&self) -> &str {
        "pu3rpr"
    }
    fn title(&self) -> &str {
        "PU-3RPR"
    }
    fn task(&self) -> &[TaskCoord] {
        &TASK
    }
    fn volume_unit(&self) -> &str {
        "m·rad^2/s^3"
    }
    /// `z ∈ [0.45, 0.65]` m, α and β within ±0.35 rad (the ranges of sec.
    /// 8.3's planning meshgrid).
    /// The start of sec. 8.3's path: z = 0.5 m, α = β = 0.
    fn home(&self) -> crate::pose::Pose {
        crate::pose::Pose::of([0.5, 0.0, 0.0])
    }
    fn workspace(&self) -> Workspace {
        Workspace {
            min: crate::pose::Pose::of([0.45, -0.35, -0.35]),
            max: crate::pose::Pose::of([0.65, 0.35, 0.35]),
        }
    }
    fn params(&self) -> &[Name] {
        &PARAM_NAMES
    }
    fn param_spec(&self, name: &str) -> Option<crate::mechanism::ParamSpec> {
        use crate::mechanism::ParamKind::{Length, Speed};
        let (label, unit, kind) = match name {
            "base_radius" => ("anchor radius", "m", Length),
            "platform_radius" => ("platform radius", "m", Length),
            "cable_min" => ("cable min", "m", Length),
            "cable_max" => ("cable max", "m", Length),
            "cylinder_min" => ("cylinder min", "m", Length),
            "cylinder_max" => ("cylinder max", "m", Length),
            "cable_speed" => ("cable speed", "m/s", Speed),
            "cylinder_speed" => ("cylinder speed", "m/s", Speed),
            _ => return None,
        };
        Some(crate::mechanism::ParamSpec::new(label, unit, kind))
    }
    fn param(&self, name: &str) -> Option<f64> {
        self.robot.geometry.get(name)
    }
    fn with_params(&self, values: &[(&str, f64)]) -> Result<Box<dyn Mechanism>, InputError> {
        Ok(Box::new(Self::new(self.geometry_with(values)?, self.part)?))
    }
    fn speed_param(&self, name: &str) -> Option<std::ops::Range<usize>> {
        match name {
            "cable_speed" => Some(0..3),
            "cylinder_speed" => Some(3..4),
            _ => None,
        }
    }
    fn design_with(&self, values: &[(&str, f64)]) -> Result<Design, InputError> {
        let g = self.geometry_with(values)?;
        Ok(Design {
            id: self.id().into(),
            value: serde_json::json!({ "geometry": g, "part": self.part, }),
        })
    }
    fn design(&self) -> Design {
        Design {
            id: "pu3rpr".into(),
            value: serde_json::json!({
                "geometry": &self.robot.geometry,
                "part": self.part,
            }),
        }
    }
    fn actuators(&self) -> Vec<Actuator> {
        let limits = self.robot.default_limits();
        (0..3)
            .map(|i| (format!("l̇{}", i + 1), "cables"))
            .chain(std::iter::once(("ḋ".to_owned(), "cylinder")))
            .zip(limits)
            .map(|((name, group), limit)| Actuator {
                name,
                group: Name::new(group),
                kind: ActuatorKind::Prismatic,
                limit,
            })
            .collect()
    }
    fn parts(&self) -> &[Part] {
        &PARTS
    }
    fn measured_part(&self) -> Option<&Part> {
        match self.part {
            TaskPart::Volume => None,
            TaskPart::Axial => Some(&PARTS[0]),
            TaskPart::Angular => Some(&PARTS[1]),
        }
    }
    fn body_sizes(&self) -> &[BodySize] {
        &BODY_SIZES
    }
    fn joints(&self, pose: &[f64]) -> Vec<f64> {
        let pose = crate::pose::three(pose);
        self.robot.joints(pose).to_vec()
    }
    fn velocity_model(
        &self,
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        let pose = crate::pose::three(pose);
        self.robot.velocity_model(pose, limits)
    }
    fn bodies(&self, pose: &[f64], sizes: &Sizes) -> BodyScene {
        let pose = crate::pose::three(pose);
        body_scene(&self.robot, &self.robot.limbs(pose), pose, sizes)
    }
    fn drawing(&self, x: &[f64], bodies: &Sizes) -> Drawing {
        let x = crate::pose::three(x);
        let mut d = Drawing::default();
        if x.iter().any(|v| !v.is_finite()) {
            return d;
        }
        let (r, g) = (&self.robot, self.robot.geometry());
        let anchors: Vec<P3> = (0..3).map(|i| r.anchor(i)).collect();
        d.plate(
            anchors.iter().map(|a| [a[0], a[1], a[2] - 0.004]).collect(),
            Role::Plate,
        );
        let pts = r.platform_points(x);
        for (a, p) in anchors.iter().zip(&pts) {
            let v = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
            let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let bad = len < g.cable_length[0] || len > g.cable_length[1];
            d.faults.push(bad);
            d.sphere(*a, 0.02, Role::Group(0));
            #[allow(clippy::cast_possible_truncation)]
            d.cylinder(
                *a,
                *p,
                bodies[CABLE_RADIUS].max(0.002) as f32,
                if bad { Role::Fault } else { Role::Group(0) },
            );
            d.sphere(*p, 0.012, Role::Link);
        }
        let z = x[0];
        let bad = z < g.cylinder_length[0] || z > g.cylinder_length[1];
        d.faults.push(bad);
        // The cylinder: the barrel and the moving rod above it, at the
        // sizes the interference check uses.
        let sleeve = bodies[BARREL_LENGTH].min(z).max(0.0);
        #[allow(clippy::cast_possible_truncation)]
        {
            d.cylinder(
                [0.0; 3],
                [0.0, 0.0, sleeve],
                bodies[BARREL_RADIUS].max(0.004) as f32,
                Role::Link,
            );
            d.cylinder(
                [0.0, 0.0, sleeve],
                [0.0, 0.0, z],
                bodies[ROD_RADIUS].max(0.003) as f32,
                if bad { Role::Fault } else { Role::Group(1) },
            );
        }
        d.sphere([0.0, 0.0, z], 0.025, Role::Link);
        d.plate(pts.to_vec(), Role::Plate);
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
        // Its forward kinematics (Newton, warm-started) and the cable
        // bodies: 2.1 µs a pose for the sum polytope, measured.
        crate::mechanism::Cost {
            pose_ns: 2500.0 + crate::mechanism::Cost::polytope_ns(4, polytope),
            build_ns: 1000.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn jacobian_matches_finite_differences_with_beta() {
        let r = Pu3rpr::default();
        let h = 1e-6;
        for x in [
            [0.5, 0.0, 0.0],
            [0.55, 0.12, -0.2],
            [0.62, -0.3, 0.25],
            [0.45, 0.17, 0.33],
        ] {
            let j = r.inverse_jacobian(x);
            for c in 0..3 {
                let (mut xp, mut xm) = (x, x);
                xp[c] += h;
                xm[c] -= h;
                let (lp, lm) = (r.joints(xp), r.joints(xm));
                for i in 0..4 {
                    assert_relative_eq!(j[(i, c)], (lp[i] - lm[i]) / (2.0 * h), epsilon = 1e-8);
                }
            }
        }
    }

    #[test]
    fn forward_of_inverse_is_identity() {
        let r = Pu3rpr::default();
        for x in [
            [0.5, 0.0, 0.0],
            [0.55, 0.12, -0.2],
            [0.62, -0.3, 0.25],
            [0.7, 0.2, 0.1],
        ] {
            let l = r.inverse_kinematics(x).unwrap();
            let y = r.forward_kinematics(&l, [0.0, 0.0]).unwrap();
            for k in 0..3 {
                assert_relative_eq!(y[k], x[k], epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn pseudo_inverse_is_a_left_inverse() {
        let r = Pu3rpr::default();
        let x = [0.55, 0.1, -0.15];
        let jf = r.forward_jacobian(x).unwrap();
        let j = r.inverse_jacobian(x);
        assert_relative_eq!(jf * j, Matrix3::identity(), epsilon = 1e-12);
    }

    #[test]
    fn parts_and_units() {
        let r = Pu3rpr::default();
        let lim = r.default_limits();
        let x = [0.5, 0.0, 0.0];
        let model = r.velocity_model(x, &lim).unwrap();
        let i = model.indices(PolytopeKind::Sum).unwrap();
        let z = model.mixed_polytope().unwrap();
        let (axial, angular) = (
            z.project(&[0]).unwrap().summary(),
            z.project(&[1, 2]).unwrap().summary(),
        );
        assert!(i.summary.volume > 0.0);
        assert!(axial.volume > 0.0 && angular.volume > 0.0);
        assert_eq!((axial.dim, angular.dim), (1, 2));
        // The mechanism measures its angular part as the model's
        // projection.
        let m = Pu3rprMechanism::new(Pu3rprGeometry::default(), TaskPart::Angular).unwrap();
        let measure = Measure::new(&m, &lim, PolytopeKind::Sum, None).unwrap();
        assert_relative_eq!(
            m.volume(&mut crate::mechanism::Data::new(), &x, &measure)
                .unwrap(),
            angular.volume,
            max_relative = 1e-12
        );
        // The consistent polytope {ẋ : J ẋ ∈ box} lies inside J⁺ · box.
        let c = model.indices(PolytopeKind::Consistent).unwrap();
        assert!(c.summary.volume <= i.summary.volume);
    }

    /// The polytope built on the stack is the velocity model's Minkowski
    /// sum to the bit, with the model's errors, over a grid of poses and
    /// bad limits.
    #[test]
    fn the_stack_polytope_is_the_models() {
        let r = Pu3rpr::new(Pu3rprGeometry::default()).unwrap();
        let limits = r.default_limits();
        let mut compared = 0;
        for i in 0..9 {
            for j in 0..9 {
                let x = [
                    0.3 + 0.05 * f64::from(i),
                    -0.8 + 0.2 * f64::from(j),
                    0.3 - 0.07 * f64::from(j),
                ];
                let a = r.polytope(x, &limits);
                let b = r
                    .velocity_model(x, &limits)
                    .and_then(|m| Ok(m.mixed_polytope()?));
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "{x:?}");
                compared += usize::from(a.is_ok());
            }
        }
        assert!(compared > 20, "{compared} polytopes");
        let x = [0.5, 0.0, 0.0];
        for bad in [
            vec![
                Limit {
                    min: 1.0,
                    max: -1.0
                };
                4
            ],
            vec![
                Limit {
                    min: -1e308,
                    max: 1e308
                };
                4
            ],
            limits[..3].to_vec(),
        ] {
            let a = r.polytope(x, &bad).map(|z| format!("{z:?}"));
            let b = r
                .velocity_model(x, &bad)
                .and_then(|m| Ok(m.mixed_polytope()?))
                .map(|z| format!("{z:?}"));
            assert_eq!(a.map_err(|e| e.to_string()), b.map_err(|e| e.to_string()));
        }
    }

    #[test]
    fn limits_and_bad_input() {
        let r = Pu3rpr::default();
        assert!(matches!(
            r.inverse_kinematics([0.9, 0.0, 0.0]),
            Err(KinematicsError::OutOfReach { .. })
        ));
        assert!(r.inverse_kinematics([0.5, f64::NAN, 0.0]).is_err());
        assert!(r.velocity_model([0.5, 0.0, 0.0], &[]).is_err());
        assert!(
            r.forward_kinematics(&[0.5, 0.5, f64::INFINITY, 0.5], [0.0; 2])
                .is_err()
        );
    }
}
