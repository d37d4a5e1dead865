//! A mechanism described in a file: its task coordinates, parameters,
//! inverse kinematics (actuator coordinates as expressions in the pose),
//! actuator groups and bodies, read from TOML (docs/MECHANISM-FILES.md)
//! and compiled once into a [`tape`] whose dual-number pass gives the
//! exact inverse Jacobians `A_g = ∂q_g/∂x`. A [`Described`] is a
//! [`Mechanism`] like the built-ins: `index`, `gmi`, the atlas, the app
//! and the worker take it through the same per-pose evaluation
//! ([`crate::mechanism::measure`]).
//!
//! The forward map of each group is formed as the paper's (eq. 4.2–4.5):
//! `J_g = A_g⁻¹` per group ([`file::ForwardSpec::PerGroup`]), or the
//! pseudo-inverse of all the rows stacked ([`file::ForwardSpec::Stacked`],
//! the PU-3RPR's of sec. 8). The zonotopes and their sum are then eq.
//! 3.4–3.5.
//!
//! An expression without a finite value at a pose (a square root of a
//! negative number, a division by zero, `acos` beyond ±1) makes that pose
//! out of reach, with the reason and the line
//! ([`KinematicsError::Undefined`]); it never reaches a readout as NaN.

use std::fmt;
use std::ops::Range;
use std::sync::{Arc, Mutex, PoisonError};

use nalgebra::{DMatrix, Matrix3};

pub mod compile;
pub mod expr;
pub mod file;
pub mod tape;

use compile::Compiler;
use file::clip;
use file::{BodySpec, File, ForwardSpec, SpeedSpec};
use tape::{D3, Tape};

use crate::error::InputError;
use crate::indices::{ActuatorGroup, ActuatorKind, PolytopeKind, TaskRow, VelocityModel};
use crate::interference::{Body, BodyScene, BodyShape, BodySize, MARGIN, Sizes, disc, link};
use crate::limits::Limit;
use crate::mechanism::{
    Actuator, CoordKind, Design, Drawing, Kinematics, KinematicsError, Measure, Mechanism, Part,
    Role, Stroke, TaskCoord, Workspace, check_scene,
};
use crate::name::{Name, Shared};
use crate::polytope::nd::ZonotopeN;
use crate::polytope::{P3, Zonotope};
use crate::pose::MAX_TASK;
use smallvec::SmallVec;

/// The name of a described mechanism's [`Design`]: `{"file": {"text":
/// …, "name": …, "params": {…}}}`.
pub const DESIGN_ID: &str = "file";
/// The largest mechanism file, in bytes.
pub const MAX_FILE: usize = 1 << 20;
/// The most bodies a file may have.
pub const MAX_BODIES: usize = 64;
/// The most actuators a file may have.
pub const MAX_ACTUATORS: usize = 64;

/// A mechanism file that cannot be read: one line with the file, the line
/// and column or the field, and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileError {
    /// The file's name.
    pub file: String,
    /// The line (1-based), if known.
    pub line: Option<usize>,
    /// The column (1-based, in characters), if known.
    pub column: Option<usize>,
    /// The field, when there is no line.
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        match (self.line, self.column, &self.field) {
            (Some(l), Some(c), _) => write!(f, ":{l}:{c}")?,
            (Some(l), None, _) => write!(f, ":{l}")?,
            (None, _, Some(field)) => write!(f, ": {field}")?,
            _ => {}
        }
        write!(f, ": {}", crate::error::one_line(&self.message, 300))
    }
}

impl std::error::Error for FileError {}

impl From<FileError> for InputError {
    fn from(e: FileError) -> Self {
        Self::File(e.to_string())
    }
}

/// A described mechanism's names, from its file: owned by its compiled
/// form (`Arc<Compiled>`), so shared by every design of it (a parameter
/// value, an atlas cell) and freed with the last ([`crate::name`]); the
/// trait's accessors borrow them.
/// The body sizes a file's bodies may name (docs/MECHANISM-FILES.md,
/// *Bodies*), with their defaults, m: a file's
/// [`body_sizes`](Mechanism::body_sizes) are those its bodies name, and
/// the margin.
pub static SIZES: [BodySize; 9] = [
    BodySize::new("leg_radius", 0.015, "radius of a leg"),
    BodySize::new("cable_radius", 0.003, "radius of a cable"),
    BodySize::new("barrel_radius", 0.03, "radius of a barrel"),
    BodySize::new("barrel_length", 0.2, "length of a barrel"),
    BodySize::new("rod_radius", 0.012, "radius of a rod"),
    BodySize::new("base_thickness", 0.01, "thickness of the base plate"),
    BodySize::new(
        "platform_thickness",
        0.01,
        "thickness of the platform plate",
    ),
    BodySize::new(
        "joint_length",
        0.05,
        "length of a link at a joint that belongs to the joint",
    ),
    MARGIN,
];

#[derive(Debug, PartialEq)]
struct Meta {
    id: Name,
    title: Name,
    params: Vec<Name>,
    labels: Vec<(Name, Name)>,
    known: Name,
    parts: Vec<Part>,
    /// `volume` and the parts' names, for messages.
    part_names: Name,
    /// The body sizes its bodies name (and the margin), in the order of
    /// [`SIZES`].
    sizes: Vec<BodySize>,
    /// Where each of `sizes` is in [`SIZES`] (its tape input).
    size_slots: Vec<u8>,
    pairs: Shared<[(u8, u8)]>,
    groups: Vec<Name>,
    bodies: Vec<Name>,
    volume_unit: Name,
}

#[derive(Clone, Debug)]
struct Act {
    name: String,
    joint: String,
    coord: u32,
    /// The slots of its lower and upper limits (design constants: the
    /// slot template holds their values).
    range: Option<(u32, u32)>,
    /// Its speed limit as the file writes it, or the parameter it names
    /// (a symmetric limit of that parameter's value).
    speed: Speed,
    group: usize,
    unit: &'static str,
    origin: u32,
}

/// An actuator's speed limit in the file.
#[derive(Clone, Copy, Debug)]
enum Speed {
    /// A number or a range.
    Given(Limit),
    /// A parameter's value, `±v`.
    Param(usize),
}

#[derive(Clone, Debug)]
struct Grp {
    kind: ActuatorKind,
    members: Range<usize>,
}

#[derive(Clone, Debug)]
struct Constraint {
    name: String,
    value: u32,
    /// The slots of its limits (design constants).
    range: (u32, u32),
    unit: &'static str,
}

#[derive(Clone, Copy, Debug)]
enum Shape {
    Capsule {
        a: [u32; 3],
        b: [u32; 3],
        trim: Option<u32>,
    },
    Disc {
        center: [u32; 3],
        axis: [u32; 3],
        thickness: u32,
    },
}

#[derive(Clone, Debug)]
struct BodyC {
    shape: Shape,
    radius: u32,
    role: Role,
    actuator: Option<usize>,
    drawn: bool,
    /// What messages call it (`body 'leg 1'`) and the lines of its
    /// radius and of its shape's expressions.
    what: String,
    radius_line: usize,
    shape_line: usize,
}

/// How far from the origin a body may reach (m), per coordinate: a
/// thousand times a pose's bound. A capsule's end, a disc's centre or a
/// radius beyond it makes the pose out of reach (an error of the file
/// where it does not depend on the pose): a capsule from `[1e300, 0, 0]`
/// has a squared length that overflows, and its line near the other
/// bodies is known only to about 1e284 m.
pub const BODY_REACH: f64 = 1e6;

#[derive(Clone, Debug)]
struct DrawItem {
    shape: DrawC,
    role: Role,
    actuator: Option<usize>,
}

/// The most points drawn for a file that draws nothing of its own.
const MAX_POINTS_DRAWN: usize = 64;

#[derive(Clone, Debug)]
enum DrawC {
    Sphere([u32; 3], f32),
    Cylinder([u32; 3], [u32; 3], f32),
    Plate(Vec<[u32; 3]>),
    Axes([u32; 3], f64),
}

/// A mechanism described in a file, compiled: what its file fixes
/// ([`Compiled`], shared by all its designs) and its design.
#[derive(Clone)]
pub struct Described {
    /// What the file fixes.
    compiled: Arc<Compiled>,
    values: Vec<f64>,
    /// The actuators' speed limits at this design.
    limits: Arc<Vec<Limit>>,
    /// The part `m` measures (an index into its parts), or the whole
    /// polytope.
    measured: Option<usize>,
    /// The slots every pose starts from: the design constants at this
    /// design (`Tape::design_template`).
    template: Arc<Vec<f64>>,
}

/// What a file fixes, whatever its parameters' values: its names, its
/// tape and programs, its actuators, bodies and drawings.
struct Compiled {
    meta: Meta,
    /// Its task coordinates, with their ranges (owned: a range typed in
    /// the editor is not kept past the mechanism).
    task: Vec<TaskCoord>,
    text: Arc<str>,
    file_name: Arc<str>,
    speed_params: Vec<Option<Range<usize>>>,
    /// Each parameter's bounds.
    bounds: Vec<[f64; 2]>,
    workspace: Workspace,
    tape: Tape,
    origins: Vec<compile::Origin>,
    /// What the reach needs: the limited coordinates and constraints.
    kin: Vec<u32>,
    /// Every coordinate.
    full: Vec<u32>,
    kin_dual: tape::DualProgram,
    body_prog: Vec<u32>,
    closure_prog: Vec<u32>,
    actuators: Vec<Act>,
    groups: Vec<Grp>,
    forward: ForwardSpec,
    constraints: Vec<Constraint>,
    closure: Vec<u32>,
    bodies: Vec<BodyC>,
    draws: Vec<DrawItem>,
}

impl fmt::Debug for Described {
    /// Its names, not its tape (which a message has no use for).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Described")
            .field("id", &self.compiled.meta.id)
            .field("file", &&*self.compiled.file_name)
            .field("params", &self.values)
            .finish_non_exhaustive()
    }
}

/// Read a mechanism file from disk, at most [`MAX_FILE`] bytes (a device
/// file included), and compile it.
///
/// # Errors
/// One line naming the file: unreadable, too long, or any error of
/// [`Described::from_text`].
#[cfg(not(target_arch = "wasm32"))]
pub fn load(path: &std::path::Path) -> Result<Described, FileError> {
    let name = path.display().to_string();
    let text = crate::textfile::read_bounded(path, MAX_FILE).map_err(|e| FileError {
        file: name.clone(),
        line: None,
        column: None,
        field: None,
        message: e,
    })?;
    Described::from_text(&text, &name)
}

