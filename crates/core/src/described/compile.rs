//! From a parsed file to a tape: names resolved, quantities ordered (a
//! cycle is an error), expressions typed (scalars and 3-vectors) and
//! lowered into scalar operations, the parameters as design constants
//! (`tape.rs`: a new design runs their operations, not a compile).

use std::collections::HashMap;

use super::FileError;
use super::expr::{self, BinOp, Kind, Node};
use super::file::{Ex, ExprText, clip, line_col};
use super::tape::{Bin, Op, Tape, Un};

/// How deep quantities may rest on each other (`a = "b"`, `b = "c"`, …):
/// the compiler lowers a chain by recursion, each level of which may nest
/// [`expr::MAX_DEPTH`] deep, so the chain is bounded to keep the stack
/// within a worker thread's (2 MB).
pub const MAX_CHAIN: usize = 100;

/// A value: one slot, or three.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Val {
    /// A number.
    S(u32),
    /// A 3-vector.
    V([u32; 3]),
}

/// The first input of the body sizes (after the pose's coordinates, at
/// most [`crate::pose::MAX_TASK`] of them).
pub const SIZE_INPUT: u8 = crate::pose::MAX_TASK as u8;

/// Where an expression is: what it belongs to and its place in the file.
#[derive(Clone, Debug)]
pub struct Origin {
    /// The quantity, actuator or body, e.g. `quantity 'd1'`.
    pub what: String,
    /// Its line in the file (1-based).
    pub line: usize,
}

/// A parsed expression and where its text starts in the file.
#[derive(Clone, Debug)]
pub struct Parsed {
    node: Node,
    /// Byte offset of the expression's first character in the file.
    base: usize,
    origin: u32,
}

/// The compiler's state: the tape, the names, the origins.
pub struct Compiler<'f> {
    /// The file's text (for lines and columns).
    pub text: &'f str,
    /// The file's name (for messages).
    pub file_name: &'f str,
    /// The tape being built.
    pub tape: Tape,
    /// What each origin index names.
    pub origins: Vec<Origin>,
    names: HashMap<String, Name>,
    quantities: HashMap<String, Parsed>,
    lowered: HashMap<String, Val>,
    in_progress: Vec<String>,
    /// The byte offset of every newline of `text`: an expression's line
    /// by a binary search (scanning the text for each of 10⁵ quantities
    /// made the compile quadratic in the file's size).
    newlines: Vec<usize>,
    /// Whether body sizes may be named (bodies and drawings only).
    pub sizes_allowed: bool,
    /// Whether the pose may be named (not in a range or a bound).
    pub pose_allowed: bool,
}

#[derive(Clone, Copy, Debug)]
enum Name {
    Pose(u8),
    /// Parameter `k`, and its value at the design being compiled.
    Param(u16, f64),
    Constant(f64),
    Size(u8),
    Quantity,
}

const FUNCTIONS: [&str; 22] = [
    "sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "exp", "ln", "abs", "atan2", "hypot",
    "min", "max", "pow", "dot", "cross", "norm", "unit", "rotx", "roty", "rotz",
];

