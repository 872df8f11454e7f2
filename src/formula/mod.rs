//! Analytic models written as expression strings: theta(t), phi(t) and optionally their rates,
//! over the time, the parameters, the derived groups and named sub-expressions (`let`s), compiled
//! once ([`Formula::compile`]), bound to the parameters once ([`Formula::bind`]) and evaluated at
//! many times ([`Bound::state`]).
//!
//! The syntax is read by `parse` (columns and plain-English errors); each expression is then
//! handed to the `exmex` crate fully parenthesised, which evaluates it and takes its symbolic
//! partial derivatives. A rate the user did not write is the exact total time derivative,
//!
//! ```text
//! d/dt f(t, tau, L_1..L_k) = df/dt + w df/dtau + sum_i df/dL_i dL_i/dt,
//! ```
//!
//! with each dL_i/dt the same sum over L_i's own expression (the chain rule over the let graph),
//! every partial an exmex expression: no finite difference anywhere. Parameters and groups are
//! constants. exmex has no derivative for `abs`, `min`, `max` and `atan2`; each call of those is
//! lifted out into an internal node whose arguments are nodes too, and its rate is the chain rule
//! written here (`rate_of_call`); `pow(x, y)` is `x^y`, which exmex differentiates.
//!
//! Evaluation runs on a `tape` of register instructions read from exmex's text of every
//! expression and partial (each checked against exmex's own evaluation at compile time):
//! shared sub-expressions are computed once per sample, and everything that depends neither on
//! `t` nor on `tau` (the lets on the groups, say) once, at `bind`.

mod ops;
mod parse;
mod tape;
#[cfg(test)]
mod tests;

use std::collections::HashMap;

use exmex::prelude::*;

use crate::model::{Groups, Params};
use parse::{Ast, Func};
use tape::{Ins, Tape};

/// The exmex expression type used throughout: f64, our operators, exmex's number literals.
type Fx = FlatEx<f64, ops::Ops>;

/// What the user wrote for one formula solver. `key` is the TOML key path prefix used in
/// messages, e.g. "solvers.formula.first-harmonic".
pub struct Source<'a> {
    pub key: &'a str,
    pub theta: &'a str,
    pub phi: &'a str,
    /// When `None`: the exact time derivative of theta.
    pub theta_dot: Option<&'a str>,
    /// When `None`: the exact time derivative of phi.
    pub phi_dot: Option<&'a str>,
    /// `[solvers.formula.<name>.let]`: named sub-expressions in the order written; each may use
    /// earlier and later lets (resolved by dependency; a cycle is an error naming the cycle).
    pub lets: &'a [(String, String)],
}

/// A compiled formula: every expression parsed and, where a rate is derived, differentiated.
#[derive(Clone, Debug)]
pub struct Formula {
    /// Every needed value and rate as register instructions.
    tape: Tape,
    /// The instructions that depend on time, in order (run at every `state`).
    timed: Vec<usize>,
    /// The instructions that do not, in order (run once, at `bind`).
    fixed: Vec<usize>,
    /// The needed lets ("let A1") and their registers, in dependency order: those that depend
    /// on time, then those that do not.
    lets_timed: Vec<(String, usize)>,
    lets_fixed: Vec<(String, usize)>,
    /// The registers of theta, phi, theta_dot, phi_dot.
    out: [usize; 4],
}

/// An error in a formula: the full key path, the 1-based column in that expression string when it
/// applies, and what was found and what was expected.
#[derive(Clone, Debug, PartialEq)]
pub struct FormulaError {
    /// "solvers.formula.first-harmonic.theta" or "solvers.formula.first-harmonic.let.A1".
    pub key: String,
    pub column: Option<usize>,
    pub message: String,
}

impl std::fmt::Display for FormulaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.key, self.message)
    }
}

impl std::error::Error for FormulaError {}

/// A quantity that is not finite at some time (the caller adds the time).
#[derive(Clone, Debug, PartialEq)]
pub struct NonFinite {
    /// "theta", "phi", "theta_dot", "phi_dot", or "let A1".
    pub quantity: String,
    pub value: f64,
}

