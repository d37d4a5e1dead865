//! The unit everything above the polytope layer takes: a [`Mechanism`].
//!
//! A mechanism says what it is (its task coordinates, geometry parameters,
//! actuators and their groups, default workspace and limits) and what it
//! does at a pose: its inverse kinematics with the per-group Jacobians as
//! a [`VelocityModel`], or the reason the pose is out of reach; its bodies,
//! for the interference check and the 3D view. One per-pose evaluation
//! ([`Measure`], out of reach → interference → singular or unbounded, in
//! that order) and one integration over a workspace grid
//! ([`crate::analysis::integrate`]) serve `index`, `gmi`, the atlas, the
//! app's readouts, maps and plots, and the worker's tasks.
//!
//! The built-ins are listed once, in [`crate::robots::BUILTINS`]; a
//! mechanism is built from its serialised [`Design`] by that list. The
//! fast per-pose path is the generic [`measure`], which a mechanism's
//! [`Kinematics`] feeds (the limbs solved once, then the bodies and the
//! Jacobians of the same solution).

use std::fmt;

mod error;
pub use error::{KinematicsError, TASK_SPEED_RANGE};

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::indices::{ActuatorKind, Indices, PolytopeKind, VelocityModel};
use crate::interference::{BodyScene, BodySize, BodySizes, Sizes};
use crate::limits::Limit;
use crate::name::{Name, Shared};
use crate::polytope::nd::ZonotopeN;
use crate::polytope::{P3, PolytopeIndices, SlabPolytope, Zonotope};
use crate::pose::Pose;

/// Whether a task coordinate is a position or an angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CoordKind {
    /// A position, m.
    Axial,
    /// An angle, rad.
    Angular,
}

/// One task coordinate of a pose.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskCoord {
    /// Its symbol, e.g. `x` or `α`.
    pub name: Name,
    /// Its unit, `m` or `rad`.
    pub unit: Name,
    /// Axial or angular.
    pub kind: CoordKind,
    /// The range a pose slider spans.
    pub range: (f64, f64),
}

/// One actuator.
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator {
    /// Its speed's symbol, e.g. `ḋ1`.
    pub name: String,
    /// The group it belongs to, e.g. `prismatic`.
    pub group: Name,
    /// Prismatic (m/s) or revolute (rad/s).
    pub kind: ActuatorKind,
    /// Its default speed limit.
    pub limit: Limit,
}

/// A part of the task space whose own polytope an index may use (its
/// projection on some task rows), for mechanisms whose rows mix units.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// Its name, e.g. `axial`.
    pub name: Name,
    /// The task rows it keeps.
    pub rows: Shared<[usize]>,
    /// The unit of its polytope's measure, e.g. `m/s`.
    pub unit: Name,
}

/// What a geometry parameter is. Its kind fixes the bounds every value of
/// it is checked against, whatever sets it (`--geometry`, `--vary`, a
/// slider, a file's design): a speed is not a length. A mechanism may
/// refuse more (a radius of 0, a range whose minimum passes its maximum,
/// a file's own `bounds`), never less.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ParamKind {
    /// A length or an offset, m: `|v| ≤ 1e3`.
    Length,
    /// An angle, rad: `|v| ≤ 1e3`.
    Angle,
    /// A speed limit, m/s or rad/s: `0 < v ≤ 1e9`.
    Speed,
    /// A count: a whole number in `[0, 1e6]`.
    Count,
    /// A number without a unit of its own (a file's ratio): `|v| ≤ 1e3`.
    Number,
}

impl ParamKind {
    /// The kind's bounds, in words.
    pub fn range(self) -> &'static str {
        match self {
            Self::Length => "|length| ≤ 1e3 m",
            Self::Angle => "|angle| ≤ 1e3 rad",
            Self::Speed => "0 < speed ≤ 1e9 per second",
            Self::Count => "a whole number from 0 to 1e6",
            Self::Number => "|value| ≤ 1e3",
        }
    }

    /// `Err` when `v` is outside the kind's bounds (or not finite).
    ///
    /// # Errors
    /// [`InputError::NonFinite`] or [`InputError::OutOfRange`] naming
    /// `what`.
    pub fn check(self, what: &'static str, v: f64) -> Result<(), InputError> {
        if !v.is_finite() {
            return Err(InputError::NonFinite { what, value: v });
        }
        let ok = match self {
            Self::Length | Self::Angle | Self::Number => v.abs() <= crate::error::MAX_POSE,
            Self::Speed => v > 0.0 && v <= crate::limits::MAX_SPEED,
            Self::Count => v.fract() == 0.0 && (0.0..=1e6).contains(&v),
        };
        if ok {
            Ok(())
        } else {
            Err(InputError::OutOfRange {
                what,
                value: v,
                range: self.range(),
            })
        }
    }
}

/// A geometry parameter as a mechanism declares it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamSpec {
    /// Its label for people, e.g. `base radius r_a`.
    pub label: Name,
    /// Its unit, e.g. `m` or `m/s`.
    pub unit: Name,
    /// What it is, which fixes its bounds.
    pub kind: ParamKind,
}

impl ParamSpec {
    /// A built-in's spec, of constant label and unit.
    pub const fn new(label: &'static str, unit: &'static str, kind: ParamKind) -> Self {
        Self {
            label: Name::new(label),
            unit: Name::new(unit),
            kind,
        }
    }
}

/// A variant of a mechanism: a choice its design makes among named
/// values (the 3-RPC's actuation), set by the command line's `--variant
/// NAME=VALUE` and kept in its design under `name`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Variant {
    /// Its name, a field of the design, e.g. `actuation`.
    pub name: &'static str,
    /// The values it takes, e.g. `prismatic`, `revolute`, `mixed`.
    pub values: &'static [&'static str],
}