impl<'f> Compiler<'f> {
    /// A compiler over `text` (for positions) with the pose coordinates,
    /// parameters (with their values) and quantities of a file.
    ///
    /// # Errors
    /// A name defined twice, or a name that is not an identifier.
    pub fn new(
        text: &'f str,
        file_name: &'f str,
        pose: &[String],
        params: &[(String, f64)],
        quantities: &std::collections::BTreeMap<String, Ex>,
    ) -> Result<Self, FileError> {
        let mut c = Self {
            text,
            file_name,
            tape: Tape::default(),
            origins: Vec::new(),
            names: HashMap::new(),
            quantities: HashMap::new(),
            lowered: HashMap::new(),
            in_progress: Vec::new(),
            newlines: text.match_indices('\n').map(|(k, _)| k).collect(),
            sizes_allowed: false,
            pose_allowed: true,
        };
        for (name, v) in [
            ("pi", std::f64::consts::PI),
            ("tau", std::f64::consts::TAU),
            ("e", std::f64::consts::E),
        ] {
            c.names.insert(name.into(), Name::Constant(v));
        }
        for (k, s) in super::SIZES.iter().enumerate() {
            c.names
                .insert(s.name.to_string(), Name::Size(SIZE_INPUT + k as u8));
        }
        let define = |c: &mut Self, name: &str, n: Name, field: &str| {
            if !is_identifier(name) {
                return Err(c.field_error(
                    field,
                    &format!(
                        "'{}' is not a name (letters, digits and _, not starting with a digit)",
                        clip(name)
                    ),
                ));
            }
            if FUNCTIONS.contains(&name) {
                return Err(c.field_error(field, &format!("'{name}' is a function's name")));
            }
            if let Some(old) = c.names.get(name) {
                let what = match old {
                    Name::Constant(_) => "a constant",
                    Name::Size(_) => "a body size",
                    _ => "already defined",
                };
                return Err(c.field_error(field, &format!("'{name}' is {what}")));
            }
            c.names.insert(name.to_owned(), n);
            Ok(())
        };
        for (k, name) in pose.iter().enumerate() {
            define(&mut c, name, Name::Pose(k as u8), "task")?;
        }
        for (k, (name, v)) in params.iter().enumerate() {
            let k = u16::try_from(k).map_err(|_| c.too_big())?;
            define(&mut c, name, Name::Param(k, *v), "parameter")?;
        }
        for (name, ex) in quantities {
            define(
                &mut c,
                name,
                Name::Quantity,
                &format!("quantities.{}", clip(name)),
            )?;
            let p = c.parse(ex, &format!("quantity '{}'", clip(name)))?;
            c.quantities.insert(name.clone(), p);
        }
        // The pose's coordinates are the tape's first slots, in order.
        for k in 0..pose.len() {
            let k = u8::try_from(k).map_err(|_| c.too_big())?;
            c.tape.push(Op::Input(k), 0).map_err(|_| c.too_big())?;
        }
        Ok(c)
    }

    /// An error at a field (no position).
    pub fn field_error(&self, field: &str, message: &str) -> FileError {
        FileError {
            file: self.file_name.to_owned(),
            line: None,
            column: None,
            field: Some(field.to_owned()),
            message: message.to_owned(),
        }
    }

    /// An error at byte `offset` of the file.
    pub fn at(&self, offset: usize, message: &str) -> FileError {
        let (line, column) = line_col(self.text, offset);
        FileError {
            file: self.file_name.to_owned(),
            line: Some(line),
            column: Some(column),
            field: None,
            message: message.to_owned(),
        }
    }

    /// The 1-based line of byte `offset`.
    pub fn line_of(&self, offset: usize) -> usize {
        self.newlines.partition_point(|&k| k < offset) + 1
    }

    fn too_big(&self) -> FileError {
        self.field_error(
            "quantities",
            &format!(
                "the mechanism needs more than {} operations",
                super::tape::MAX_OPS
            ),
        )
    }

    /// Parse an expression of the file, remembering where it is.
    ///
    /// # Errors
    /// A syntax error, at its line and column.
    pub fn parse(&mut self, ex: &Ex, what: &str) -> Result<Parsed, FileError> {
        let span = ex.span();
        let line = self.line_of(span.start);
        let origin = u32::try_from(self.origins.len()).unwrap_or(u32::MAX);
        self.origins.push(Origin {
            what: what.to_owned(),
            line,
        });
        match ex.get_ref() {
            ExprText::Number(v) => Ok(Parsed {
                node: Node {
                    kind: Kind::Number(*v),
                    span: (0, 0),
                },
                base: span.start,
                origin,
            }),
            ExprText::Text(t) => {
                let raw = self.text.get(span.clone()).unwrap_or("");
                let quote = if raw.starts_with("\"\"\"") || raw.starts_with("'''") {
                    3
                } else {
                    1
                };
                let base = span.start + quote;
                let node = expr::parse(t)
                    .map_err(|e| self.at(base + e.span.0, &format!("in {what}: {}", e.message)))?;
                Ok(Parsed { node, base, origin })
            }
        }
    }

    /// Parse and lower an expression to a value.
    ///
    /// # Errors
    /// Any error of the expression, at its place.
    pub fn value(&mut self, ex: &Ex, what: &str) -> Result<Val, FileError> {
        let p = self.parse(ex, what)?;
        self.lower(&p.node, p.base, p.origin)
    }

    /// As [`Self::value`], a number.
    ///
    /// # Errors
    /// A vector, or any error of the expression.
    pub fn scalar(&mut self, ex: &Ex, what: &str) -> Result<u32, FileError> {
        let p = self.parse(ex, what)?;
        match self.lower(&p.node, p.base, p.origin)? {
            Val::S(k) => Ok(k),
            Val::V(_) => Err(self.at(
                p.base + p.node.span.0,
                &format!("{what} must be a number, not a vector"),
            )),
        }
    }

