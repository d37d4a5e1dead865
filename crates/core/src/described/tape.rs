//! A mechanism file compiled once into a tape: a list of scalar operations
//! in dependency order, each writing one slot. What depends only on
//! literal numbers is folded into constants when the tape is built; what
//! depends on the parameters too (and not on the pose) is a *design
//! constant*: its operations run once per design
//! ([`Tape::design_template`]) into the slot template every pose starts
//! from, so a new design is a pass over those operations, not a compile.
//! Repeated subexpressions are written once (hash-consing), and a pose is
//! then a single pass over the operations it needs: in `f64` for values,
//! or in forward-mode dual numbers (num-dual's `DualSVec64<3>`: a value
//! and its three partial derivatives with respect to the pose) for the
//! exact Jacobians.
//!
//! The shape of the tape never depends on a parameter's value: the
//! simplifications (`x·0`, `x+0`, an exponent taken as a whole number)
//! look at literals only, so every design of a file runs the same
//! operations as a compile at its values would.

use std::collections::HashMap;

use nalgebra::{Const, U1};
use num_dual::{DualNum, DualSVec64};

/// A value with its gradient over three pose coordinates.
pub type D3 = DualSVec64<3>;

/// A value with its gradient over six pose coordinates: a task of 4 to 6
/// coordinates in one pass, where two passes of [`D3`] evaluated every
/// value twice (the same operations on each derivative, so the same bits).
pub type D6 = DualSVec64<6>;

/// A one-argument operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Un {
    /// `-a`.
    Neg,
    /// `sqrt(a)`.
    Sqrt,
    /// `sin(a)`.
    Sin,
    /// `cos(a)`.
    Cos,
    /// `tan(a)`.
    Tan,
    /// `asin(a)`.
    Asin,
    /// `acos(a)`.
    Acos,
    /// `atan(a)`.
    Atan,
    /// `exp(a)`.
    Exp,
    /// `ln(a)`.
    Ln,
    /// `abs(a)`.
    Abs,
}

/// A two-argument operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Bin {
    /// `a + b`.
    Add,
    /// `a - b`.
    Sub,
    /// `a * b`.
    Mul,
    /// `a / b`.
    Div,
    /// `a ^ b`.
    Pow,
    /// `atan2(a, b)`.
    Atan2,
    /// `hypot(a, b)`.
    Hypot,
    /// `min(a, b)`.
    Min,
    /// `max(a, b)`.
    Max,
}

/// One operation; its result is the slot of its index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    /// A constant (its bits, for hashing).
    Const(u64),
    /// Input `k`: a pose coordinate (0–2) or a body size (3…).
    Input(u8),
    /// Parameter `k` of the file (a design constant).
    Param(u16),
    /// `f(a)`.
    Un(Un, u32),
    /// `f(a, b)`.
    Bin(Bin, u32, u32),
    /// `a ^ n` for a whole `n`.
    PowI(u32, i32),
}

/// A step of a [`DualProgram`]; `c` is the slot of a design constant (a
/// leaf, whose value the step reads without a derivative).
#[derive(Clone, Copy, Debug)]
pub enum DOp {
    /// `a + c`.
    AddC(u32, u32),
    /// `a + (−c)`.
    AddNegC(u32, u32),
    /// `c − a`.
    CSub(u32, u32),
    /// `a · c`.
    MulC(u32, u32),
    /// `a / c`.
    DivC(u32, u32),
    /// Any other operation.
    Op(Op),
}

/// A program for dual numbers ([`Tape::dual_program`]).
#[derive(Clone, Debug, Default)]
pub struct DualProgram {
    /// The steps: the slot written and how.
    pub steps: Vec<(u32, DOp)>,
    /// The design constants' slots the steps read.
    pub leaves: Vec<u32>,
}

/// The tape and what built it.
#[derive(Clone, Debug, Default)]
pub struct Tape {
    /// The operations, in dependency order.
    pub ops: Vec<Op>,
    /// Which named quantity each operation comes from (an index into the
    /// compiler's list of origins), for the reason of an undefined value.
    pub origin: Vec<u32>,
    /// The slots of the inputs, with their input numbers.
    inputs: Vec<(u32, u8)>,
    /// Each slot's value at the design the tape was built at, where it is
    /// a design constant (a literal, a parameter or what rests on them
    /// only); `None` where it depends on the pose or a body size.
    known: Vec<Option<f64>>,
    dedup: HashMap<Op, u32>,
}

