//! What the app shows, as plain data: the persisted settings (robot, pose,
//! limits, geometry, display), the paper's presets, and the evaluation of a
//! setting (indices, polytopes, meshes) by the science core.

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::indices::{Ellipsoid, Indices, PolytopeKind, SumPolytopes, VelocityModel};
use crate::interference::{self, BodySizes, Clearance};
use crate::limits::Limit;
use std::collections::BTreeMap;

use crate::mechanism::{Builtin, Design, Mechanism};
use crate::name::Name;
use crate::polytope::{Boundary, Mesh, P3, PolytopeIndices, SlabPolytope, Zonotope};
use crate::pose::Pose;

pub use super::file_text::FileText;

pub(crate) mod legacy;

/// Which mechanism the settings show: a built-in (its place in the
/// registry, [`crate::robots::BUILTINS`], persisted by its id) or a loaded
/// mechanism file ([`Settings::files`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shown {
    /// The `k`-th built-in.
    Builtin(u8),
    /// The `k`-th loaded mechanism file.
    File(u8),
}

impl Default for Shown {
    fn default() -> Self {
        Self::Builtin(0)
    }
}

impl Shown {
    /// The built-ins, in the registry's order (menus).
    pub fn builtins() -> impl Iterator<Item = Self> {
        (0..crate::robots::BUILTINS.len())
            .filter_map(|k| u8::try_from(k).ok())
            .map(Self::Builtin)
    }

    /// The built-in named `id`, in any case (states written before this
    /// version name them `Rpc3`, `Pu3rpr`).
    pub fn builtin_named(id: &str) -> Option<Self> {
        crate::robots::BUILTINS
            .iter()
            .position(|b| b.id.eq_ignore_ascii_case(id))
            .and_then(|k| u8::try_from(k).ok())
            .map(Self::Builtin)
    }

    /// Its entry in the registry, for a built-in.
    pub fn builtin(self) -> Option<&'static Builtin> {
        match self {
            Self::Builtin(k) => crate::robots::BUILTINS.get(usize::from(k)),
            Self::File(_) => None,
        }
    }

    /// Display name of a built-in.
    pub fn label(self) -> String {
        self.builtin().map_or_else(
            || "mechanism file".to_owned(),
            |b| (b.default)().title().to_owned(),
        )
    }
}

impl Serialize for Shown {
    /// A built-in by its id (`"rpc3"`), a file as `{"File": k}`.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match self {
            Self::Builtin(_) => s.serialize_str(self.builtin().map_or("", |b| b.id)),
            Self::File(k) => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("File", k)?;
                m.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for Shown {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let v = serde_json::Value::deserialize(d)?;
        if let Some(id) = v.as_str() {
            return Self::builtin_named(id).ok_or_else(|| {
                D::Error::custom(format!(
                    "no built-in mechanism '{}' (expected one of {})",
                    crate::error::one_line(id, 40),
                    crate::robots::BUILTIN_NAMES
                ))
            });
        }
        v.get("File")
            .and_then(serde_json::Value::as_u64)
            .and_then(|k| u8::try_from(k).ok())
            .map(Self::File)
            .ok_or_else(|| D::Error::custom("a mechanism is a built-in's id or {\"File\": k}"))
    }
}

/// What the user set for one built-in: its variants and parameters over
/// its defaults, its pose, and the speed limits set by hand (by actuator
/// name: a variant's actuators keep theirs when it changes, and the rest
/// follow the design).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BuiltinState {
    /// Its variants by name, e.g. `actuation = "prismatic"`
    /// ([`Mechanism::variants`]).
    pub variants: BTreeMap<String, String>,
    /// Its parameters set by name ([`Mechanism::params`]).
    pub params: BTreeMap<String, f64>,
    /// The pose, in its task coordinates (its home pose,
    /// [`Mechanism::home`], where none is set).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose: Option<Pose>,
    /// Speed limits set by hand, by actuator name.
    pub limits: BTreeMap<String, Limit>,
}

impl BuiltinState {
    /// The built-in at these variants, at its default parameters: its
    /// names, units and actuators, whatever the parameters.
    fn kind(&self, b: &Builtin) -> Result<Box<dyn Mechanism>, InputError> {
        let base = (b.default)();
        if self.variants.is_empty() {
            return Ok(base);
        }
        let mut d = base.design();
        for (name, value) in &self.variants {
            if !base.variants().iter().any(|v| v.name == name) {
                return Err(InputError::UnknownParameter {
                    name: crate::error::one_line(name, 40),
                    known: Name::new("the mechanism's variants"),
                });
            }
            d.value[name] = serde_json::json!(value);
        }
        d.build()
    }

    /// The built-in at these variants and parameters.
    fn mechanism(&self, b: &Builtin) -> Result<Box<dyn Mechanism>, InputError> {
        let kind = self.kind(b)?;
        if self.params.is_empty() {
            return Ok(kind);
        }
        let values: Vec<(&str, f64)> = self.params.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        kind.with_params(&values)
    }
}

/// The most mechanism files the settings hold.
pub const MAX_FILES: usize = 16;

/// A mechanism described in a file (docs/MECHANISM-FILES.md), with what
/// the user set for it. Its text always compiles: the editor applies a
/// text only when it does.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MechanismFile {
    /// The file's name (messages, the menu's tooltip).
    pub name: String,
    /// Its text (TOML), shared and known by its id ([`FileText`]). Left
    /// out of a saved state, which names it by [`Self::text_id`] instead.
    #[serde(skip_serializing_if = "FileText::is_empty")]
    pub text: FileText,
    /// In a saved state or a link that does not carry the text: the id of
    /// the text in the store beside the state ([`FileText::id`]; read by
    /// [`Settings::resolve_files`]). Empty in the app.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub text_id: String,
    /// The pose, in its task coordinates.
    pub pose: Pose,
    /// Its speed limits, one per actuator (its defaults when the count is
    /// not the actuators').
    pub limits: Vec<Limit>,
    /// Its parameters set by name (over the file's defaults).
    pub params: Vec<(String, f64)>,
}

/// A compiled mechanism: the text (its identity is the key), the file's
/// name, the parameters (name, bits) and what compiling gave.
type Compiled = (
    FileText,
    String,
    Vec<(String, u64)>,
    Result<crate::described::Described, crate::described::FileError>,
);

/// The mechanisms compiled from the files' texts, most recently used
/// last. A lookup compares the text's identity ([`FileText::same`]), the
/// name and the parameters: it reads no text, whatever its size (the
/// plots look the mechanism up several times per sample).
static COMPILED: std::sync::Mutex<Vec<Compiled>> = std::sync::Mutex::new(Vec::new());

/// How many compiled mechanisms are kept: every file's at its defaults
/// (the robot selector lists their titles each frame) and as many again
/// with parameters set.
const KEPT: usize = 2 * MAX_FILES + 8;

