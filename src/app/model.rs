//! What the app shows, as plain data: the persisted settings (robot, pose,
//! limits, geometry, display), the paper's presets, and the evaluation of a
//! setting (indices, polytopes, meshes) by the science core.

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::indices::{Ellipsoid, Indices, PolytopeKind, SumPolytopes, VelocityModel};
use crate::interference::{self, BodySizes, Clearance};
use crate::limits::Limit;
use crate::mechanism::{Builtin, Design, Mechanism};
use crate::polytope::{Boundary, Mesh, P3, PolytopeIndices, SlabPolytope, Zonotope};
use crate::robots::pu3rpr::{Pu3rprGeometry, Pu3rprMechanism, TaskPart};
use crate::robots::rpc3::{Actuation, Rpc3Geometry, Rpc3Mechanism};

pub use super::file_text::FileText;

/// Which mechanism the settings show: a built-in (the persisted name; the
/// order of [`crate::robots::BUILTINS`]) or a loaded mechanism file
/// ([`Settings::files`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum RobotKind {
    /// The 3-RPC translational platform (paper sec. 4–5).
    #[default]
    Rpc3,
    /// The PU-3RPR cable platform with a central cylinder (paper sec. 8).
    Pu3rpr,
    /// The `k`-th loaded mechanism file.
    File(u8),
}

impl RobotKind {
    /// The built-ins, in the registry's order (menus).
    pub const ALL: [Self; 2] = [Self::Rpc3, Self::Pu3rpr];

    /// Its entry in the registry, for a built-in.
    pub fn builtin(self) -> Option<&'static Builtin> {
        match self {
            Self::Rpc3 => Some(&crate::robots::BUILTINS[0]),
            Self::Pu3rpr => Some(&crate::robots::BUILTINS[1]),
            Self::File(_) => None,
        }
    }

    /// Display name of a built-in.
    pub fn label(self) -> &'static str {
        self.builtin()
            .map_or("mechanism file", |b| (b.default)().title())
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
    pub pose: P3,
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
    let m = crate::described::Described::with_values(text, name, values);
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
            pose: std::array::from_fn(|k| 0.5 * (w.min[k] + w.max[k])),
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
        }
    }
}

/// Everything the user sets; persisted between runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Mechanism.
    pub robot: RobotKind,
    /// 3-RPC actuation variant.
    pub actuation: Actuation,
    /// 3-RPC platform position (x, y, z), m.
    pub rpc3_pose: P3,
    /// 3-RPC prismatic joint speed limits, m/s.
    pub rpc3_prismatic: [Limit; 3],
    /// 3-RPC revolute joint speed limits, rad/s.
    pub rpc3_revolute: [Limit; 3],
    /// 3-RPC geometry.
    pub rpc3_geometry: Rpc3Geometry,
    /// PU-3RPR pose (z m, α rad, β rad).
    pub pu_pose: P3,
    /// PU-3RPR cable speed limits, m/s.
    pub pu_cables: [Limit; 3],
    /// PU-3RPR cylinder speed limit, m/s.
    pub pu_cylinder: Limit,
    /// PU-3RPR geometry.
    pub pu_geometry: Pu3rprGeometry,
    /// Body sizes and the interference margin (every mechanism).
    pub bodies: BodySizes,
    /// Loaded mechanism files (`RobotKind::File(k)` shows the `k`-th).
    pub files: Vec<MechanismFile>,
    /// Velocity-view toggles.
    pub display: ViewToggles,
}

fn sym(v: f64) -> Limit {
    Limit { min: -v, max: v }
}

impl Default for Settings {
    fn default() -> Self {
        let pu = Pu3rprGeometry::default();
        Self {
            robot: RobotKind::Rpc3,
            actuation: Actuation::Mixed,
            rpc3_pose: [0.0, 0.0, 0.5],
            rpc3_prismatic: [sym(0.25); 3],
            rpc3_revolute: [sym(0.5); 3],
            rpc3_geometry: Rpc3Geometry::default(),
            pu_pose: [0.5, 0.0, 0.0],
            pu_cables: [sym(pu.cable_speed); 3],
            pu_cylinder: sym(pu.cylinder_speed),
            pu_geometry: pu,
            bodies: BodySizes::default(),
            files: Vec::new(),
            display: ViewToggles::default(),
        }
    }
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