/// The stack of the thread a formula is compiled on, bytes: ample for the deepest tree allowed
/// (`tests/it/user.rs` compiles a 64-term sum and sin nested 60 deep from a 2 MiB thread;
/// before, 23 terms overflowed a 2 MiB worker). Reserved, and touched only as deep as a tree
/// goes.
const COMPILE_STACK: usize = 256 << 20;

/// The names a formula may use besides its lets: time, the parameters, the groups (as
/// `solidpend explain` names them) and the two constants, in this order. The slot of each in
/// the value array is its index here.
const VARIABLES: &[&str] = &[
    "t", "tau", "g", "l", "h", "m", "J", "a", "b", "w", "eps", "delta", "sigma", "mu", "gamma",
    "omega_n", "Omega", "nu_slow", "nu_fast", "D1", "D2", "D3", "pi", "e",
];
const T: usize = 0;
const TAU: usize = 1;

/// The value of every fixed variable (t and tau zero).
fn fixed_values(p: &Params) -> [f64; 24] {
    let gr = Groups::new(p);
    [
        0.0,
        0.0,
        p.g,
        p.l,
        p.h,
        p.m,
        p.j,
        p.a,
        p.b,
        p.omega,
        gr.eps,
        gr.delta,
        gr.sigma,
        gr.mu,
        gr.gamma,
        gr.omega_n(),
        gr.big_omega(),
        gr.nu_slow,
        gr.nu_fast,
        gr.resonance[0],
        gr.resonance[1],
        gr.resonance[2],
        std::f64::consts::PI,
        std::f64::consts::E,
    ]
}

/// Where a rate comes from.
#[derive(Clone, Copy, Debug)]
enum Rate {
    /// The user's expression: the value of this node.
    Given(usize),
    /// The total derivative of this node.
    Derived(usize),
}

/// One exmex expression and the value slot of each of its variables (in exmex's order).
#[derive(Clone, Debug)]
struct Expr {
    /// Boxed: exmex keeps its nodes inline, some 20 kB.
    f: Box<Fx>,
    slots: Vec<usize>,
}

impl Expr {
    fn new(f: Fx, slot_of: &HashMap<String, usize>) -> Self {
        let slots = f.var_names().iter().map(|v| slot_of[v]).collect();
        Expr {
            f: Box::new(f),
            slots,
        }
    }
}

#[derive(Clone, Debug)]
enum Kind {
    /// An exmex expression, and (when the node's rate is needed) its partial derivative with
    /// respect to each time-dependent variable, with that variable's slot.
    Expr(Expr, Vec<(Expr, usize)>),
    /// A call exmex cannot differentiate, on the slots of its arguments.
    Call(Func, usize, usize),
}

#[derive(Clone, Debug)]
struct Node {
    slot: usize,
    kind: Kind,
    /// "let A1" for a user's let (checked finite), `None` for internal and output nodes.
    label: Option<String>,
    /// Depends on t or tau.
    timed: bool,
    /// Its rate is needed.
    rate: bool,
    /// The key of the expression it came from.
    key: String,
    /// Its name in exmex's expressions (a let's name, `#3`, `@...theta`).
    name: String,
}

impl Node {
    /// The slots this node reads.
    fn reads(&self) -> Vec<usize> {
        match &self.kind {
            Kind::Expr(e, _) => e.slots.clone(),
            Kind::Call(_, a, b) => vec![*a, *b],
        }
    }
}

/// The value of a lifted call at argument values `x, y` (`y` unused for `abs`).
#[inline]
fn value_of_call(f: Func, x: f64, y: f64) -> f64 {
    match f {
        Func::Abs => x.abs(),
        // Not f64::min/max: those return the other argument for a NaN and would hide it.
        Func::Min => {
            if x <= y {
                x
            } else if x > y {
                y
            } else {
                f64::NAN
            }
        }
        Func::Max => {
            if x >= y {
                x
            } else if x < y {
                y
            } else {
                f64::NAN
            }
        }
        Func::Atan2 => x.atan2(y),
        _ => unreachable!("only abs, min, max and atan2 are lifted"),
    }
}

