//! The evaluation tape: every needed value and rate of a formula as one list of register
//! instructions, shared sub-expressions computed once (`sin(tau)` in theta, phi and their
//! derivatives is one instruction), constants and everything that does not depend on time
//! computed once at bind. exmex's own evaluation costs some 60-80 ns per expression call
//! whatever its size (measured), several calls a sample; the tape does the same arithmetic in
//! one pass.
//!
//! The tape is read from exmex's own text of each expression and of each partial derivative
//! exmex computed (`Display`), with exmex's rules: a unary operator (`-`, `sin`, ...) is always
//! printed with its argument in parentheses and binds before any binary operator; the binary
//! operators of one parenthesis level apply in exmex's priority order (`^` 4, `/` 3, `*` 2,
//! `-` 1, `+` 0; ties left to right). `compile` checks every expression read against exmex's
//! own evaluation at a probe point (`Tape::probe`), and an expression that does not read or
//! does not agree is evaluated by exmex itself there (`Ins::Exmex`), so a misreading can cost
//! speed, never a wrong number.

use std::collections::HashMap;

use exmex::Express;

use super::parse::Func;
use super::{Fx, VARIABLES, rate_of_call, value_of_call};

/// One instruction; operands are register indices. Register `i < VARIABLES.len()` is variable
/// `i`; instruction `k` writes register `VARIABLES.len() + k`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Ins {
    /// A constant, as its bits (so that instructions hash).
    Const(u64),
    Neg(usize),
    Bin(char, usize, usize),
    Unary(Func, usize),
    /// A lifted call (`abs`, `min`, `max`, `atan2`) on two registers (`abs` ignores the second).
    Call(Func, usize, usize),
    /// Its rate: the call, the arguments' registers, then their rates' registers.
    CallRate(Func, [usize; 4]),
    /// An expression exmex evaluates itself (index in `Tape::exmex`).
    Exmex(usize),
}

/// The instructions, and what each one's register depends on.
#[derive(Clone, Debug, Default)]
pub(super) struct Tape {
    pub(super) ins: Vec<Ins>,
    /// Whether each register depends on t or tau.
    timed: Vec<bool>,
    /// The expressions exmex evaluates itself, with the register of each of their variables.
    exmex: Vec<(Box<Fx>, Vec<usize>)>,
    seen: HashMap<Ins, usize>,
}

const BASE: usize = VARIABLES.len();

impl Tape {
    pub(super) fn new() -> Self {
        Tape {
            timed: (0..BASE)
                .map(|i| i == super::T || i == super::TAU)
                .collect(),
            ..Tape::default()
        }
    }

    pub(super) fn is_timed(&self, reg: usize) -> bool {
        self.timed[reg]
    }

    pub(super) fn n_regs(&self) -> usize {
        BASE + self.ins.len()
    }

    /// The register holding `ins`'s result: an existing one if the same instruction was pushed.
    pub(super) fn push(&mut self, ins: Ins) -> usize {
        if let Some(&r) = self.seen.get(&ins) {
            return r;
        }
        let operands: Vec<usize> = match ins {
            Ins::Const(_) => vec![],
            Ins::Neg(a) | Ins::Unary(_, a) => vec![a],
            Ins::Bin(_, a, b) | Ins::Call(_, a, b) => vec![a, b],
            Ins::CallRate(_, r) => r.to_vec(),
            Ins::Exmex(k) => self.exmex[k].1.clone(),
        };
        let timed = operands.iter().any(|&r| self.timed[r]);
        self.ins.push(ins);
        self.timed.push(timed);
        let r = BASE + self.ins.len() - 1;
        self.seen.insert(ins, r);
        r
    }

    pub(super) fn constant(&mut self, v: f64) -> usize {
        self.push(Ins::Const(v.to_bits()))
    }

    /// The register of `f`, read from exmex's text of it (variables' registers from `reg_of`);
    /// exmex evaluates it itself when the text does not read or disagrees at the probe point.
    pub(super) fn expression(&mut self, f: &Fx, reg_of: &HashMap<String, usize>) -> usize {
        let text = f.to_string();
        let mut reader = Reader {
            s: text.as_bytes(),
            i: 0,
            tape: self,
            reg_of,
        };
        let read = reader.level().filter(|_| reader.i == reader.s.len());
        let regs: Vec<usize> = f.var_names().iter().map(|v| reg_of[v]).collect();
        match read {
            Some(r) if self.agrees(r, f, &regs) => r,
            _ => {
                self.exmex.push((Box::new(f.clone()), regs));
                self.push(Ins::Exmex(self.exmex.len() - 1))
            }
        }
    }