/// A workspace box over a mechanism's task coordinates (one range per
/// coordinate).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Workspace {
    /// Lower corner (m or rad per coordinate).
    pub min: Pose,
    /// Upper corner.
    pub max: Pose,
}

impl Workspace {
    /// A box, checked: 1 to 6 coordinates, as many in `min` as in `max`,
    /// finite, within ±1e3 and `min ≤ max` on every axis.
    ///
    /// # Errors
    /// The first bad bound, in words.
    pub fn new(min: &[f64], max: &[f64]) -> Result<Self, InputError> {
        if max.len() != min.len() {
            return Err(InputError::WrongLength {
                what: "workspace maximum",
                expected: min.len(),
                got: max.len(),
            });
        }
        let (lo, hi) = (Pose::new(min)?, Pose::new(max)?);
        for (axis, (&a, &b)) in min.iter().zip(max).enumerate() {
            for v in [a, b] {
                if !v.is_finite() {
                    return Err(InputError::NonFinite {
                        what: "workspace bound",
                        value: v,
                    });
                }
                if v.abs() > crate::error::MAX_POSE {
                    return Err(InputError::OutOfRange {
                        what: "workspace bound",
                        value: v,
                        range: "within ±1e3 m",
                    });
                }
            }
            if a > b {
                return Err(InputError::Workspace {
                    axis,
                    min: a,
                    max: b,
                });
            }
        }
        Ok(Self { min: lo, max: hi })
    }

    /// How many task coordinates it spans.
    pub fn dim(&self) -> usize {
        self.min.len()
    }

    /// Its middle.
    pub fn middle(&self) -> Pose {
        Pose::from_fn(self.dim(), |k| 0.5 * (self.min[k] + self.max[k]))
    }
}

/// What a 3D view draws: the role of a shape picks its colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A passive link or joint.
    Link,
    /// The base or the platform plate.
    Plate,
    /// An actuator of group `k` (the group's colour).
    Group(usize),
    /// A joint beyond its limits.
    Fault,
}

/// One shape of a drawing (m; radii as the renderer takes them).
#[derive(Clone, Debug, PartialEq)]
pub enum Stroke {
    /// A ball.
    Sphere {
        /// Centre.
        center: P3,
        /// Radius.
        radius: f32,
        /// Colour role.
        role: Role,
    },
    /// A cylinder from `a` to `b`.
    Cylinder {
        /// One end.
        a: P3,
        /// The other end.
        b: P3,
        /// Radius.
        radius: f32,
        /// Colour role.
        role: Role,
    },
    /// A flat convex plate through `points`.
    Plate {
        /// Its corners, in order.
        points: Vec<P3>,
        /// Colour role.
        role: Role,
    },
    /// A frame's three axes at `origin`.
    Axes {
        /// Where.
        origin: P3,
        /// Their length.
        length: f64,
    },
}

/// What the 3D view draws of a mechanism at a pose, in drawing order, and
/// which joints are beyond their limits.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Drawing {
    /// The shapes.
    pub strokes: Vec<Stroke>,
    /// One flag per actuated joint: beyond its limits.
    pub faults: Vec<bool>,
}

impl Drawing {
    /// The sphere around every shape (centre, radius; m), or `None` for a
    /// drawing of nothing (or of points not finite).
    pub fn bounds(&self) -> Option<(P3, f64)> {
        let mut pts: Vec<(P3, f64)> = Vec::new();
        for s in &self.strokes {
            match s {
                Stroke::Sphere { center, radius, .. } => pts.push((*center, f64::from(*radius))),
                Stroke::Cylinder { a, b, radius, .. } => {
                    pts.push((*a, f64::from(*radius)));
                    pts.push((*b, f64::from(*radius)));
                }
                Stroke::Plate { points, .. } => pts.extend(points.iter().map(|p| (*p, 0.0))),
                Stroke::Axes { origin, length, .. } => pts.push((*origin, *length)),
            }
        }
        pts.retain(|(p, r)| p.iter().all(|v| v.is_finite()) && r.is_finite());
        if pts.is_empty() {
            return None;
        }
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for (p, r) in &pts {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k] - r);
                hi[k] = hi[k].max(p[k] + r);
            }
        }
        let c: P3 = std::array::from_fn(|k| 0.5 * (lo[k] + hi[k]));
        let r = pts
            .iter()
            .map(|(p, rr)| crate::vec3::norm(crate::vec3::sub(*p, c)) + rr)
            .fold(0.0, f64::max);
        Some((c, r))
    }

    /// A ball.
    pub fn sphere(&mut self, center: P3, radius: f32, role: Role) {
        self.strokes.push(Stroke::Sphere {
            center,
            radius,
            role,
        });
    }
    /// A cylinder.
    pub fn cylinder(&mut self, a: P3, b: P3, radius: f32, role: Role) {
        self.strokes.push(Stroke::Cylinder { a, b, radius, role });
    }
    /// A plate.
    pub fn plate(&mut self, points: Vec<P3>, role: Role) {
        self.strokes.push(Stroke::Plate { points, role });
    }
}

/// What evaluating a mechanism costs, in nanoseconds of wall time on the
/// reference machine (2 cores, every core busy; docs/RELIABILITY.md,
/// *Long jobs*): one pose of `gmi` or the atlas, with its interference
/// check, and one design of an atlas (a file compiles once per design).
/// An estimate from the work's size, set at or above what was measured
/// for the bundled mechanisms, so that `gmi` and the atlas refuse before
/// they start a job that would run past [`MAX_WORK_NS`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cost {
    /// One pose, ns.
    pub pose_ns: f64,
    /// Building one design, ns.
    pub build_ns: f64,
}

/// The largest job `gmi` and the atlas admit: about a minute of wall time
/// on the reference machine.
pub const MAX_WORK_NS: f64 = 60e9;

