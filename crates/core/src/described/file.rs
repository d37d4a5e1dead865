//! The mechanism file's shape, as serde reads it from TOML
//! (docs/MECHANISM-FILES.md is its reference).

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

/// An expression: a number, or a text in the expression language.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum ExprText {
    /// A literal.
    Number(f64),
    /// An expression.
    Text(String),
}

/// An expression with its place in the file.
pub type Ex = Spanned<ExprText>;

/// A whole file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct File {
    /// Its name for people, e.g. `3-RPC`.
    pub name: String,
    /// Its short name in reports (letters, digits, `-`, `_`).
    pub id: String,
    /// Where it comes from: the reference it is taken from.
    pub source: String,
    /// A sentence on what it is.
    #[serde(default)]
    pub description: String,
    /// Exactly three task coordinates.
    pub task: Vec<TaskSpec>,
    /// The default workspace box (default: the task coordinates' ranges).
    pub workspace: Option<WorkspaceSpec>,
    /// The geometry parameters, in order.
    #[serde(default)]
    pub parameter: Vec<ParamSpec>,
    /// Named quantities: expressions in the pose, the parameters and each
    /// other.
    #[serde(default)]
    pub quantities: BTreeMap<String, Ex>,
    /// The actuator groups, in order.
    pub group: Vec<GroupSpec>,
    /// How the forward map is formed.
    #[serde(default)]
    pub forward: Option<ForwardSpec>,
    /// Passive joints with limits: the pose is out of reach beyond them.
    #[serde(default)]
    pub constraint: Vec<ConstraintSpec>,
    /// Loop-closure residuals.
    #[serde(default)]
    pub closure: ClosureSpec,
    /// Parts of the task space reported apart (rows that share a unit).
    #[serde(default)]
    pub part: Vec<PartSpec>,
    /// The bodies, for the 3D view and the interference check.
    #[serde(default)]
    pub body: Vec<BodySpec>,
    /// Which bodies are checked against each other.
    #[serde(default)]
    pub interference: InterferenceSpec,
    /// Extra shapes for the 3D view.
    #[serde(default)]
    pub draw: Vec<DrawSpec>,
}

/// Loop-closure residuals: expressions that vanish at every pose the
/// inverse kinematics solves (the tests check them).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClosureSpec {
    /// The residuals.
    #[serde(default)]
    pub residuals: Vec<Ex>,
}

/// The interference check.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterferenceSpec {
    /// The pairs of bodies checked, by name (a name ending in `*` is a
    /// prefix: `leg *` is every leg).
    #[serde(default)]
    pub pairs: Vec<[String; 2]>,
}

/// One task coordinate.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// Its name in expressions, e.g. `alpha`.
    pub name: String,
    /// How it is shown, e.g. `α` (default: the name).
    pub symbol: Option<String>,
    /// `m` or `rad`.
    pub unit: String,
    /// `axial` or `angular`.
    pub kind: crate::mechanism::CoordKind,
    /// The range a pose slider spans.
    pub range: [f64; 2],
}

/// A workspace box.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceSpec {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

/// One geometry parameter.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamSpec {
    /// Its name in expressions.
    pub name: String,
    /// Its label for people (default: the name).
    #[serde(default)]
    pub label: String,
    /// Its unit.
    #[serde(default)]
    pub unit: String,
    /// Its default value.
    pub default: f64,
    /// The values it may take (default: within ±1e3).
    pub bounds: Option<[f64; 2]>,
}

/// One group of actuators of one kind.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupSpec {
    /// Its name, e.g. `prismatic`.
    pub name: String,
    /// `prismatic` or `revolute`.
    pub kind: crate::indices::ActuatorKind,
    /// Its actuators, in order.
    pub actuator: Vec<ActuatorSpec>,
}

/// One actuator.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Its speed's symbol, e.g. `ḋ1`.
    pub name: String,
    /// Its joint's name in messages, e.g. `leg 1` (default: the name).
    pub joint: Option<String>,
    /// Its coordinate: an expression in the pose.
    pub coordinate: Ex,
    /// The coordinate's limits, expressions in the parameters; beyond them
    /// the pose is out of reach.
    pub range: Option<[Ex; 2]>,
    /// Its default speed limit: `v` (±v), `[min, max]`, or a parameter's
    /// name (± that parameter, which the atlas may vary).
    pub speed: SpeedSpec,
}

/// A speed limit.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum SpeedSpec {
    /// `±v`.
    Symmetric(f64),
    /// `[min, max]`.
    Range([f64; 2]),
    /// `±parameter`.
    Param(String),
}

/// How the forward map (task speeds from actuator speeds) is formed.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ForwardSpec {
    /// Each group's own inverse (each group has one actuator per task
    /// coordinate): `J_g = A_g⁻¹`, the paper's eq. 4.2–4.5.
    PerGroup,
    /// The pseudo-inverse of all the groups' rows stacked, `J = A⁺`
    /// (the PU-3RPR's, sec. 8); the groups are its column blocks.
    Stacked,
}

/// A passive joint with limits.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    /// Its name in messages.
    pub name: String,
    /// Its value: an expression in the pose.
    pub value: Ex,
    /// Its limits, expressions in the parameters.
    pub range: [Ex; 2],
}

/// A part of the task space.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartSpec {
    /// Its name, e.g. `axial`.
    pub name: String,
    /// The task coordinates it keeps, by name.
    pub rows: Vec<String>,
}

/// One body.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Its name, unique.
    pub name: String,
    /// A capsule: the two ends of its axis (vector expressions).
    pub capsule: Option<[Ex; 2]>,
    /// A disc (a flat cylinder): its centre.
    pub center: Option<Ex>,
    /// The disc's axis (normalised).
    pub axis: Option<Ex>,
    /// Radius: an expression in the parameters, the pose and the body
    /// sizes.
    pub radius: Ex,
    /// The disc's thickness (its height along the axis).
    pub thickness: Option<Ex>,
    /// A capsule's ends are mounted on these bodies: against each, the
    /// capsule is checked without the length `trim` at that end.
    pub mount: Option<[String; 2]>,
    /// The length at a mounted end that belongs to the joint.
    pub trim: Option<Ex>,
    /// The actuator this body drives or is (its group's colour; the fault
    /// colour beyond its range).
    pub actuator: Option<String>,
    /// `false`: checked for interference, not drawn (default `true`).
    pub draw: Option<bool>,
}

/// One extra shape of the 3D view.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrawSpec {
    /// A ball at this point.
    pub sphere: Option<Ex>,
    /// A cylinder between these points.
    pub cylinder: Option<[Ex; 2]>,
    /// A plate through these points.
    pub plate: Option<Vec<Ex>>,
    /// A frame's axes at this point.
    pub axes: Option<Ex>,
    /// The ball's or cylinder's radius, or the axes' length, m.
    #[serde(default)]
    pub size: f64,
    /// `link`, `plate`, or a group's name (its colour).
    #[serde(default)]
    pub role: Option<String>,
    /// Drawn in the fault colour when this actuator is beyond its range.
    pub actuator: Option<String>,
}