    /// As [`Self::value`], a vector.
    ///
    /// # Errors
    /// A number, or any error of the expression.
    pub fn vector(&mut self, ex: &Ex, what: &str) -> Result<[u32; 3], FileError> {
        let p = self.parse(ex, what)?;
        match self.lower(&p.node, p.base, p.origin)? {
            Val::V(v) => Ok(v),
            Val::S(_) => Err(self.at(
                p.base + p.node.span.0,
                &format!("{what} must be a vector [x, y, z], not a number"),
            )),
        }
    }

    /// As [`Self::scalar`], a design constant: an expression in the
    /// parameters only; its slot and its value at this design.
    ///
    /// # Errors
    /// An expression that names the pose, or has no finite value.
    pub fn constant(&mut self, ex: &Ex, what: &str) -> Result<(u32, f64), FileError> {
        let pose = std::mem::replace(&mut self.pose_allowed, false);
        let r = self.scalar(ex, what);
        self.pose_allowed = pose;
        let k = r?;
        match self.tape.known(k) {
            Some(v) if v.is_finite() => Ok((k, v)),
            Some(v) => Err(self.at(
                ex.span().start,
                &format!("{what} is {v} for these parameters"),
            )),
            None => Err(self.at(
                ex.span().start,
                &format!("{what} must not depend on the pose"),
            )),
        }
    }

    fn push(&mut self, op: Op, origin: u32) -> Result<u32, FileError> {
        let k = self.tape.push(op, origin).map_err(|_| self.too_big())?;
        if let Some(v) = self.tape.known(k)
            && !v.is_finite()
        {
            let o = &self.origins[origin as usize];
            return Err(FileError {
                file: self.file_name.to_owned(),
                line: Some(o.line),
                column: None,
                field: None,
                message: format!(
                    "{} has no finite value for these parameters ({})",
                    o.what,
                    super::tape::reason(op, self.arg(op, 0), self.arg(op, 1))
                ),
            });
        }
        Ok(k)
    }

    fn arg(&self, op: Op, i: usize) -> f64 {
        let k = match (op, i) {
            (Op::Un(_, a) | Op::PowI(a, _) | Op::Bin(_, a, _), 0) => a,
            (Op::Bin(_, _, b), 1) => b,
            (Op::PowI(_, n), 1) => return f64::from(n),
            _ => return 0.0,
        };
        self.tape.known(k).unwrap_or(f64::NAN)
    }

    fn constant_slot(&mut self, v: f64, origin: u32) -> Result<u32, FileError> {
        self.push(Op::Const(v.to_bits()), origin)
    }

    fn un(&mut self, f: Un, a: u32, o: u32) -> Result<u32, FileError> {
        self.push(Op::Un(f, a), o)
    }

    fn bin(&mut self, f: Bin, a: u32, b: u32, o: u32) -> Result<u32, FileError> {
        self.push(Op::Bin(f, a, b), o)
    }

    fn dot(&mut self, a: [u32; 3], b: [u32; 3], o: u32) -> Result<u32, FileError> {
        let x = self.bin(Bin::Mul, a[0], b[0], o)?;
        let y = self.bin(Bin::Mul, a[1], b[1], o)?;
        let z = self.bin(Bin::Mul, a[2], b[2], o)?;
        let xy = self.bin(Bin::Add, x, y, o)?;
        self.bin(Bin::Add, xy, z, o)
    }