impl Cost {
    /// The polytope's part of a pose with `n` actuators in 3-D: the
    /// zonotope's facets visit pairs of generators against every
    /// generator (`n³`); the consistent polytope's vertex enumeration
    /// visits triples of its `2n` planes against every plane
    /// (`(2n)⁴/6`). Fitted to the mixed 3-RPC (6 actuators: 0.46 µs sum,
    /// 11.4 µs consistent) and the PU-3RPR (4: 6.5 µs consistent).
    #[allow(clippy::cast_precision_loss)]
    pub fn polytope_ns(n: usize, polytope: PolytopeKind) -> f64 {
        let n = n as f64;
        match polytope {
            PolytopeKind::Sum => 300.0 + n.powi(3),
            PolytopeKind::Consistent => 6500.0 + 0.25 * (2.0 * n).powi(4),
        }
    }

    /// [`Self::polytope_ns`] in `d` task dimensions: the same up to 3;
    /// above, the n-D code's: the volume's `C(n, d)` determinants of
    /// `d³`, and the consistent polytope's `C(2n, d)` systems of `d³`
    /// with their tests against the `2n` planes, about 5 ns each (the
    /// Gough–Stewart's 6 slabs in 6-D measured 1.2 ms a pose).
    #[allow(clippy::cast_precision_loss)]
    pub fn polytope_ns_in(d: usize, n: usize, polytope: PolytopeKind) -> f64 {
        if d <= 3 {
            return Self::polytope_ns(n, polytope);
        }
        let choose = |p: usize, k: usize| -> f64 {
            (0..k.min(p)).fold(1.0, |acc, i| acc * (p - i) as f64 / (i + 1) as f64)
        };
        let df = d as f64;
        match polytope {
            PolytopeKind::Sum => 300.0 + choose(n, d) * df.powi(3),
            PolytopeKind::Consistent => {
                6500.0 + 5.0 * choose(2 * n, d) * (df.powi(3) + 2.0 * n as f64 * df)
            }
        }
    }

    /// A job of `designs` designs over `samples` poses each, ns.
    #[allow(clippy::cast_precision_loss)]
    pub fn job_ns(&self, designs: usize, samples: usize) -> f64 {
        designs as f64 * (self.build_ns + samples as f64 * self.pose_ns)
    }

    /// `Err` when a job of `designs` × `samples` would run past
    /// [`MAX_WORK_NS`]: one line with the estimate and its parts.
    ///
    /// # Errors
    /// [`InputError::TooSlow`].
    pub fn check(
        &self,
        what: &'static str,
        designs: usize,
        samples: usize,
    ) -> Result<(), InputError> {
        let ns = self.job_ns(designs, samples);
        if ns.is_nan() || ns > MAX_WORK_NS {
            return Err(InputError::TooSlow {
                what,
                seconds: ns * 1e-9,
                limit: MAX_WORK_NS * 1e-9,
                hint: if designs > 1 {
                    "fewer designs or a coarser grid"
                } else {
                    "a coarser grid, or the sum polytope"
                },
                detail: if designs > 1 {
                    format!(
                        "{designs} designs × ({} s to build + {samples} poses × {} µs)",
                        crate::numfmt::fixed(self.build_ns * 1e-9, 3),
                        crate::numfmt::fixed(self.pose_ns * 1e-3, 2)
                    )
                } else {
                    format!(
                        "{samples} poses × {} µs",
                        crate::numfmt::fixed(self.pose_ns * 1e-3, 2)
                    )
                },
            });
        }
        Ok(())
    }
}

/// A mechanism: what it is and what it does at a pose. Object safe; the
/// built-ins are in [`crate::robots`].
pub trait Mechanism: Send + Sync + fmt::Debug {
    /// Its name in the command line and in files, e.g. `rpc3`.
    fn id(&self) -> &str;
    /// Its name for people, e.g. `3-RPC`.
    fn title(&self) -> &str;
    /// Its task coordinates, 1 to [`crate::pose::MAX_TASK`] of them: a
    /// pose has one value per coordinate.
    fn task(&self) -> &[TaskCoord];
    /// The unit of `m`, the whole task polytope's volume.
    fn volume_unit(&self) -> &str;
    /// The default workspace box of `gmi` and the atlas.
    fn workspace(&self) -> Workspace;
    /// The pose a view opens at: the middle of the workspace unless the
    /// mechanism names another.
    fn home(&self) -> Pose {
        self.workspace().middle()
    }

    /// The geometry parameters a design study may set by name.
    fn params(&self) -> &[Name];
    /// What parameter `name` is: its label for people (`base radius
    /// r_a`), its unit and its kind (the bounds of its values); `None` for
    /// a name that is not one of [`Self::params`].
    fn param_spec(&self, name: &str) -> Option<ParamSpec>;
    /// The value of parameter `name`.
    fn param(&self, name: &str) -> Option<f64>;
    // A design has three forms, each for its own reader: `design` (what
    // rebuilds it: persisted, in links and atlas jobs; a file's holds its
    // text), `geometry_json` (the `geometry` of the reports: no text, no
    // variant) and a built mechanism (`with_params`). `design_with` is the
    // atlas's: names checked, the whole not, so that a bad design is one
    // cell's error and not the job's. `with_params` is not
    // `design_with` + the registry's build: a file's copy shares its
    // compiled tape instead of compiling its text again.

    /// A copy with parameters set, the result checked as a whole.
    ///
    /// # Errors
    /// An unknown name (in words, with the known ones) or a geometry the
    /// model cannot take.
    fn with_params(&self, values: &[(&str, f64)]) -> Result<Box<dyn Mechanism>, InputError>;
    /// Its design with parameters set, each name checked but not the
    /// geometry as a whole (an atlas checks each of its cells).
    ///
    /// # Errors
    /// An unknown name, in words with the known ones.
    fn design_with(&self, values: &[(&str, f64)]) -> Result<Design, InputError>;
    /// For a parameter that is a speed limit: the actuators it sets (each
    /// to ±value), else `None`.
    fn speed_param(&self, _name: &str) -> Option<std::ops::Range<usize>> {
        None
    }
    /// Its geometry as a serde value (the `geometry` of the JSON reports):
    /// by default its design's `geometry` field.
    fn geometry_json(&self) -> serde_json::Value {
        self.design()
            .value
            .get("geometry")
            .cloned()
            .unwrap_or_default()
    }
    /// Its design: the serialised form the registry rebuilds it from.
    fn design(&self) -> Design;