/// The mechanism of `text` with `values`, compiled once.
fn compiled(
    text: &FileText,
    name: &str,
    values: &[(&str, f64)],
) -> Result<crate::described::Described, crate::described::FileError> {
    use std::sync::PoisonError;
    let same_values = |v: &[(String, u64)]| {
        v.len() == values.len()
            && v.iter()
                .zip(values)
                .all(|((n, b), (m, x))| n == m && *b == x.to_bits())
    };
    {
        let mut all = COMPILED.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(k) = all
            .iter()
            .position(|(t, n, v, _)| t.same(text) && n == name && same_values(v))
        {
            let hit = all.remove(k);
            let m = hit.3.clone();
            all.push(hit);
            return m;
        }
    }
    // The core's cache compiles a text once: other values are its tape
    // at those values (`Described::cached`), not a compile.
    let m = crate::described::Described::cached(text, name, values);
    let mut all = COMPILED.lock().unwrap_or_else(PoisonError::into_inner);
    if all.len() >= KEPT {
        drop(all.remove(0));
    }
    let key = values
        .iter()
        .map(|(n, v)| ((*n).to_owned(), v.to_bits()))
        .collect();
    all.push((text.clone(), name.to_owned(), key, m.clone()));
    m
}

/// The middle of a workspace: a file's pose where it has none of its own.
fn middle(w: &crate::mechanism::Workspace) -> Pose {
    Pose::from_fn(w.min.len(), |k| 0.5 * (w.min[k] + w.max[k]))
}

impl MechanismFile {
    /// A file's text, checked: its mechanism, at the middle of its
    /// workspace.
    ///
    /// # Errors
    /// The file's error, in one line.
    pub fn new(name: &str, text: impl Into<FileText>) -> Result<Self, String> {
        let text = text.into();
        let m = compiled(&text, name, &[]).map_err(|e| e.to_string())?;
        let w = m.workspace();
        Ok(Self {
            name: name.to_owned(),
            text,
            text_id: String::new(),
            pose: middle(&w),
            limits: m.default_limits(),
            params: Vec::new(),
        })
    }

    /// Its mechanism with its parameters.
    ///
    /// # Errors
    /// The file's error, or a parameter out of its bounds.
    pub fn mechanism(&self) -> Result<crate::described::Described, InputError> {
        let values: Vec<(&str, f64)> = self.params.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        Ok(compiled(&self.text, &self.name, &values)?)
    }

    /// Its pose where it has one value per task coordinate of its text;
    /// else (a hand-edited state or link) the middle of its workspace.
    pub fn fitted_pose(&self) -> Pose {
        match self.kind() {
            Some(m) if m.task().len() != self.pose.len() => {
                use crate::mechanism::Mechanism as _;
                middle(&m.workspace())
            }
            _ => self.pose,
        }
    }

    /// Its mechanism at the file's defaults.
    pub fn kind(&self) -> Option<crate::described::Described> {
        compiled(&self.text, &self.name, &[]).ok()
    }

    /// Whether its text compiles: its error, in one line.
    fn check(&self) -> Result<(), String> {
        compiled(&self.text, &self.name, &[])
            .map(|_| ())
            .map_err(|e| e.to_string())
    }
}

/// The index a plot shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PlotIndex {
    /// Manipulability `m`, the polytope volume.
    #[default]
    Volume,
    /// Dexterity `ι`/`ζ = μmin/μmax`.
    Dexterity,
    /// `μmin`.
    MuMin,
    /// Yoshikawa's `w = √det(J_s J_sᵀ)`.
    Yoshikawa,
    /// `κ⁻¹`.
    InvCondition,
}

impl PlotIndex {
    /// All, for menus.
    pub const ALL: [Self; 5] = [
        Self::Volume,
        Self::Dexterity,
        Self::MuMin,
        Self::Yoshikawa,
        Self::InvCondition,
    ];

    /// Symbol and name, for a mechanism of `groups` actuator groups: the
    /// dexterity is ζ of a mixed polytope (eq. 3.5), ι of one zonotope
    /// (eq. 3.3), as the readouts and the command line say.
    pub fn label_for(self, groups: usize) -> &'static str {
        match self {
            Self::Dexterity if groups <= 1 => "ι (dexterity)",
            _ => self.label(),
        }
    }

    /// The symbol alone (an axis's label, where the title names it).
    pub fn symbol_for(self, groups: usize) -> &'static str {
        match self {
            Self::Volume => "m",
            Self::Dexterity if groups <= 1 => "ι",
            Self::Dexterity => "ζ",
            Self::MuMin => "μmin",
            Self::Yoshikawa => "w",
            Self::InvCondition => "κ⁻¹",
        }
    }

    /// Symbol and name (the dexterity as ζ, the mixed polytope's).
    pub fn label(self) -> &'static str {
        match self {
            Self::Volume => "m (manipulability)",
            Self::Dexterity => "ζ (dexterity)",
            Self::MuMin => "μmin",
            Self::Yoshikawa => "w (conventional)",
            Self::InvCondition => "κ⁻¹ (conventional)",
        }
    }

    /// The value in an evaluation.
    pub fn of(self, i: &Indices) -> f64 {
        match self {
            Self::Volume => i.summary.volume,
            Self::Dexterity => i.summary.dexterity,
            Self::MuMin => i.summary.mu_min,
            Self::Yoshikawa => i.yoshikawa,
            Self::InvCondition => i.inv_condition,
        }
    }
}

/// Toggles of the velocity view (persisted; the sweep's phase and whether
/// it plays are animation, in [`super::Animation`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewToggles {
    /// Each actuator group's zonotope.
    pub groups: bool,
    /// The mixed polytope (Minkowski sum of the groups).
    pub mixed: bool,
    /// The 2-norm ellipsoid of the scaled Jacobian.
    pub ellipsoid: bool,
    /// The kinematically consistent polytope.
    pub consistent: bool,
    /// The sweep animation: one group's zonotope slid over the other's surface.
    pub sweep: bool,
    /// Index shown in the plots.
    pub plot_index: PlotIndex,
    /// A direction pinned by a click on a polytope (an arrow and its
    /// readout), if any.
    pub pinned: Option<super::explore::Pinned>,
    /// The task coordinate the index plot runs along (its default where
    /// none is set or it is not the mechanism's: `z`, else the third).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub along: Option<usize>,
    /// The two task coordinates of the heat map (the first two others
    /// where none are set or they are not the mechanism's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plane: Option<[usize; 2]>,
    /// For a task of more than 3 coordinates: which of the mechanism's
    /// parts of at most 3 rows the velocity view projects on (its first
    /// where this is not one; the first three rows where it has none).
    #[serde(skip_serializing_if = "is_zero")]
    pub projection: usize,
}

#[allow(clippy::trivially_copy_pass_by_ref)] // serde's signature
fn is_zero(k: &usize) -> bool {
    *k == 0
}

impl Default for ViewToggles {
    fn default() -> Self {
        Self {
            groups: true,
            mixed: true,
            ellipsoid: false,
            consistent: false,
            sweep: false,
            plot_index: PlotIndex::Volume,
            pinned: None,
            along: None,
            plane: None,
            projection: 0,
        }
    }
}