impl Described {
    /// Compile a mechanism file's text with its default parameters.
    /// `file_name` is what messages call it.
    ///
    /// # Errors
    /// A syntax error (line and column), a field of the wrong shape, an
    /// unknown name, a cycle between quantities, a group of the wrong
    /// size, a body naming a missing body or actuator, a parameter out of
    /// its bounds: one line each.
    pub fn from_text(text: &str, file_name: &str) -> Result<Self, FileError> {
        Self::with_values(text, file_name, &[])
    }

    /// As [`Self::from_text`] with some parameters set by name.
    ///
    /// # Errors
    /// As [`Self::from_text`], or an unknown parameter.
    pub fn with_values(
        text: &str,
        file_name: &str,
        values: &[(&str, f64)],
    ) -> Result<Self, FileError> {
        let err = |message: String| FileError {
            file: file_name.to_owned(),
            line: None,
            column: None,
            field: None,
            message,
        };
        if text.len() > MAX_FILE {
            return Err(err(format!(
                "the file is {} bytes, at most {MAX_FILE}",
                text.len()
            )));
        }
        let file = parse_cached(text, file_name)?;
        build(&file, text, file_name, values)
    }
}

/// The files compiled last, each at its defaults, kept: the app asks for
/// its mechanism many times a frame and for every sample of its plots, an
/// atlas for every design.
type Kept = (Arc<str>, Arc<str>, Described);
static COMPILED: Mutex<Vec<Kept>> = Mutex::new(Vec::new());
/// How many compiled files are kept.
const KEPT: usize = 8;

impl Described {
    /// As [`Self::with_values`], from a small cache of the last files
    /// compiled: the same text and name give the compiled file at these
    /// values ([`Self::at_design`]: no compile, the tape shared).
    ///
    /// # Errors
    /// As [`Self::with_values`] (errors are not kept).
    pub fn cached(text: &str, file_name: &str, values: &[(&str, f64)]) -> Result<Self, FileError> {
        let hit = {
            let mut all = COMPILED.lock().unwrap_or_else(PoisonError::into_inner);
            all.iter()
                .position(|(t, n, _)| **t == *text && **n == *file_name)
                .map(|k| {
                    let hit = all.remove(k);
                    let m = hit.2.clone();
                    all.push(hit);
                    m
                })
        };
        let base = match hit {
            Some(m) => m,
            None => {
                // A file whose defaults do not compile is compiled at the
                // values given, and not kept.
                let Ok(m) = Self::with_values(text, file_name, &[]) else {
                    return Self::with_values(text, file_name, values);
                };
                let mut all = COMPILED.lock().unwrap_or_else(PoisonError::into_inner);
                if all.len() >= KEPT {
                    all.remove(0);
                }
                all.push((
                    Arc::clone(&m.compiled.text),
                    Arc::clone(&m.compiled.file_name),
                    m.clone(),
                ));
                m
            }
        };
        if values.is_empty() {
            return Ok(base);
        }
        let v = base.values_with(values).map_err(|e| FileError {
            file: file_name.to_owned(),
            line: None,
            column: None,
            field: Some("parameter".into()),
            message: e,
        })?;
        if v.iter()
            .zip(&base.values)
            .all(|(a, b)| a.to_bits() == b.to_bits())
        {
            return Ok(base);
        }
        base.at_design(v)
    }

    /// This design's values with some set by name (a value `+ 0.0`: no
    /// negative zero).
    fn values_with(&self, values: &[(&str, f64)]) -> Result<Vec<f64>, String> {
        let mut v = self.values.clone();
        for &(name, x) in values {
            let Some(k) = self.compiled.meta.params.iter().position(|p| *p == name) else {
                return Err(format!(
                    "unknown parameter '{}' (expected one of {})",
                    clip(name),
                    self.compiled.meta.known
                ));
            };
            v[k] = x + 0.0;
        }
        Ok(v)
    }
}

/// The last file parsed, kept: an atlas builds every cell from the same
/// text with other parameters, and the TOML is then read once.
static PARSED: Mutex<Option<(Arc<str>, Arc<File>)>> = Mutex::new(None);

fn parse_cached(text: &str, file_name: &str) -> Result<Arc<File>, FileError> {
    if let Some((t, f)) = &*PARSED.lock().unwrap_or_else(PoisonError::into_inner)
        && **t == *text
    {
        return Ok(Arc::clone(f));
    }
    let file = Arc::new(parse(text, file_name)?);
    *PARSED.lock().unwrap_or_else(PoisonError::into_inner) =
        Some((Arc::from(text), Arc::clone(&file)));
    Ok(file)
}

fn parse(text: &str, file_name: &str) -> Result<File, FileError> {
    file::read(text, file_name)
}

impl Described {
    /// The same mechanism measuring its part `name` (`volume`: the whole
    /// polytope), as the PU-3RPR's `--index` (sec. 3.3).
    ///
    /// # Errors
    /// A mechanism without that part, in words with its parts.
    pub fn with_part(mut self, name: &str) -> Result<Self, InputError> {
        if name == "volume" {
            self.measured = None;
            return Ok(self);
        }
        match self.compiled.meta.parts.iter().position(|p| p.name == name) {
            Some(k) => {
                self.measured = Some(k);
                Ok(self)
            }
            None => Err(InputError::UnknownParameter {
                name: clip(name),
                known: self.compiled.meta.part_names.clone(),
            }),
        }
    }

    /// The file's text.
    pub fn text(&self) -> &str {
        &self.compiled.text
    }

    /// The file's name, as messages call it.
    pub fn file_name(&self) -> &str {
        &self.compiled.file_name
    }

    /// The loop-closure residuals at `pose` (the file's `closure`
    /// expressions), `None` where one has no finite value.
    pub fn closure_residuals(&self, pose: &[f64]) -> Option<Vec<f64>> {
        if pose.len() != self.compiled.task.len() {
            return None;
        }
        let mut slots = self.slots(pose);
        self.compiled
            .tape
            .eval(&self.compiled.closure_prog, &mut slots)
            .then(|| {
                self.compiled
                    .closure
                    .iter()
                    .map(|&k| slots[k as usize])
                    .collect()
            })
    }

    /// The exact inverse Jacobian `∂q/∂x` at `pose`: one row per
    /// actuator, in order (solved, within the limits).
    ///
    /// # Errors
    /// As [`Kinematics::solve`], or a derivative without a finite value.
    pub fn inverse_jacobian(&self, pose: &[f64]) -> Result<Vec<Vec<f64>>, KinematicsError> {
        let mut b = Buffers::default();
        self.solve(&mut b, pose)?;
        let n = pose.len();
        let mut rows = Vec::new();
        self.rows(&mut b.dual, &b.slots, &mut rows)?;
        Ok(rows.iter().map(|r| r[..n].to_vec()).collect())
    }

    /// The actuator coordinates at `pose` (solved or not), `None` where
    /// one has no finite value.
    pub fn coordinates(&self, pose: &[f64]) -> Option<Vec<f64>> {
        if pose.len() != self.compiled.task.len() {
            return None;
        }
        let mut slots = self.slots(pose);
        self.compiled
            .tape
            .eval(&self.compiled.full, &mut slots)
            .then(|| {
                self.compiled
                    .actuators
                    .iter()
                    .map(|a| slots[a.coord as usize])
                    .collect()
            })
    }

    fn slots(&self, pose: &[f64]) -> Vec<f64> {
        let mut slots = (*self.template).clone();
        slots[..pose.len()].copy_from_slice(pose);
        slots
    }

    fn undefined(&self, program: &[u32], slots: &[f64]) -> KinematicsError {
        let (k, reason) = self
            .compiled
            .tape
            .first_undefined(program, slots)
            .unwrap_or((0, "a value that is not finite".to_owned()));
        let o = &self.compiled.origins[self.compiled.tape.origin[k as usize] as usize];
        KinematicsError::Undefined {
            reason,
            quantity: o.what.clone(),
            line: o.line,
        }
    }

    /// The rows `∂q_i/∂x` of every actuator, from dual passes of three
    /// coordinates each (one for a task of up to 3, two above: the values
    /// are the same in both).
    fn rows(
        &self,
        d: &mut Duals,
        slots: &[f64],
        rows: &mut Vec<[f64; MAX_TASK]>,
    ) -> Result<(), KinematicsError> {
        rows.clear();
        rows.resize(self.compiled.actuators.len(), [0.0; MAX_TASK]);
        // One pass of the width the task needs: up to 3 coordinates in
        // `D3`, 4 to 6 in `D6` (the values once, where two passes of `D3`
        // had them twice).
        if self.compiled.task.len() <= 3 {
            self.rows_pass(&mut d.d3, slots, rows)
        } else {
            self.rows_pass(&mut d.d6, slots, rows)
        }
    }

    /// [`Self::rows`] in dual numbers of `N` derivatives (`N` at least the
    /// task's coordinates).
    fn rows_pass<const N: usize>(
        &self,
        d: &mut Vec<num_dual::DualSVec64<N>>,
        slots: &[f64],
        rows: &mut [[f64; MAX_TASK]],
    ) -> Result<(), KinematicsError> {
        use num_dual::DualSVec64;
        let n = self.compiled.task.len();
        if d.len() < slots.len() {
            d.resize(slots.len(), DualSVec64::from_re(0.0));
        }
        for &k in &self.compiled.kin_dual.leaves {
            d[k as usize] = DualSVec64::from_re(slots[k as usize]);
        }
        for (k, v) in d.iter_mut().take(n).enumerate() {
            *v = DualSVec64::from_re(slots[k]).derivative(k);
        }
        self.compiled
            .tape
            .eval_dual_program(&self.compiled.kin_dual, d);
        for (a, row) in self.compiled.actuators.iter().zip(rows.iter_mut()) {
            let g = tape::gradient(&d[a.coord as usize]);
            if !d[a.coord as usize].re.is_finite() {
                // A coordinate without limits, not evaluated by the
                // reach: its reason from the values.
                let mut f = slots.to_vec();
                self.compiled.tape.eval(&self.compiled.full, &mut f);
                return Err(self.undefined(&self.compiled.full, &f));
            }
            if !g[..n].iter().all(|v| v.is_finite()) {
                let o = &self.compiled.origins[a.origin as usize];
                return Err(KinematicsError::Undefined {
                    reason: "a derivative without a finite value".to_owned(),
                    quantity: o.what.clone(),
                    line: o.line,
                });
            }
            row[..n].copy_from_slice(&g[..n]);
        }
        Ok(())
    }

