//! The mechanism file's shape, read from TOML (docs/MECHANISM-FILES.md is
//! its reference). The text is parsed by the `toml` crate into its spanned
//! tree ([`toml::de::DeTable`]) and read from there by hand, not by serde:
//! every value keeps its place in the file for the messages, and the web
//! bundle carries no serde deserializer per shape (about 100 KB gzip in a
//! probe of five shapes).

use std::collections::BTreeMap;
use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::FileError;

/// An expression: a number, or a text in the expression language.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprText {
    /// A literal.
    Number(f64),
    /// An expression.
    Text(String),
}

/// An expression with its place in the file.
pub type Ex = Spanned<ExprText>;

/// A whole file.
#[derive(Clone, Debug)]
pub struct File {
    /// Its name for people, e.g. `3-RPC`.
    pub name: String,
    /// Its short name in reports (letters, digits, `-`, `_`).
    pub id: String,
    /// Where it comes from: the reference it is taken from.
    pub source: String,
    /// A sentence on what it is.
    pub description: String,
    /// 1 to 6 task coordinates.
    pub task: Vec<TaskSpec>,
    /// The default workspace box (default: the task coordinates' ranges).
    pub workspace: Option<WorkspaceSpec>,
    /// The geometry parameters, in order.
    pub parameter: Vec<ParamSpec>,
    /// Named quantities: expressions in the pose, the parameters and each
    /// other.
    pub quantities: BTreeMap<String, Ex>,
    /// The actuator groups, in order.
    pub group: Vec<GroupSpec>,
    /// How the forward map is formed.
    pub forward: Option<ForwardSpec>,
    /// Passive joints with limits: the pose is out of reach beyond them.
    pub constraint: Vec<ConstraintSpec>,
    /// Loop-closure residuals.
    pub closure: ClosureSpec,
    /// Parts of the task space reported apart (rows that share a unit).
    pub part: Vec<PartSpec>,
    /// The bodies, for the 3D view and the interference check.
    pub body: Vec<BodySpec>,
    /// Which bodies are checked against each other.
    pub interference: InterferenceSpec,
    /// Extra shapes for the 3D view.
    pub draw: Vec<DrawSpec>,
}

/// Loop-closure residuals: expressions that vanish at every pose the
/// inverse kinematics solves (the tests check them).
#[derive(Clone, Debug, Default)]
pub struct ClosureSpec {
    /// The residuals.
    pub residuals: Vec<Ex>,
}

/// The interference check.
#[derive(Clone, Debug, Default)]
pub struct InterferenceSpec {
    /// The pairs of bodies checked, by name (a name ending in `*` is a
    /// prefix: `leg *` is every leg).
    pub pairs: Vec<[String; 2]>,
}

/// One task coordinate.
#[derive(Clone, Debug)]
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
#[derive(Clone, Debug)]
pub struct WorkspaceSpec {
    /// Lower corner (one value per task coordinate).
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
}

/// One geometry parameter.
#[derive(Clone, Debug)]
pub struct ParamSpec {
    /// Its name in expressions.
    pub name: String,
    /// Its label for people (default: the name).
    pub label: String,
    /// Its unit.
    pub unit: String,
    /// Its default value.
    pub default: f64,
    /// The values it may take (default: within ±1e3).
    pub bounds: Option<[f64; 2]>,
}

/// One group of actuators of one kind.
#[derive(Clone, Debug)]
pub struct GroupSpec {
    /// Its name, e.g. `prismatic`.
    pub name: String,
    /// `prismatic` or `revolute`.
    pub kind: crate::indices::ActuatorKind,
    /// Its actuators, in order.
    pub actuator: Vec<ActuatorSpec>,
}

/// One actuator.
#[derive(Clone, Debug)]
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
#[derive(Clone, Debug)]
pub enum SpeedSpec {
    /// `±v`.
    Symmetric(f64),
    /// `[min, max]`.
    Range([f64; 2]),
    /// `±parameter`.
    Param(String),
}

/// How the forward map (task speeds from actuator speeds) is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForwardSpec {
    /// Each group's own inverse (each group has one actuator per task
    /// coordinate): `J_g = A_g⁻¹`, the paper's eq. 4.2–4.5.
    PerGroup,
    /// The pseudo-inverse of all the groups' rows stacked, `J = A⁺`
    /// (the PU-3RPR's, sec. 8); the groups are its column blocks.
    Stacked,
}