    fn lower(&mut self, node: &Node, base: usize, o: u32) -> Result<Val, FileError> {
        let here = base + node.span.0;
        match &node.kind {
            Kind::Number(v) => Ok(Val::S(self.constant_slot(*v, o)?)),
            Kind::Name(n) => self.name(n, here, o),
            Kind::Neg(a) => match self.lower(a, base, o)? {
                Val::S(a) => Ok(Val::S(self.un(Un::Neg, a, o)?)),
                Val::V(v) => Ok(Val::V([
                    self.un(Un::Neg, v[0], o)?,
                    self.un(Un::Neg, v[1], o)?,
                    self.un(Un::Neg, v[2], o)?,
                ])),
            },
            Kind::Vector(parts) => {
                let mut v = [0; 3];
                for (slot, p) in v.iter_mut().zip(parts.iter()) {
                    match self.lower(p, base, o)? {
                        Val::S(k) => *slot = k,
                        Val::V(_) => {
                            return Err(
                                self.at(base + p.span.0, "a vector's component must be a number")
                            );
                        }
                    }
                }
                Ok(Val::V(v))
            }
            Kind::Component(a, k) => match self.lower(a, base, o)? {
                Val::V(v) => Ok(Val::S(v[*k])),
                Val::S(_) => Err(self.at(here, "a component (.x, .y, .z) of a number")),
            },
            Kind::Binary(op, a, b) => {
                let va = self.lower(a, base, o)?;
                let vb = self.lower(b, base, o)?;
                self.binary(*op, va, vb, b, base, here, o)
            }
            Kind::Call(f, args) => self.call(f, args, base, here, o),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn binary(
        &mut self,
        op: BinOp,
        a: Val,
        b: Val,
        b_node: &Node,
        base: usize,
        here: usize,
        o: u32,
    ) -> Result<Val, FileError> {
        use Val::{S, V};
        let elementwise =
            |c: &mut Self, f: Bin, a: [u32; 3], b: [u32; 3]| -> Result<Val, FileError> {
                Ok(V([
                    c.bin(f, a[0], b[0], o)?,
                    c.bin(f, a[1], b[1], o)?,
                    c.bin(f, a[2], b[2], o)?,
                ]))
            };
        let scaled =
            |c: &mut Self, f: Bin, v: [u32; 3], s: u32, s_first: bool| -> Result<Val, FileError> {
                let mut out = [0; 3];
                for (slot, &x) in out.iter_mut().zip(&v) {
                    *slot = if s_first {
                        c.bin(f, s, x, o)?
                    } else {
                        c.bin(f, x, s, o)?
                    };
                }
                Ok(V(out))
            };
        match (op, a, b) {
            (BinOp::Add, S(a), S(b)) => Ok(S(self.bin(Bin::Add, a, b, o)?)),
            (BinOp::Sub, S(a), S(b)) => Ok(S(self.bin(Bin::Sub, a, b, o)?)),
            (BinOp::Mul, S(a), S(b)) => Ok(S(self.bin(Bin::Mul, a, b, o)?)),
            (BinOp::Div, S(a), S(b)) => Ok(S(self.bin(Bin::Div, a, b, o)?)),
            (BinOp::Add, V(a), V(b)) => elementwise(self, Bin::Add, a, b),
            (BinOp::Sub, V(a), V(b)) => elementwise(self, Bin::Sub, a, b),
            (BinOp::Mul, S(s), V(v)) => scaled(self, Bin::Mul, v, s, true),
            (BinOp::Mul, V(v), S(s)) => scaled(self, Bin::Mul, v, s, false),
            (BinOp::Div, V(v), S(s)) => scaled(self, Bin::Div, v, s, false),
            (BinOp::Pow, S(a), S(b)) => {
                // A literal exponent only: the tape's shape must not
                // depend on a parameter's value.
                let exp = self.tape.literal(b);
                Ok(S(match exp {
                    Some(2.0) => self.bin(Bin::Mul, a, a, o)?,
                    Some(n) if n.fract() == 0.0 && n.abs() <= 64.0 =>
                    {
                        #[allow(clippy::cast_possible_truncation)]
                        self.push(Op::PowI(a, n as i32), o)?
                    }
                    _ => self.bin(Bin::Pow, a, b, o)?,
                }))
            }
            (op, a, b) => {
                let kind = |v: Val| {
                    if matches!(v, S(_)) {
                        "a number"
                    } else {
                        "a vector"
                    }
                };
                let hint = match op {
                    BinOp::Mul => " (dot(a, b) or cross(a, b) for two vectors)",
                    _ => "",
                };
                let _ = b_node;
                let _ = base;
                Err(self.at(
                    here,
                    &format!("'{op}' of {} and {}{hint}", kind(a), kind(b)),
                ))
            }
        }
    }

    fn call(
        &mut self,
        f: &str,
        args: &[Node],
        base: usize,
        here: usize,
        o: u32,
    ) -> Result<Val, FileError> {
        let unary = match f {
            "sqrt" => Some(Un::Sqrt),
            "sin" => Some(Un::Sin),
            "cos" => Some(Un::Cos),
            "tan" => Some(Un::Tan),
            "asin" => Some(Un::Asin),
            "acos" => Some(Un::Acos),
            "atan" => Some(Un::Atan),
            "exp" => Some(Un::Exp),
            "ln" => Some(Un::Ln),
            "abs" => Some(Un::Abs),
            _ => None,
        };
        let binary = match f {
            "atan2" => Some(Bin::Atan2),
            "hypot" => Some(Bin::Hypot),
            "min" => Some(Bin::Min),
            "max" => Some(Bin::Max),
            "pow" => Some(Bin::Pow),
            _ => None,
        };
        let arity = match f {
            _ if unary.is_some() => 1,
            "norm" | "unit" => 1,
            _ if binary.is_some() => 2,
            "dot" | "cross" | "rotx" | "roty" | "rotz" => 2,
            _ => {
                let known = if self.names.contains_key(f) {
                    format!("'{f}' is not a function")
                } else {
                    format!(
                        "unknown function '{}' (expected one of {})",
                        clip(f),
                        FUNCTIONS.join(", ")
                    )
                };
                return Err(self.at(here, &known));
            }
        };
        if args.len() != arity {
            return Err(self.at(
                here,
                &format!(
                    "{f} takes {arity} argument{}, got {}",
                    if arity == 1 { "" } else { "s" },
                    args.len()
                ),
            ));
        }
        let mut vals = Vec::with_capacity(2);
        for a in args {
            vals.push((self.lower(a, base, o)?, base + a.span.0));
        }
        let scalar = |c: &Self, k: usize| match vals[k].0 {
            Val::S(s) => Ok(s),
            Val::V(_) => Err(c.at(vals[k].1, &format!("{f} takes a number here, not a vector"))),
        };
        let vector = |c: &Self, k: usize| match vals[k].0 {
            Val::V(v) => Ok(v),
            Val::S(_) => Err(c.at(
                vals[k].1,
                &format!("{f} takes a vector [x, y, z] here, not a number"),
            )),
        };
        if let Some(u) = unary {
            let a = scalar(self, 0)?;
            return Ok(Val::S(self.un(u, a, o)?));
        }
        if let Some(b) = binary {
            let (x, y) = (scalar(self, 0)?, scalar(self, 1)?);
            if b == Bin::Pow {
                return self.binary(BinOp::Pow, Val::S(x), Val::S(y), &args[1], base, here, o);
            }
            return Ok(Val::S(self.bin(b, x, y, o)?));
        }
        match f {
            "dot" => {
                let (a, b) = (vector(self, 0)?, vector(self, 1)?);
                Ok(Val::S(self.dot(a, b, o)?))
            }
            "norm" => {
                let a = vector(self, 0)?;
                let d = self.dot(a, a, o)?;
                Ok(Val::S(self.un(Un::Sqrt, d, o)?))
            }
            "unit" => {
                let a = vector(self, 0)?;
                let d = self.dot(a, a, o)?;
                let n = self.un(Un::Sqrt, d, o)?;
                Ok(Val::V([
                    self.bin(Bin::Div, a[0], n, o)?,
                    self.bin(Bin::Div, a[1], n, o)?,
                    self.bin(Bin::Div, a[2], n, o)?,
                ]))
            }
            "cross" => {
                let (a, b) = (vector(self, 0)?, vector(self, 1)?);
                let mut out = [0; 3];
                for (i, slot) in out.iter_mut().enumerate() {
                    let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                    let p = self.bin(Bin::Mul, a[j], b[k], o)?;
                    let q = self.bin(Bin::Mul, a[k], b[j], o)?;
                    *slot = self.bin(Bin::Sub, p, q, o)?;
                }
                Ok(Val::V(out))
            }
            _ => {
                // rotx, roty, rotz: the vector turned by the angle about
                // that axis (right hand).
                let (angle, v) = (scalar(self, 0)?, vector(self, 1)?);
                let s = self.un(Un::Sin, angle, o)?;
                let c = self.un(Un::Cos, angle, o)?;
                let (i, j) = match f {
                    "rotx" => (1, 2),
                    "roty" => (2, 0),
                    _ => (0, 1),
                };
                let ci = self.bin(Bin::Mul, c, v[i], o)?;
                let sj = self.bin(Bin::Mul, s, v[j], o)?;
                let si = self.bin(Bin::Mul, s, v[i], o)?;
                let cj = self.bin(Bin::Mul, c, v[j], o)?;
                let mut out = v;
                out[i] = self.bin(Bin::Sub, ci, sj, o)?;
                out[j] = self.bin(Bin::Add, si, cj, o)?;
                Ok(Val::V(out))
            }
        }
    }

    fn name(&mut self, n: &str, here: usize, o: u32) -> Result<Val, FileError> {
        let Some(&kind) = self.names.get(n) else {
            let msg = if FUNCTIONS.contains(&n) {
                format!("'{n}' is a function: call it as {n}(…)")
            } else {
                format!("unknown name '{}'", clip(n))
            };
            return Err(self.at(here, &msg));
        };
        match kind {
            Name::Constant(v) => Ok(Val::S(self.constant_slot(v, o)?)),
            Name::Param(k, v) => {
                let slot = self.tape.param(k, v, o).map_err(|_| self.too_big())?;
                if !v.is_finite() {
                    return Err(self.at(here, &format!("parameter '{n}' is {v}")));
                }
                Ok(Val::S(slot))
            }
            Name::Pose(k) => {
                if !self.pose_allowed {
                    return Err(self.at(here, &format!("'{n}' is a pose coordinate: a range or bound must not depend on the pose")));
                }
                Ok(Val::S(self.push(Op::Input(k), o)?))
            }
            Name::Size(k) => {
                if !self.sizes_allowed {
                    return Err(self.at(
                        here,
                        &format!("'{n}' is a body size: only a body or a drawing may name it"),
                    ));
                }
                Ok(Val::S(self.push(Op::Input(k), o)?))
            }
            Name::Quantity => {
                if let Some(&v) = self.lowered.get(n) {
                    if !self.pose_allowed && !self.is_constant(v) {
                        return Err(self.at(
                            here,
                            &format!("'{n}' depends on the pose: a range or bound must not"),
                        ));
                    }
                    return Ok(v);
                }
                if let Some(at) = self.in_progress.iter().position(|q| q == n) {
                    let mut cycle: Vec<&str> =
                        self.in_progress[at..].iter().map(String::as_str).collect();
                    cycle.push(n);
                    return Err(self.at(
                        here,
                        &format!(
                            "the quantities depend on each other in a cycle: {}",
                            cycle.join(" → ")
                        ),
                    ));
                }
                if self.in_progress.len() >= MAX_CHAIN {
                    return Err(self.at(
                        here,
                        &format!(
                            "'{n}' rests on more than {MAX_CHAIN} quantities in a chain (each naming the next): at most {MAX_CHAIN}"
                        ),
                    ));
                }
                let p = self.quantities[n].clone();
                // A quantity is lowered once, in the pose's context (body
                // sizes are for bodies; a quantity that names the pose is
                // an error only where the pose is not allowed).
                let sizes = std::mem::replace(&mut self.sizes_allowed, false);
                let pose = std::mem::replace(&mut self.pose_allowed, true);
                self.in_progress.push(n.to_owned());
                let r = self.lower(&p.node, p.base, p.origin);
                self.in_progress.pop();
                self.sizes_allowed = sizes;
                self.pose_allowed = pose;
                let v = r?;
                if !self.pose_allowed && !self.is_constant(v) {
                    return Err(self.at(
                        here,
                        &format!("'{n}' depends on the pose: a range or bound must not"),
                    ));
                }
                self.lowered.insert(n.to_owned(), v);
                Ok(v)
            }
        }
    }

    fn is_constant(&self, v: Val) -> bool {
        match v {
            Val::S(k) => self.tape.known(k).is_some(),
            Val::V(v) => v.iter().all(|&k| self.tape.known(k).is_some()),
        }
    }

    /// The vector quantities, in the order of the file (the points a
    /// file without bodies or `[[draw]]` is drawn by).
    pub fn vectors(&self) -> Vec<[u32; 3]> {
        let mut v: Vec<(usize, [u32; 3])> = self
            .lowered
            .iter()
            .filter_map(|(n, val)| match val {
                Val::V(v) => Some((self.quantities.get(n).map_or(usize::MAX, |p| p.base), *v)),
                Val::S(_) => None,
            })
            .collect();
        v.sort_unstable();
        v.into_iter().map(|(_, v)| v).collect()
    }

    /// Lower every quantity (so that an error in one that nothing uses is
    /// still reported).
    ///
    /// # Errors
    /// The first quantity's error.
    pub fn lower_all(&mut self) -> Result<(), FileError> {
        let mut names: Vec<(usize, String)> = self
            .quantities
            .iter()
            .map(|(n, p)| (p.base, n.clone()))
            .collect();
        names.sort();
        for (base, n) in names {
            self.name(&n, base, 0)?;
        }
        Ok(())
    }
}

/// Whether `s` is a name: a letter or `_`, then letters, digits and `_`.
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_alphabetic() || c == '_')
        && chars.all(|c| c.is_alphanumeric() || c == '_')
        && s.len() <= 64
}