    /// The actuators, in order (groups contiguous).
    fn actuators(&self) -> Vec<Actuator>;
    /// The default limits, one per actuator.
    fn default_limits(&self) -> Vec<Limit> {
        self.actuators().into_iter().map(|a| a.limit).collect()
    }
    /// The parts of the task space whose projections are reported apart
    /// (none when every task row has one unit).
    fn parts(&self) -> &[Part] {
        &[]
    }
    /// Its variants (none for most mechanisms): each a field of its
    /// design with the values it takes.
    fn variants(&self) -> &'static [Variant] {
        &[]
    }
    /// The part `m` is measured over, if not the whole polytope.
    fn measured_part(&self) -> Option<&Part> {
        None
    }
    /// The body sizes its bodies use, with their defaults (the margin
    /// among them where it has bodies): what `--bodies` and the app's
    /// Bodies panel offer, and the order of [`Sizes`].
    fn body_sizes(&self) -> &[BodySize];

    /// The actuator coordinates at `pose`, whether or not within their
    /// limits (m or rad).
    fn joints(&self, pose: &[f64]) -> Vec<f64>;
    /// The velocity model at `pose` with `limits`.
    ///
    /// # Errors
    /// Out of reach, a wrong number of limits, or a singular group.
    fn velocity_model(
        &self,
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError>;
    /// The bodies at `pose`, as they stand (also out of reach).
    fn bodies(&self, pose: &[f64], sizes: &Sizes) -> BodyScene;
    /// Whether it has bodies at all (a file may declare none: then nothing
    /// is checked for interference, which is not an error of the pose).
    fn declares_bodies(&self) -> bool {
        true
    }
    /// What the 3D view draws at `pose` (as it stands, also out of
    /// reach: the joints beyond their limits are faults); nothing at a
    /// pose that is not finite.
    fn drawing(&self, pose: &[f64], sizes: &Sizes) -> Drawing;
    /// The one per-pose evaluation ([`evaluate`]): what `want` asks for at
    /// `pose`, with one order of exclusions — out of reach, then
    /// interference (where `m` has bodies), then a singular or unbounded
    /// polytope. Each mechanism forwards to [`evaluate`] with itself (its
    /// [`Kinematics`]: its limbs solved once per pose).
    ///
    /// # Errors
    /// Why the pose has none.
    fn evaluate(
        &self,
        data: &mut Data,
        pose: &[f64],
        m: &Measure<'_>,
        want: Want<'_>,
    ) -> Result<Evaluated, KinematicsError>;
    /// `m` at `pose` ([`measure`]), in the caller's workspace.
    ///
    /// # Errors
    /// Why the pose has no `m`.
    fn volume(
        &self,
        data: &mut Data,
        pose: &[f64],
        m: &Measure<'_>,
    ) -> Result<f64, KinematicsError> {
        Ok(match self.evaluate(data, pose, m, Want::Volume)? {
            Evaluated::Volume(v) => v,
            Evaluated::Summary(s) => s.volume,
            Evaluated::Indices(i) => i.summary.volume,
            Evaluated::Report(_) | Evaluated::Parts(_) => self.summary(data, pose, m)?.volume,
        })
    }
    /// `m`, μ and ζ at `pose` ([`measure`]), in the caller's workspace.
    ///
    /// # Errors
    /// Why the pose has none.
    fn summary(
        &self,
        data: &mut Data,
        pose: &[f64],
        m: &Measure<'_>,
    ) -> Result<PolytopeIndices, KinematicsError> {
        match self.evaluate(data, pose, m, Want::Summary)? {
            Evaluated::Summary(s) => Ok(s),
            Evaluated::Indices(i) if m.rows.is_none() => Ok(i.summary),
            _ => measure_summary_of_model(self, pose, m),
        }
    }
    /// Every index at `pose` (eq. 2.1–3.5: w, κ⁻¹, m, μ, ζ, the groups'
    /// volumes) of the whole polytope, with the exclusions of
    /// [`Mechanism::evaluate`] (so a pose singular and interfering is
    /// interfering here as in the GMI).
    ///
    /// # Errors
    /// Why the pose has none.
    fn indices(&self, pose: &[f64], m: &Measure<'_>) -> Result<Indices, KinematicsError> {
        match self.evaluate(&mut Data::new(), pose, m, Want::Indices)? {
            Evaluated::Indices(i) => Ok(*i),
            _ => Ok(self.velocity_model(pose, m.limits)?.indices(m.polytope)?),
        }
    }
    /// What a report of `pose` shows ([`Report`]: the velocity model, the
    /// bodies and whether they interfere), from one solve of the limbs,
    /// with the exclusions of [`Mechanism::evaluate`] but for
    /// interference, which it names instead (an interfering pose is
    /// reported with its pair).
    ///
    /// # Errors
    /// Out of reach (or a body without a value at the pose).
    fn report(&self, pose: &[f64], m: &Measure<'_>) -> Result<Report, KinematicsError> {
        let mut data = Data::new();
        match self.evaluate(&mut data, pose, m, Want::Report)? {
            Evaluated::Report(r) => Ok(*r),
            _ => {
                let scene = m.bodies.map(|b| self.bodies(pose, &b));
                let interference = match (&scene, m.bodies) {
                    (Some(s), Some(b)) => check_scene(s, b.margin).err(),
                    _ => None,
                };
                let unchecked = Measure { bodies: None, ..*m };
                Ok(Report {
                    summary: self.summary(&mut data, pose, &unchecked),
                    model: self.velocity_model(pose, m.limits),
                    scene,
                    interference,
                })
            }
        }
    }
    /// What a pose and a design of it cost ([`Cost`]). The default: a
    /// closed-form kinematics of about 1 µs with its bodies, and the
    /// polytope's [`Cost::polytope_ns`].
    fn cost(&self, polytope: PolytopeKind) -> Cost {
        Cost {
            pose_ns: 1000.0
                + Cost::polytope_ns_in(self.task().len(), self.actuators().len(), polytope),
            build_ns: 1000.0,
        }
    }
}