/// The time derivative of a lifted call from its arguments' values `x, y` and rates `dx, dy`.
/// Where the function has a kink (abs at 0, min and max at a tie) this is the right derivative,
/// d/dt from above: abs(u) = max(u, -u) gives |u'|, min gives min(x', y'), max gives max(x', y').
#[inline]
fn rate_of_call(f: Func, x: f64, y: f64, dx: f64, dy: f64) -> f64 {
    match f {
        Func::Abs => {
            if x > 0.0 {
                dx
            } else if x < 0.0 {
                -dx
            } else {
                dx.abs()
            }
        }
        Func::Min => {
            if x < y {
                dx
            } else if x > y {
                dy
            } else {
                value_of_call(Func::Min, dx, dy)
            }
        }
        Func::Max => {
            if x > y {
                dx
            } else if x < y {
                dy
            } else {
                value_of_call(Func::Max, dx, dy)
            }
        }
        // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2), here with y = first argument.
        Func::Atan2 => (y * dx - x * dy) / (x * x + y * y),
        _ => unreachable!("only abs, min, max and atan2 are lifted"),
    }
}

/// The known name nearest to `name`, if one is near enough to be a likely typo (case ignored
/// first, then transpositions counted as one edit).
pub(super) fn nearest<'a>(name: &str, known: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_lowercase();
    let limit = 1 + name.chars().count() / 4;
    known
        .map(|k| {
            let d = strsim::damerau_levenshtein(&lower, &k.to_lowercase());
            (d, strsim::damerau_levenshtein(name, k), k)
        })
        .filter(|(d, _, _)| *d <= limit && *d < name.chars().count())
        .min_by_key(|(d, d_case, _)| (*d, *d_case))
        .map(|(_, _, k)| k)
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Builds the nodes: each expression becomes exmex text, with the lifted calls as nodes first.
struct Emitter {
    nodes: Vec<Node>,
    slot_of: HashMap<String, usize>,
    key: String,
    /// Internal nodes made so far (their names are `#0`, `#1`, ...: no user can write `#`).
    internal: usize,
}

impl Emitter {
    fn internal_name(&mut self) -> String {
        self.internal += 1;
        format!("#{}", self.internal - 1)
    }

    fn new_slot(&mut self, name: String) -> usize {
        let slot = VARIABLES.len() + self.nodes.len();
        self.slot_of.insert(name, slot);
        slot
    }

    /// The exmex text of `ast`, fully parenthesised; names as `{name}`.
    fn text(&mut self, ast: &Ast) -> Result<String, FormulaError> {
        Ok(match ast {
            // Display never uses an exponent and round-trips: exmex's literals are plain decimals.
            Ast::Num(v) => format!("{v}"),
            Ast::Name(n, _) => format!("{{{n}}}"),
            Ast::Neg(a) => format!("(-({}))", self.text(a)?),
            Ast::Bin(op, a, b) => format!("(({}){op}({}))", self.text(a)?, self.text(b)?),
            Ast::Call(Func::Pow, args) => {
                format!("(({})^({}))", self.text(&args[0])?, self.text(&args[1])?)
            }
            Ast::Call(f @ (Func::Abs | Func::Min | Func::Max | Func::Atan2), args) => {
                let x = self.argument(&args[0])?;
                let y = match args.get(1) {
                    Some(a) => self.argument(a)?,
                    None => x,
                };
                let name = self.internal_name();
                let slot = self.new_slot(name.clone());
                self.nodes.push(Node {
                    slot,
                    kind: Kind::Call(*f, x, y),
                    label: None,
                    timed: false,
                    rate: false,
                    key: self.key.clone(),
                    name: name.clone(),
                });
                format!("{{{name}}}")
            }
            Ast::Call(f, args) => format!("{}({})", ops::repr(*f), self.text(&args[0])?),
        })
    }