/// A passive joint with limits.
#[derive(Clone, Debug)]
pub struct ConstraintSpec {
    /// Its name in messages.
    pub name: String,
    /// Its value: an expression in the pose.
    pub value: Ex,
    /// Its limits, expressions in the parameters.
    pub range: [Ex; 2],
}

/// The keys of `index --json` that a part's name (a key beside them)
/// may not take.
pub const REPORT_KEYS: [&str; 21] = [
    "robot",
    "geometry",
    "pose",
    "joints",
    "polytope",
    "limits",
    "units",
    "bodies",
    "min_clearance",
    "clearance_pair",
    "interference",
    "volume",
    "yoshikawa",
    "inv_condition",
    "mu_min",
    "mu_max",
    "dexterity",
    "origin_inside",
    "vertices",
    "facets",
    "group_volumes",
];

/// A part of the task space.
#[derive(Clone, Debug)]
pub struct PartSpec {
    /// Its name, e.g. `axial`.
    pub name: String,
    /// The task coordinates it keeps, by name.
    pub rows: Vec<String>,
}

/// One body.
#[derive(Clone, Debug)]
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
#[derive(Clone, Debug)]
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
    pub size: f64,
    /// `link`, `plate`, or a group's name (its colour).
    pub role: Option<String>,
    /// Drawn in the fault colour when this actuator is beyond its range.
    pub actuator: Option<String>,
}

/// A value of the tree with its place.
type Node<'i> = Spanned<DeValue<'i>>;

/// At most 40 characters of `s`, for messages.
pub fn clip(s: &str) -> String {
    s.chars().take(40).collect()
}

/// Reads the tree into a [`File`], each error at its place.
struct Reader<'a> {
    text: &'a str,
    name: &'a str,
}

/// A table being read: its entries, and where it is.
struct Table<'t, 'i> {
    map: &'t DeTable<'i>,
    span: Range<usize>,
    what: String,
}

impl<'t, 'i> Table<'t, 'i> {
    fn get(&self, key: &str) -> Option<&'t Node<'i>> {
        self.map
            .iter()
            .find(|(k, _)| k.get_ref().as_ref() == key)
            .map(|(_, v)| v)
    }
}