/// A tape that holds [`MAX_OPS`] operations takes no more.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Full;

/// The largest number of operations a tape may hold.
pub const MAX_OPS: usize = 1 << 20;

fn un_f64(f: Un, a: f64) -> f64 {
    match f {
        Un::Neg => -a,
        Un::Sqrt => a.sqrt(),
        Un::Sin => a.sin(),
        Un::Cos => a.cos(),
        Un::Tan => a.tan(),
        Un::Asin => a.asin(),
        Un::Acos => a.acos(),
        Un::Atan => a.atan(),
        Un::Exp => a.exp(),
        Un::Ln => a.ln(),
        Un::Abs => a.abs(),
    }
}

fn bin_f64(f: Bin, a: f64, b: f64) -> f64 {
    match f {
        Bin::Add => a + b,
        Bin::Sub => a - b,
        Bin::Mul => a * b,
        Bin::Div => a / b,
        Bin::Pow => a.powf(b),
        Bin::Atan2 => a.atan2(b),
        Bin::Hypot => a.hypot(b),
        // NaN-propagating, unlike f64::min and f64::max.
        Bin::Min => {
            if a.is_nan() || b.is_nan() {
                f64::NAN
            } else {
                a.min(b)
            }
        }
        Bin::Max => {
            if a.is_nan() || b.is_nan() {
                f64::NAN
            } else {
                a.max(b)
            }
        }
    }
}

fn un_d3<const N: usize>(f: Un, a: &DualSVec64<N>) -> DualSVec64<N> {
    match f {
        Un::Neg => -*a,
        Un::Sqrt => a.sqrt(),
        Un::Sin => a.sin(),
        Un::Cos => a.cos(),
        Un::Tan => a.tan(),
        Un::Asin => a.asin(),
        Un::Acos => a.acos(),
        Un::Atan => a.atan(),
        Un::Exp => a.exp(),
        Un::Ln => a.ln(),
        // A selection, not a rule: the branch's own derivative (+ at 0).
        Un::Abs => {
            if a.re < 0.0 {
                -*a
            } else {
                *a
            }
        }
    }
}

fn bin_d3<const N: usize>(f: Bin, a: &DualSVec64<N>, b: &DualSVec64<N>) -> DualSVec64<N> {
    match f {
        Bin::Add => *a + *b,
        Bin::Sub => *a - *b,
        Bin::Mul => *a * *b,
        Bin::Div => *a / *b,
        Bin::Pow => a.powd(*b),
        // d atan2(a, b) = (b da − a db) / (a² + b²), which num-dual's
        // atan2 (the derivative of atan(a/b)) loses where b = 0.
        Bin::Atan2 => {
            let r2 = a.re * a.re + b.re * b.re;
            let mut d = (*a * b.re - *b * a.re) / r2;
            d.re = a.re.atan2(b.re);
            d
        }
        // d hypot(a, b) = (a da + b db) / hypot(a, b), without overflow in
        // the value.
        Bin::Hypot => {
            let h = a.re.hypot(b.re);
            let mut d = (*a * a.re + *b * b.re) / h;
            d.re = h;
            d
        }
        Bin::Min => {
            if a.re.is_nan() || b.re.is_nan() {
                DualSVec64::from_re(f64::NAN)
            } else if a.re <= b.re {
                *a
            } else {
                *b
            }
        }
        Bin::Max => {
            if a.re.is_nan() || b.re.is_nan() {
                DualSVec64::from_re(f64::NAN)
            } else if a.re >= b.re {
                *a
            } else {
                *b
            }
        }
    }
}

/// The gradient of a dual value.
pub fn gradient<const N: usize>(d: &DualSVec64<N>) -> [f64; N] {
    let g = d.eps.unwrap_generic(Const::<N>, U1);
    std::array::from_fn(|k| g[k])
}