    /// Each group's forward Jacobian columns, from the rows `A`.
    fn forward_columns(
        &self,
        rows: &[[f64; MAX_TASK]],
        limits: &[Limit],
        cols: &mut Vec<[f64; MAX_TASK]>,
    ) -> Result<(), KinematicsError> {
        let n = self.compiled.task.len();
        cols.clear();
        cols.resize(rows.len(), [0.0; MAX_TASK]);
        match self.compiled.forward {
            ForwardSpec::PerGroup => {
                for (g, grp) in self.compiled.groups.iter().enumerate() {
                    let r = &rows[grp.members.clone()];
                    let singular = |det| KinematicsError::Singular {
                        group: self.compiled.meta.groups[g].clone(),
                        det,
                    };
                    if n == 3 {
                        let a = Matrix3::from_fn(|i, j| r[i][j]);
                        let j = crate::indices::forward3(&a).map_err(singular)?;
                        for (k, c) in grp.members.clone().enumerate() {
                            cols[c][..3].copy_from_slice(&[j[(0, k)], j[(1, k)], j[(2, k)]]);
                        }
                    } else {
                        let a = DMatrix::from_fn(n, n, |i, j| r[i][j]);
                        let j = crate::indices::forward_n(&a).map_err(singular)?;
                        for (k, c) in grp.members.clone().enumerate() {
                            for i in 0..n {
                                cols[c][i] = j[(i, k)];
                            }
                        }
                    }
                }
            }
            ForwardSpec::Stacked => {
                // J⁺ = (AᵀWA)⁻¹AᵀW, singular when AᵀWA loses rank
                // (relative to its diagonal), as the PU-3RPR's. W = I
                // where every actuator is of one kind (the paper's A⁺,
                // sec. 8: one unit, and a change of it scales J and the
                // box inversely); where kinds mix, W = diag(1/s_i²) with
                // s_i the scale of actuator i's speed limit, so that a
                // change of one actuator's unit (q_i → c·q_i, its limit
                // with it) leaves the polytope as it is.
                let w = self.stacked_weights(limits);
                let group = self
                    .compiled
                    .meta
                    .groups
                    .first()
                    .cloned()
                    .unwrap_or(Name::new("actuator"));
                if n != 3 {
                    let inv = stacked_inverse(rows, &w, n)
                        .map_err(|det| KinematicsError::Singular { group, det })?;
                    for (c, (r, w)) in rows.iter().zip(&w).enumerate() {
                        for i in 0..n {
                            cols[c][i] = (0..n).map(|j| inv[(i, j)] * (w * r[j])).sum();
                        }
                    }
                    return Ok(());
                }
                let mut ata = Matrix3::<f64>::zeros();
                for (r, w) in rows.iter().zip(&w) {
                    for i in 0..3 {
                        for j in 0..3 {
                            ata[(i, j)] += w * r[i] * r[j];
                        }
                    }
                }
                let det = ata.determinant();
                let scale: f64 = (0..3).map(|c| ata[(c, c)]).product();
                let inv = if det.is_finite() && scale.is_normal() && (det == 0.0 || det.is_normal())
                {
                    if det.abs() <= 1e-12 * scale {
                        return Err(KinematicsError::Singular { group, det });
                    }
                    ata.try_inverse()
                        .ok_or(KinematicsError::Singular { group, det })?
                } else {
                    // Beyond f64's range (rows of 1e59 square to 1e118,
                    // their determinant to 1e354): the same test on the
                    // matrix scaled to a unit diagonal, B = D·AᵀWA·D with
                    // D = diag(1/√(AᵀWA)_ii), whose determinant is
                    // det / scale; then (AᵀWA)⁻¹ = D·B⁻¹·D.
                    let d = nalgebra::Vector3::from_fn(|i, _| 1.0 / ata[(i, i)].sqrt());
                    if !d.iter().all(|v| v.is_finite() && *v > 0.0) {
                        return Err(KinematicsError::Singular { group, det });
                    }
                    let b = Matrix3::from_fn(|i, j| d[i] * ata[(i, j)] * d[j]);
                    let det_b = b.determinant();
                    if det_b.is_nan() || det_b.abs() <= 1e-12 {
                        return Err(KinematicsError::Singular { group, det: det_b });
                    }
                    let bi = b
                        .try_inverse()
                        .ok_or(KinematicsError::Singular { group, det: det_b })?;
                    Matrix3::from_fn(|i, j| d[i] * bi[(i, j)] * d[j])
                };
                for (c, (r, w)) in rows.iter().zip(&w).enumerate() {
                    let v = inv * (*w * nalgebra::Vector3::new(r[0], r[1], r[2]));
                    cols[c][..3].copy_from_slice(&[v.x, v.y, v.z]);
                }
            }
        }
        Ok(())
    }

    /// The stacked map's row weights: 1 where every group is of one kind,
    /// else `1/s²` with `s` the largest magnitude of the actuator's limit
    /// (of its default limit where the given one is locked at 0, else 1).
    fn stacked_weights(&self, limits: &[Limit]) -> SmallVec<[f64; 8]> {
        let one_kind = self
            .compiled
            .groups
            .windows(2)
            .all(|g| g[0].kind == g[1].kind);
        self.limits
            .iter()
            .zip(limits)
            .map(|(own, l)| {
                if one_kind {
                    return 1.0;
                }
                let scale = |l: &Limit| l.min.abs().max(l.max.abs());
                let s = [scale(l), scale(own), 1.0]
                    .into_iter()
                    .find(|s| *s > 0.0)
                    .unwrap_or(1.0);
                // 1/s², in two steps: s² underflows below 1e-154.
                (1.0 / s) / s
            })
            .collect()
    }

    /// Each group's reach along every task row, `Σ_k |J_rk| · max|limit_k|`,
    /// zero or within [`crate::mechanism::TASK_SPEED_RANGE`] (the limits
    /// are valid): beyond it the polytope's squares and volumes would
    /// overflow or underflow (rows of 1e-300 beside rows of 1e300 printed
    /// m 0 and μmax inf).
    fn check_span(
        &self,
        cols: &[[f64; MAX_TASK]],
        limits: &[Limit],
    ) -> Result<(), KinematicsError> {
        let (lo, hi) = crate::mechanism::TASK_SPEED_RANGE;
        let n = self.compiled.task.len();
        for (g, grp) in self.compiled.groups.iter().enumerate() {
            let mut reach = [0.0_f64; MAX_TASK];
            for k in grp.members.clone() {
                let l = limits[k];
                let v = l.min.abs().max(l.max.abs());
                for (r, c) in reach.iter_mut().zip(cols[k]) {
                    *r += c.abs() * v;
                }
            }
            if let Some(&speed) = reach[..n]
                .iter()
                .find(|&&r| r.is_nan() || r > hi || (r > 0.0 && r < lo))
            {
                return Err(KinematicsError::IllConditioned {
                    group: self.compiled.meta.groups[g].clone(),
                    speed,
                });
            }
        }
        Ok(())
    }

    /// The inverse Jacobian's rows and the forward Jacobian's columns at
    /// the solved pose (one per actuator) into `data.rows` and
    /// `data.cols`, checked: limits, finite entries, a span within range.
    fn columns(&self, data: &mut Buffers, limits: &[Limit]) -> Result<(), KinematicsError> {
        self.check_limits(limits)?;
        if !data.rows_fresh {
            self.rows(&mut data.dual, &data.slots, &mut data.rows)?;
            data.rows_fresh = true;
        }
        for l in limits {
            l.validate().map_err(crate::polytope::PolytopeError::from)?;
        }
        self.forward_columns(&data.rows, limits, &mut data.cols)?;
        self.check_span(&data.cols, limits)?;
        let n = self.compiled.task.len();
        if let Some(&v) = data
            .cols
            .iter()
            .flat_map(|c| &c[..n])
            .find(|v| !v.is_finite())
        {
            return Err(crate::polytope::PolytopeError::from(InputError::NonFinite {
                what: "Jacobian entry",
                value: v,
            })
            .into());
        }
        Ok(())
    }

    fn check_limits(&self, limits: &[Limit]) -> Result<(), KinematicsError> {
        if limits.len() == self.compiled.actuators.len() {
            return Ok(());
        }
        Err(InputError::WrongLength {
            what: "limits",
            expected: self.compiled.actuators.len(),
            got: limits.len(),
        }
        .into())
    }

    /// The body pass at `pose` with `sizes` into `data.scratch` (from the
    /// limbs solved into `data.slots`), its shapes checked.
    fn body_values(
        &self,
        data: &mut Buffers,
        pose: &[f64],
        sizes: &Sizes,
    ) -> Result<(), KinematicsError> {
        let Buffers {
            slots: solved,
            scratch: slots,
            ..
        } = data;
        slots.clear();
        slots.extend_from_slice(solved);
        self.compiled
            .tape
            .set_inputs(slots, &self.size_inputs(pose, sizes));
        if !self.compiled.tape.eval(&self.compiled.body_prog, slots) {
            return Err(self.undefined(&self.compiled.body_prog, slots));
        }
        self.check_shapes(slots)
    }

    /// The tape's inputs: the pose, then every size of [`SIZES`] (the
    /// file's own at their values, the others at their defaults).
    fn size_inputs(&self, pose: &[f64], sizes: &Sizes) -> [f64; MAX_TASK + SIZES.len()] {
        let mut v = [0.0; MAX_TASK + SIZES.len()];
        v[..pose.len()].copy_from_slice(pose);
        for (x, s) in v[MAX_TASK..].iter_mut().zip(&SIZES) {
            *x = s.default;
        }
        for (i, &k) in self.compiled.meta.size_slots.iter().enumerate() {
            v[MAX_TASK + usize::from(k)] = sizes[i];
        }
        v
    }

    /// The body and drawing slots at `pose` with `sizes`, or `None` where
    /// one has no finite value.
    fn body_slots(&self, pose: &[f64], sizes: &Sizes) -> Option<Vec<f64>> {
        if pose.len() != self.compiled.task.len() || !pose.iter().all(|v| v.is_finite()) {
            return None;
        }
        let mut slots = self.slots(pose);
        self.compiled
            .tape
            .set_inputs(&mut slots, &self.size_inputs(pose, sizes));
        (self.compiled.tape.eval(&self.compiled.kin, &mut slots)
            && self
                .compiled
                .tape
                .eval(&self.compiled.body_prog, &mut slots))
        .then_some(slots)
    }

    /// Every body's shape at these slots ([`BodyC::check`]).
    fn check_shapes(&self, slots: &[f64]) -> Result<(), KinematicsError> {
        for b in &self.compiled.bodies {
            b.check(|k| Some(slots[k as usize]))?;
        }
        Ok(())
    }

    /// The bodies at these slots, checked by [`Self::check_shapes`].
    fn scene_of(&self, slots: &[f64]) -> BodyScene {
        let mut bodies = Vec::new();
        let drawn = self.bodies_into(slots, true, &mut bodies);
        BodyScene {
            bodies,
            pairs: self.compiled.meta.pairs.clone(),
            drawn,
        }
    }