    /// The slot holding the value of a lifted call's argument: a name's own, or a new node's.
    fn argument(&mut self, ast: &Ast) -> Result<usize, FormulaError> {
        if let Ast::Name(n, _) = ast {
            return Ok(self.slot_of[n]);
        }
        let name = self.internal_name();
        self.node(ast, name, None)
    }

    /// Adds the node computing `ast` under `name`; returns its slot.
    fn node(
        &mut self,
        ast: &Ast,
        name: String,
        label: Option<String>,
    ) -> Result<usize, FormulaError> {
        let text = self.text(ast)?;
        let f = Fx::parse(&text).map_err(|e| FormulaError {
            key: self.key.clone(),
            column: None,
            message: format!("exmex could not read the expression (as `{text}`): {e}"),
        })?;
        let expr = Expr::new(f, &self.slot_of);
        let slot = self.new_slot(name.clone());
        self.nodes.push(Node {
            slot,
            kind: Kind::Expr(expr, Vec::new()),
            label,
            timed: false,
            rate: false,
            key: self.key.clone(),
            name,
        });
        Ok(slot)
    }
}

impl Formula {
    /// Parses and checks every expression of `src`, orders the lets by dependency, and takes the
    /// partial derivatives the rates that were not given need.
    pub fn compile(src: &Source) -> Result<Formula, FormulaError> {
        // The parser and exmex's derivatives recurse through the tree: on a thread of its own
        // with a stack sized for the deepest tree allowed, whichever thread (a rayon worker has
        // 2 MiB) asks.
        std::thread::scope(|s| {
            std::thread::Builder::new()
                .name("formula-compile".into())
                .stack_size(COMPILE_STACK)
                .spawn_scoped(s, || Formula::compile_here(src))
                .map_err(|e| FormulaError {
                    key: src.key.to_string(),
                    column: None,
                    message: format!("cannot start the thread that compiles it: {e}"),
                })?
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        })
    }