/// Everything the user sets; persisted between runs. Per mechanism: a
/// built-in's state by its id ([`Self::builtins`]), a file's with it
/// ([`Self::files`]). States and links written before this version (the
/// robots' flat fields) are read by `model/legacy.rs`.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(from = "legacy::SettingsWire")]
pub struct Settings {
    /// The mechanism shown.
    pub robot: Shown,
    /// What the user set for each built-in, by its id (one not here is at
    /// its defaults).
    pub builtins: BTreeMap<String, BuiltinState>,
    /// Body sizes and the interference margin (every mechanism).
    pub bodies: BodySizes,
    /// Loaded mechanism files (`Shown::File(k)` shows the `k`-th).
    pub files: Vec<MechanismFile>,
    /// Velocity-view toggles.
    pub display: ViewToggles,
}

/// Settings are equal when they mean the same: a value written down at
/// its default ([`Settings::tidy`]) is the default.
impl PartialEq for Settings {
    fn eq(&self, other: &Self) -> bool {
        let same = |a: &Self, b: &Self| {
            a.robot == b.robot
                && a.builtins == b.builtins
                && a.bodies == b.bodies
                && a.files == b.files
                && a.display == b.display
        };
        // Equal as written (the derived views' keys, every frame) needs
        // no tidying; unequal as written may still mean the same.
        if same(self, other) {
            return true;
        }
        if self.builtins == other.builtins {
            return false;
        }
        let (mut a, mut b) = (self.clone(), other.clone());
        a.tidy();
        b.tidy();
        same(&a, &b)
    }
}

fn sym(v: f64) -> Limit {
    Limit { min: -v, max: v }
}

/// A preset of the paper's setups.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// Table 3 / Fig. 5: prismatic 3-RPC on the axis, ḋ1, ḋ2 ∈ ±1 m/s,
    /// ḋ3 ∈ ±0.25 m/s, at z = 0.4 m.
    Table3,
    /// Fig. 4: the mixed 3-RPC (±0.25 m/s, ±0.5 rad/s) at z = 0.4 m.
    Fig4Low,
    /// Fig. 4: the mixed 3-RPC at z = 0.5 m.
    Fig4High,
    /// Sec. 8.3, n = 0: the PU-3RPR at the start of the desired path.
    Sec83N0,
    /// Sec. 8.3, n = 1: the same start pose (the weight only changes planning).
    Sec83N1,
}

impl Preset {
    /// All presets, for the panel.
    pub const ALL: [Self; 5] = [
        Self::Table3,
        Self::Fig4Low,
        Self::Fig4High,
        Self::Sec83N0,
        Self::Sec83N1,
    ];

    /// Button text.
    pub fn label(self) -> &'static str {
        match self {
            Self::Table3 => "Table 3 (prismatic, z = 0.4)",
            Self::Fig4Low => "Fig. 4, z = 0.4 (mixed)",
            Self::Fig4High => "Fig. 4, z = 0.5 (mixed)",
            Self::Sec83N0 => "Sec. 8.3, n = 0 (PU-3RPR)",
            Self::Sec83N1 => "Sec. 8.3, n = 1 (PU-3RPR)",
        }
    }

    /// The settings of this preset; display toggles are kept. (The
    /// paper's setups name its two robots: here, and in the registry, only.)
    pub fn apply(self, s: &mut Settings) {
        let display = s.display.clone();
        *s = Settings::default();
        s.display = display;
        match self {
            Self::Table3 => {
                let b = s.show_builtin("rpc3");
                b.variants.insert("actuation".into(), "prismatic".into());
                b.pose = Some(Pose::of([0.0, 0.0, 0.4]));
                for (name, v) in [("ḋ1", 1.0), ("ḋ2", 1.0), ("ḋ3", 0.25)] {
                    b.limits.insert(name.into(), sym(v));
                }
            }
            Self::Fig4Low => s.show_builtin("rpc3").pose = Some(Pose::of([0.0, 0.0, 0.4])),
            Self::Fig4High => s.show_builtin("rpc3").pose = Some(Pose::of([0.0, 0.0, 0.5])),
            Self::Sec83N0 | Self::Sec83N1 => {
                // x(0) of z = 0.5 + 0.1 t, α = π t / 18, β = 0.
                s.show_builtin("pu3rpr").pose = Some(Pose::of([0.5, 0.0, 0.0]));
            }
        }
    }
}

/// One actuator, for tooltips and the limits panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator {
    /// Name with the paper's symbol, e.g. `ḋ1`.
    pub name: String,
    /// Unit of its speed.
    pub unit: &'static str,
    /// Its limit.
    pub limit: Limit,
}

/// Units of the readouts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Units {
    /// Of `m`.
    pub volume: String,
    /// Of `μmin`, `μmax` (and of the task rows).
    pub speed: String,
}

impl Units {
    /// A mechanism's: `m³/s³` and `m/s` where its task coordinates share
    /// a unit, else its volume's unit and the list of its speeds' units.
    pub fn of(m: &dyn Mechanism) -> Self {
        let mut units: Vec<&str> = m.task().iter().map(|t| t.unit.as_str()).collect();
        units.dedup();
        match units.as_slice() {
            [u] => Self {
                volume: superscripts(&format!("{u}^{n}/s^{n}", n = m.task().len())),
                speed: format!("{u}/s"),
            },
            _ => Self {
                volume: superscripts(m.volume_unit()),
                speed: format!(
                    "({})",
                    units
                        .iter()
                        .map(|u| format!("{u}/s"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            },
        }
    }
}

/// A unit's powers as superscripts (`m^2/s^2` → `m²/s²`; `^1` dropped).
fn superscripts(unit: &str) -> String {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::with_capacity(unit.len());
    let mut chars = unit.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '^' && chars.peek().is_some_and(char::is_ascii_digit) {
            let mut digits = String::new();
            while let Some(d) = chars.peek().copied().filter(char::is_ascii_digit) {
                digits.push(d);
                chars.next();
            }
            if digits != "1" {
                out.extend(digits.bytes().map(|d| SUP[usize::from(d - b'0')]));
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// Readouts at a reachable, non-singular pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Readout {
    /// Indices of the mixed polytope (sum of groups) and the conventional ones.
    pub indices: Indices,
    /// Indices of the consistent polytope (computed when shown).
    pub consistent: Option<PolytopeIndices>,
    /// The parts of a task space whose rows mix units (the PU-3RPR's
    /// axial and angular projections).
    pub parts: Vec<PartReadout>,
    /// Units.
    pub units: Units,
}

/// A part's polytope at the pose ([`crate::mechanism::Part`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PartReadout {
    /// Its name, e.g. `axial`.
    pub name: Name,
    /// Its task rows' names, e.g. `α̇, β̇`.
    pub rows: String,
    /// The unit of its measure, e.g. `rad²/s²`.
    pub unit: String,
    /// Its indices.
    pub indices: PolytopeIndices,
}

/// One actuator group's polytope in the velocity view.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupShape {
    /// Group name, e.g. `prismatic`.
    pub name: String,
    /// Its zonotope `Z_g`.
    pub zonotope: Zonotope,
    /// Its boundary as triangles with edges.
    pub mesh: Mesh,
    /// The same boundary's edges only (the sweep's fading copies).
    pub outline: Mesh,
}

/// The first group's facets, which the sweep's path runs on.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPath {
    /// Centre of the first group's zonotope.
    pub center: P3,
    /// Its facets: outward unit normal and offset (`n · x = offset`).
    pub facets: Vec<(P3, f64)>,
    /// Its zonotope, for the support function where it is flat.
    pub zonotope: Zonotope,
}

/// Geometry of the velocity view.
#[derive(Clone, Debug, PartialEq)]
pub struct Velocity {
    /// The groups' polytopes, in the order of the actuators.
    pub groups: Vec<GroupShape>,
    /// The mixed polytope.
    pub mixed: Zonotope,
    /// Its mesh.
    pub mixed_mesh: Mesh,
    /// Its vertices with sign vectors (for hover).
    pub boundary: Boundary,
    /// The 2-norm ellipsoid.
    pub ellipsoid: Ellipsoid,
    /// The consistent polytope's mesh, when shown and bounded.
    pub consistent: Option<Mesh>,
    /// The consistent polytope itself, when shown (for picking).
    pub consistent_slabs: Option<SlabPolytope>,
    /// Task-row names, e.g. `ẋ`.
    pub rows: Vec<String>,
    /// The sweep's path on the first group (with two groups or more).
    pub sweep: Option<SweepPath>,
    /// For a task of more than 3 coordinates, what the view shows: the
    /// projection of its polytopes on a part's rows, in words.
    pub projection: Option<String>,
}

/// The evaluation of one setting.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Readouts, or why there are none (out of reach, singular, bad limits).
    pub readout: Result<Readout, String>,
    /// Velocity-space geometry (when the readout exists).
    pub velocity: Option<Velocity>,
    /// The actuators, in order.
    pub actuators: Vec<Actuator>,
    /// The smallest clearance between the bodies at the pose (also out of
    /// reach), if the geometry is valid.
    pub clearance: Option<Clearance>,
}

/// Why a plotted pose has no value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Excluded {
    /// Out of reach, singular, or no bounded polytope.
    Unreachable,
    /// Within the joint limits, but two bodies interfere.
    Interference,
}