    /// The bodies at these slots into `out` (cleared), in the order of
    /// [`BodyScene::bodies`], named or not (`Name::default()`: the
    /// per-pose check names a pair only when it finds one); the number of
    /// bodies to draw.
    fn bodies_into(&self, slots: &[f64], named: bool, out: &mut Vec<Body>) -> usize {
        let p = |v: [u32; 3]| v.map(|k| slots[k as usize]);
        let names = &self.compiled.meta.bodies;
        let name = |i: usize| {
            if named {
                names[i].clone()
            } else {
                Name::default()
            }
        };
        let caps = self
            .compiled
            .bodies
            .iter()
            .filter(|b| matches!(b.shape, Shape::Capsule { .. }))
            .count();
        // In place: the whole bodies first, then the capsules without their
        // end `b`, then without their end `a`.
        let n = self.compiled.bodies.len();
        let placeholder = Body {
            name: Name::default(),
            shape: BodyShape::Capsule {
                a: [0.0; 3],
                b: [0.0; 3],
                radius: 0.0,
            },
        };
        out.clear();
        out.resize(n + 2 * caps, placeholder);
        let mut k = 0;
        for (i, b) in self.compiled.bodies.iter().enumerate() {
            let radius = slots[b.radius as usize].max(0.0);
            match b.shape {
                Shape::Capsule { a, b: end, trim } => {
                    let joint = trim.map_or(0.0, |t| slots[t as usize].max(0.0));
                    let [w, nb, na] = link(&name(i), p(a), p(end), radius, joint);
                    out[i] = w;
                    out[n + k] = nb;
                    out[n + caps + k] = na;
                    k += 1;
                }
                Shape::Disc {
                    center,
                    axis,
                    thickness,
                } => {
                    let ax = crate::vec3::unit_scaled(p(axis)).unwrap_or([0.0, 0.0, 1.0]);
                    out[i] = disc(
                        name(i),
                        p(center),
                        ax,
                        radius,
                        0.5 * slots[thickness as usize].max(0.0),
                    );
                }
            }
        }
        n
    }

    fn beyond(&self, slots: &[f64]) -> Result<(), KinematicsError> {
        for a in &self.compiled.actuators {
            let v = slots[a.coord as usize];
            if let Some((lo, hi)) = a.range.map(|(l, h)| (slots[l as usize], slots[h as usize]))
                && (v < lo || v > hi)
            {
                return Err(if a.unit == "m" {
                    KinematicsError::OutOfReach {
                        joint: a.joint.clone(),
                        length: v,
                        min: lo,
                        max: hi,
                    }
                } else {
                    KinematicsError::Beyond {
                        joint: a.joint.clone(),
                        value: v,
                        min: lo,
                        max: hi,
                        unit: Name::new(a.unit),
                    }
                });
            }
        }
        for c in &self.compiled.constraints {
            let v = slots[c.value as usize];
            let (lo, hi) = (slots[c.range.0 as usize], slots[c.range.1 as usize]);
            if v < lo || v > hi {
                return Err(KinematicsError::Beyond {
                    joint: c.name.clone(),
                    value: v,
                    min: lo,
                    max: hi,
                    unit: Name::new(c.unit),
                });
            }
        }
        Ok(())
    }
}

/// `(AᵀWA)⁻¹` of a stacked map of `n` task coordinates (the 3-D code's
/// test on the matrix scaled to a unit diagonal, `B = D·AᵀWA·D` with
/// `D = diag(1/√(AᵀWA)_ii)`: singular when `|det B| ≤ 1e-12`, which is
/// `|det| ≤ 1e-12 ∏ (AᵀWA)_ii` without its overflow); `Err(det B)` when
/// singular.
fn stacked_inverse(rows: &[[f64; MAX_TASK]], w: &[f64], n: usize) -> Result<DMatrix<f64>, f64> {
    let mut ata = DMatrix::<f64>::zeros(n, n);
    for (r, w) in rows.iter().zip(w) {
        for i in 0..n {
            for j in 0..n {
                ata[(i, j)] += w * r[i] * r[j];
            }
        }
    }
    let d: Vec<f64> = (0..n).map(|i| 1.0 / ata[(i, i)].sqrt()).collect();
    if !d.iter().all(|v| v.is_finite() && *v > 0.0) {
        return Err(0.0);
    }
    let b = DMatrix::from_fn(n, n, |i, j| d[i] * ata[(i, j)] * d[j]);
    let det_b = b.determinant();
    if det_b.is_nan() || det_b.abs() <= 1e-12 {
        return Err(det_b);
    }
    let bi = b.try_inverse().ok_or(det_b)?;
    Ok(DMatrix::from_fn(n, n, |i, j| d[i] * bi[(i, j)] * d[j]))
}

/// A described mechanism's workspace ([`crate::mechanism::Data`]): its
/// tape's slots at the pose being evaluated, which keep its design's
/// constants from one pose to the next (a pose costs no allocation), a
/// copy of them for the bodies' pass, and the dual numbers of the
/// Jacobian's pass.
#[derive(Default)]
pub struct Buffers {
    /// The design whose constants `slots` holds (kept alive here, so that
    /// another design is never taken for it).
    template: Option<Arc<Vec<f64>>>,
    slots: Vec<f64>,
    scratch: Vec<f64>,
    dual: Duals,
    /// The inverse Jacobian's rows and the forward Jacobian's columns at
    /// the pose (one per actuator), kept from pose to pose.
    rows: Vec<[f64; MAX_TASK]>,
    cols: Vec<[f64; MAX_TASK]>,
    /// `rows` are those of the pose `slots` hold (set when they are
    /// computed, cleared by every solve): a report's summary and its
    /// velocity model take the dual passes once.
    rows_fresh: bool,
    /// The bodies of the per-pose interference check, unnamed (no
    /// reference count touched per pose), kept from pose to pose.
    bodies: Vec<Body>,
}

/// The dual numbers of the Jacobian's pass, of the width the task needs.
#[derive(Default)]
struct Duals {
    d3: Vec<D3>,
    d6: Vec<tape::D6>,
}

fn unit_of(kind: CoordKind) -> &'static str {
    match kind {
        CoordKind::Axial => "m",
        CoordKind::Angular => "rad",
    }
}

fn volume_unit(task: &[TaskCoord]) -> String {
    let d = task.len();
    let mut units: Vec<(&str, usize)> = Vec::new();
    for t in task {
        match units.iter_mut().find(|(u, _)| *u == t.unit) {
            Some((_, n)) => *n += 1,
            None => units.push((&t.unit, 1)),
        }
    }
    if units.len() == 1 {
        return if d == 1 {
            format!("{}/s", units[0].0)
        } else {
            format!("({}/s)^{d}", units[0].0)
        };
    }
    let parts: Vec<String> = units
        .iter()
        .map(|(u, n)| {
            if *n == 1 {
                (*u).to_owned()
            } else {
                format!("{u}^{n}")
            }
        })
        .collect();
    format!("{}/s^{d}", parts.join("·"))
}