    /// Whether register `r` equals exmex's `f` at a probe point: every variable a distinct
    /// value in (0.1, 0.6), where every function of a formula is defined.
    fn agrees(&self, r: usize, f: &Fx, regs: &[usize]) -> bool {
        let mut vals: Vec<f64> = (0..BASE).map(|i| 0.1 + 0.5 * probe(i)).collect();
        vals.resize(self.n_regs(), 0.0);
        let all: Vec<usize> = (0..self.ins.len()).collect();
        self.run(&all, &mut vals);
        let args: Vec<f64> = regs.iter().map(|&g| vals[g]).collect();
        let Ok(want) = f.eval(&args) else {
            return false;
        };
        let got = vals[r];
        // The same operations in the same order: equal but for a NaN (both NaN is agreement).
        got == want || (got.is_nan() && want.is_nan())
    }

    /// Runs instructions `list` (indices, in order) on the registers.
    #[inline]
    pub(super) fn run(&self, list: &[usize], regs: &mut [f64]) {
        for &k in list {
            let v = match self.ins[k] {
                Ins::Const(bits) => f64::from_bits(bits),
                Ins::Neg(a) => -regs[a],
                Ins::Bin(op, a, b) => {
                    let (x, y) = (regs[a], regs[b]);
                    match op {
                        '+' => x + y,
                        '-' => x - y,
                        '*' => x * y,
                        '/' => x / y,
                        _ => x.powf(y),
                    }
                }
                Ins::Unary(f, a) => unary(f, regs[a]),
                Ins::Call(f, a, b) => value_of_call(f, regs[a], regs[b]),
                Ins::CallRate(f, [a, b, da, db]) => {
                    rate_of_call(f, regs[a], regs[b], regs[da], regs[db])
                }
                Ins::Exmex(e) => {
                    let (f, vars) = &self.exmex[e];
                    let args: Vec<f64> = vars.iter().map(|&g| regs[g]).collect();
                    f.eval(&args).unwrap_or(f64::NAN)
                }
            };
            regs[BASE + k] = v;
        }
    }

    /// The instructions `roots` need, in order, split into (timed, fixed).
    pub(super) fn schedule(&self, roots: &[usize]) -> (Vec<usize>, Vec<usize>) {
        let mut needed = vec![false; self.ins.len()];
        for &r in roots {
            if r >= BASE {
                needed[r - BASE] = true;
            }
        }
        for k in (0..self.ins.len()).rev() {
            if !needed[k] {
                continue;
            }
            let ops: Vec<usize> = match self.ins[k] {
                Ins::Const(_) => vec![],
                Ins::Neg(a) | Ins::Unary(_, a) => vec![a],
                Ins::Bin(_, a, b) | Ins::Call(_, a, b) => vec![a, b],
                Ins::CallRate(_, r) => r.to_vec(),
                Ins::Exmex(e) => self.exmex[e].1.clone(),
            };
            for r in ops {
                if r >= BASE {
                    needed[r - BASE] = true;
                }
            }
        }
        (0..self.ins.len())
            .filter(|&k| needed[k])
            .partition(|&k| self.timed[BASE + k])
    }

    /// How many instructions exmex evaluates itself (for tests: none for any formula we know).
    #[cfg(test)]
    pub(super) fn exmex_count(&self) -> usize {
        self.exmex.len()
    }
}

/// A fixed pseudo-random value in [0, 1) for probe variable `i`.
fn probe(i: usize) -> f64 {
    ((i as f64 + 1.0) * 0.618_033_988_749_895).fract()
}

#[inline]
fn unary(f: Func, x: f64) -> f64 {
    match f {
        Func::Sin => x.sin(),
        Func::Cos => x.cos(),
        Func::Tan => x.tan(),
        Func::Asin => x.asin(),
        Func::Acos => x.acos(),
        Func::Atan => x.atan(),
        Func::Sinh => x.sinh(),
        Func::Cosh => x.cosh(),
        Func::Tanh => x.tanh(),
        Func::Exp => x.exp(),
        Func::Ln => x.ln(),
        Func::Sqrt => x.sqrt(),
        Func::Abs | Func::Pow | Func::Min | Func::Max | Func::Atan2 => f64::NAN,
    }
}

/// Reads exmex's text into the tape; `None` on anything unexpected.
struct Reader<'a> {
    s: &'a [u8],
    i: usize,
    tape: &'a mut Tape,
    reg_of: &'a HashMap<String, usize>,
}