    fn compile_here(src: &Source) -> Result<Formula, FormulaError> {
        let err = |key: String, (column, message): (Option<usize>, String)| FormulaError {
            key,
            column,
            message,
        };
        let let_key = |name: &str| format!("{}.let.{name}", src.key);

        // The lets' names.
        for (name, _) in src.lets {
            let key = let_key(name);
            if !is_identifier(name) {
                return Err(err(
                    key,
                    (
                        None,
                        format!(
                            "`{name}` is not a valid let name; expected letters, digits and `_`, \
                             starting with a letter or `_`"
                        ),
                    ),
                ));
            }
            if VARIABLES.contains(&name.as_str()) {
                return Err(err(
                    key,
                    (
                        None,
                        format!(
                            "the let `{name}` would shadow the variable `{name}`; choose another \
                             name (variables: {})",
                            VARIABLES.join(", ")
                        ),
                    ),
                ));
            }
            if parse::function_names().any(|f| f == name) {
                return Err(err(
                    key,
                    (
                        None,
                        format!("the let `{name}` has the name of a function; choose another name"),
                    ),
                ));
            }
        }

        // Every expression parsed, lets first.
        let mut lets = Vec::with_capacity(src.lets.len());
        for (name, text) in src.lets {
            let ast = parse::parse(text).map_err(|e| err(let_key(name), e))?;
            lets.push((name.as_str(), ast));
        }
        let mut outputs = Vec::new();
        for (field, text) in [
            ("theta", Some(src.theta)),
            ("phi", Some(src.phi)),
            ("theta_dot", src.theta_dot),
            ("phi_dot", src.phi_dot),
        ] {
            let key = format!("{}.{field}", src.key);
            let ast = match text {
                Some(t) => Some(parse::parse(t).map_err(|e| err(key.clone(), e))?),
                None => None,
            };
            outputs.push((key, ast));
        }

        // Every name known.
        let let_names: Vec<&str> = lets.iter().map(|(n, _)| *n).collect();
        let known = || VARIABLES.iter().copied().chain(let_names.iter().copied());
        let keyed = lets.iter().map(|(n, a)| (let_key(n), a)).chain(
            outputs
                .iter()
                .filter_map(|(k, a)| a.as_ref().map(|a| (k.clone(), a))),
        );
        for (key, ast) in keyed {
            let mut names = Vec::new();
            ast.names(&mut names);
            if let Some((n, c)) = names.into_iter().find(|(n, _)| !known().any(|k| k == n)) {
                let hint = nearest(&n, known())
                    .map(|k| format!("did you mean `{k}`? "))
                    .unwrap_or_default();
                return Err(err(
                    key,
                    (
                        Some(c),
                        format!(
                            "unknown name `{n}` at column {c}; {hint}known names: {}",
                            known().collect::<Vec<_>>().join(", ")
                        ),
                    ),
                ));
            }
        }

        // The lets in dependency order; a cycle is an error.
        let order = let_order(&lets).map_err(|(i, column, cycle)| {
            err(
                let_key(lets[i].0),
                (
                    Some(column),
                    format!(
                        "the lets form a cycle: {}; a let may use other lets, but not itself \
                         through them",
                        cycle.join(" -> ")
                    ),
                ),
            )
        })?;

        let mut em = Emitter {
            nodes: Vec::new(),
            slot_of: VARIABLES
                .iter()
                .enumerate()
                .map(|(i, v)| (v.to_string(), i))
                .collect(),
            key: String::new(),
            internal: 0,
        };
        for i in order {
            let (name, ast) = &lets[i];
            em.key = let_key(name);
            em.node(ast, name.to_string(), Some(format!("let {name}")))?;
        }
        let mut slots = Vec::new();
        for (key, ast) in &outputs {
            em.key = key.clone();
            slots.push(match ast {
                Some(a) => Some(em.node(a, format!("@{key}"), None)?),
                None => None,
            });
        }
        let theta = slots[0].expect("theta is always given");
        let phi = slots[1].expect("phi is always given");
        let rate = |given: Option<usize>, of: usize| given.map_or(Rate::Derived(of), Rate::Given);
        let (theta_dot, phi_dot) = (rate(slots[2], theta), rate(slots[3], phi));

        let mut nodes = em.nodes;
        let node_of = |slot: usize| slot.checked_sub(VARIABLES.len());
        // Time dependence, forwards (every node comes after what it reads).
        for i in 0..nodes.len() {
            let timed = nodes[i]
                .reads()
                .iter()
                .any(|&s| s == T || s == TAU || node_of(s).is_some_and(|j| nodes[j].timed));
            nodes[i].timed = timed;
        }
        // What is needed, and which rates, backwards from the outputs.
        let mut needed = vec![false; nodes.len()];
        let mut outputs_used = vec![theta, phi];
        for r in [theta_dot, phi_dot] {
            match r {
                Rate::Given(s) => outputs_used.push(s),
                Rate::Derived(s) => {
                    let j = node_of(s).unwrap();
                    nodes[j].rate = nodes[j].timed;
                }
            }
        }
        for s in outputs_used {
            needed[node_of(s).unwrap()] = true;
        }
        for i in (0..nodes.len()).rev() {
            if !needed[i] {
                continue;
            }
            let rate = nodes[i].rate;
            for s in nodes[i].reads() {
                if let Some(j) = node_of(s) {
                    needed[j] = true;
                    if rate && nodes[j].timed {
                        nodes[j].rate = true;
                    }
                }
            }
        }
        // The partial derivatives the needed rates use.
        let slot_of = em.slot_of;
        let timed_slot = |nodes: &[Node], s: usize| {
            s == T || s == TAU || node_of(s).is_some_and(|j| nodes[j].timed)
        };
        for i in 0..nodes.len() {
            if !nodes[i].rate {
                continue;
            }
            let Kind::Expr(e, _) = &nodes[i].kind else {
                continue;
            };
            let mut partials = Vec::new();
            for (k, &s) in e.slots.iter().enumerate() {
                if !timed_slot(&nodes, s) {
                    continue;
                }
                let d = (*e.f).clone().partial(k).map_err(|x| FormulaError {
                    key: nodes[i].key.clone(),
                    column: None,
                    message: format!(
                        "exmex could not differentiate this expression with respect to `{}`: {x}",
                        VARIABLES.get(s).copied().unwrap_or("a let")
                    ),
                })?;
                partials.push((Expr::new(d, &slot_of), s));
            }
            if let Kind::Expr(_, p) = &mut nodes[i].kind {
                *p = partials;
            }
        }
        // The tape: each needed node's value and rate as instructions, read from exmex's
        // text of its expression and partials.
        let mut tape = Tape::new();
        let zero = tape.constant(0.0);
        let one = tape.constant(1.0);
        let mut val_reg: Vec<usize> = (0..VARIABLES.len() + nodes.len()).collect();
        let mut rate_reg = vec![zero; val_reg.len()];
        rate_reg[T] = one;
        // d tau / dt = w, the register of the variable `w`.
        rate_reg[TAU] = VARIABLES.iter().position(|v| *v == "w").unwrap();
        let mut reg_of: HashMap<String, usize> = VARIABLES
            .iter()
            .enumerate()
            .map(|(i, v)| (v.to_string(), i))
            .collect();
        let mut lets_timed = Vec::new();
        let mut lets_fixed = Vec::new();
        for (i, node) in nodes.iter().enumerate() {
            if !needed[i] {
                continue;
            }
            let value = match &node.kind {
                Kind::Expr(e, partials) => {
                    let v = tape.expression(&e.f, &reg_of);
                    if node.rate {
                        let mut r = zero;
                        for (d, s) in partials {
                            let p = tape.expression(&d.f, &reg_of);
                            let term = if *s == T {
                                p
                            } else {
                                tape.push(Ins::Bin('*', p, rate_reg[*s]))
                            };
                            r = if r == zero {
                                term
                            } else {
                                tape.push(Ins::Bin('+', r, term))
                            };
                        }
                        rate_reg[node.slot] = r;
                    }
                    v
                }
                Kind::Call(f, x, y) => {
                    let (vx, vy) = (val_reg[*x], val_reg[*y]);
                    if node.rate {
                        rate_reg[node.slot] =
                            tape.push(Ins::CallRate(*f, [vx, vy, rate_reg[*x], rate_reg[*y]]));
                    }
                    tape.push(Ins::Call(*f, vx, vy))
                }
            };
            val_reg[node.slot] = value;
            reg_of.insert(node.name.clone(), value);
            if let Some(label) = &node.label {
                let list = if tape.is_timed(value) {
                    &mut lets_timed
                } else {
                    &mut lets_fixed
                };
                list.push((label.clone(), value));
            }
        }
        let rate = |r: Rate| match r {
            Rate::Given(s) => val_reg[s],
            Rate::Derived(s) => rate_reg[s],
        };
        let out = [val_reg[theta], val_reg[phi], rate(theta_dot), rate(phi_dot)];
        let roots: Vec<usize> = out
            .iter()
            .copied()
            .chain(lets_timed.iter().chain(&lets_fixed).map(|l| l.1))
            .collect();
        let (timed, fixed) = tape.schedule(&roots);
        Ok(Formula {
            tape,
            timed,
            fixed,
            lets_timed,
            lets_fixed,
            out,
        })
    }