#[allow(clippy::too_many_lines)]
fn build(
    file: &File,
    text: &str,
    file_name: &str,
    values: &[(&str, f64)],
) -> Result<Described, FileError> {
    let field = |field: &str, message: String| FileError {
        file: file_name.to_owned(),
        line: None,
        column: None,
        field: Some(field.to_owned()),
        message,
    };
    if file.id.is_empty()
        || file.id.len() > 40
        || !file
            .id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(field(
            "id",
            format!(
                "'{}' is not a short name (1–40 letters, digits, - or _)",
                clip(&file.id)
            ),
        ));
    }
    if file.id == DESIGN_ID || crate::robots::BUILTINS.iter().any(|b| b.id == file.id) {
        return Err(field("id", format!("'{}' is a built-in's name", file.id)));
    }
    if file.source.trim().is_empty() {
        return Err(field(
            "source",
            "say where the mechanism comes from (a reference)".into(),
        ));
    }
    let n = file.task.len();
    if !(1..=MAX_TASK).contains(&n) {
        return Err(field(
            "task",
            format!(
                "a mechanism has 1 to {MAX_TASK} task coordinates ([[task]] tables), the file gives {n}"
            ),
        ));
    }
    let mut task: Vec<TaskCoord> = Vec::with_capacity(n);
    let mut pose_names: Vec<String> = Vec::with_capacity(n);
    for t in &file.task {
        let [lo, hi] = t.range;
        if !(lo.is_finite()
            && hi.is_finite()
            && lo < hi
            && lo.abs() <= crate::error::MAX_POSE
            && hi.abs() <= crate::error::MAX_POSE)
        {
            return Err(field(
                &format!("task '{}'.range", clip(&t.name)),
                format!("[{lo}, {hi}] is not a range within ±1e3 with min < max"),
            ));
        }
        if t.unit != unit_of(t.kind) {
            return Err(field(
                &format!("task '{}'.unit", clip(&t.name)),
                format!(
                    "an {} coordinate is in {}, not '{}'",
                    match t.kind {
                        CoordKind::Axial => "axial",
                        CoordKind::Angular => "angular",
                    },
                    unit_of(t.kind),
                    clip(&t.unit)
                ),
            ));
        }
        task.push(TaskCoord {
            name: Name::from(t.symbol.as_deref().unwrap_or(&t.name)),
            unit: Name::new(unit_of(t.kind)),
            kind: t.kind,
            range: (lo, hi),
        });
        pose_names.push(t.name.clone());
    }
    let workspace = match &file.workspace {
        Some(w) if w.min.len() != n || w.max.len() != n => {
            return Err(field(
                "workspace",
                format!(
                    "min and max need {n} values each, one per task coordinate, not {} and {}",
                    w.min.len(),
                    w.max.len()
                ),
            ));
        }
        Some(w) => Workspace::new(&w.min, &w.max).map_err(|e| field("workspace", e.to_string()))?,
        None => Workspace {
            min: crate::pose::Pose::from_fn(n, |k| task[k].range.0),
            max: crate::pose::Pose::from_fn(n, |k| task[k].range.1),
        },
    };
    // Parameters: defaults, then the values given, each in its bounds.
    let mut params: Vec<(String, f64)> = Vec::with_capacity(file.parameter.len());
    for p in &file.parameter {
        params.push((p.name.clone(), p.default));
    }
    for &(name, v) in values {
        let Some(slot) = params.iter_mut().find(|(n, _)| n == name) else {
            let known: Vec<&str> = file.parameter.iter().map(|p| p.name.as_str()).collect();
            return Err(field(
                "parameter",
                format!(
                    "unknown parameter '{}' (expected one of {})",
                    clip(name),
                    known.join(", ")
                ),
            ));
        };
        slot.1 = v + 0.0;
    }
    for (p, (_, v)) in file.parameter.iter().zip(&params) {
        let [lo, hi] = p
            .bounds
            .unwrap_or([-crate::error::MAX_POSE, crate::error::MAX_POSE]);
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(field(
                &format!("parameter '{}'.bounds", clip(&p.name)),
                format!("[{lo}, {hi}] is not a range"),
            ));
        }
        if !v.is_finite() || *v < lo || *v > hi {
            return Err(field(
                &format!("parameter '{}'", clip(&p.name)),
                format!(
                    "{} is outside its bounds [{}, {}]",
                    crate::numfmt::short(*v),
                    crate::numfmt::short(lo),
                    crate::numfmt::short(hi)
                ),
            ));
        }
    }
    let mut c = Compiler::new(text, file_name, &pose_names, &params, &file.quantities)?;
    c.lower_all()?;

    // Actuators, by group.
    if file.group.is_empty() {
        return Err(field(
            "group",
            "a mechanism has at least one actuator group".into(),
        ));
    }
    let mut actuators = Vec::new();
    let mut groups = Vec::new();
    let mut group_names = Vec::new();
    for (g, spec) in file.group.iter().enumerate() {
        let at = format!("group '{}'", clip(&spec.name));
        if spec.actuator.is_empty() {
            return Err(field(&at, "a group has at least one actuator".into()));
        }
        if group_names.contains(&spec.name) {
            return Err(field(&at, "two groups have this name".into()));
        }
        group_names.push(spec.name.clone());
        let start = actuators.len();
        for a in &spec.actuator {
            let what = format!("actuator '{}'", clip(&a.name));
            let coord = c.scalar(&a.coordinate, &what)?;
            let origin = u32::try_from(c.origins.len() - 1).unwrap_or(0);
            let range = match &a.range {
                Some([lo, hi]) => {
                    let lo = c.constant(lo, &format!("{what}'s lower limit"))?.0;
                    let hi = c.constant(hi, &format!("{what}'s upper limit"))?.0;
                    Some((lo, hi))
                }
                None => None,
            };
            let speed = match &a.speed {
                SpeedSpec::Symmetric(v) => Speed::Given(
                    Limit::symmetric(*v)
                        .map_err(|e| field(&format!("{what}.speed"), e.to_string()))?,
                ),
                SpeedSpec::Range([lo, hi]) => Speed::Given(
                    Limit::new(*lo, *hi)
                        .map_err(|e| field(&format!("{what}.speed"), e.to_string()))?,
                ),
                SpeedSpec::Param(p) => match params.iter().position(|(n, _)| n == p) {
                    Some(k) => Speed::Param(k),
                    None => {
                        return Err(field(
                            &format!("{what}.speed"),
                            format!("unknown parameter '{}'", clip(p)),
                        ));
                    }
                },
            };
            if actuators.iter().any(|x: &Act| x.name == a.name) {
                return Err(field(&what, "two actuators have this name".into()));
            }
            actuators.push(Act {
                name: a.name.clone(),
                joint: a.joint.clone().unwrap_or_else(|| a.name.clone()),
                coord,
                range,
                speed,
                group: g,
                unit: match spec.kind {
                    ActuatorKind::Prismatic => "m",
                    ActuatorKind::Revolute => "rad",
                },
                origin,
            });
            if actuators.len() > MAX_ACTUATORS {
                return Err(field("group", format!("at most {MAX_ACTUATORS} actuators")));
            }
        }
        groups.push(Grp {
            kind: spec.kind,
            members: start..actuators.len(),
        });
    }
    let forward = match file.forward {
        Some(f) => f,
        None if groups.iter().all(|g| g.members.len() == n) => ForwardSpec::PerGroup,
        None => ForwardSpec::Stacked,
    };
    match forward {
        ForwardSpec::PerGroup => {
            for (g, grp) in groups.iter().enumerate() {
                if grp.members.len() != n {
                    return Err(field(
                        &format!("group '{}'", clip(&group_names[g])),
                        format!(
                            "has {} actuators: with forward = \"per-group\" each group needs {n}, one per task coordinate (or forward = \"stacked\")",
                            grp.members.len()
                        ),
                    ));
                }
            }
        }
        ForwardSpec::Stacked => {
            if actuators.len() < n {
                return Err(field(
                    "group",
                    format!(
                        "{} actuators cannot drive {n} task coordinates",
                        actuators.len()
                    ),
                ));
            }
        }
    }
    let mut speed_params = vec![None; params.len()];
    for (k, (name, _)) in params.iter().enumerate() {
        let members: Vec<usize> = file
            .group
            .iter()
            .flat_map(|g| &g.actuator)
            .enumerate()
            .filter(|(_, a)| matches!(&a.speed, SpeedSpec::Param(p) if p == name))
            .map(|(i, _)| i)
            .collect();
        if let (Some(&lo), Some(&hi)) = (members.first(), members.last())
            && members.len() == hi - lo + 1
        {
            speed_params[k] = Some(lo..hi + 1);
        }
    }

    let mut constraints = Vec::new();
    for s in &file.constraint {
        let what = format!("constraint '{}'", clip(&s.name));
        let value = c.scalar(&s.value, &what)?;
        let lo = c.constant(&s.range[0], &format!("{what}'s lower limit"))?.0;
        let hi = c.constant(&s.range[1], &format!("{what}'s upper limit"))?.0;
        constraints.push(Constraint {
            name: s.name.clone(),
            value,
            range: (lo, hi),
            unit: "",
        });
    }
    let mut closure = Vec::new();
    for (k, ex) in file.closure.residuals.iter().enumerate() {
        closure.push(c.scalar(ex, &format!("closure {}", k + 1))?);
    }

    // Parts.
    let mut parts = Vec::new();
    for p in &file.part {
        let mut rows = Vec::new();
        for r in &p.rows {
            let Some(k) = file.task.iter().position(|t| &t.name == r) else {
                return Err(field(
                    &format!("part '{}'", clip(&p.name)),
                    format!("'{}' is not a task coordinate", clip(r)),
                ));
            };
            rows.push(k);
        }
        if rows.is_empty() {
            return Err(field(
                &format!("part '{}'", clip(&p.name)),
                "a part keeps at least one row".into(),
            ));
        }
        let units: Vec<&str> = rows.iter().map(|&k| task[k].unit.as_str()).collect();
        let unit = if units.iter().all(|u| *u == units[0]) {
            if rows.len() == 1 {
                format!("{}/s", units[0])
            } else {
                format!("({}/s)^{}", units[0], rows.len())
            }
        } else {
            return Err(field(
                &format!("part '{}'", clip(&p.name)),
                "a part's rows share one unit".into(),
            ));
        };
        parts.push(Part {
            name: Name::from(&p.name),
            rows: rows.into(),
            unit: unit.into(),
        });
    }

    // Bodies.
    if file.body.len() > MAX_BODIES {
        return Err(field(
            "body",
            format!("{} bodies, at most {MAX_BODIES}", file.body.len()),
        ));
    }
    c.sizes_allowed = true;
    let body_names: Vec<&str> = file.body.iter().map(|b| b.name.as_str()).collect();
    let mut bodies = Vec::new();
    let mut sizes_used: Vec<&'static str> = vec!["margin"];
    for b in &file.body {
        bodies.push(body(&mut c, b, &body_names, &actuators, &mut sizes_used)?);
    }
    let mut draws = Vec::new();
    for (k, d) in file.draw.iter().enumerate() {
        let what = format!("draw {}", k + 1);
        let size = if d.size.is_finite() && (0.0..=crate::error::MAX_POSE).contains(&d.size) {
            d.size
        } else {
            return Err(field(
                &format!("{what}.size"),
                format!("{} is not a size in [0, 1e3] m", d.size),
            ));
        };
        #[allow(clippy::cast_possible_truncation)]
        let item = match (&d.sphere, &d.cylinder, &d.plate, &d.axes) {
            (Some(p), None, None, None) => DrawC::Sphere(c.vector(p, &what)?, size as f32),
            (None, Some([a, b]), None, None) => {
                DrawC::Cylinder(c.vector(a, &what)?, c.vector(b, &what)?, size as f32)
            }
            (None, None, Some(ps), None) => {
                if ps.len() < 3 || ps.len() > 64 {
                    return Err(field(&what, "a plate has 3 to 64 corners".into()));
                }
                DrawC::Plate(
                    ps.iter()
                        .map(|p| c.vector(p, &what))
                        .collect::<Result<_, _>>()?,
                )
            }
            (None, None, None, Some(p)) => DrawC::Axes(c.vector(p, &what)?, size),
            _ => {
                return Err(field(
                    &what,
                    "give one of sphere, cylinder, plate or axes".into(),
                ));
            }
        };
        let role = role_of(d.role.as_deref(), &group_names)
            .map_err(|m| field(&format!("{what}.role"), m))?;
        let act = match &d.actuator {
            Some(n) => Some(actuators.iter().position(|a| &a.name == n).ok_or_else(|| {
                field(
                    &format!("{what}.actuator"),
                    format!("no actuator '{}'", clip(n)),
                )
            })?),
            None => None,
        };
        draws.push(DrawItem {
            shape: item,
            role,
            actuator: act,
        });
    }

    // A file that draws nothing of its own (no body, no `[[draw]]`) is
    // drawn by its points: a ball at each vector quantity, at most
    // MAX_POINTS_DRAWN of them, so that its robot view is not empty.
    if file.body.is_empty() && draws.is_empty() {
        // A ball of 2 % of the widest axial task range (a 0.4 m range
        // gives 8 mm), 1 cm where no task is axial.
        let reach = task
            .iter()
            .filter(|t| t.kind == CoordKind::Axial)
            .map(|t| t.range.1 - t.range.0)
            .filter(|w| w.is_finite() && *w > 0.0)
            .fold(0.0_f64, f64::max);
        #[allow(clippy::cast_possible_truncation)]
        let radius = if reach > 0.0 {
            (0.02 * reach).clamp(1e-4, 1e3) as f32
        } else {
            0.01
        };
        for p in c.vectors().into_iter().take(MAX_POINTS_DRAWN) {
            draws.push(DrawItem {
                shape: DrawC::Sphere(p, radius),
                role: Role::Link,
                actuator: None,
            });
        }
    }

    // Pairs, by name (a name ending in `*` is a prefix).
    let mut pairs: Vec<(u8, u8)> = Vec::new();
    let n_whole = bodies.len();
    let n_caps = bodies
        .iter()
        .filter(|b| matches!(b.shape, Shape::Capsule { .. }))
        .count();
    let cap_index: Vec<Option<usize>> = {
        let mut k = 0;
        bodies
            .iter()
            .map(|b| {
                matches!(b.shape, Shape::Capsule { .. }).then(|| {
                    k += 1;
                    k - 1
                })
            })
            .collect()
    };
    let mounts: Vec<[Option<usize>; 2]> = file
        .body
        .iter()
        .map(|b| {
            b.mount.as_ref().map_or([None, None], |m| {
                m.each_ref().map(|n| body_names.iter().position(|x| x == n))
            })
        })
        .collect();
    // The entry of body `i` in a pair with body `j`: whole, or without the
    // end it has mounted on `j`.
    let entry = |i: usize, j: usize| -> u8 {
        let k = match (cap_index[i], mounts[i]) {
            (Some(ci), [_, Some(m)]) if m == j => n_whole + ci,
            (Some(ci), [Some(m), _]) if m == j => n_whole + n_caps + ci,
            _ => i,
        };
        u8::try_from(k).unwrap_or(u8::MAX)
    };
    let matches = |pat: &str| -> Vec<usize> {
        match pat.strip_suffix('*') {
            Some(prefix) => (0..body_names.len())
                .filter(|&i| body_names[i].starts_with(prefix))
                .collect(),
            None => body_names
                .iter()
                .position(|n| *n == pat)
                .into_iter()
                .collect(),
        }
    };
    for (k, [a, b]) in file.interference.pairs.iter().enumerate() {
        let (ia, ib) = (matches(a), matches(b));
        for (pat, found) in [(a, &ia), (b, &ib)] {
            if found.is_empty() {
                return Err(field(
                    &format!("interference.pairs[{k}]"),
                    format!("no body is named '{}'", clip(pat)),
                ));
            }
        }
        for &i in &ia {
            for &j in &ib {
                if i == j {
                    continue;
                }
                let (x, y) = (entry(i, j), entry(j, i));
                if !pairs
                    .iter()
                    .any(|&(p, q)| (p, q) == (x, y) || (q, p) == (x, y))
                {
                    pairs.push((x, y));
                }
            }
        }
    }
    sizes_used.sort_unstable();
    sizes_used.dedup();
    let size_slots: Vec<u8> = (0..SIZES.len() as u8)
        .filter(|&k| sizes_used.contains(&SIZES[usize::from(k)].name.as_str()))
        .collect();

    let outputs: Vec<u32> = actuators
        .iter()
        .map(|a| a.coord)
        .chain(constraints.iter().map(|c| c.value))
        .collect();
    let tape = std::mem::take(&mut c.tape);
    let full = tape.program(&outputs);
    let limited: Vec<u32> = actuators
        .iter()
        .filter(|a| a.range.is_some())
        .map(|a| a.coord)
        .chain(constraints.iter().map(|c| c.value))
        .collect();
    let kin = tape.program(&limited);
    let kin_dual = tape.program(&actuators.iter().map(|a| a.coord).collect::<Vec<_>>());
    let mut body_out = Vec::new();
    for b in &bodies {
        body_out.push(b.radius);
        match b.shape {
            Shape::Capsule { a, b, trim } => {
                body_out.extend(a);
                body_out.extend(b);
                body_out.extend(trim);
            }
            Shape::Disc {
                center,
                axis,
                thickness,
            } => {
                body_out.extend(center);
                body_out.extend(axis);
                body_out.push(thickness);
            }
        }
    }
    for d in &draws {
        match &d.shape {
            DrawC::Sphere(p, _) | DrawC::Axes(p, _) => body_out.extend(p),
            DrawC::Cylinder(a, b, _) => {
                body_out.extend(a);
                body_out.extend(b);
            }
            DrawC::Plate(ps) => ps.iter().for_each(|p| body_out.extend(p)),
        }
    }
    let in_kin: std::collections::HashSet<u32> = kin.iter().copied().collect();
    let body_prog: Vec<u32> = tape
        .program(&body_out)
        .into_iter()
        .filter(|k| !in_kin.contains(k))
        .collect();
    let closure_prog = tape.program(&closure);
    let mut kin_dual = tape.dual_program(&kin_dual);
    // Outputs that are leaves themselves (a constant coordinate).
    for a in &actuators {
        if tape.known(a.coord).is_some() {
            kin_dual.leaves.push(a.coord);
        }
    }

    let labels: Vec<(Name, Name)> = file
        .parameter
        .iter()
        .map(|p| {
            (
                Name::from(if p.label.is_empty() {
                    &p.name
                } else {
                    &p.label
                }),
                Name::from(&p.unit),
            )
        })
        .collect();
    let param_names: Vec<Name> = file.parameter.iter().map(|p| Name::from(&p.name)).collect();
    let known = Name::from(param_names.join(", "));
    let meta = Meta {
        id: Name::from(&file.id),
        title: Name::from(&file.name),
        params: param_names,
        labels,
        known,
        part_names: Name::from(
            std::iter::once("volume")
                .chain(parts.iter().map(|p| p.name.as_str()))
                .collect::<Vec<_>>()
                .join(", "),
        ),
        parts,
        sizes: size_slots
            .iter()
            .map(|&k| SIZES[usize::from(k)].clone())
            .collect(),
        size_slots,
        pairs: pairs.into(),
        groups: group_names.iter().map(Name::from).collect(),
        bodies: body_names.iter().map(|b| Name::from(*b)).collect(),
        volume_unit: Name::from(volume_unit(&task)),
    };
    let origins = std::mem::take(&mut c.origins);
    let bounds = file
        .parameter
        .iter()
        .map(|p| {
            p.bounds
                .unwrap_or([-crate::error::MAX_POSE, crate::error::MAX_POSE])
        })
        .collect();
    // The compiled file without a design; its design is set as every
    // other design of it is (`Described::at_design`).
    let compiled = Described {
        compiled: Arc::new(Compiled {
            meta,
            task,
            text: Arc::from(text),
            file_name: Arc::from(file_name),
            speed_params,
            bounds,
            workspace,
            tape,
            origins,
            kin,
            full,
            kin_dual,
            body_prog,
            closure_prog,
            actuators,
            groups,
            forward,
            constraints,
            closure,
            bodies,
            draws,
        }),
        values: Vec::new(),
        limits: Arc::new(Vec::new()),
        measured: None,
        template: Arc::new(Vec::new()),
    };
    compiled.at_design(params.iter().map(|(_, v)| *v).collect())
}