/// A mechanism's workspace for its evaluations (Pinocchio's `Data` beside
/// its `Model`): the buffers its kinematics writes at a pose
/// ([`Kinematics::Data`]), made once by a caller that evaluates many
/// poses (a piece of a grid, an atlas cell, a plot, a plan) and passed to
/// each [`Mechanism::evaluate`], so that no pose allocates and nothing is
/// kept in hidden per-thread state. It holds what the mechanism it was
/// last used with put in it: a workspace that is empty or holds another
/// mechanism's kind is made over at its first use (a described mechanism
/// also starts it over for another design).
#[derive(Default)]
pub struct Data(Option<Box<dyn std::any::Any + Send>>);

impl fmt::Debug for Data {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.0.is_some() {
            "Data(..)"
        } else {
            "Data(empty)"
        })
    }
}

impl Data {
    /// An empty workspace (nothing allocated until a mechanism uses it).
    pub fn new() -> Self {
        Self::default()
    }

    /// The workspace as a `T`, made (`T::default()`) if it holds anything
    /// else.
    pub fn get<T: Default + Send + 'static>(&mut self) -> &mut T {
        let slot = self.0.get_or_insert_with(|| Box::new(T::default()));
        if !slot.is::<T>() {
            *slot = Box::new(T::default());
        }
        match slot.downcast_mut::<T>() {
            Some(t) => t,
            None => unreachable!("the workspace was just made a T"),
        }
    }
}