impl Settings {
    /// The mechanism the settings show: the robot with its geometry
    /// (checked) and variant. The one place the settings' fields become a
    /// [`Mechanism`].
    ///
    /// # Errors
    /// A geometry the model cannot take.
    pub fn mechanism(&self) -> Result<Box<dyn Mechanism>, InputError> {
        match self.robot {
            Shown::Builtin(_) => match self.robot.builtin() {
                Some(b) => self.builtin_state(b).mechanism(b),
                None => Err(InputError::Unsupported("no such built-in mechanism")),
            },
            Shown::File(k) => Ok(Box::new(
                self.file(k)
                    .ok_or(InputError::Unsupported("no such mechanism file"))?
                    .mechanism()?,
            )),
        }
    }

    /// What the user set for built-in `b` (its defaults where nothing is).
    pub fn builtin_state(&self, b: &Builtin) -> std::borrow::Cow<'_, BuiltinState> {
        match self.builtins.get(b.id) {
            Some(st) => std::borrow::Cow::Borrowed(st),
            None => std::borrow::Cow::Owned(BuiltinState::default()),
        }
    }

    /// What the user sets for the built-in named `id`, to edit (created at
    /// its defaults).
    pub fn builtin_mut(&mut self, id: &str) -> &mut BuiltinState {
        self.builtins.entry(id.to_owned()).or_default()
    }

    /// Show the built-in named `id` (an unknown one leaves the robot as it
    /// is), and edit what the user sets for it.
    pub fn show_builtin(&mut self, id: &str) -> &mut BuiltinState {
        if let Some(r) = Shown::builtin_named(id) {
            self.robot = r;
        }
        self.builtin_mut(id)
    }

    /// The pose of the built-in named `id` (its home pose where none is
    /// set).
    pub fn pose_of(&self, id: &str) -> Pose {
        Shown::builtin_named(id)
            .and_then(Shown::builtin)
            .map_or(Pose::of([0.0; 3]), |b| self.builtin_pose(b))
    }

    /// The pose set for built-in `b`, or its home pose.
    /// One of another count than its task's (a hand-edited state or
    /// link) is not its pose: the home pose is.
    fn builtin_pose(&self, b: &Builtin) -> Pose {
        let home = (b.default)().home();
        self.builtin_state(b)
            .pose
            .filter(|p| p.len() == home.len())
            .unwrap_or(home)
    }

    /// What the user set that equals a default, dropped: a limit at its
    /// actuator's default, a pose at the home pose, a built-in with nothing
    /// set (the editors take `&mut` to a value each frame, which writes the
    /// default down; the settings mean the same without it).
    pub fn tidy(&mut self) {
        for b in crate::robots::BUILTINS {
            let Some(st) = self.builtins.get_mut(b.id) else {
                continue;
            };
            let m = st.mechanism(b).or_else(|_| st.kind(b));
            if let Ok(m) = m {
                let acts = m.actuators();
                st.limits.retain(|n, l| {
                    acts.iter()
                        .find(|a| a.name == *n)
                        .is_none_or(|a| a.limit != *l)
                });
                if st.pose == Some(m.home()) {
                    st.pose = None;
                }
            }
            if *st == BuiltinState::default() {
                self.builtins.remove(b.id);
            }
        }
    }

    /// The state of the built-in shown, to edit.
    fn current_builtin_mut(&mut self) -> Option<&mut BuiltinState> {
        let id = self.robot.builtin()?.id;
        Some(self.builtin_mut(id))
    }

    /// The value of variant `name` of the built-in shown (its design's
    /// where the user set none).
    pub fn variant(&self, name: &str) -> Option<String> {
        let b = self.robot.builtin()?;
        if let Some(v) = self.builtin_state(b).variants.get(name) {
            return Some(v.clone());
        }
        self.kind()
            .design()
            .value
            .get(name)
            .and_then(serde_json::Value::as_str)
            .map(str::to_owned)
    }

    /// Set variant `name` of the built-in shown.
    pub fn set_variant(&mut self, name: &str, value: &str) {
        if let Some(st) = self.current_builtin_mut() {
            st.variants.insert(name.to_owned(), value.to_owned());
        }
    }

    /// The `k`-th mechanism file.
    pub fn file(&self, k: u8) -> Option<&MechanismFile> {
        self.files.get(usize::from(k))
    }

    /// The mechanism file shown, if one is.
    pub fn current_file(&self) -> Option<&MechanismFile> {
        match self.robot {
            Shown::File(k) => self.file(k),
            Shown::Builtin(_) => None,
        }
    }

    fn current_file_mut(&mut self) -> Option<&mut MechanismFile> {
        match self.robot {
            Shown::File(k) => self.files.get_mut(usize::from(k)),
            Shown::Builtin(_) => None,
        }
    }

    /// Add a mechanism file (or replace the one of the same name) and
    /// show it.
    ///
    /// # Errors
    /// The file's error, or too many files.
    pub fn add_file(&mut self, name: &str, text: &str) -> Result<(), String> {
        let f = MechanismFile::new(name, text)?;
        let k = match self.files.iter().position(|x| x.name == name) {
            Some(k) => {
                self.files[k] = f;
                k
            }
            None if self.files.len() >= MAX_FILES => {
                return Err(format!(
                    "at most {MAX_FILES} mechanism files: remove one first"
                ));
            }
            None => {
                self.files.push(f);
                self.files.len() - 1
            }
        };
        self.robot = Shown::File(u8::try_from(k).unwrap_or(0));
        Ok(())
    }

    /// Apply an edited text to the mechanism file shown, when it compiles
    /// (its pose, limits and parameters kept where they still fit).
    ///
    /// # Errors
    /// The text's error, in one line; the file keeps its last good text.
    pub fn edit_file(&mut self, text: &str) -> Result<(), String> {
        let Some(f) = self.current_file_mut() else {
            return Err("no mechanism file is shown".into());
        };
        let fresh = MechanismFile::new(&f.name, text)?;
        let params: Vec<(String, f64)> = f
            .params
            .iter()
            .filter(|(n, _)| fresh.kind().is_some_and(|m| m.param(n).is_some()))
            .cloned()
            .collect();
        let keep_limits = f.limits.len() == fresh.limits.len();
        let limits = if keep_limits {
            f.limits.clone()
        } else {
            fresh.limits.clone()
        };
        // The pose kept where the task keeps its count.
        let pose = if f.pose.len() == fresh.pose.len() {
            f.pose
        } else {
            fresh.pose
        };
        *f = MechanismFile {
            params,
            limits,
            pose,
            ..fresh
        };
        if f.mechanism().is_err() {
            f.params.clear();
        }
        Ok(())
    }

    /// Drop the files whose text does not compile (a hand-edited state or
    /// link), and a robot that names a file that is not there. What was
    /// dropped, in words.
    pub fn check_files(&mut self) -> Vec<String> {
        let mut dropped = Vec::new();
        let mut k = 0;
        while k < self.files.len() {
            if let Err(e) = self.files[k].check() {
                dropped.push(e);
                self.remove_file(k);
            } else {
                k += 1;
            }
        }
        self.files.truncate(MAX_FILES);
        if let Shown::File(j) = self.robot
            && usize::from(j) >= self.files.len()
        {
            self.robot = Shown::default();
        }
        dropped
    }

    /// Take the texts that a saved state or a link names by their id
    /// ([`MechanismFile::text_id`]) from `store`, checking each against its
    /// id; a file whose text is not there is left out, with the robot that
    /// shows it. What was left out, in words.
    pub fn resolve_files(&mut self, store: Option<&dyn super::store::TextStore>) -> Vec<String> {
        let mut left = Vec::new();
        let mut k = 0;
        while k < self.files.len() {
            let f = &mut self.files[k];
            let id = std::mem::take(&mut f.text_id);
            // A text given with it is the one (a hand-written state).
            if id.is_empty() || !f.text.is_empty() {
                k += 1;
                continue;
            }
            let why = match store.map(|s| (s.get(&id), s.place())) {
                Some((Ok(Some(t)), _)) if FileText::has_id(&t, &id) => {
                    f.text = FileText::new(t);
                    k += 1;
                    continue;
                }
                Some((Ok(Some(_)), place)) => format!("{place} holds another text under its id"),
                Some((Ok(None), place)) => format!("{place} has not got it"),
                Some((Err(e), _)) => e,
                None => "no text is stored here".to_owned(),
            };
            left.push(format!(
                "{} was left out: the state names its text ({id}), and {why}; open the file again",
                f.name
            ));
            self.remove_file(k);
        }
        left
    }

    /// Remove the `k`-th file; the robot that shows it becomes the first
    /// built-in, one that shows a later file follows it.
    fn remove_file(&mut self, k: usize) {
        self.files.remove(k);
        if let Shown::File(j) = self.robot
            && usize::from(j) >= k
        {
            self.robot = if usize::from(j) == k {
                Shown::default()
            } else {
                Shown::File(j - 1)
            };
        }
    }

    /// The mechanism's kind at its default geometry, with the settings'
    /// variant: its names, units and actuators, whatever the geometry.
    pub fn kind(&self) -> Box<dyn Mechanism> {
        let Some(b) = self.robot.builtin() else {
            return match self.current_file().and_then(MechanismFile::kind) {
                Some(m) => Box::new(m),
                None => (crate::robots::BUILTINS[0].default)(),
            };
        };
        self.builtin_state(b)
            .kind(b)
            .unwrap_or_else(|_| (b.default)())
    }

    /// Load `design` (a mechanism's serialised form, e.g. an atlas cell's)
    /// into the settings: its robot and geometry. False when it is not a
    /// built-in the app shows.
    pub fn load_design(&mut self, d: &Design) -> bool {
        if d.id == crate::described::DESIGN_ID {
            let (Some(name), Some(text)) = (
                d.value.get("name").and_then(|v| v.as_str()),
                d.value.get("text").and_then(|v| v.as_str()),
            ) else {
                return false;
            };
            let params: Vec<(String, f64)> = d
                .value
                .get("params")
                .and_then(|p| p.as_object())
                .map(|m| {
                    m.iter()
                        .filter_map(|(k, v)| Some((k.clone(), v.as_f64()?)))
                        .collect()
                })
                .unwrap_or_default();
            let keep = self
                .files
                .iter()
                .find(|f| f.name == name && f.text == text)
                .cloned();
            if keep.is_none() && self.add_file(name, text).is_err() {
                return false;
            }
            if let Some(k) = self
                .files
                .iter()
                .position(|f| f.name == name && f.text == text)
            {
                self.robot = Shown::File(u8::try_from(k).unwrap_or(0));
                self.files[k].params = params;
            }
            return true;
        }
        let (Some(robot), Ok(m)) = (Shown::builtin_named(&d.id), d.build()) else {
            return false;
        };
        let st = self.builtin_mut(&d.id);
        st.variants = m
            .variants()
            .iter()
            .filter_map(|v| {
                let value = d.value.get(v.name)?.as_str()?;
                Some((v.name.to_owned(), value.to_owned()))
            })
            .collect();
        st.params = m
            .params()
            .iter()
            .filter_map(|p| Some((p.to_string(), m.param(p)?)))
            .collect();
        self.robot = robot;
        true
    }

    /// The value of geometry parameter `name` of the current robot.
    pub fn param(&self, name: &str) -> Option<f64> {
        match self.robot {
            Shown::Builtin(_) => {
                let b = self.robot.builtin()?;
                match self.builtin_state(b).params.get(name) {
                    Some(v) => Some(*v),
                    None => self.kind().param(name),
                }
            }
            Shown::File(_) => {
                let f = self.current_file()?;
                f.params
                    .iter()
                    .find(|(n, _)| n == name)
                    .map(|(_, v)| *v)
                    .or_else(|| f.kind()?.param(name))
            }
        }
    }

    /// Set geometry parameter `name` of the current robot (unchecked: the
    /// evaluation says what is wrong with a geometry). A speed parameter
    /// ([`Mechanism::speed_param`]) is its actuators' symmetric limit: the
    /// limits set by hand for them go, and they follow it.
    pub fn set_param(&mut self, name: &str, value: f64) {
        match self.robot {
            Shown::Builtin(_) => {
                let kind = self.kind();
                if !kind.params().iter().any(|p| *p == name) {
                    return;
                }
                let driven: Vec<String> = kind
                    .speed_param(name)
                    .map(|r| kind.actuators()[r].iter().map(|a| a.name.clone()).collect())
                    .unwrap_or_default();
                if let Some(st) = self.current_builtin_mut() {
                    st.params.insert(name.to_owned(), value);
                    for a in driven {
                        st.limits.remove(&a);
                    }
                }
            }
            Shown::File(_) => {
                if let Some(f) = self.current_file_mut() {
                    match f.params.iter_mut().find(|(n, _)| n == name) {
                        Some(p) => p.1 = value,
                        None => f.params.push((name.to_owned(), value)),
                    }
                }
            }
        }
    }

    /// The current actuators' names and default limits (at the design's
    /// parameters where it builds).
    fn default_actuators(&self) -> Vec<crate::mechanism::Actuator> {
        self.mechanism()
            .map_or_else(|_| self.kind().actuators(), |m| m.actuators())
    }

    /// The limits of the current actuators, in order, to edit in place.
    pub fn limits_mut(&mut self) -> Vec<&mut Limit> {
        match self.robot {
            Shown::Builtin(_) => {
                let acts = self.default_actuators();
                let Some(st) = self.current_builtin_mut() else {
                    return Vec::new();
                };
                for a in &acts {
                    st.limits.entry(a.name.clone()).or_insert(a.limit);
                }
                let mut refs: Vec<(usize, &mut Limit)> = st
                    .limits
                    .iter_mut()
                    .filter_map(|(n, l)| acts.iter().position(|a| a.name == *n).map(|i| (i, l)))
                    .collect();
                refs.sort_by_key(|(i, _)| *i);
                refs.into_iter().map(|(_, l)| l).collect()
            }
            Shown::File(_) => {
                let n = self.kind().actuators().len();
                let defaults = self.kind().default_limits();
                match self.current_file_mut() {
                    Some(f) => {
                        if f.limits.len() != n {
                            f.limits = defaults;
                        }
                        f.limits.iter_mut().collect()
                    }
                    None => Vec::new(),
                }
            }
        }
    }

    /// The actuators of the current robot and variant, with the settings'
    /// limits.
    pub fn actuators(&self) -> Vec<Actuator> {
        self.kind()
            .actuators()
            .into_iter()
            .zip(self.limits())
            .map(|(a, limit)| Actuator {
                name: a.name,
                unit: a.kind.unit(),
                limit,
            })
            .collect()
    }

    /// Limits of the current actuators, in order.
    pub fn limits(&self) -> Vec<Limit> {
        match self.robot {
            Shown::Builtin(_) => {
                let Some(b) = self.robot.builtin() else {
                    return Vec::new();
                };
                let st = self.builtin_state(b);
                self.default_actuators()
                    .into_iter()
                    .map(|a| st.limits.get(&a.name).copied().unwrap_or(a.limit))
                    .collect()
            }
            Shown::File(_) => {
                let kind = self.kind();
                match self.current_file() {
                    Some(f) if f.limits.len() == kind.actuators().len() => f.limits.clone(),
                    _ => kind.default_limits(),
                }
            }
        }
    }

    fn model(&self) -> Result<VelocityModel, String> {
        self.mechanism()
            .map_err(|e| format!("geometry: {e}"))?
            .velocity_model(&self.pose(), &self.limits())
            .map_err(|e| e.to_string())
    }

    /// The indices used by the plots (cheap: no meshes).
    pub fn indices(&self) -> Result<Indices, String> {
        self.model()?
            .indices(PolytopeKind::Sum)
            .map_err(|e| e.to_string())
    }

    /// A plot's sample at the pose: the indices, or why there are none
    /// (an interfering pose is excluded like one out of reach, and told
    /// apart).
    ///
    /// Through the core's one per-pose evaluation (`Mechanism::indices`),
    /// with its order of exclusions: out of reach, then interference, then
    /// singular — so a pose both singular and interfering is interfering
    /// here as in the GMI and the atlas (it was out of reach in the plots).
    pub fn sample(&self) -> Result<Indices, Excluded> {
        self.sampler().sample(&self.pose())
    }

    /// What samples these settings at many poses (a plot, a map): the
    /// mechanism built once, with one workspace for all its poses.
    pub fn sampler(&self) -> Sampler {
        let m = self.mechanism().ok();
        let bodies = m.as_deref().and_then(|m| self.checked_bodies(m));
        Sampler::new(m, self.limits(), bodies)
    }

    /// The body sizes, where `m`'s own are valid (a loaded state or link
    /// may hold any); otherwise nothing is checked for interference and
    /// [`Self::bodies_error`] says why.
    fn checked_bodies(&self, m: &dyn Mechanism) -> Option<&BodySizes> {
        self.bodies
            .validate_for(m.body_sizes())
            .is_ok()
            .then_some(&self.bodies)
    }

    /// Why the shown mechanism's body sizes are not used, if they are not.
    pub fn bodies_error(&self) -> Option<String> {
        let m = self.mechanism().ok()?;
        self.bodies
            .validate_for(m.body_sizes())
            .err()
            .map(|e| e.to_string())
    }

    /// The bodies at the pose (drawn also out of reach), if the geometry
    /// and the sizes are valid and the pose finite.
    pub fn body_scene(&self) -> Option<interference::BodyScene> {
        let p = self.pose();
        let m = self.mechanism().ok()?;
        if p.iter().any(|v| !v.is_finite()) || self.checked_bodies(&*m).is_none() {
            return None;
        }
        Some(m.bodies(&p, &self.bodies.resolve(m.body_sizes())))
    }

    /// The smallest clearance at the pose.
    pub fn clearance(&self) -> Option<Clearance> {
        self.body_scene()?.min_clearance()
    }

    /// The pair closer than the margin at the pose, if any.
    pub fn interference(&self) -> Option<Clearance> {
        self.body_scene()?.interference(self.bodies.margin())
    }

    /// Evaluate: readouts and velocity geometry, or a message.
    pub fn evaluate(&self) -> Evaluation {
        let actuators = self.actuators();
        // One solve of the limbs for the model and the bodies
        // (`Mechanism::report`); a pose it has no report of (out of reach,
        // bad limits or sizes) takes the model's own message, and its
        // bodies are drawn as they stand.
        let report = self.report();
        let (model, clearance) = match report {
            Some(r) => (
                r.model.map_err(|e| e.to_string()),
                r.scene
                    .as_ref()
                    .and_then(interference::BodyScene::min_clearance),
            ),
            None => (self.model(), self.clearance()),
        };
        let evaluated = model.and_then(|m| {
            if m.dim() > 3 {
                self.evaluate_high(&m)
            } else {
                self.evaluate_inner(&m, true)
            }
        });
        match evaluated {
            Ok((r, v)) => Evaluation {
                readout: Ok(r),
                velocity: Some(v),
                actuators,
                clearance,
            },
            Err(e) => Evaluation {
                readout: Err(e),
                velocity: None,
                actuators,
                clearance,
            },
        }
    }

    /// The report of the pose ([`Mechanism::report`]), where the limits
    /// and sizes make a measure and the pose has one.
    fn report(&self) -> Option<crate::mechanism::Report> {
        let m = self.mechanism().ok()?;
        let limits = self.limits();
        let bodies = self.checked_bodies(&*m);
        let measure =
            crate::mechanism::Measure::new(&*m, &limits, PolytopeKind::Sum, bodies).ok()?;
        m.report(&self.pose(), &measure).ok()
    }

    /// The parts of the mechanism shown that the velocity view can project
    /// on, for a task of more than 3 coordinates: each part of at most 3
    /// rows (name, rows), else the first three rows.
    pub fn view_parts(&self) -> Vec<(String, Vec<usize>)> {
        let kind = self.kind();
        let parts: Vec<(String, Vec<usize>)> = kind
            .parts()
            .iter()
            .filter(|p| (1..=3).contains(&p.rows.len()))
            .map(|p| (p.name.to_string(), p.rows.to_vec()))
            .collect();
        if parts.is_empty() {
            let n = kind.task().len().min(3);
            return vec![("the first three coordinates".to_owned(), (0..n).collect())];
        }
        parts
    }

    /// Each part's indices of the sum polytope at `pose`, in the order of
    /// the mechanism's parts (none where the pose has no polytope).
    fn parts_at(
        &self,
        pose: &[f64],
    ) -> Vec<Result<PolytopeIndices, crate::polytope::PolytopeError>> {
        use crate::mechanism::{Data, Evaluated, Measure, Want};
        let Ok(m) = self.mechanism() else {
            return Vec::new();
        };
        let limits = self.limits();
        let Ok(measure) = Measure::new(&*m, &limits, PolytopeKind::Sum, None) else {
            return Vec::new();
        };
        let whole = Measure {
            rows: None,
            ..measure
        };
        match m.evaluate(&mut Data::new(), pose, &whole, Want::Parts(m.parts())) {
            Ok(Evaluated::Parts(w)) => w.parts,
            _ => Vec::new(),
        }
    }

    /// A task of more than 3 coordinates: the indices of its n-D polytope
    /// and of its parts, and the velocity view of its projection on the
    /// part chosen ([`ViewToggles::projection`]).
    fn evaluate_high(&self, model: &VelocityModel) -> Result<(Readout, Velocity), String> {
        let err = |e: crate::polytope::PolytopeError| e.to_string();
        let indices = model.indices(PolytopeKind::Sum).map_err(err)?;
        finite(&indices)?;
        let kind = self.kind();
        // Each part's from the core's per-pose entry (`Want::Parts`: the
        // one polytope projected; `index`'s numbers to the bit).
        let parts = self.parts_at(&self.pose());
        let part_of = |(p, s): (&crate::mechanism::Part, &Result<PolytopeIndices, _>)| {
            Some(PartReadout {
                name: p.name.clone(),
                rows: row_names(model, &p.rows),
                unit: superscripts(&p.unit),
                indices: *s.as_ref().ok()?,
            })
        };
        let parts = kind
            .parts()
            .iter()
            .zip(&parts)
            .filter_map(part_of)
            .collect();
        let consistent = if self.display.consistent {
            model.part_summary(PolytopeKind::Consistent, None).ok()
        } else {
            None
        };
        let views = self.view_parts();
        let (name, rows) = views
            .get(self.display.projection)
            .or_else(|| views.first())
            .cloned()
            .ok_or_else(|| "no part to project the polytopes on".to_owned())?;
        let projected = model.project(&rows).map_err(|e| e.to_string())?;
        let (_, mut velocity) = self.evaluate_inner(&projected, false)?;
        // The consistent polytope's projection on the part: the hull of
        // its vertices projected (drawn; its readout is the whole's).
        if self.display.consistent {
            velocity.consistent = model
                .consistent_polytope_n()
                .and_then(|p| p.project_mesh(&rows))
                .ok();
        }
        velocity.projection = Some(format!(
            "{name} ({}), projected from {}-D",
            row_names(model, &rows),
            model.dim()
        ));
        Ok((
            Readout {
                indices,
                consistent,
                parts,
                units: Units::of(&*kind),
            },
            velocity,
        ))
    }

    fn evaluate_inner(
        &self,
        model: &VelocityModel,
        with_parts: bool,
    ) -> Result<(Readout, Velocity), String> {
        let err = |e: crate::polytope::PolytopeError| e.to_string();
        let SumPolytopes { groups, mixed } = model.sum_polytopes().map_err(err)?;
        let boundary = mixed.boundary();
        let indices = model.indices_of(PolytopeKind::Sum, &groups, mixed.summary());
        finite(&indices)?;
        let sweep = (groups.len() >= 2).then(|| {
            let a = &groups[0];
            SweepPath {
                center: a.center(),
                facets: a
                    .boundary()
                    .facets
                    .iter()
                    .map(|f| (f.normal, f.offset))
                    .collect(),
                zonotope: a.clone(),
            }
        });
        let groups: Vec<GroupShape> = groups
            .into_iter()
            .zip(&model.groups)
            .map(|(z, g)| {
                let mesh = z.mesh();
                let outline = Mesh {
                    edges: mesh.edges.clone(),
                    ..Mesh::default()
                };
                GroupShape {
                    name: g.name.clone(),
                    zonotope: z,
                    mesh,
                    outline,
                }
            })
            .collect();
        let consistent_poly = if self.display.consistent {
            model.consistent_polytope().ok()
        } else {
            None
        };
        let consistent = consistent_poly.as_ref().and_then(|p| p.summary().ok());
        let consistent_mesh = consistent_poly.as_ref().and_then(|p| p.mesh().ok());
        let kind = self.kind();
        let parts = kind
            .parts()
            .iter()
            .filter(|_| with_parts)
            .filter_map(|p| {
                let s = mixed.project(&p.rows[..]).ok()?.summary();
                Some(PartReadout {
                    name: p.name.clone(),
                    rows: row_names(model, &p.rows),
                    unit: superscripts(&p.unit),
                    indices: s,
                })
            })
            .collect();
        let units = Units::of(&*kind);
        let velocity = Velocity {
            groups,
            mixed_mesh: mixed.mesh_of(&boundary),
            boundary,
            ellipsoid: model.ellipsoid(),
            consistent: consistent_mesh,
            consistent_slabs: consistent_poly.clone(),
            rows: model.task_rows.iter().map(|r| r.name.clone()).collect(),
            mixed,
            sweep,
            projection: None,
        };
        Ok((
            Readout {
                indices,
                consistent,
                parts,
                units,
            },
            velocity,
        ))
    }

    /// Pose sliders: (label, unit, range) for the current robot, one per
    /// task coordinate.
    pub fn pose_ranges(&self) -> Vec<(Name, Name, (f64, f64))> {
        self.kind()
            .task()
            .iter()
            .map(|t| (t.name.clone(), t.unit.clone(), t.range))
            .collect()
    }

    /// The current pose (one value per task coordinate).
    pub fn pose(&self) -> Pose {
        match self.robot {
            Shown::Builtin(_) => self
                .robot
                .builtin()
                .map_or(Pose::of([0.0; 3]), |b| self.builtin_pose(b)),
            Shown::File(_) => self
                .current_file()
                .map_or(Pose::of([0.0; 3]), MechanismFile::fitted_pose),
        }
    }

    /// Mutable pose of the current robot.
    pub fn pose_mut(&mut self) -> &mut Pose {
        if let Shown::File(k) = self.robot
            && usize::from(k) < self.files.len()
        {
            let f = &mut self.files[usize::from(k)];
            f.pose = f.fitted_pose();
            return &mut f.pose;
        }
        const _: () = assert!(!crate::robots::BUILTINS.is_empty());
        let Some(b) = self.robot.builtin().or_else(|| Shown::default().builtin()) else {
            unreachable!("the registry has a first built-in (asserted above)")
        };
        let home = self.builtin_pose(b);
        let st = self.builtin_mut(b.id);
        &mut *st.pose.insert(home)
    }
}