impl Reader<'_> {
    fn at(&self, span: &Range<usize>, message: String) -> FileError {
        let (line, column) = line_col(self.text, span.start);
        FileError {
            file: self.name.to_owned(),
            line: Some(line),
            column: Some(column),
            field: None,
            message,
        }
    }

    /// The table of `node`, with only the keys `known`.
    fn table<'t, 'i>(
        &self,
        node: &'t Node<'i>,
        what: &str,
        known: &[&str],
    ) -> Result<Table<'t, 'i>, FileError> {
        let DeValue::Table(map) = node.get_ref() else {
            return Err(self.at(
                &node.span(),
                format!("{what} must be a table, not {}", node.get_ref().type_str()),
            ));
        };
        for (k, _) in map {
            let key: &str = k.get_ref().as_ref();
            if !known.contains(&key) {
                return Err(self.at(
                    &k.span(),
                    format!(
                        "unknown field `{}` in {what} (expected one of {})",
                        clip(key),
                        known.join(", ")
                    ),
                ));
            }
        }
        Ok(Table {
            map,
            span: node.span(),
            what: what.to_owned(),
        })
    }

    fn missing(&self, t: &Table<'_, '_>, key: &str) -> FileError {
        self.at(&t.span, format!("missing field `{key}` in {}", t.what))
    }

    /// A string (a name, a label, a reference) without a control or
    /// bidirectional character: what a file names is printed in the
    /// command line's tables, the app's labels and the browser's
    /// accessibility tree, where such a character would be obeyed.
    fn string(&self, node: &Node<'_>, what: &str) -> Result<String, FileError> {
        let s = node.get_ref().as_str().ok_or_else(|| {
            self.at(
                &node.span(),
                format!("{what} must be a string, not {}", node.get_ref().type_str()),
            )
        })?;
        if let Some(c) = s.chars().find(|&c| crate::error::is_unprintable(c)) {
            return Err(self.at(
                &node.span(),
                format!(
                    "{what} holds the control or bidirectional character \\u{{{:x}}}: names and labels must be printable",
                    u32::from(c)
                ),
            ));
        }
        Ok(s.to_owned())
    }

    fn req_string(&self, t: &Table<'_, '_>, key: &str) -> Result<String, FileError> {
        let node = t.get(key).ok_or_else(|| self.missing(t, key))?;
        self.string(node, &format!("`{key}` in {}", t.what))
    }

    fn opt_string(&self, t: &Table<'_, '_>, key: &str) -> Result<Option<String>, FileError> {
        t.get(key)
            .map(|n| self.string(n, &format!("`{key}` in {}", t.what)))
            .transpose()
    }

    /// A number: an integer or a finite float.
    fn number(&self, node: &Node<'_>, what: &str) -> Result<f64, FileError> {
        let text = match node.get_ref() {
            DeValue::Integer(i) if i.radix() == 10 => i.as_str(),
            DeValue::Float(f) => f.as_str(),
            v => {
                return Err(self.at(
                    &node.span(),
                    format!("{what} must be a number, not {}", v.type_str()),
                ));
            }
        };
        match text.replace('_', "").parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v + 0.0),
            _ => Err(self.at(
                &node.span(),
                format!("{what} must be a finite number, not {}", clip(text)),
            )),
        }
    }

    fn req_number(&self, t: &Table<'_, '_>, key: &str) -> Result<f64, FileError> {
        let node = t.get(key).ok_or_else(|| self.missing(t, key))?;
        self.number(node, &format!("`{key}` in {}", t.what))
    }

    fn array<'t, 'i>(&self, node: &'t Node<'i>, what: &str) -> Result<&'t [Node<'i>], FileError> {
        match node.get_ref() {
            DeValue::Array(a) => Ok(a),
            v => Err(self.at(
                &node.span(),
                format!("{what} must be an array, not {}", v.type_str()),
            )),
        }
    }

    fn pair<'t, 'i>(&self, node: &'t Node<'i>, what: &str) -> Result<[&'t Node<'i>; 2], FileError> {
        match self.array(node, what)? {
            [a, b] => Ok([a, b]),
            a => Err(self.at(
                &node.span(),
                format!("{what} must have 2 values, not {}", a.len()),
            )),
        }
    }

    fn numbers<const N: usize>(&self, node: &Node<'_>, what: &str) -> Result<[f64; N], FileError> {
        let a = self.array(node, what)?;
        if a.len() != N {
            return Err(self.at(
                &node.span(),
                format!("{what} must have {N} numbers, not {}", a.len()),
            ));
        }
        let mut out = [0.0; N];
        for (o, v) in out.iter_mut().zip(a) {
            *o = self.number(v, what)?;
        }
        Ok(out)
    }

    /// 1 to [`crate::pose::MAX_TASK`] numbers (one per task coordinate).
    fn req_list(&self, t: &Table<'_, '_>, key: &str) -> Result<Vec<f64>, FileError> {
        let node = t.get(key).ok_or_else(|| self.missing(t, key))?;
        let what = format!("`{key}` in {}", t.what);
        let a = self.array(node, &what)?;
        if a.is_empty() || a.len() > crate::pose::MAX_TASK {
            return Err(self.at(
                &node.span(),
                format!(
                    "{what} must have 1 to {} numbers (one per task coordinate), not {}",
                    crate::pose::MAX_TASK,
                    a.len()
                ),
            ));
        }
        a.iter().map(|v| self.number(v, &what)).collect()
    }

    fn req_numbers<const N: usize>(
        &self,
        t: &Table<'_, '_>,
        key: &str,
    ) -> Result<[f64; N], FileError> {
        let node = t.get(key).ok_or_else(|| self.missing(t, key))?;
        self.numbers(node, &format!("`{key}` in {}", t.what))
    }

    /// An expression: a number or a string.
    fn ex(&self, node: &Node<'_>, what: &str) -> Result<Ex, FileError> {
        let value = match node.get_ref() {
            DeValue::String(s) => ExprText::Text(s.to_string()),
            DeValue::Integer(_) | DeValue::Float(_) => ExprText::Number(self.number(node, what)?),
            v => {
                return Err(self.at(
                    &node.span(),
                    format!(
                        "{what} must be an expression (a string) or a number, not {}",
                        v.type_str()
                    ),
                ));
            }
        };
        Ok(Spanned::new(node.span(), value))
    }

    fn req_ex(&self, t: &Table<'_, '_>, key: &str) -> Result<Ex, FileError> {
        let node = t.get(key).ok_or_else(|| self.missing(t, key))?;
        self.ex(node, &format!("`{key}` in {}", t.what))
    }

    fn opt_ex(&self, t: &Table<'_, '_>, key: &str) -> Result<Option<Ex>, FileError> {
        t.get(key)
            .map(|n| self.ex(n, &format!("`{key}` in {}", t.what)))
            .transpose()
    }

    fn ex_pair(&self, node: &Node<'_>, what: &str) -> Result<[Ex; 2], FileError> {
        let [a, b] = self.pair(node, what)?;
        Ok([self.ex(a, what)?, self.ex(b, what)?])
    }

    fn opt_ex_pair(&self, t: &Table<'_, '_>, key: &str) -> Result<Option<[Ex; 2]>, FileError> {
        t.get(key)
            .map(|n| self.ex_pair(n, &format!("`{key}` in {}", t.what)))
            .transpose()
    }

    /// The tables of an array of tables (`[[key]]`), or none.
    fn tables<'t, 'i>(&self, t: &Table<'t, 'i>, key: &str) -> Result<Vec<&'t Node<'i>>, FileError> {
        match t.get(key) {
            None => Ok(Vec::new()),
            Some(node) => Ok(self.array(node, &format!("`{key}`"))?.iter().collect()),
        }
    }

    fn one_of<T: Copy>(
        &self,
        t: &Table<'_, '_>,
        key: &str,
        options: &[(&str, T)],
    ) -> Result<T, FileError> {
        let node = t.get(key).ok_or_else(|| self.missing(t, key))?;
        let s = self.string(node, &format!("`{key}` in {}", t.what))?;
        options
            .iter()
            .find(|(n, _)| *n == s)
            .map(|(_, v)| *v)
            .ok_or_else(|| {
                let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
                self.at(
                    &node.span(),
                    format!(
                        "`{key}` in {} is '{}', not one of {}",
                        t.what,
                        clip(&s),
                        names.join(", ")
                    ),
                )
            })
    }

    fn file(&self, root: &Node<'_>) -> Result<File, FileError> {
        let t = self.table(
            root,
            "the file",
            &[
                "name",
                "id",
                "source",
                "description",
                "forward",
                "task",
                "workspace",
                "parameter",
                "quantities",
                "group",
                "constraint",
                "closure",
                "part",
                "body",
                "interference",
                "draw",
            ],
        )?;
        let mut task = Vec::new();
        for node in self.tables(&t, "task")? {
            let x = self.table(
                node,
                "a [[task]]",
                &["name", "symbol", "unit", "kind", "range"],
            )?;
            task.push(TaskSpec {
                name: self.req_string(&x, "name")?,
                symbol: self.opt_string(&x, "symbol")?,
                unit: self.req_string(&x, "unit")?,
                kind: self.one_of(
                    &x,
                    "kind",
                    &[
                        ("axial", crate::mechanism::CoordKind::Axial),
                        ("angular", crate::mechanism::CoordKind::Angular),
                    ],
                )?,
                range: self.req_numbers(&x, "range")?,
            });
        }
        let workspace = match t.get("workspace") {
            None => None,
            Some(node) => {
                let w = self.table(node, "[workspace]", &["min", "max"])?;
                Some(WorkspaceSpec {
                    min: self.req_list(&w, "min")?,
                    max: self.req_list(&w, "max")?,
                })
            }
        };
        let mut parameter = Vec::new();
        for node in self.tables(&t, "parameter")? {
            let p = self.table(
                node,
                "a [[parameter]]",
                &["name", "label", "unit", "default", "bounds"],
            )?;
            parameter.push(ParamSpec {
                name: self.req_string(&p, "name")?,
                label: self.opt_string(&p, "label")?.unwrap_or_default(),
                unit: self.opt_string(&p, "unit")?.unwrap_or_default(),
                default: self.req_number(&p, "default")?,
                bounds: p
                    .get("bounds")
                    .map(|n| self.numbers(n, "`bounds`"))
                    .transpose()?,
            });
        }
        let mut quantities = BTreeMap::new();
        if let Some(node) = t.get("quantities") {
            let DeValue::Table(map) = node.get_ref() else {
                return Err(self.at(&node.span(), "[quantities] must be a table".into()));
            };
            for (k, v) in map {
                let key: &str = k.get_ref().as_ref();
                quantities.insert(
                    key.to_owned(),
                    self.ex(v, &format!("quantity `{}`", clip(key)))?,
                );
            }
        }
        let mut group = Vec::new();
        for node in self.tables(&t, "group")? {
            let g = self.table(node, "a [[group]]", &["name", "kind", "actuator"])?;
            let name = self.req_string(&g, "name")?;
            let what = format!("group '{}'", clip(&name));
            let kind = self.one_of(
                &g,
                "kind",
                &[
                    ("prismatic", crate::indices::ActuatorKind::Prismatic),
                    ("revolute", crate::indices::ActuatorKind::Revolute),
                ],
            )?;
            let mut actuator = Vec::new();
            let list = g
                .get("actuator")
                .ok_or_else(|| self.missing(&g, "actuator"))?;
            for a in self.array(list, &format!("the actuators of {what}"))? {
                let a = self.table(
                    a,
                    &format!("an actuator of {what}"),
                    &["name", "joint", "coordinate", "range", "speed"],
                )?;
                let speed_node = a.get("speed").ok_or_else(|| self.missing(&a, "speed"))?;
                let speed = match speed_node.get_ref() {
                    DeValue::String(s) => SpeedSpec::Param(s.to_string()),
                    DeValue::Array(_) => SpeedSpec::Range(self.numbers(speed_node, "`speed`")?),
                    _ => SpeedSpec::Symmetric(self.number(speed_node, "`speed`")?),
                };
                actuator.push(ActuatorSpec {
                    name: self.req_string(&a, "name")?,
                    joint: self.opt_string(&a, "joint")?,
                    coordinate: self.req_ex(&a, "coordinate")?,
                    range: self.opt_ex_pair(&a, "range")?,
                    speed,
                });
            }
            group.push(GroupSpec {
                name,
                kind,
                actuator,
            });
        }
        let forward = match t.get("forward") {
            None => None,
            Some(_) => Some(self.one_of(
                &t,
                "forward",
                &[
                    ("per-group", ForwardSpec::PerGroup),
                    ("stacked", ForwardSpec::Stacked),
                ],
            )?),
        };
        let mut constraint = Vec::new();
        for node in self.tables(&t, "constraint")? {
            let c = self.table(node, "a [[constraint]]", &["name", "value", "range"])?;
            let range = c.get("range").ok_or_else(|| self.missing(&c, "range"))?;
            constraint.push(ConstraintSpec {
                name: self.req_string(&c, "name")?,
                value: self.req_ex(&c, "value")?,
                range: self.ex_pair(range, "`range`")?,
            });
        }
        let mut closure = ClosureSpec::default();
        if let Some(node) = t.get("closure") {
            let c = self.table(node, "[closure]", &["residuals"])?;
            if let Some(r) = c.get("residuals") {
                for e in self.array(r, "`residuals`")? {
                    closure.residuals.push(self.ex(e, "a residual")?);
                }
            }
        }
        let mut part = Vec::new();
        for node in self.tables(&t, "part")? {
            let p = self.table(node, "a [[part]]", &["name", "rows"])?;
            let rows_node = p.get("rows").ok_or_else(|| self.missing(&p, "rows"))?;
            let rows: Vec<String> = self
                .array(rows_node, "`rows`")?
                .iter()
                .map(|r| self.string(r, "a row"))
                .collect::<Result<_, _>>()?;
            let name_node = p.get("name").ok_or_else(|| self.missing(&p, "name"))?;
            let name = self.string(name_node, "`name` in a [[part]]")?;
            // A part is a key of `index --json`, beside the report's own
            // keys and the other parts: a name that is one of them would
            // replace it.
            if REPORT_KEYS.contains(&name.as_str()) {
                return Err(self.at(
                    &name_node.span(),
                    format!(
                        "a part may not be named '{name}': it is a key of the reports (`index --json`); name it otherwise"
                    ),
                ));
            }
            if part.iter().any(|q: &PartSpec| q.name == name) {
                return Err(self.at(
                    &name_node.span(),
                    format!("two parts are named '{}'", clip(&name)),
                ));
            }
            if let Some(r) = rows
                .iter()
                .enumerate()
                .find_map(|(i, r)| rows[..i].contains(r).then_some(r))
            {
                return Err(self.at(
                    &rows_node.span(),
                    format!("part '{}' keeps row '{}' twice", clip(&name), clip(r)),
                ));
            }
            part.push(PartSpec { name, rows });
        }
        let mut body = Vec::new();
        for node in self.tables(&t, "body")? {
            let b = self.table(
                node,
                "a [[body]]",
                &[
                    "name",
                    "capsule",
                    "center",
                    "axis",
                    "radius",
                    "thickness",
                    "mount",
                    "trim",
                    "actuator",
                    "draw",
                ],
            )?;
            let mount = match b.get("mount") {
                None => None,
                Some(m) => {
                    let [x, y] = self.pair(m, "`mount`")?;
                    Some([self.string(x, "`mount`")?, self.string(y, "`mount`")?])
                }
            };
            let draw =
                match b.get("draw") {
                    None => None,
                    Some(d) => Some(d.get_ref().as_bool().ok_or_else(|| {
                        self.at(&d.span(), "`draw` must be true or false".into())
                    })?),
                };
            body.push(BodySpec {
                name: self.req_string(&b, "name")?,
                capsule: self.opt_ex_pair(&b, "capsule")?,
                center: self.opt_ex(&b, "center")?,
                axis: self.opt_ex(&b, "axis")?,
                radius: self.req_ex(&b, "radius")?,
                thickness: self.opt_ex(&b, "thickness")?,
                mount,
                trim: self.opt_ex(&b, "trim")?,
                actuator: self.opt_string(&b, "actuator")?,
                draw,
            });
        }
        let mut interference = InterferenceSpec::default();
        if let Some(node) = t.get("interference") {
            let i = self.table(node, "[interference]", &["pairs"])?;
            if let Some(pairs) = i.get("pairs") {
                for p in self.array(pairs, "`pairs`")? {
                    let [a, b] = self.pair(p, "a pair")?;
                    interference
                        .pairs
                        .push([self.string(a, "a pair")?, self.string(b, "a pair")?]);
                }
            }
        }
        let mut draw = Vec::new();
        for node in self.tables(&t, "draw")? {
            let d = self.table(
                node,
                "a [[draw]]",
                &[
                    "sphere", "cylinder", "plate", "axes", "size", "role", "actuator",
                ],
            )?;
            let plate = match d.get("plate") {
                None => None,
                Some(p) => Some(
                    self.array(p, "`plate`")?
                        .iter()
                        .map(|e| self.ex(e, "a corner"))
                        .collect::<Result<_, _>>()?,
                ),
            };
            draw.push(DrawSpec {
                sphere: self.opt_ex(&d, "sphere")?,
                cylinder: self.opt_ex_pair(&d, "cylinder")?,
                plate,
                axes: self.opt_ex(&d, "axes")?,
                size: d
                    .get("size")
                    .map(|n| self.number(n, "`size`"))
                    .transpose()?
                    .unwrap_or(0.0),
                role: self.opt_string(&d, "role")?,
                actuator: self.opt_string(&d, "actuator")?,
            });
        }
        let description = self.opt_string(&t, "description")?.unwrap_or_default();
        if t.get("group").is_none() {
            return Err(self.missing(&t, "group"));
        }
        Ok(File {
            name: self.req_string(&t, "name")?,
            id: self.req_string(&t, "id")?,
            source: self.req_string(&t, "source")?,
            description,
            task,
            workspace,
            parameter,
            quantities,
            group,
            forward,
            constraint,
            closure,
            part,
            body,
            interference,
            draw,
        })
    }
}

/// Read a file's text.
///
/// # Errors
/// A syntax error, or a field of the wrong shape, at its line and column.
pub fn read(text: &str, name: &str) -> Result<File, FileError> {
    let root = DeTable::parse(text).map_err(|e| {
        let (line, column) = e
            .span()
            .map(|s| line_col(text, s.start))
            .map_or((None, None), |(l, c)| (Some(l), Some(c)));
        FileError {
            file: name.to_owned(),
            line,
            column,
            field: None,
            message: e.message().trim().to_owned(),
        }
    })?;
    let span = root.span();
    let node = Spanned::new(span, DeValue::Table(root.into_inner()));
    Reader { text, name }.file(&node)
}

/// The 1-based line and column (in characters) of byte `offset`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let mut start = offset;
    while start > 0 && !text.is_char_boundary(start) {
        start -= 1;
    }
    let before = &text[..start];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}