/// What a mechanism's kinematics gives the one per-pose evaluation
/// ([`evaluate`]): its limbs solved once, then the bodies and the polytope
/// from that solution, each step writing in the caller's workspace
/// ([`Self::Data`]).
pub trait Kinematics {
    /// The limbs at a pose.
    type Solved;
    /// What its evaluations write at a pose ([`Data`]): `()` for a closed
    /// form.
    type Data: Default + Send + 'static;
    /// Solve the pose, within the joint limits.
    ///
    /// # Errors
    /// Out of reach, or a bad pose.
    fn solve(&self, data: &mut Self::Data, pose: &[f64]) -> Result<Self::Solved, KinematicsError>;
    /// `Err(Interference)` when two bodies are closer than the margin.
    ///
    /// # Errors
    /// [`KinematicsError::Interference`].
    fn check_bodies(
        &self,
        data: &mut Self::Data,
        solved: &Self::Solved,
        pose: &[f64],
        sizes: &Sizes,
    ) -> Result<(), KinematicsError> {
        check_scene(&self.scene(data, solved, pose, sizes)?, sizes.margin)
    }
    /// The bodies of the limbs solved at `pose`.
    ///
    /// # Errors
    /// A body without a valid value at the pose.
    fn scene(
        &self,
        data: &mut Self::Data,
        solved: &Self::Solved,
        pose: &[f64],
        sizes: &Sizes,
    ) -> Result<BodyScene, KinematicsError>;
    /// The mixed polytope (Minkowski sum of the groups' zonotopes, eq.
    /// 3.4–3.5).
    ///
    /// # Errors
    /// Wrong limits, or a singular group.
    fn mixed(
        &self,
        data: &mut Self::Data,
        solved: &Self::Solved,
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<Zonotope, KinematicsError>;
    /// The mixed polytope of a pose of more than 3 task coordinates (the
    /// n-D code); a mechanism of at most 3 never gets this call.
    ///
    /// # Errors
    /// Wrong limits, or a singular group; by default, that the mechanism
    /// has no such poses.
    fn mixed_high(
        &self,
        _data: &mut Self::Data,
        _solved: &Self::Solved,
        pose: &[f64],
        _limits: &[Limit],
    ) -> Result<ZonotopeN, KinematicsError> {
        Err(InputError::WrongLength {
            what: "pose",
            expected: 3,
            got: pose.len(),
        }
        .into())
    }
    /// The velocity model (for the consistent polytope).
    ///
    /// # Errors
    /// As [`Mechanism::velocity_model`].
    fn model(
        &self,
        data: &mut Self::Data,
        solved: &Self::Solved,
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError>;
}

/// `Err(Interference)` when two bodies of `scene` are closer than
/// `margin`.
///
/// # Errors
/// [`KinematicsError::Interference`] naming the pair.
pub fn check_scene(scene: &BodyScene, margin: f64) -> Result<(), KinematicsError> {
    check_bodies_of(&scene.bodies, &scene.pairs, margin)
}

/// [`check_scene`] of bodies and pairs held anywhere (a mechanism's
/// per-pose check with its bodies on the stack).
///
/// # Errors
/// [`KinematicsError::Interference`] naming the pair.
pub fn check_bodies_of(
    bodies: &[crate::interference::Body],
    pairs: &[(u8, u8)],
    margin: f64,
) -> Result<(), KinematicsError> {
    match crate::interference::interference_of(bodies, pairs, margin) {
        Some(c) => Err(KinematicsError::Interference {
            pair: c.pair,
            clearance: c.distance,
            margin,
        }),
        None => Ok(()),
    }
}

/// What `m` is at every pose: the limits, the polytope, the part of the
/// task space, and the bodies checked for interference.
#[derive(Clone, Copy, Debug)]
pub struct Measure<'a> {
    /// Speed limits, one per actuator.
    pub limits: &'a [Limit],
    /// Which polytope gives `m`.
    pub polytope: PolytopeKind,
    /// The task rows kept (a [`Part`]'s), or all.
    pub rows: Option<&'a [usize]>,
    /// The mechanism's body sizes checked for interference, resolved
    /// ([`BodySizes::resolve`]); `None`: the paper's model, joint limits
    /// only.
    pub bodies: Option<Sizes>,
}

impl<'a> Measure<'a> {
    /// The measure of `mechanism` (over its measured part), checked: one
    /// limit per actuator, valid limits and body sizes, and a polytope the
    /// part can take.
    ///
    /// # Errors
    /// The first bad setting.
    pub fn new(
        mechanism: &'a dyn Mechanism,
        limits: &'a [Limit],
        polytope: PolytopeKind,
        bodies: Option<&'a BodySizes>,
    ) -> Result<Self, InputError> {
        let n = mechanism.actuators().len();
        if limits.len() != n {
            return Err(InputError::WrongLength {
                what: "limits",
                expected: n,
                got: limits.len(),
            });
        }
        if let Some(b) = bodies {
            b.validate_for(mechanism.body_sizes())?;
        }
        let bodies = bodies.map(|b| b.resolve(mechanism.body_sizes()));
        let rows = mechanism.measured_part().map(|p| &p.rows[..]);
        Ok(Self {
            limits,
            polytope,
            rows,
            bodies,
        })
    }
}

/// The polytope `m` is measured on.
// Made and taken apart at every pose, on the stack: a box would be an
// allocation per pose (the zonotope holds its generators inline).
#[allow(clippy::large_enum_variant)]
enum Measured {
    Zonotope(Zonotope),
    /// A zonotope of more than 3 dimensions (the n-D code).
    High(ZonotopeN),
    Slabs(SlabPolytope),
    /// The consistent polytope's projection on a part, measured.
    Projected(PolytopeIndices),
}

/// The one per-pose evaluation: solve, then interference, then the
/// polytope (eq. 3.4–3.5, or the consistent one), projected on the part.
///
/// Inlined into its callers, as are the 3-RPC's `mixed` and
/// `Zonotope::new` on its way: the zonotope (its generators inline, about
/// 330 bytes) otherwise went through several returns and enum wrappings,
/// each copy a `memcpy`, which a profile of the GMI put at a quarter of
/// its time; with
/// them inlined the copies go, and the GMI 41³ of the mixed 3-RPC took
/// 9.2 ms against 12.3 ms (criterion, back to back), the same to the bit.
#[inline(always)]
fn polytope<K: Kinematics + ?Sized>(
    k: &K,
    data: &mut K::Data,
    pose: &[f64],
    m: &Measure<'_>,
) -> Result<Measured, KinematicsError> {
    let solved = k.solve(data, pose)?;
    if let Some(b) = &m.bodies {
        k.check_bodies(data, &solved, pose, b)?;
    }
    polytope_of(k, data, &solved, pose, m)
}

/// The measured polytope of limbs solved at `pose` (their bodies checked).
// Inlined as `polytope` is: returned by value, the zonotope (its
// generators inline) is a copy of about 1.6 KB per pose (the GMI of the
// 3-RPC took 1.17x as long with this out of line). Not in the browser's
// build, whose size has a budget (the copies added 20 KB gzip).
#[cfg_attr(not(target_arch = "wasm32"), inline(always))]
fn polytope_of<K: Kinematics + ?Sized>(
    k: &K,
    data: &mut K::Data,
    solved: &K::Solved,
    pose: &[f64],
    m: &Measure<'_>,
) -> Result<Measured, KinematicsError> {
    Ok(match m.polytope {
        PolytopeKind::Sum if pose.len() > 3 => {
            let z = k.mixed_high(data, solved, pose, m.limits)?;
            match m.rows {
                Some(rows) => {
                    let p = z.project(rows)?;
                    match p.to_zonotope() {
                        Some(low) => Measured::Zonotope(low),
                        None => Measured::High(p),
                    }
                }
                None => Measured::High(z),
            }
        }
        PolytopeKind::Sum => {
            let z = k.mixed(data, solved, pose, m.limits)?;
            Measured::Zonotope(match m.rows {
                Some(rows) => z.project(rows)?,
                None => z,
            })
        }
        // Above 3 task coordinates the n-D slabs' indices.
        PolytopeKind::Consistent if pose.len() > 3 => Measured::Projected(
            k.model(data, solved, pose, m.limits)?
                .part_summary(PolytopeKind::Consistent, m.rows)?,
        ),
        PolytopeKind::Consistent => {
            let s = k
                .model(data, solved, pose, m.limits)?
                .consistent_polytope()?;
            match m.rows {
                Some(rows) => Measured::Projected(s.project_summary(rows)?),
                None => Measured::Slabs(s),
            }
        }
    })
}

/// What an evaluation at a pose is asked for, cheapest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Want<'a> {
    /// `m` alone (the GMI, an atlas cell): no vertices or facets.
    Volume,
    /// `m`, μmin, μmax, ζ (of the measured part, where there is one).
    Summary,
    /// Every index of the whole polytope (the readouts, the plots).
    Indices,
    /// What a report shows ([`Report`]): the velocity model and the
    /// bodies (`index`, the app's readouts).
    Report,
    /// `m`, μmin, μmax, ζ of the whole polytope and of its projection on
    /// each of these parts (sec. 3.3), from the one polytope the pose
    /// has: what `index` reports of a task whose rows mix units, without
    /// the report's velocity model.
    Parts(&'a [Part]),
}

/// The whole polytope's indices at a pose and each part's ([`Want::Parts`]).
#[derive(Clone, Debug, PartialEq)]
pub struct WithParts {
    /// The whole polytope's (its measure's part aside).
    pub whole: PolytopeIndices,
    /// Each part's projection, in the order asked, or why it has none.
    pub parts: Vec<Result<PolytopeIndices, crate::polytope::PolytopeError>>,
}

/// What a report of one pose shows, from one solve of the limbs.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The measured polytope's `m`, μ and ζ, or why the pose has none
    /// past its reach (singular, unbounded; interference aside: see
    /// [`Self::interference`]) — what `gmi` counts.
    pub summary: Result<PolytopeIndices, KinematicsError>,
    /// The velocity model (the polytopes, their meshes, their parts), or
    /// why there is none.
    pub model: Result<VelocityModel, KinematicsError>,
    /// The bodies at the pose, where the measure has sizes.
    pub scene: Option<BodyScene>,
    /// The pair of bodies closer than the margin, as the one evaluation
    /// classifies it ([`KinematicsError::Interference`]).
    pub interference: Option<KinematicsError>,
}