    /// Binds the parameters (and the groups derived from them) once, for evaluation at many
    /// times: the lets that do not depend on time are evaluated here.
    pub fn bind(&self, p: &Params) -> Bound<'_> {
        let mut regs = vec![0.0; self.tape.n_regs()];
        regs[..VARIABLES.len()].copy_from_slice(&fixed_values(p));
        self.tape.run(&self.fixed, &mut regs);
        let fixed_error = first_non_finite(&self.lets_fixed, &regs);
        Bound {
            f: self,
            regs,
            w: p.omega,
            fixed_error,
        }
    }

    /// The names of the variables a formula may use, for docs and messages, in a stable order:
    /// `t`, `tau`, the parameters, the groups, then the constants `pi` and `e`.
    pub fn variables() -> &'static [&'static str] {
        VARIABLES
    }
}

/// The lets in an order where each comes after those it uses, or the cycle found:
/// (index of the let where it starts, the column of its use of the next, the names around it).
fn let_order(lets: &[(&str, Ast)]) -> Result<Vec<usize>, (usize, usize, Vec<String>)> {
    let index: HashMap<&str, usize> = lets.iter().enumerate().map(|(i, (n, _))| (*n, i)).collect();
    // Each let's uses of other lets, first column of each, in the order written.
    let uses: Vec<Vec<(usize, usize)>> = lets
        .iter()
        .map(|(_, ast)| {
            let mut names = Vec::new();
            ast.names(&mut names);
            let mut out: Vec<(usize, usize)> = Vec::new();
            for (n, c) in names {
                if let Some(&j) = index.get(n.as_str())
                    && !out.iter().any(|(k, _)| *k == j)
                {
                    out.push((j, c));
                }
            }
            out
        })
        .collect();
    // 0 unvisited, 1 on the path, 2 done.
    let mut state = vec![0u8; lets.len()];
    let mut order = Vec::new();
    fn visit(
        i: usize,
        uses: &[Vec<(usize, usize)>],
        state: &mut [u8],
        path: &mut Vec<usize>,
        order: &mut Vec<usize>,
    ) -> Result<(), Vec<usize>> {
        state[i] = 1;
        path.push(i);
        for &(j, _) in &uses[i] {
            match state[j] {
                0 => visit(j, uses, state, path, order)?,
                1 => {
                    let start = path.iter().position(|&k| k == j).unwrap();
                    let mut cycle = path[start..].to_vec();
                    cycle.push(j);
                    return Err(cycle);
                }
                _ => {}
            }
        }
        path.pop();
        state[i] = 2;
        order.push(i);
        Ok(())
    }
    for i in 0..lets.len() {
        if state[i] == 0 {
            visit(i, &uses, &mut state, &mut Vec::new(), &mut order).map_err(|cycle| {
                let (first, second) = (cycle[0], cycle[1]);
                let column = uses[first].iter().find(|(j, _)| *j == second).unwrap().1;
                let names = cycle.iter().map(|&k| lets[k].0.to_string()).collect();
                (first, column, names)
            })?;
        }
    }
    Ok(order)
}