/// Not finite indices (near a singularity) as a message.
fn finite(i: &Indices) -> Result<(), String> {
    for v in [
        i.summary.volume,
        i.summary.mu_min,
        i.summary.mu_max,
        i.yoshikawa,
        i.inv_condition,
    ] {
        if !v.is_finite() {
            return Err("the indices are not finite at this pose (near a singularity)".into());
        }
    }
    Ok(())
}

/// The names of a model's task `rows`, e.g. `ẋ, ẏ, ż`.
fn row_names(model: &VelocityModel, rows: &[usize]) -> String {
    rows.iter()
        .filter_map(|&r| model.task_rows.get(r).map(|t| t.name.as_str()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The settings' mechanism at many poses ([`Settings::sampler`]): each
/// [`Self::sample`] is the core's one per-pose evaluation
/// ([`crate::mechanism::Mechanism::evaluate`]), with its order of
/// exclusions, in one workspace.
#[derive(Debug)]
pub struct Sampler {
    /// The mechanism, if its measure is valid (`Measure::new` checked it
    /// once, with the limits and the bodies).
    mechanism: Option<Box<dyn Mechanism>>,
    limits: Vec<Limit>,
    /// The mechanism's body sizes, resolved once.
    bodies: Option<interference::Sizes>,
    data: crate::mechanism::Data,
}

impl Sampler {
    fn new(
        mechanism: Option<Box<dyn Mechanism>>,
        limits: Vec<Limit>,
        bodies: Option<&BodySizes>,
    ) -> Self {
        use crate::mechanism::Measure;
        let mechanism =
            mechanism.filter(|m| Measure::new(&**m, &limits, PolytopeKind::Sum, bodies).is_ok());
        let bodies = mechanism
            .as_ref()
            .zip(bodies)
            .map(|(m, b)| b.resolve(m.body_sizes()));
        Self {
            mechanism,
            limits,
            bodies,
            data: crate::mechanism::Data::new(),
        }
    }

    /// The indices at `pose`, or why there are none.
    pub fn sample(&mut self, pose: &[f64]) -> Result<Indices, Excluded> {
        use crate::mechanism::{Evaluated, KinematicsError, Measure, Want};
        let m = self.mechanism.as_deref().ok_or(Excluded::Unreachable)?;
        // Checked once by `Measure::new` in `Self::new`.
        let measure = Measure {
            limits: &self.limits,
            polytope: PolytopeKind::Sum,
            rows: m.measured_part().map(|p| &p.rows[..]),
            bodies: self.bodies,
        };
        match m.evaluate(&mut self.data, pose, &measure, Want::Indices) {
            Ok(Evaluated::Indices(i)) => Ok(*i),
            Ok(_) => m.indices(pose, &measure).map_err(|_| Excluded::Unreachable),
            Err(KinematicsError::Interference { .. }) => Err(Excluded::Interference),
            Err(_) => Err(Excluded::Unreachable),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_evaluates_and_is_finite() {
        let e = Settings::default().evaluate();
        let r = e.readout.unwrap();
        assert!(r.indices.summary.volume > 0.0);
        assert_eq!(e.actuators.len(), 6);
        let v = e.velocity.unwrap();
        assert_eq!(v.groups.len(), 2);
        assert!(v.boundary.vertices.iter().all(|x| x.signs.len() == 6));
    }

    /// A pose of another count than the task's (a hand-edited state or
    /// link, a file edited to fewer coordinates) is not used: every
    /// slider and plot indexes a pose of the mechanism's count.
    #[test]
    fn a_pose_of_the_wrong_count_is_replaced() {
        let mut s = Settings::default();
        s.builtin_mut("rpc3").pose = Some(Pose::of([0.1]));
        assert_eq!(s.pose().len(), 3);
        assert_eq!(s.pose_mut().len(), 3);
        let text = include_str!("../../../assets/mechanisms/gough-stewart.toml");
        s.add_file("gs.toml", text).unwrap();
        s.files[0].pose = Pose::of([0.0, 0.0, 0.6]);
        assert_eq!(s.pose().len(), 6);
        assert!(s.evaluate().readout.is_ok());
        s.pose_mut()[5] = 0.01;
        assert_eq!(s.pose().len(), 6);
        // An edit to 2 coordinates: the pose follows.
        let five = include_str!("../../../assets/mechanisms/fivebar-rr.toml");
        s.edit_file(five).unwrap();
        assert_eq!(s.pose().len(), 2);
        assert!(s.evaluate().readout.is_ok());
    }

    #[test]
    fn units_take_any_power() {
        assert_eq!(superscripts("m^3·rad^3/s^6"), "m³·rad³/s⁶");
        assert_eq!(superscripts("m^2/s^2"), "m²/s²");
        assert_eq!(superscripts("rad^1/s^12"), "rad/s¹²");
        assert_eq!(superscripts("m^/s^x"), "m^/s^x");
    }

    #[test]
    fn unreachable_pose_is_a_message() {
        let mut s = Settings::default();
        s.builtin_mut("rpc3").pose = Some(Pose::of([0.0, 0.0, 0.9]));
        let e = s.evaluate();
        let msg = e.readout.unwrap_err();
        assert!(msg.contains("out of reach"), "{msg}");
        assert!(e.velocity.is_none());
    }

    #[test]
    fn presets_load_the_paper_setups() {
        let mut s = Settings::default();
        Preset::Table3.apply(&mut s);
        let i = s.indices().unwrap();
        // Table 3 at z = 0.4: w = 0.334, m = 8.018 / 3 (see crates/core/tests/paper_tables.rs).
        assert!((i.yoshikawa - 0.334).abs() < 1e-3);
        assert!((3.0 * i.summary.volume - 8.018).abs() < 1e-3);
        Preset::Sec83N1.apply(&mut s);
        assert_eq!(s.robot, Shown::builtin_named("pu3rpr").unwrap());
        let v = s.indices().unwrap().summary.volume;
        assert!((v - 16.62).abs() < 0.01, "{v}");
    }

    #[test]
    fn ellipsoid_is_inscribed_in_the_box_image() {
        // Every ellipsoid point lies inside the mixed zonotope.
        let e = Settings::default().evaluate();
        let v = e.velocity.unwrap();
        let (c, a) = (v.ellipsoid.center, v.ellipsoid.axes);
        for f in &v.boundary.facets {
            let n = nalgebra::Vector3::from(f.normal);
            // max over the ellipsoid of n·x is n·c + |Aᵀ n|.
            let h = n.dot(&nalgebra::Vector3::from(c)) + (a.transpose() * n).norm();
            assert!(h <= f.offset + 1e-9);
        }
    }
}
