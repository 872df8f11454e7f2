//! The operators exmex may meet in the text `super::Emitter` writes: the arithmetic and the
//! unary functions exmex can differentiate, under the names exmex's derivative rules look up
//! (those rules build `sin`, `cos`, `sqrt`, `ln`, `sinh`, `cosh`, `tanh`, `^` and the
//! arithmetic, all here). No constants and no other functions: `pi` and `e` are variables with
//! fixed values, and `abs`, `min`, `max`, `atan2` and `pow` never reach exmex as calls.

use exmex::{BinOp, MakeOperators, Operator};

use super::parse::Func;

/// exmex's operator factory for formulas.
#[derive(Clone, Debug)]
pub(super) struct Ops;

impl MakeOperators<f64> for Ops {
    fn make<'a>() -> Vec<Operator<'a, f64>> {
        // The priorities are exmex's own (the text is fully parenthesised, so they never
        // decide anything there; exmex's derivative rules build expressions with them).
        let bin = |apply: fn(f64, f64) -> f64, prio, is_commutative| BinOp {
            apply,
            prio,
            is_commutative,
        };
        vec![
            Operator::make_bin("^", bin(f64::powf, 4, false)),
            Operator::make_bin("*", bin(|a, b| a * b, 2, true)),
            Operator::make_bin("/", bin(|a, b| a / b, 3, false)),
            Operator::make_bin_unary("+", bin(|a, b| a + b, 0, true), |a| a),
            Operator::make_bin_unary("-", bin(|a, b| a - b, 1, false), |a| -a),
            Operator::make_unary("sin", f64::sin),
            Operator::make_unary("cos", f64::cos),
            Operator::make_unary("tan", f64::tan),
            Operator::make_unary("asin", f64::asin),
            Operator::make_unary("acos", f64::acos),
            Operator::make_unary("atan", f64::atan),
            Operator::make_unary("sinh", f64::sinh),
            Operator::make_unary("cosh", f64::cosh),
            Operator::make_unary("tanh", f64::tanh),
            Operator::make_unary("exp", f64::exp),
            Operator::make_unary("ln", f64::ln),
            Operator::make_unary("sqrt", f64::sqrt),
        ]
    }
}

/// The exmex name of a unary function (`log` is `ln`).
pub(super) fn repr(f: Func) -> &'static str {
    match f {
        Func::Sin => "sin",
        Func::Cos => "cos",
        Func::Tan => "tan",
        Func::Asin => "asin",
        Func::Acos => "acos",
        Func::Atan => "atan",
        Func::Sinh => "sinh",
        Func::Cosh => "cosh",
        Func::Tanh => "tanh",
        Func::Exp => "exp",
        Func::Ln => "ln",
        Func::Sqrt => "sqrt",
        Func::Abs | Func::Pow | Func::Min | Func::Max | Func::Atan2 => {
            unreachable!("lifted out or rewritten before exmex")
        }
    }
}

/// Whether exmex has `f` as a unary operator (and differentiates it).
pub(super) fn is_exmex_unary(f: Func) -> bool {
    !matches!(
        f,
        Func::Abs | Func::Pow | Func::Min | Func::Max | Func::Atan2
    )
}