    /// The settings of this preset; display toggles are kept.
    pub fn apply(self, s: &mut Settings) {
        let display = s.display.clone();
        *s = Settings::default();
        s.display = display;
        match self {
            Self::Table3 => {
                s.actuation = Actuation::Prismatic;
                s.rpc3_pose = [0.0, 0.0, 0.4];
                s.rpc3_prismatic = [sym(1.0), sym(1.0), sym(0.25)];
            }
            Self::Fig4Low => s.rpc3_pose = [0.0, 0.0, 0.4],
            Self::Fig4High => s.rpc3_pose = [0.0, 0.0, 0.5],
            Self::Sec83N0 | Self::Sec83N1 => {
                s.robot = RobotKind::Pu3rpr;
                // x(0) of z = 0.5 + 0.1 t, α = π t / 18, β = 0.
                s.pu_pose = [0.5, 0.0, 0.0];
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
        let mut units: Vec<&str> = m.task().iter().map(|t| t.unit).collect();
        units.dedup();
        match units.as_slice() {
            [u] => Self {
                volume: format!("{u}³/s³"),
                speed: format!("{u}/s"),
            },
            _ => Self {
                volume: m.volume_unit().replace("^2", "²").replace("^3", "³"),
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
    pub name: &'static str,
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
        Ok(match self.robot {
            RobotKind::Rpc3 => Box::new(Rpc3Mechanism::new(
                self.rpc3_geometry.clone(),
                self.actuation,
            )?),
            RobotKind::Pu3rpr => Box::new(Pu3rprMechanism::new(
                self.pu_geometry.clone(),
                TaskPart::Volume,
            )?),
            RobotKind::File(k) => Box::new(
                self.file(k)
                    .ok_or(InputError::Unsupported("no such mechanism file"))?
                    .mechanism()?,
            ),
        })
    }

    /// The `k`-th mechanism file.
    pub fn file(&self, k: u8) -> Option<&MechanismFile> {
        self.files.get(usize::from(k))
    }

    /// The mechanism file shown, if one is.
    pub fn current_file(&self) -> Option<&MechanismFile> {
        match self.robot {
            RobotKind::File(k) => self.file(k),
            _ => None,
        }
    }

    fn current_file_mut(&mut self) -> Option<&mut MechanismFile> {
        match self.robot {
            RobotKind::File(k) => self.files.get_mut(usize::from(k)),
            _ => None,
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
        self.robot = RobotKind::File(u8::try_from(k).unwrap_or(0));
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
        let pose = f.pose;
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
        if let RobotKind::File(j) = self.robot
            && usize::from(j) >= self.files.len()
        {
            self.robot = RobotKind::Rpc3;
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

    /// Remove the `k`-th file; the robot that shows it becomes the 3-RPC,
    /// one that shows a later file follows it.
    fn remove_file(&mut self, k: usize) {
        self.files.remove(k);
        if let RobotKind::File(j) = self.robot
            && usize::from(j) >= k
        {
            self.robot = if usize::from(j) == k {
                RobotKind::Rpc3
            } else {
                RobotKind::File(j - 1)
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
        Design {
            id: b.id.to_owned(),
            value: serde_json::json!({ "actuation": self.actuation }),
        }
        .build()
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
                self.robot = RobotKind::File(u8::try_from(k).unwrap_or(0));
                self.files[k].params = params;
            }
            return true;
        }
        let Some(robot) = RobotKind::ALL
            .into_iter()
            .find(|r| r.builtin().is_some_and(|b| b.id == d.id))
        else {
            return false;
        };
        let Some(g) = d.value.get("geometry") else {
            return false;
        };
        let ok = match robot {
            RobotKind::Rpc3 => Rpc3Geometry::deserialize(g).map(|g| self.rpc3_geometry = g),
            RobotKind::Pu3rpr | RobotKind::File(_) => {
                Pu3rprGeometry::deserialize(g).map(|g| self.pu_geometry = g)
            }
        };
        if ok.is_ok() {
            self.robot = robot;
        }
        ok.is_ok()
    }

    /// The value of geometry parameter `name` of the current robot.
    pub fn param(&self, name: &str) -> Option<f64> {
        match self.robot {
            RobotKind::Rpc3 => self.rpc3_geometry.get(name),
            RobotKind::Pu3rpr => self.pu_geometry.get(name),
            RobotKind::File(_) => {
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
    /// evaluation says what is wrong with a geometry).
    pub fn set_param(&mut self, name: &str, value: f64) {
        let _ = match self.robot {
            RobotKind::Rpc3 => self.rpc3_geometry.set(name, value),
            RobotKind::Pu3rpr => self.pu_geometry.set(name, value),
            RobotKind::File(_) => {
                if let Some(f) = self.current_file_mut() {
                    match f.params.iter_mut().find(|(n, _)| n == name) {
                        Some(p) => p.1 = value,
                        None => f.params.push((name.to_owned(), value)),
                    }
                }
                Ok(())
            }
        };
    }

    /// The limits of the current actuators, in order, to edit in place.
    pub fn limits_mut(&mut self) -> Vec<&mut Limit> {
        match self.robot {
            RobotKind::Rpc3 => {
                let (p, r) = (
                    self.rpc3_prismatic.iter_mut(),
                    self.rpc3_revolute.iter_mut(),
                );
                match self.actuation {
                    Actuation::Prismatic => p.collect(),
                    Actuation::Revolute => r.collect(),
                    Actuation::Mixed => p.chain(r).collect(),
                }
            }
            RobotKind::Pu3rpr => self
                .pu_cables
                .iter_mut()
                .chain(std::iter::once(&mut self.pu_cylinder))
                .collect(),
            RobotKind::File(_) => {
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
            RobotKind::Rpc3 => {
                let (p, r) = (self.rpc3_prismatic.iter(), self.rpc3_revolute.iter());
                match self.actuation {
                    Actuation::Prismatic => p.copied().collect(),
                    Actuation::Revolute => r.copied().collect(),
                    Actuation::Mixed => p.chain(r).copied().collect(),
                }
            }
            RobotKind::Pu3rpr => self
                .pu_cables
                .iter()
                .chain(std::iter::once(&self.pu_cylinder))
                .copied()
                .collect(),
            RobotKind::File(_) => {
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
            .velocity_model(self.pose(), &self.limits())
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
        let m = self.mechanism().map_err(|_| Excluded::Unreachable)?;
        let limits = self.limits();
        let bodies = self.bodies.validate().is_ok().then_some(&self.bodies);
        let measure = crate::mechanism::Measure::new(&*m, &limits, PolytopeKind::Sum, bodies)
            .map_err(|_| Excluded::Unreachable)?;
        match m.indices(self.pose(), &measure) {
            Ok(i) => Ok(i),
            Err(crate::mechanism::KinematicsError::Interference { .. }) => {
                Err(Excluded::Interference)
            }
            Err(_) => Err(Excluded::Unreachable),
        }
    }

    /// The bodies at the pose (drawn also out of reach), if the geometry
    /// is valid and the pose finite.
    pub fn body_scene(&self) -> Option<interference::BodyScene> {
        let p = self.pose();
        if p.iter().any(|v| !v.is_finite()) || self.bodies.validate().is_err() {
            return None;
        }
        Some(self.mechanism().ok()?.bodies(p, &self.bodies))
    }

    /// The smallest clearance at the pose.
    pub fn clearance(&self) -> Option<Clearance> {
        self.body_scene()?.min_clearance()
    }

    /// The pair closer than the margin at the pose, if any.
    pub fn interference(&self) -> Option<Clearance> {
        self.body_scene()?.interference(self.bodies.margin)
    }

    /// Evaluate: readouts and velocity geometry, or a message.
    pub fn evaluate(&self) -> Evaluation {
        let actuators = self.actuators();
        let clearance = self.clearance();
        match self.evaluate_inner() {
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

    fn evaluate_inner(&self) -> Result<(Readout, Velocity), String> {
        let model = self.model()?;
        let err = |e: crate::polytope::PolytopeError| e.to_string();
        let SumPolytopes { groups, mixed } = model.sum_polytopes().map_err(err)?;
        let boundary = mixed.boundary();
        let indices = model.indices_of(PolytopeKind::Sum, &groups, mixed.summary());
        for v in [
            indices.summary.volume,
            indices.summary.mu_min,
            indices.summary.mu_max,
            indices.yoshikawa,
            indices.inv_condition,
        ] {
            if !v.is_finite() {
                return Err("the indices are not finite at this pose (near a singularity)".into());
            }
        }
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
            .filter_map(|p| {
                let s = mixed.project(p.rows).ok()?.summary();
                let rows: Vec<&str> = p
                    .rows
                    .iter()
                    .filter_map(|&r| model.task_rows.get(r).map(|t| t.name.as_str()))
                    .collect();
                Some(PartReadout {
                    name: p.name,
                    rows: rows.join(", "),
                    unit: p.unit.replace("^2", "²").replace("^3", "³"),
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

    /// Pose sliders: (label, unit, range) for the current robot.
    pub fn pose_ranges(&self) -> [(&'static str, &'static str, (f64, f64)); 3] {
        self.kind().task().map(|t| (t.name, t.unit, t.range))
    }

    /// The current pose.
    pub fn pose(&self) -> P3 {
        match self.robot {
            RobotKind::Rpc3 => self.rpc3_pose,
            RobotKind::Pu3rpr => self.pu_pose,
            RobotKind::File(_) => self.current_file().map_or([0.0; 3], |f| f.pose),
        }
    }

    /// Mutable pose of the current robot.
    pub fn pose_mut(&mut self) -> &mut P3 {
        if let RobotKind::File(k) = self.robot
            && usize::from(k) < self.files.len()
        {
            return &mut self.files[usize::from(k)].pose;
        }
        match self.robot {
            RobotKind::Pu3rpr => &mut self.pu_pose,
            _ => &mut self.rpc3_pose,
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

    #[test]
    fn unreachable_pose_is_a_message() {
        let s = Settings {
            rpc3_pose: [0.0, 0.0, 0.9],
            ..Settings::default()
        };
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
        assert_eq!(s.robot, RobotKind::Pu3rpr);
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