/// What an evaluation gives: what was asked for.
#[derive(Clone, Debug, PartialEq)]
pub enum Evaluated {
    /// [`Want::Volume`].
    Volume(f64),
    /// [`Want::Summary`].
    Summary(PolytopeIndices),
    /// [`Want::Indices`].
    Indices(Box<Indices>),
    /// [`Want::Report`].
    Report(Box<Report>),
    /// [`Want::Parts`].
    Parts(Box<WithParts>),
}

/// The one per-pose evaluation of a mechanism's [`Kinematics`]: its limbs
/// solved once, then its bodies checked (where `m` has them), then the
/// polytope and what `want` asks of it.
///
/// # Errors
/// Out of reach first, then interference, then singular or unbounded.
pub fn evaluate<K: Kinematics + ?Sized>(
    k: &K,
    data: &mut K::Data,
    pose: &[f64],
    m: &Measure<'_>,
    want: Want<'_>,
) -> Result<Evaluated, KinematicsError> {
    match want {
        Want::Parts(parts) => {
            // The whole (not the measure's own part), once; each part its
            // projection.
            let whole = Measure { rows: None, ..*m };
            let solved = k.solve(data, pose)?;
            if let Some(b) = &m.bodies {
                k.check_bodies(data, &solved, pose, b)?;
            }
            let with = match polytope_of(k, data, &solved, pose, &whole)? {
                Measured::Zonotope(z) => WithParts {
                    whole: z.summary(),
                    parts: parts
                        .iter()
                        .map(|p| Ok(z.project(&p.rows[..])?.summary()))
                        .collect(),
                },
                Measured::High(z) => WithParts {
                    whole: z.summary()?,
                    parts: parts
                        .iter()
                        .map(|p| {
                            let q = z.project(&p.rows[..])?;
                            match q.to_zonotope() {
                                Some(low) => Ok(low.summary()),
                                None => q.summary(),
                            }
                        })
                        .collect(),
                },
                Measured::Slabs(s) => WithParts {
                    whole: s.summary()?,
                    parts: parts
                        .iter()
                        .map(|p| s.project_summary(&p.rows[..]))
                        .collect(),
                },
                // The n-D consistent polytope's, measured through its
                // model (its vertices' hull per part).
                Measured::Projected(whole) => {
                    let model = k.model(data, &solved, pose, m.limits)?;
                    WithParts {
                        whole,
                        parts: parts
                            .iter()
                            .map(|p| model.part_summary(m.polytope, Some(&p.rows[..])))
                            .collect(),
                    }
                }
            };
            Ok(Evaluated::Parts(Box::new(with)))
        }
        Want::Volume => measure(k, data, pose, m).map(Evaluated::Volume),
        Want::Summary => measure_summary(k, data, pose, m).map(Evaluated::Summary),
        Want::Indices => {
            let solved = k.solve(data, pose)?;
            if let Some(b) = &m.bodies {
                k.check_bodies(data, &solved, pose, b)?;
            }
            let model = k.model(data, &solved, pose, m.limits)?;
            Ok(Evaluated::Indices(Box::new(model.indices(m.polytope)?)))
        }
        Want::Report => {
            let solved = k.solve(data, pose)?;
            let scene = match &m.bodies {
                Some(b) => Some(k.scene(data, &solved, pose, b)?),
                None => None,
            };
            // As `check_bodies` classifies (each is `check_scene` of this
            // scene).
            let interference = match (&scene, m.bodies) {
                (Some(s), Some(b)) => check_scene(s, b.margin).err(),
                _ => None,
            };
            let summary = polytope_of(k, data, &solved, pose, m).and_then(|p| {
                Ok(match p {
                    Measured::Zonotope(z) => z.summary(),
                    Measured::High(z) => z.summary()?,
                    Measured::Slabs(s) => s.summary()?,
                    Measured::Projected(p) => p,
                })
            });
            Ok(Evaluated::Report(Box::new(Report {
                summary,
                model: k.model(data, &solved, pose, m.limits),
                scene,
                interference,
            })))
        }
    }
}

/// The summary through the velocity model, for a mechanism whose
/// [`Mechanism::evaluate`] answered with something else.
fn measure_summary_of_model<M: Mechanism + ?Sized>(
    mech: &M,
    pose: &[f64],
    m: &Measure<'_>,
) -> Result<PolytopeIndices, KinematicsError> {
    let model = mech.velocity_model(pose, m.limits)?;
    Ok(model.part_summary(m.polytope, m.rows)?)
}

/// `m` at `pose`: the volume of the measured polytope (eq. 3.5), or why
/// the pose has none.
///
/// # Errors
/// Out of reach first, then interference, then singular or unbounded.
pub fn measure<K: Kinematics + ?Sized>(
    k: &K,
    data: &mut K::Data,
    pose: &[f64],
    m: &Measure<'_>,
) -> Result<f64, KinematicsError> {
    Ok(match polytope(k, data, pose, m)? {
        Measured::Zonotope(z) => z.volume(),
        Measured::High(z) => z.volume()?,
        Measured::Slabs(s) => s.volume()?,
        Measured::Projected(p) => p.volume,
    })
}