/// `v` to four significant digits (a reason's number, not its last bit).
fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    #[allow(clippy::cast_possible_truncation)]
    let e = v.abs().log10().floor() as i32;
    if (-3..5).contains(&e) {
        let decimals = usize::try_from((3 - e).max(0)).unwrap_or(0);
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    } else {
        format!("{v:.3e}")
    }
}

/// Why an operation has no finite value at its arguments, in words.
pub fn reason(op: Op, a: f64, b: f64) -> String {
    let short = sig4;
    match op {
        Op::Un(Un::Sqrt, _) => format!("sqrt of a negative number ({})", short(a)),
        Op::Un(Un::Ln, _) => format!("ln of a number that is not positive ({})", short(a)),
        Op::Un(Un::Asin, _) => format!("asin of {}, beyond ±1", short(a)),
        Op::Un(Un::Acos, _) => format!("acos of {}, beyond ±1", short(a)),
        Op::Un(Un::Tan, _) => format!("tan at a pole ({})", short(a)),
        Op::Bin(Bin::Div, ..) if b == 0.0 => "a division by zero".to_owned(),
        Op::Bin(Bin::Pow, ..) | Op::PowI(..) => {
            format!(
                "{} to the power {} is undefined or too large",
                short(a),
                short(b)
            )
        }
        _ => "a number too large for f64".to_owned(),
    }
}

impl Tape {
    /// Append `op` (or find it), folding it when its arguments are
    /// constants. [`Full`] when the tape is.
    pub fn push(&mut self, op: Op, origin: u32) -> Result<u32, Full> {
        let op = self.simplify(op);
        if let Op::Const(_) | Op::Input(_) | Op::Param(_) = op {
        } else if let Some(v) = self.fold(op) {
            return self.push_raw(Op::Const(v.to_bits()), origin);
        }
        match op {
            // Identities that keep the value exactly: x+0, x-0, x*1, x/1.
            Op::Bin(Bin::Add, a, b) if self.is(b, 0.0) => return Ok(a),
            Op::Bin(Bin::Add, a, b) if self.is(a, 0.0) => return Ok(b),
            Op::Bin(Bin::Sub, a, b) if self.is(b, 0.0) => return Ok(a),
            Op::Bin(Bin::Mul | Bin::Div, a, b) if self.is(b, 1.0) => return Ok(a),
            Op::Bin(Bin::Mul, a, b) if self.is(a, 1.0) => return Ok(b),
            _ => {}
        }
        self.push_raw(op, origin)
    }

    fn simplify(&self, op: Op) -> Op {
        match op {
            // 0 − x is −x (the same bits but for the sign of zero).
            Op::Bin(Bin::Sub, a, b) if self.is(a, 0.0) => Op::Un(Un::Neg, b),
            // x · 0 and 0 · x are 0: what is multiplied by a zero does not
            // reach the result.
            Op::Bin(Bin::Mul, a, b) if self.is(a, 0.0) || self.is(b, 0.0) => {
                Op::Const(0f64.to_bits())
            }
            _ => op,
        }
    }

    /// Parameter `k` of the file, whose value at the design the tape is
    /// built at is `value`.
    pub fn param(&mut self, k: u16, value: f64, origin: u32) -> Result<u32, Full> {
        let slot = self.push_raw(Op::Param(k), origin)?;
        self.known[slot as usize] = Some(value);
        Ok(slot)
    }

    fn push_raw(&mut self, op: Op, origin: u32) -> Result<u32, Full> {
        if let Some(&k) = self.dedup.get(&op) {
            return Ok(k);
        }
        if self.ops.len() >= MAX_OPS {
            return Err(Full);
        }
        let k = u32::try_from(self.ops.len()).map_err(|_| Full)?;
        let known = match op {
            Op::Const(b) => Some(f64::from_bits(b)),
            Op::Input(_) | Op::Param(_) => None,
            Op::Un(f, a) => self.known(a).map(|a| un_f64(f, a)),
            Op::Bin(f, a, b) => match (self.known(a), self.known(b)) {
                (Some(a), Some(b)) => Some(bin_f64(f, a, b)),
                _ => None,
            },
            Op::PowI(a, n) => self.known(a).map(|a| a.powi(n)),
        };
        self.ops.push(op);
        self.origin.push(origin);
        self.known.push(known);
        if let Op::Input(i) = op {
            self.inputs.push((k, i));
        }
        self.dedup.insert(op, k);
        Ok(k)
    }