impl Described {
    /// The same file at the design whose parameters are `values` (in the
    /// file's order): each in its bounds, the design constants computed
    /// (`Tape::design_template`: a pass over their operations, no
    /// compile), the actuators' limits and the bodies that do not depend
    /// on the pose checked. The tape is shared: its shape does not depend
    /// on a parameter's value, so this is the mechanism a compile at
    /// `values` gives, number for number.
    ///
    /// # Errors
    /// A value outside its bounds; a range, body or expression without a
    /// finite or valid value at this design, at its line.
    fn at_design(&self, values: Vec<f64>) -> Result<Self, FileError> {
        let err = |field: Option<String>, line: Option<usize>, message: String| FileError {
            file: (*self.compiled.file_name).to_owned(),
            line,
            column: None,
            field,
            message,
        };
        if values.len() != self.compiled.meta.params.len() {
            return Err(err(
                Some("parameter".into()),
                None,
                format!(
                    "{} values for {} parameters",
                    values.len(),
                    self.compiled.meta.params.len()
                ),
            ));
        }
        check_bounds(&self.compiled.meta.params, &self.compiled.bounds, &values)
            .map_err(|(f, m)| err(Some(f), None, m))?;
        let template = self
            .compiled
            .tape
            .design_template(&values)
            .map_err(|(k, why)| {
                let o = &self.compiled.origins[self.compiled.tape.origin[k as usize] as usize];
                err(
                    None,
                    Some(o.line),
                    format!(
                        "{} has no finite value for these parameters ({why})",
                        o.what
                    ),
                )
            })?;
        let mut limits = Vec::with_capacity(self.compiled.actuators.len());
        for a in &self.compiled.actuators {
            let what = || format!("actuator '{}'", clip(&a.name));
            if let Some((lo, hi)) = a.range {
                let (lo, hi) = (template[lo as usize], template[hi as usize]);
                if lo > hi {
                    return Err(err(
                        Some(format!("{}.range", what())),
                        None,
                        format!("[{lo}, {hi}]: the lower limit is above the upper"),
                    ));
                }
            }
            let limit = match a.speed {
                Speed::Given(l) => Ok(l),
                Speed::Param(k) => Limit::symmetric(values[k]),
            }
            .and_then(|l| l.validate().map(|()| l))
            .map_err(|e| err(Some(format!("{}.speed", what())), None, e.to_string()))?;
            limits.push(limit);
        }
        for b in &self.compiled.bodies {
            let known = |k: u32| self.compiled.tape.known(k).map(|_| template[k as usize]);
            if let Err(KinematicsError::Undefined { reason, line, .. }) = b.check(known) {
                return Err(err(None, Some(line), format!("{} has {reason}", b.what)));
            }
        }
        Ok(Self {
            values,
            limits: Arc::new(limits),
            template: Arc::new(template),
            ..self.clone()
        })
    }
}

/// Each parameter's value within its bounds (finite): the field and the
/// message of the first that is not.
fn check_bounds(
    names: &[Name],
    bounds: &[[f64; 2]],
    values: &[f64],
) -> Result<(), (String, String)> {
    for ((name, [lo, hi]), v) in names.iter().zip(bounds).zip(values) {
        if !v.is_finite() || *v < *lo || *v > *hi {
            return Err((
                format!("parameter '{}'", clip(name)),
                format!(
                    "{} is outside its bounds [{}, {}]",
                    crate::numfmt::short(*v),
                    crate::numfmt::short(*lo),
                    crate::numfmt::short(*hi)
                ),
            ));
        }
    }
    Ok(())
}

fn role_of(role: Option<&str>, groups: &[String]) -> Result<Role, String> {
    Ok(match role {
        None | Some("link") => Role::Link,
        Some("plate") => Role::Plate,
        Some(g) => Role::Group(
            groups
                .iter()
                .position(|x| x == g)
                .ok_or_else(|| format!("'{}' is not link, plate or a group's name", clip(g)))?,
        ),
    })
}