/// `m`, μmin, μmax and ζ at `pose` (eq. 3.1–3.5), as [`measure`].
///
/// # Errors
/// As [`measure`].
pub fn measure_summary<K: Kinematics + ?Sized>(
    k: &K,
    data: &mut K::Data,
    pose: &[f64],
    m: &Measure<'_>,
) -> Result<PolytopeIndices, KinematicsError> {
    Ok(match polytope(k, data, pose, m)? {
        Measured::Zonotope(z) => z.summary(),
        Measured::High(z) => z.summary()?,
        Measured::Slabs(s) => s.summary()?,
        Measured::Projected(p) => p,
    })
}

/// A mechanism in its serialised form: its name and its design, as
/// `{"rpc3": {...}}`. Built by `Design::build` through the registry
/// ([`crate::robots::BUILTINS`]; an unknown name is an error there).
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    /// The mechanism's name ([`Mechanism::id`]).
    pub id: String,
    /// Its design (geometry and variant), as the mechanism writes it.
    pub value: serde_json::Value,
}

/// One built-in mechanism: its name and how to build it.
#[derive(Clone, Copy)]
pub struct Builtin {
    /// [`Mechanism::id`].
    pub id: &'static str,
    /// The default design.
    pub default: fn() -> Box<dyn Mechanism>,
    /// From a design's value.
    pub from_design: fn(&serde_json::Value) -> Result<Box<dyn Mechanism>, InputError>,
}

impl Serialize for Design {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(1))?;
        m.serialize_entry(&self.id, &self.value)?;
        m.end()
    }
}

impl<'de> Deserialize<'de> for Design {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let map = serde_json::Map::<String, serde_json::Value>::deserialize(d)?;
        let mut it = map.into_iter();
        match (it.next(), it.next()) {
            (Some((id, value)), None) => Ok(Self { id, value }),
            _ => Err(D::Error::custom(
                "a design is one mechanism's name with its design",
            )),
        }
    }
}

/// A design value's field `name`, deserialised (its default when absent).
///
/// # Errors
/// A field of the wrong shape.
pub fn design_field<T: serde::de::DeserializeOwned + Default>(
    value: &serde_json::Value,
    name: &str,
) -> Result<T, InputError> {
    match value.get(name) {
        None => Ok(T::default()),
        Some(v) => T::deserialize(v).map_err(|e| InputError::UnknownParameter {
            name: format!("{name}: {}", crate::error::one_line(&e.to_string(), 80)),
            known: Name::new("the design's fields"),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A report is the one evaluation's classification and numbers from
    /// one solve: with a margin above the 3-RPC's clearance at its home
    /// pose (0.023 m) it names the interference that `summary` refuses the
    /// pose for, and keeps the pose's model; elsewhere its summary is
    /// `summary`'s; its model is the mechanism's, its scene the
    /// mechanism's bodies.
    #[test]
    fn a_report_classifies_as_the_one_evaluation() {
        use crate::robots::rpc3::Rpc3Mechanism;
        let m = Rpc3Mechanism::default();
        let limits = m.default_limits();
        let wide = BodySizes::default().with("margin", 0.03);
        let (mut interfering, mut clear) = (0, 0);
        for sizes in [BodySizes::default(), wide] {
            let measure = Measure::new(&m, &limits, PolytopeKind::Sum, Some(&sizes)).unwrap();
            for pose in [[0.0, 0.0, 0.5], [0.05, -0.02, 0.45], [0.07, 0.07, 0.6]] {
                let r = m.report(&pose, &measure).unwrap();
                match m.summary(&mut Data::new(), &pose, &measure) {
                    Err(e @ KinematicsError::Interference { .. }) => {
                        assert_eq!(r.interference, Some(e));
                        interfering += 1;
                    }
                    Ok(s) => {
                        assert_eq!(r.interference, None);
                        assert_eq!(r.summary, Ok(s));
                        clear += 1;
                    }
                    Err(e) => panic!("{pose:?}: {e}"),
                }
                assert_eq!(r.model, m.velocity_model(&pose, &limits));
                assert_eq!(
                    r.scene,
                    Some(m.bodies(&pose, &sizes.resolve(m.body_sizes())))
                );
            }
            assert!(
                m.report(&[0.0, 0.0, 0.9], &measure).is_err(),
                "out of reach"
            );
        }
        assert!(
            interfering > 0 && clear > 0,
            "{interfering} interfering, {clear} clear"
        );
    }

    /// The sphere around a ball and a rod: the rod's ends with its radius,
    /// the ball's centre with its own; nothing for an empty drawing or one
    /// whose points are not finite.
    #[test]
    fn a_drawings_bounds_hold_its_shapes() {
        let mut d = Drawing::default();
        assert_eq!(d.bounds(), None);
        d.cylinder([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.5, Role::Link);
        d.sphere([0.0, 0.0, 2.0], 0.25, Role::Link);
        let (c, r) = d.bounds().unwrap();
        // The box: x ±1.5, y ±0.5, z −0.5 … 2.25: centre (0, 0, 0.875).
        assert!((c[2] - 0.875).abs() < 1e-12 && c[0].abs() < 1e-12, "{c:?}");
        for (p, pr) in [
            ([-1.0, 0.0, 0.0], 0.5),
            ([1.0, 0.0, 0.0], 0.5),
            ([0.0, 0.0, 2.0], 0.25),
        ] {
            assert!(crate::vec3::norm(crate::vec3::sub(p, c)) + pr <= r + 1e-12);
        }
        let mut bad = Drawing::default();
        bad.sphere([f64::NAN, 0.0, 0.0], 1.0, Role::Link);
        assert_eq!(bad.bounds(), None);
    }
}