/// The first of `lets` whose register is not finite.
fn first_non_finite(lets: &[(String, usize)], regs: &[f64]) -> Option<NonFinite> {
    lets.iter()
        .find(|(_, r)| !regs[*r].is_finite())
        .map(|(label, r)| NonFinite {
            quantity: label.clone(),
            value: regs[*r],
        })
}

/// A formula bound to one set of parameters, evaluated at many times without allocating.
#[derive(Clone, Debug)]
pub struct Bound<'f> {
    f: &'f Formula,
    /// Every register: the variables (t and tau set at each `state`), then the instructions'.
    regs: Vec<f64>,
    w: f64,
    /// A let that does not depend on time and is not finite: every `state` reports it.
    fixed_error: Option<NonFinite>,
}

impl Bound<'_> {
    /// [theta, phi, theta_dot, phi_dot] (rad, rad, rad/s, rad/s) at time t (s).
    pub fn state(&mut self, t: f64) -> Result<[f64; 4], NonFinite> {
        if let Some(e) = &self.fixed_error {
            return Err(e.clone());
        }
        self.regs[T] = t;
        self.regs[TAU] = self.w * t;
        self.f.tape.run(&self.f.timed, &mut self.regs);
        if let Some(e) = first_non_finite(&self.f.lets_timed, &self.regs) {
            return Err(e);
        }
        let out = self.f.out.map(|r| self.regs[r]);
        for (q, v) in ["theta", "phi", "theta_dot", "phi_dot"].iter().zip(out) {
            if !v.is_finite() {
                return Err(NonFinite {
                    quantity: q.to_string(),
                    value: v,
                });
            }
        }
        Ok(out)
    }
}