fn body(
    c: &mut Compiler<'_>,
    b: &BodySpec,
    names: &[&str],
    actuators: &[Act],
    sizes_used: &mut Vec<&'static str>,
) -> Result<BodyC, FileError> {
    let what = format!("body '{}'", clip(&b.name));
    if names.iter().filter(|n| **n == b.name).count() > 1 {
        return Err(c.field_error(&what, "two bodies have this name"));
    }
    for ex in [Some(&b.radius), b.thickness.as_ref(), b.trim.as_ref()]
        .into_iter()
        .flatten()
    {
        if let file::ExprText::Text(t) = ex.get_ref()
            && let Ok(node) = expr::parse(t)
        {
            let mut used = Vec::new();
            expr::names(&node, &mut used);
            for (n, _) in used {
                if let Some(s) = SIZES.iter().find(|s| s.name == n.as_str()) {
                    sizes_used.push(s.name.as_str());
                }
            }
        }
    }
    let radius = c.scalar(&b.radius, &what)?;
    let radius_line = c.line_of(b.radius.span().start);
    let shape_line = b
        .capsule
        .as_ref()
        .map(|[a, _]| a)
        .or(b.axis.as_ref())
        .map_or(radius_line, |e| c.line_of(e.span().start));
    let shape = match (&b.capsule, &b.center, &b.axis, &b.thickness) {
        (Some([a, e]), None, None, None) => Shape::Capsule {
            a: c.vector(a, &what)?,
            b: c.vector(e, &what)?,
            trim: match &b.trim {
                Some(t) => Some(c.scalar(t, &what)?),
                None => None,
            },
        },
        (None, Some(center), Some(axis), Some(t)) => Shape::Disc {
            center: c.vector(center, &what)?,
            axis: c.vector(axis, &what)?,
            thickness: c.scalar(t, &what)?,
        },
        _ => {
            return Err(c.field_error(
                &what,
                "a body is a capsule = [a, b], or a disc with center, axis and thickness",
            ));
        }
    };
    if let Some(m) = &b.mount {
        if !matches!(shape, Shape::Capsule { .. }) {
            return Err(c.field_error(&format!("{what}.mount"), "only a capsule is mounted"));
        }
        for n in m {
            if !n.is_empty() && !names.contains(&n.as_str()) {
                return Err(c.field_error(
                    &format!("{what}.mount"),
                    &format!("no body is named '{}'", clip(n)),
                ));
            }
        }
    }
    let actuator = match &b.actuator {
        Some(n) => Some(actuators.iter().position(|a| &a.name == n).ok_or_else(|| {
            c.field_error(
                &format!("{what}.actuator"),
                &format!("no actuator '{}'", clip(n)),
            )
        })?),
        None => None,
    };
    let role = match (actuator, &shape) {
        (Some(a), _) => Role::Group(actuators[a].group),
        (None, Shape::Disc { .. }) => Role::Plate,
        _ => Role::Link,
    };
    let body = BodyC {
        shape,
        radius,
        role,
        actuator,
        drawn: b.draw.unwrap_or(true),
        what,
        radius_line,
        shape_line,
    };
    // What does not depend on the pose is checked here, at its line; the
    // rest at each pose.
    if let Err(KinematicsError::Undefined { reason, line, .. }) = body.check(|k| c.tape.known(k)) {
        return Err(FileError {
            file: c.file_name.to_owned(),
            line: Some(line),
            column: None,
            field: None,
            message: format!("{} has {reason}", body.what),
        });
    }
    Ok(body)
}

impl BodyC {
    /// A negative radius, trim or thickness, a disc axis of length zero,
    /// or a body beyond [`BODY_REACH`]: the reason, at the body's line.
    /// `get` gives a slot's value, `None` where it is not known (the file
    /// is checked with its constants, each pose with all its values).
    fn check(&self, get: impl Fn(u32) -> Option<f64>) -> Result<(), KinematicsError> {
        let at = |reason: String, line: usize| KinematicsError::Undefined {
            reason,
            quantity: self.what.clone(),
            line,
        };
        let p = |v: [u32; 3]| -> Option<P3> { Some([get(v[0])?, get(v[1])?, get(v[2])?]) };
        let short = crate::numfmt::short;
        if let Some(r) = get(self.radius) {
            if r < 0.0 {
                return Err(at(
                    format!("a negative radius ({})", short(r)),
                    self.radius_line,
                ));
            }
            if r > BODY_REACH {
                return Err(at(
                    format!("a radius of {} m, above {} m", short(r), short(BODY_REACH)),
                    self.radius_line,
                ));
            }
        }
        match self.shape {
            Shape::Capsule { a, b, trim } => {
                if let Some(t) = trim.and_then(&get)
                    && t < 0.0
                {
                    return Err(at(
                        format!("a negative trim ({})", short(t)),
                        self.shape_line,
                    ));
                }
                for end in [p(a), p(b)].into_iter().flatten() {
                    if let Some(v) = end.iter().find(|v| v.abs() > BODY_REACH) {
                        return Err(at(
                            format!("an end at {} m, beyond ±{} m", short(*v), short(BODY_REACH)),
                            self.shape_line,
                        ));
                    }
                }
            }
            Shape::Disc {
                center,
                axis,
                thickness,
            } => {
                if let Some(t) = get(thickness)
                    && t < 0.0
                {
                    return Err(at(
                        format!("a negative thickness ({})", short(t)),
                        self.shape_line,
                    ));
                }
                if let Some(n) = p(axis)
                    && crate::vec3::unit_scaled(n).is_none()
                {
                    return Err(at("a disc axis of length zero".to_owned(), self.shape_line));
                }
                if let Some(c) = p(center)
                    && let Some(v) = c.iter().find(|v| v.abs() > BODY_REACH)
                {
                    return Err(at(
                        format!(
                            "a centre at {} m, beyond ±{} m",
                            short(*v),
                            short(BODY_REACH)
                        ),
                        self.shape_line,
                    ));
                }
            }
        }
        Ok(())
    }
}

impl Kinematics for Described {
    type Solved = ();
    type Data = Buffers;
    fn solve(&self, data: &mut Buffers, pose: &[f64]) -> Result<(), KinematicsError> {
        crate::error::check_pose(pose, self.compiled.task.len())?;
        // In the caller's workspace, which keeps this design's constants
        // from one pose to the next.
        if !data
            .template
            .as_ref()
            .is_some_and(|t| Arc::ptr_eq(t, &self.template))
        {
            data.slots.clear();
            data.slots.extend_from_slice(&self.template);
            data.template = Some(Arc::clone(&self.template));
        }
        data.rows_fresh = false;
        let slots = &mut data.slots;
        slots[..pose.len()].copy_from_slice(pose);
        if !self.compiled.tape.eval(&self.compiled.kin, slots) {
            return Err(self.undefined(&self.compiled.kin, slots));
        }
        self.beyond(slots)
    }
    fn check_bodies(
        &self,
        data: &mut Buffers,
        solved: &(),
        pose: &[f64],
        sizes: &Sizes,
    ) -> Result<(), KinematicsError> {
        if self.compiled.bodies.is_empty() || self.compiled.meta.pairs.is_empty() {
            return Ok(());
        }
        // In the browser's build (its size has a budget), the scene's
        // check: the same classification, with the names.
        if cfg!(target_arch = "wasm32") {
            return check_scene(&self.scene(data, solved, pose, sizes)?, sizes.margin);
        }
        self.body_values(data, pose, sizes)?;
        let Buffers {
            scratch: slots,
            bodies,
            ..
        } = data;
        self.bodies_into(slots, false, bodies);
        let hit =
            crate::interference::interference_of(bodies, &self.compiled.meta.pairs, sizes.margin);
        bodies.clear();
        match hit {
            // Named: the scene's check (the same bodies, the same pair).
            Some(_) => check_scene(&self.scene(data, solved, pose, sizes)?, sizes.margin),
            None => Ok(()),
        }
    }
    fn scene(
        &self,
        data: &mut Buffers,
        _: &(),
        pose: &[f64],
        sizes: &Sizes,
    ) -> Result<BodyScene, KinematicsError> {
        self.body_values(data, pose, sizes)?;
        Ok(self.scene_of(&data.scratch))
    }
    fn mixed(
        &self,
        data: &mut Buffers,
        _: &(),
        _: &[f64],
        limits: &[Limit],
    ) -> Result<Zonotope, KinematicsError> {
        use crate::polytope::{add, scale};
        let n = self.compiled.task.len();
        self.columns(data, limits)?;
        let cols = &data.cols;
        let mut center = [0.0; 3];
        let mut generators = crate::polytope::Generators::with_capacity(cols.len());
        for grp in &self.compiled.groups {
            let mut c = [0.0; 3];
            for k in grp.members.clone() {
                let l = limits[k];
                let col = [cols[k][0], cols[k][1], cols[k][2]];
                c = add(c, scale(col, l.mid()));
                generators.push(scale(col, l.half_width()));
            }
            center = add(center, c);
        }
        Ok(Zonotope::new(n, center, generators)?)
    }
    fn mixed_high(
        &self,
        data: &mut Buffers,
        _: &(),
        _: &[f64],
        limits: &[Limit],
    ) -> Result<ZonotopeN, KinematicsError> {
        let n = self.compiled.task.len();
        self.columns(data, limits)?;
        let cols = &data.cols;
        let mut center = [0.0; MAX_TASK];
        let mut generators = Vec::with_capacity(cols.len());
        for (col, l) in cols.iter().zip(limits) {
            let (mid, half) = (l.mid(), l.half_width());
            for (c, v) in center.iter_mut().zip(col) {
                *c += v * mid;
            }
            generators.push(col.map(|v| v * half));
        }
        Ok(ZonotopeN::from_points(n, center, generators)?)
    }
    fn model(
        &self,
        data: &mut Buffers,
        _: &(),
        _: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        let n = self.compiled.task.len();
        self.check_limits(limits)?;
        if !data.rows_fresh {
            self.rows(&mut data.dual, &data.slots, &mut data.rows)?;
            data.rows_fresh = true;
        }
        for l in limits {
            l.validate().map_err(crate::polytope::PolytopeError::from)?;
        }
        self.forward_columns(&data.rows, limits, &mut data.cols)?;
        self.check_span(&data.cols, limits)?;
        let (rows, cols) = (&data.rows, &data.cols);
        let groups = self
            .compiled
            .groups
            .iter()
            .enumerate()
            .map(|(g, grp)| {
                let m = grp.members.clone();
                ActuatorGroup {
                    name: self.compiled.meta.groups[g].to_string(),
                    kind: grp.kind,
                    jacobian: DMatrix::from_fn(n, m.len(), |r, c| cols[m.start + c][r]),
                    inverse: Some(DMatrix::from_fn(m.len(), n, |r, c| rows[m.start + r][c])),
                    limits: limits[m.clone()].to_vec(),
                }
            })
            .collect();
        let task_rows = self
            .compiled
            .task
            .iter()
            .map(|t| TaskRow::new(&format!("{}\u{307}", t.name), &format!("{}/s", t.unit)))
            .collect();
        Ok(VelocityModel::new(task_rows, groups)?)
    }
}