    /// The literal constant in slot `k`, if it is one (the same at every
    /// design).
    pub fn literal(&self, k: u32) -> Option<f64> {
        match self.ops[k as usize] {
            Op::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// Slot `k`'s value at the design the tape was built at, if it is a
    /// design constant (it depends on no pose coordinate and no body
    /// size).
    pub fn known(&self, k: u32) -> Option<f64> {
        self.known[k as usize]
    }

    fn is(&self, k: u32, v: f64) -> bool {
        self.literal(k) == Some(v)
    }

    fn fold(&self, op: Op) -> Option<f64> {
        match op {
            Op::Un(f, a) => Some(un_f64(f, self.literal(a)?)),
            Op::Bin(f, a, b) => Some(bin_f64(f, self.literal(a)?, self.literal(b)?)),
            Op::PowI(a, n) => Some(self.literal(a)?.powi(n)),
            _ => None,
        }
    }

    /// The slots a design fills before any pose: every design constant,
    /// in order.
    fn design_slots(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.ops.len()).filter(|&k| self.known[k].is_some())
    }

    /// The slot template of the design whose parameters are `params`:
    /// the literals written, the design constants computed (the same
    /// operations, in the same order, as the folding at a compile would
    /// do), the inputs at zero. The first design constant without a
    /// finite value is the error, with the slot.
    ///
    /// # Errors
    /// That slot, and why in words.
    pub fn design_template(&self, params: &[f64]) -> Result<Vec<f64>, (u32, String)> {
        let mut slots = vec![0.0; self.ops.len()];
        for k in self.design_slots() {
            let v = match self.ops[k] {
                Op::Const(b) => f64::from_bits(b),
                Op::Param(i) => params.get(usize::from(i)).copied().unwrap_or(f64::NAN),
                Op::Un(f, a) => un_f64(f, slots[a as usize]),
                Op::Bin(f, a, b) => bin_f64(f, slots[a as usize], slots[b as usize]),
                Op::PowI(a, n) => slots[a as usize].powi(n),
                Op::Input(_) => 0.0,
            };
            if !v.is_finite() {
                let arg = |a: u32| slots[a as usize];
                let (a, b) = match self.ops[k] {
                    Op::Un(_, a) => (arg(a), 0.0),
                    Op::Bin(_, a, b) => (arg(a), arg(b)),
                    Op::PowI(a, n) => (arg(a), f64::from(n)),
                    _ => (v, 0.0),
                };
                #[allow(clippy::cast_possible_truncation)]
                return Err((k as u32, reason(self.ops[k], a, b)));
            }
            slots[k] = v;
        }
        Ok(slots)
    }

    /// The operations needed for `outputs`, in order, without the design
    /// constants and inputs (which a slot template holds).
    pub fn program(&self, outputs: &[u32]) -> Vec<u32> {
        let mut need = vec![false; self.ops.len()];
        let mut stack: Vec<u32> = outputs.to_vec();
        while let Some(k) = stack.pop() {
            if std::mem::replace(&mut need[k as usize], true) || self.known[k as usize].is_some() {
                continue;
            }
            match self.ops[k as usize] {
                Op::Un(_, a) | Op::PowI(a, _) => stack.push(a),
                Op::Bin(_, a, b) => stack.extend([a, b]),
                Op::Const(_) | Op::Input(_) | Op::Param(_) => {}
            }
        }
        (0..self.ops.len())
            .filter(|&k| need[k] && self.known[k].is_none() && !matches!(self.ops[k], Op::Input(_)))
            .map(|k| k as u32)
            .collect()
    }

    /// Write `inputs` into their slots.
    pub fn set_inputs(&self, slots: &mut [f64], inputs: &[f64]) {
        for &(k, i) in &self.inputs {
            slots[k as usize] = inputs.get(usize::from(i)).copied().unwrap_or(0.0);
        }
    }

    /// Run `program` in `f64`; `false` when some result is not finite.
    #[inline]
    pub fn eval(&self, program: &[u32], slots: &mut [f64]) -> bool {
        let mut finite = true;
        for &k in program {
            let v = match self.ops[k as usize] {
                Op::Un(f, a) => un_f64(f, slots[a as usize]),
                Op::Bin(f, a, b) => bin_f64(f, slots[a as usize], slots[b as usize]),
                Op::PowI(a, n) => slots[a as usize].powi(n),
                Op::Const(b) => f64::from_bits(b),
                Op::Input(_) | Op::Param(_) => slots[k as usize],
            };
            finite &= v.is_finite();
            slots[k as usize] = v;
        }
        finite
    }

    /// `program` for dual numbers: each step with a design constant as
    /// an argument takes it as an `f64` (no derivative to carry), and the
    /// design constants the steps read are listed to be written first.
    pub fn dual_program(&self, program: &[u32]) -> DualProgram {
        let mut steps = Vec::with_capacity(program.len());
        let mut leaves = Vec::new();
        let c = |x: u32| self.known(x).is_some();
        for &k in program {
            let op = match self.ops[k as usize] {
                Op::Bin(f, a, b) => match (f, c(a), c(b)) {
                    (Bin::Add, false, true) => DOp::AddC(a, b),
                    (Bin::Add, true, false) => DOp::AddC(b, a),
                    (Bin::Sub, false, true) => DOp::AddNegC(a, b),
                    (Bin::Sub, true, false) => DOp::CSub(a, b),
                    (Bin::Mul, false, true) => DOp::MulC(a, b),
                    (Bin::Mul, true, false) => DOp::MulC(b, a),
                    (Bin::Div, false, true) => DOp::DivC(a, b),
                    _ => DOp::Op(self.ops[k as usize]),
                },
                op => DOp::Op(op),
            };
            match self.ops[k as usize] {
                Op::Un(_, a) | Op::PowI(a, _) => leaves.extend(c(a).then_some(a)),
                Op::Bin(_, a, b) => leaves.extend([a, b].into_iter().filter(|&x| c(x))),
                _ => {}
            }
            steps.push((k, op));
        }
        leaves.sort_unstable();
        leaves.dedup();
        DualProgram { steps, leaves }
    }

    /// Run a [`DualProgram`]; the slots of its leaves and of the inputs
    /// must hold their values (the pose's inputs seeded with the unit
    /// derivatives, at most three at a pass).
    #[inline]
    pub fn eval_dual_program<const N: usize>(
        &self,
        program: &DualProgram,
        slots: &mut [DualSVec64<N>],
    ) {
        for &(k, op) in &program.steps {
            let v = match op {
                DOp::AddC(a, c) => slots[a as usize] + slots[c as usize].re,
                DOp::AddNegC(a, c) => slots[a as usize] + -slots[c as usize].re,
                DOp::CSub(c, a) => -slots[a as usize] + slots[c as usize].re,
                DOp::MulC(a, c) => slots[a as usize] * slots[c as usize].re,
                DOp::DivC(a, c) => slots[a as usize] / slots[c as usize].re,
                DOp::Op(Op::Un(f, a)) => un_d3(f, &slots[a as usize]),
                DOp::Op(Op::Bin(f, a, b)) => bin_d3(f, &slots[a as usize], &slots[b as usize]),
                DOp::Op(Op::PowI(a, n)) => slots[a as usize].powi(n),
                DOp::Op(Op::Const(b)) => DualSVec64::from_re(f64::from_bits(b)),
                DOp::Op(Op::Input(_) | Op::Param(_)) => slots[k as usize],
            };
            slots[k as usize] = v;
        }
    }

    /// Run `program` in dual numbers; the slots of constants and inputs
    /// must hold their values (the pose's inputs seeded with the unit
    /// derivatives, at most three at a pass).
    #[inline]
    pub fn eval_dual(&self, program: &[u32], slots: &mut [D3]) {
        for &k in program {
            let v = match self.ops[k as usize] {
                Op::Un(f, a) => un_d3(f, &slots[a as usize]),
                Op::Bin(f, a, b) => bin_d3(f, &slots[a as usize], &slots[b as usize]),
                Op::PowI(a, n) => slots[a as usize].powi(n),
                Op::Const(b) => D3::from_re(f64::from_bits(b)),
                Op::Input(_) | Op::Param(_) => slots[k as usize],
            };
            slots[k as usize] = v;
        }
    }

    /// The first operation of `program` whose value is not finite while
    /// its arguments are, with the reason (after a failed [`Self::eval`]).
    pub fn first_undefined(&self, program: &[u32], slots: &[f64]) -> Option<(u32, String)> {
        for &k in program {
            if slots[k as usize].is_finite() {
                continue;
            }
            let op = self.ops[k as usize];
            let (a, b) = match op {
                Op::Un(_, a) => (slots[a as usize], 0.0),
                Op::Bin(_, a, b) => (slots[a as usize], slots[b as usize]),
                Op::PowI(a, n) => (slots[a as usize], f64::from(n)),
                _ => (0.0, 0.0),
            };
            if a.is_finite() && b.is_finite() {
                return Some((k, reason(op, a, b)));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding_and_sharing() {
        let mut t = Tape::default();
        let x = t.push(Op::Input(0), 0).unwrap();
        let two = t.push(Op::Const(2f64.to_bits()), 0).unwrap();
        let three = t.push(Op::Const(3f64.to_bits()), 0).unwrap();
        let six = t.push(Op::Bin(Bin::Mul, two, three), 0).unwrap();
        assert_eq!(t.literal(six), Some(6.0));
        let a = t.push(Op::Bin(Bin::Mul, x, six), 0).unwrap();
        let b = t.push(Op::Bin(Bin::Mul, x, six), 0).unwrap();
        assert_eq!(a, b, "one slot for a repeated subexpression");
        let zero = t.push(Op::Const(0f64.to_bits()), 0).unwrap();
        assert_eq!(t.push(Op::Bin(Bin::Add, a, zero), 0).unwrap(), a);
        let prog = t.program(&[a]);
        assert_eq!(prog, vec![a]);
    }

    /// The rules that are not num-dual's own: atan2 where its second
    /// argument is zero, hypot, and the selections.
    #[test]
    fn atan2_and_hypot_derivatives() {
        let y = D3::from_re(1.0).derivative(0);
        let x = D3::from_re(0.0).derivative(1);
        let d = bin_d3(Bin::Atan2, &y, &x);
        assert_eq!(d.re, std::f64::consts::FRAC_PI_2);
        // ∂/∂y atan2(y, x) = x/(x²+y²) = 0, ∂/∂x = −y/(x²+y²) = −1.
        assert_eq!(gradient(&d), [0.0, -1.0, 0.0]);
        let h = bin_d3(
            Bin::Hypot,
            &D3::from_re(3.0).derivative(0),
            &D3::from_re(4.0).derivative(1),
        );
        assert_eq!(h.re, 5.0);
        assert_eq!(gradient(&h), [0.6, 0.8, 0.0]);
        let big = bin_d3(Bin::Hypot, &D3::from_re(1e200), &D3::from_re(1e200));
        assert!(big.re.is_finite());
        assert!(bin_f64(Bin::Min, f64::NAN, 1.0).is_nan());
    }

    #[test]
    fn undefined_values_name_their_reason() {
        let mut t = Tape::default();
        let x = t.push(Op::Input(0), 0).unwrap();
        let s = t.push(Op::Un(Un::Sqrt, x), 7).unwrap();
        let one = t.push(Op::Const(1f64.to_bits()), 0).unwrap();
        let r = t.push(Op::Bin(Bin::Add, s, one), 7).unwrap();
        let prog = t.program(&[r]);
        let mut slots = t.design_template(&[]).unwrap();
        t.set_inputs(&mut slots, &[-4.0]);
        assert!(!t.eval(&prog, &mut slots));
        let (k, why) = t.first_undefined(&prog, &slots).unwrap();
        assert_eq!(k, s);
        assert!(why.contains("sqrt of a negative number (-4)"), "{why}");
        t.set_inputs(&mut slots, &[4.0]);
        assert!(t.eval(&prog, &mut slots));
        assert_eq!(slots[r as usize], 3.0);
    }
}