impl Reader<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    /// One parenthesis level: operands and binary operators, applied in exmex's order.
    fn level(&mut self) -> Option<usize> {
        let mut operands = vec![self.operand()?];
        let mut ops = Vec::new();
        while let Some(c @ (b'+' | b'-' | b'*' | b'/' | b'^')) = self.peek() {
            self.i += 1;
            ops.push(c as char);
            operands.push(self.operand()?);
        }
        let prio = |op: char| match op {
            '+' => 0,
            '-' => 1,
            '*' => 2,
            '/' => 3,
            _ => 4,
        } * 10;
        // exmex raises a commutative operator between two numbers by 5 (never past another).
        let is_num =
            |r: usize| matches!(self.tape.ins.get(r.wrapping_sub(BASE)), Some(Ins::Const(_)));
        let key = |k: usize| {
            prio(ops[k])
                + if matches!(ops[k], '+' | '*') && is_num(operands[k]) && is_num(operands[k + 1]) {
                    5
                } else {
                    0
                }
        };
        let mut order: Vec<usize> = (0..ops.len()).collect();
        order.sort_by_key(|&k| std::cmp::Reverse(key(k)));
        let mut alive = vec![true; operands.len()];
        for k in order {
            let l = (0..=k).rev().find(|&j| alive[j])?;
            let r = (k + 1..operands.len()).find(|&j| alive[j])?;
            operands[l] = self.tape.push(Ins::Bin(ops[k], operands[l], operands[r]));
            alive[r] = false;
        }
        Some(operands[0])
    }

    fn operand(&mut self) -> Option<usize> {
        let c = self.peek()?;
        let rest = &self.s[self.i..];
        if c.is_ascii_digit()
            || (c == b'-'
                && rest
                    .get(1)
                    .is_some_and(|d| d.is_ascii_digit() || *d == b'i'))
            || rest.starts_with(b"inf")
            || rest.starts_with(b"NaN")
        {
            return self.number();
        }
        if c == b'{' {
            let end = self.i + rest.iter().position(|&b| b == b'}')?;
            let name = std::str::from_utf8(&self.s[self.i + 1..end]).ok()?;
            self.i = end + 1;
            return self.reg_of.get(name).copied();
        }
        if c == b'(' {
            self.i += 1;
            let r = self.level()?;
            return self.close(r);
        }
        // A unary operator: exmex prints its argument in parentheses; in a text it parsed, it
        // may stand right before its operand (`-{x}^2` is `(-x)^2` in exmex).
        let len = if c == b'-' || c == b'+' {
            1
        } else {
            rest.iter()
                .take_while(|b| b.is_ascii_alphanumeric())
                .count()
        };
        let name = std::str::from_utf8(&rest[..len]).ok()?;
        if len == 0 {
            return None;
        }
        self.i += len;
        let inner = self.operand()?;
        Some(match name {
            "-" => self.tape.push(Ins::Neg(inner)),
            "+" => inner,
            _ => {
                let f = super::parse::FUNCTIONS.iter().find(|f| f.0 == name)?.1;
                if super::ops::is_exmex_unary(f) {
                    self.tape.push(Ins::Unary(f, inner))
                } else {
                    return None;
                }
            }
        })
    }

    fn close(&mut self, r: usize) -> Option<usize> {
        (self.peek()? == b')').then(|| {
            self.i += 1;
            r
        })
    }

    fn number(&mut self) -> Option<usize> {
        let start = self.i;
        if self.peek() == Some(b'-') {
            self.i += 1;
        }
        let rest = &self.s[self.i..];
        for word in [&b"inf"[..], b"NaN"] {
            if rest.starts_with(word) {
                self.i += 3;
                let v: f64 = std::str::from_utf8(&self.s[start..self.i])
                    .ok()?
                    .parse()
                    .ok()?;
                return Some(self.tape.constant(v));
            }
        }
        while let Some(c) = self.peek() {
            let exp_sign = (c == b'-' || c == b'+')
                && matches!(self.s.get(self.i.wrapping_sub(1)), Some(b'e' | b'E'));
            if c.is_ascii_digit() || c == b'.' || c == b'e' || c == b'E' || exp_sign {
                self.i += 1;
            } else {
                break;
            }
        }
        let v: f64 = std::str::from_utf8(&self.s[start..self.i])
            .ok()?
            .parse()
            .ok()?;
        Some(self.tape.constant(v))
    }
}