impl Mechanism for Described {
    fn id(&self) -> &str {
        &self.compiled.meta.id
    }
    fn title(&self) -> &str {
        &self.compiled.meta.title
    }
    fn task(&self) -> &[TaskCoord] {
        &self.compiled.task
    }
    fn volume_unit(&self) -> &str {
        &self.compiled.meta.volume_unit
    }
    fn workspace(&self) -> Workspace {
        self.compiled.workspace
    }
    fn params(&self) -> &[Name] {
        &self.compiled.meta.params
    }
    fn param_spec(&self, name: &str) -> Option<crate::mechanism::ParamSpec> {
        use crate::mechanism::ParamKind;
        let k = self.compiled.meta.params.iter().position(|p| *p == name)?;
        let (label, unit) = self.compiled.meta.labels[k].clone();
        // A file's parameter is a speed where it sets actuators' limits,
        // else its unit says what it is.
        let kind = if self.compiled.speed_params[k].is_some() {
            ParamKind::Speed
        } else {
            match unit.as_str() {
                "m" | "mm" | "cm" => ParamKind::Length,
                "rad" | "deg" | "°" => ParamKind::Angle,
                _ => ParamKind::Number,
            }
        };
        Some(crate::mechanism::ParamSpec { label, unit, kind })
    }
    fn param(&self, name: &str) -> Option<f64> {
        self.compiled
            .meta
            .params
            .iter()
            .position(|p| *p == name)
            .map(|k| self.values[k])
    }
    fn with_params(&self, values: &[(&str, f64)]) -> Result<Box<dyn Mechanism>, InputError> {
        if values.is_empty() {
            return Ok(Box::new(self.clone()));
        }
        // The same tape at other values: no compile (`at_design`).
        let mut v = self.values.clone();
        for &(name, x) in values {
            let Some(k) = self.compiled.meta.params.iter().position(|p| *p == name) else {
                return Err(InputError::UnknownParameter {
                    name: clip(name),
                    known: self.compiled.meta.known.clone(),
                });
            };
            v[k] = x + 0.0;
        }
        Ok(Box::new(self.at_design(v)?))
    }
    fn design_with(&self, values: &[(&str, f64)]) -> Result<Design, InputError> {
        let mut v = self.values.clone();
        for &(name, x) in values {
            let Some(k) = self.compiled.meta.params.iter().position(|p| *p == name) else {
                return Err(InputError::UnknownParameter {
                    name: clip(name),
                    known: self.compiled.meta.known.clone(),
                });
            };
            v[k] = x;
        }
        Ok(self.design_of(&v))
    }
    fn speed_param(&self, name: &str) -> Option<Range<usize>> {
        let k = self.compiled.meta.params.iter().position(|p| *p == name)?;
        self.compiled.speed_params[k].clone()
    }
    fn geometry_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        for (n, v) in self.compiled.meta.params.iter().zip(&self.values) {
            m.insert(n.to_string(), serde_json::json!(v));
        }
        serde_json::Value::Object(m)
    }
    fn design(&self) -> Design {
        self.design_of(&self.values)
    }
    fn actuators(&self) -> Vec<Actuator> {
        self.compiled
            .actuators
            .iter()
            .zip(self.limits.iter())
            .map(|(a, l)| Actuator {
                name: a.name.clone(),
                group: self.compiled.meta.groups[a.group].clone(),
                kind: self.compiled.groups[a.group].kind,
                limit: *l,
            })
            .collect()
    }
    fn parts(&self) -> &[Part] {
        &self.compiled.meta.parts
    }
    fn measured_part(&self) -> Option<&Part> {
        self.measured.and_then(|k| self.compiled.meta.parts.get(k))
    }
    fn body_sizes(&self) -> &[BodySize] {
        &self.compiled.meta.sizes
    }
    fn joints(&self, pose: &[f64]) -> Vec<f64> {
        self.coordinates(pose).unwrap_or_default()
    }
    fn velocity_model(
        &self,
        pose: &[f64],
        limits: &[Limit],
    ) -> Result<VelocityModel, KinematicsError> {
        let mut b = Buffers::default();
        self.solve(&mut b, pose)?;
        self.model(&mut b, &(), pose, limits)
    }
    fn bodies(&self, pose: &[f64], sizes: &Sizes) -> BodyScene {
        match self
            .body_slots(pose, sizes)
            .filter(|s| self.check_shapes(s).is_ok())
        {
            Some(slots) => self.scene_of(&slots),
            None => BodyScene {
                bodies: Vec::new(),
                pairs: Shared::new(&[]),
                drawn: 0,
            },
        }
    }
    fn declares_bodies(&self) -> bool {
        !self.compiled.bodies.is_empty()
    }
    fn drawing(&self, pose: &[f64], sizes: &Sizes) -> Drawing {
        let mut d = Drawing::default();
        let Some(slots) = self.body_slots(pose, sizes) else {
            return d;
        };
        let faults: Vec<bool> = self
            .compiled
            .actuators
            .iter()
            .map(|a| {
                let v = slots[a.coord as usize];
                a.range
                    .is_some_and(|(lo, hi)| v < slots[lo as usize] || v > slots[hi as usize])
            })
            .collect();
        let p = |v: [u32; 3]| v.map(|k| slots[k as usize]);
        for b in self.compiled.bodies.iter().filter(|b| b.drawn) {
            let role = match b.actuator {
                Some(a) if faults[a] => Role::Fault,
                _ => b.role,
            };
            #[allow(clippy::cast_possible_truncation)]
            let r = slots[b.radius as usize].max(0.004) as f32;
            match b.shape {
                Shape::Capsule { a, b: e, .. } => d.cylinder(p(a), p(e), r, role),
                Shape::Disc { center, axis, .. } => {
                    let c = p(center);
                    let n = crate::vec3::unit_scaled(p(axis)).unwrap_or([0.0, 0.0, 1.0]);
                    // Two directions in the disc's plane.
                    let t = if n[0].abs() < 0.9 {
                        [1.0, 0.0, 0.0]
                    } else {
                        [0.0, 1.0, 0.0]
                    };
                    let u = crate::vec3::cross(n, t);
                    let ul = crate::vec3::norm(u);
                    let u = u.map(|v| v / ul);
                    let w = crate::vec3::cross(n, u);
                    let radius = slots[b.radius as usize].max(0.0);
                    let points = (0..24)
                        .map(|k| {
                            let a = f64::from(k) * std::f64::consts::TAU / 24.0;
                            let (s, co) = a.sin_cos();
                            std::array::from_fn(|i| c[i] + radius * (co * u[i] + s * w[i]))
                        })
                        .collect();
                    d.plate(points, role);
                }
            }
        }
        for item in &self.compiled.draws {
            let role = match item.actuator {
                Some(a) if faults[a] => Role::Fault,
                _ => item.role,
            };
            match &item.shape {
                DrawC::Sphere(c, r) => d.sphere(p(*c), *r, role),
                DrawC::Cylinder(a, b, r) => d.cylinder(p(*a), p(*b), *r, role),
                DrawC::Plate(ps) => d.plate(ps.iter().map(|q| p(*q)).collect(), role),
                DrawC::Axes(o, length) => d.strokes.push(Stroke::Axes {
                    origin: p(*o),
                    length: *length,
                }),
            }
        }
        d.faults = faults;
        d
    }
    fn evaluate(
        &self,
        data: &mut crate::mechanism::Data,
        pose: &[f64],
        m: &Measure<'_>,
        want: crate::mechanism::Want<'_>,
    ) -> Result<crate::mechanism::Evaluated, KinematicsError> {
        crate::mechanism::evaluate(self, data.get(), pose, m, want)
    }
    fn cost(&self, polytope: PolytopeKind) -> crate::mechanism::Cost {
        // The tape's operations at a pose (the dual pass about three times
        // a value's), each pair's distance, the polytope; a design is a
        // pass over the tape's slots (`at_design`: its template written,
        // its design constants computed), not a compile. Fitted to the
        // bundled files (1.4–2.6 µs a pose for the sum polytope, about
        // 2 µs a design).
        #[allow(clippy::cast_precision_loss)]
        let ops = (self.compiled.kin.len()
            + 3 * self.compiled.kin_dual.steps.len()
            + self.compiled.body_prog.len()) as f64;
        #[allow(clippy::cast_precision_loss)]
        let pairs = self.compiled.meta.pairs.len() as f64;
        #[allow(clippy::cast_precision_loss)]
        let slots = self.compiled.tape.ops.len() as f64;
        crate::mechanism::Cost {
            pose_ns: 500.0
                + 3.0 * ops
                + 150.0 * pairs
                + crate::mechanism::Cost::polytope_ns_in(
                    self.compiled.task.len(),
                    self.compiled.actuators.len(),
                    polytope,
                ),
            build_ns: 1000.0 + 4.0 * slots,
        }
    }
}

impl Described {
    fn design_of(&self, values: &[f64]) -> Design {
        let mut params = serde_json::Map::new();
        for (n, v) in self.compiled.meta.params.iter().zip(values) {
            params.insert(n.to_string(), serde_json::json!(v));
        }
        let mut value = serde_json::json!({
            "name": &*self.compiled.file_name,
            "text": &*self.compiled.text,
            "params": params,
        });
        // A mechanism with parts names the one `m` measures (as the
        // PU-3RPR's design does).
        if !self.compiled.meta.parts.is_empty() {
            value["part"] =
                serde_json::json!(self.measured_part().map_or("volume", |p| p.name.as_str()));
        }
        Design {
            id: DESIGN_ID.to_owned(),
            value,
        }
    }
}

/// The described mechanism of a design's value (`{"name", "text",
/// "params"}`).
///
/// # Errors
/// A value of the wrong shape, or any error of the file.
pub fn from_design(value: &serde_json::Value) -> Result<Box<dyn Mechanism>, InputError> {
    let text = value
        .get("text")
        .and_then(serde_json::Value::as_str)
        .ok_or(InputError::Unsupported(
            "a mechanism file's design needs its text",
        ))?;
    let name = value
        .get("name")
        .and_then(serde_json::Value::as_str)
        .unwrap_or("mechanism file");
    let mut values = Vec::new();
    if let Some(p) = value.get("params") {
        let map = p.as_object().ok_or(InputError::Unsupported(
            "a mechanism file's params are a map of names to numbers",
        ))?;
        for (k, v) in map {
            let x = v.as_f64().ok_or(InputError::Unsupported(
                "a mechanism file's params are a map of names to numbers",
            ))?;
            values.push((k.as_str(), x));
        }
    }
    let m = Described::cached(text, name, &values)?;
    Ok(Box::new(match value.get("part") {
        None => m,
        Some(p) => m.with_part(
            p.as_str()
                .ok_or(InputError::Unsupported("a mechanism file's part is a name"))?,
        )?,
    }))
}

#[cfg(test)]
mod tests;
