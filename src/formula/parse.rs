//! The formula syntax, read into a tree with the column of every token, so that every error
//! says where it is and what was expected. exmex's own parser reports no positions, and it gives
//! unary minus a higher priority than `^` (`-x^2` is `(-x)^2` there); this parser follows the
//! usual mathematical rules instead, and the tree is handed to exmex fully parenthesised
//! (`super::Emitter`), so exmex never has to decide a priority.
//!
//! Grammar (usual precedence; `^` binds tighter than a sign and is right-associative):
//!
//! ```text
//! sum     := product (("+" | "-") product)*
//! product := signed (("*" | "/") signed)*
//! signed  := ("-" | "+") signed | power
//! power   := primary ("^" signed)?
//! primary := number | name | function "(" sum ("," sum)* ")" | "(" sum ")"
//! ```

/// A function a formula may call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Func {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Sqrt,
    Abs,
    Pow,
    Min,
    Max,
    Atan2,
}

/// Every function name, its meaning and how many arguments it takes, in the order of the docs.
pub(super) const FUNCTIONS: &[(&str, Func, usize)] = &[
    ("sin", Func::Sin, 1),
    ("cos", Func::Cos, 1),
    ("tan", Func::Tan, 1),
    ("asin", Func::Asin, 1),
    ("acos", Func::Acos, 1),
    ("atan", Func::Atan, 1),
    ("atan2", Func::Atan2, 2),
    ("sinh", Func::Sinh, 1),
    ("cosh", Func::Cosh, 1),
    ("tanh", Func::Tanh, 1),
    ("exp", Func::Exp, 1),
    ("ln", Func::Ln, 1),
    ("log", Func::Ln, 1),
    ("sqrt", Func::Sqrt, 1),
    ("abs", Func::Abs, 1),
    ("pow", Func::Pow, 2),
    ("min", Func::Min, 2),
    ("max", Func::Max, 2),
];

/// The names of the functions, for messages.
pub(super) fn function_names() -> impl Iterator<Item = &'static str> {
    FUNCTIONS.iter().map(|f| f.0)
}

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Ast {
    Num(f64),
    /// A variable or let name, with its 1-based column.
    Name(String, usize),
    Neg(Box<Ast>),
    /// `op` is one of `+ - * / ^`.
    Bin(char, Box<Ast>, Box<Ast>),
    Call(Func, Vec<Ast>),
}

/// The longest expression read, characters: ten times the printed series' longest (113), far
/// below what would make the parser or exmex's derivatives slow (measured: 1000 nested signs
/// took 0.28 s, 4000 took 12.5 s).
pub(super) const MAX_CHARS: usize = 2000;
/// The deepest expression tree compiled: a sum of n terms is n deep. The derivatives recurse
/// through the tree in exmex with large frames (a 23-term sum overflowed a 2 MiB thread stack),
/// so a tree this deep is compiled on a thread of [`super::COMPILE_STACK`] bytes; a longer sum
/// is split into lets, each its own tree.
pub(super) const MAX_DEPTH: usize = 64;

impl Ast {
    /// The depth of the tree (a leaf is 1).
    pub(super) fn depth(&self) -> usize {
        1 + match self {
            Ast::Num(_) | Ast::Name(..) => 0,
            Ast::Neg(a) => a.depth(),
            Ast::Bin(_, a, b) => a.depth().max(b.depth()),
            Ast::Call(_, args) => args.iter().map(Ast::depth).max().unwrap_or(0),
        }
    }

    /// Every name used, with its column, in the order written.
    pub(super) fn names(&self, out: &mut Vec<(String, usize)>) {
        match self {
            Ast::Num(_) => {}
            Ast::Name(n, c) => out.push((n.clone(), *c)),
            Ast::Neg(a) => a.names(out),
            Ast::Bin(_, a, b) => {
                a.names(out);
                b.names(out);
            }
            Ast::Call(_, args) => args.iter().for_each(|a| a.names(out)),
        }
    }
}

/// A syntax error: the 1-based column (when it applies) and the message.
pub(super) type SyntaxError = (Option<usize>, String);

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64, String),
    Name(String),
    Op(char),
    Open,
    Close,
    Comma,
    End,
}

impl Tok {
    fn show(&self) -> String {
        match self {
            Tok::Num(_, s) => format!("the number `{s}`"),
            Tok::Name(n) => format!("the name `{n}`"),
            Tok::Op(c) => format!("`{c}`"),
            Tok::Open => "`(`".into(),
            Tok::Close => "`)`".into(),
            Tok::Comma => "`,`".into(),
            Tok::End => "the end".into(),
        }
    }
}

const OPERAND: &str = "a number, a name, a function call or `(`";

/// Splits `text` into tokens with their 1-based columns (the last one `End`, one past the text).
fn tokenize(text: &str) -> Result<Vec<(Tok, usize)>, SyntaxError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let col = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            if i < chars.len() && chars[i] == '.' {
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
            }
            // An exponent only when digits follow: `2e` is the number 2 then the name `e`.
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let s: String = chars[start..i].iter().collect();
            let v: f64 = s
                .parse()
                .map_err(|_| (Some(col), format!("`{s}` at column {col} is not a number")))?;
            if !v.is_finite() {
                return Err((
                    Some(col),
                    format!("the number `{s}` at column {col} is too large for a 64-bit float"),
                ));
            }
            out.push((Tok::Num(v, s), col));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push((Tok::Name(chars[start..i].iter().collect()), col));
        } else {
            let tok = match c {
                '+' | '-' | '*' | '/' | '^' => Tok::Op(c),
                '(' => Tok::Open,
                ')' => Tok::Close,
                ',' => Tok::Comma,
                _ => {
                    return Err((
                        Some(col),
                        format!(
                            "unexpected character `{c}` at column {col}; expected {OPERAND}, an \
                             operator (+ - * / ^), `)` or `,`"
                        ),
                    ));
                }
            };
            if c == '*' && chars.get(i + 1) == Some(&'*') {
                return Err((
                    Some(col),
                    format!("`**` at column {col} is not an operator; write `^` for a power"),
                ));
            }
            out.push((tok, col));
            i += 1;
        }
    }
    out.push((Tok::End, chars.len() + 1));
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, usize)>,
    pos: usize,
}

impl Parser {
    fn peek(&self) -> &Tok {
        &self.toks[self.pos].0
    }
    fn col(&self) -> usize {
        self.toks[self.pos].1
    }
    fn bump(&mut self) -> (Tok, usize) {
        let t = self.toks[self.pos].clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }

    /// The error for a token found where an operand was expected.
    fn expected_operand(&self) -> SyntaxError {
        let col = self.col();
        let prev = (self.pos > 0).then(|| &self.toks[self.pos - 1]);
        match (self.peek(), prev) {
            (Tok::End, Some((p, pc))) => (
                Some(*pc),
                format!(
                    "the expression ends after {} at column {pc}; expected {OPERAND} after it",
                    p.show()
                ),
            ),
            (t, Some((p @ Tok::Op(_), pc))) => (
                Some(col),
                format!(
                    "found {} at column {col} right after {} at column {pc}; expected {OPERAND}",
                    t.show(),
                    p.show()
                ),
            ),
            (t, _) => (
                Some(col),
                format!("found {} at column {col}; expected {OPERAND}", t.show()),
            ),
        }
    }

    fn sum(&mut self) -> Result<Ast, SyntaxError> {
        let mut left = self.product()?;
        while let Tok::Op(op @ ('+' | '-')) = *self.peek() {
            self.bump();
            let right = self.product()?;
            left = Ast::Bin(op, Box::new(left), Box::new(right));
        }
        Ok(left)
    }

    fn product(&mut self) -> Result<Ast, SyntaxError> {
        let mut left = self.signed()?;
        while let Tok::Op(op @ ('*' | '/')) = *self.peek() {
            self.bump();
            let right = self.signed()?;
            left = Ast::Bin(op, Box::new(left), Box::new(right));
        }
        Ok(left)
    }

    fn signed(&mut self) -> Result<Ast, SyntaxError> {
        match *self.peek() {
            Tok::Op('-') => {
                self.bump();
                Ok(Ast::Neg(Box::new(self.signed()?)))
            }
            Tok::Op('+') => {
                self.bump();
                self.signed()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Ast, SyntaxError> {
        let base = self.primary()?;
        if *self.peek() == Tok::Op('^') {
            self.bump();
            let exponent = self.signed()?;
            return Ok(Ast::Bin('^', Box::new(base), Box::new(exponent)));
        }
        Ok(base)
    }

    fn primary(&mut self) -> Result<Ast, SyntaxError> {
        let (tok, col) = (self.peek().clone(), self.col());
        match tok {
            Tok::Num(v, _) => {
                self.bump();
                Ok(Ast::Num(v))
            }
            Tok::Open => {
                self.bump();
                let inner = self.sum()?;
                self.close(col, None)?;
                Ok(inner)
            }
            Tok::Name(name) => {
                self.bump();
                let func = FUNCTIONS.iter().find(|f| f.0 == name);
                let called = *self.peek() == Tok::Open;
                match (func, called) {
                    (Some(&(_, f, arity)), true) => {
                        let open = self.col();
                        self.bump();
                        let mut args = vec![self.sum()?];
                        while *self.peek() == Tok::Comma {
                            self.bump();
                            args.push(self.sum()?);
                        }
                        self.close(open, Some(&name))?;
                        if args.len() != arity {
                            return Err((
                                Some(col),
                                format!(
                                    "`{name}` at column {col} takes {arity} argument{}, found {}{}",
                                    if arity == 1 { "" } else { "s" },
                                    args.len(),
                                    signature(f)
                                ),
                            ));
                        }
                        Ok(Ast::Call(f, args))
                    }
                    (Some(_), false) => Err((
                        Some(col),
                        format!(
                            "`{name}` at column {col} is a function; expected `(` after it{}",
                            signature(func.unwrap().1)
                        ),
                    )),
                    (None, true) => {
                        let near = super::nearest(&name, function_names());
                        Err((
                            Some(col),
                            format!(
                                "`{name}` at column {col} is not a function{}; functions: {}. \
                                 (A product needs `*`: `{name}*(...)`.)",
                                near.map(|n| format!(" (did you mean `{n}`?)"))
                                    .unwrap_or_default(),
                                function_names().collect::<Vec<_>>().join(", ")
                            ),
                        ))
                    }
                    (None, false) => Ok(Ast::Name(name, col)),
                }
            }
            _ => Err(self.expected_operand()),
        }
    }

    /// Expects the `)` closing the `(` at column `open` (of a call to `func`, if any).
    fn close(&mut self, open: usize, func: Option<&str>) -> Result<(), SyntaxError> {
        let col = self.col();
        match self.peek() {
            Tok::Close => {
                self.bump();
                Ok(())
            }
            Tok::End => Err((
                Some(open),
                format!("`(` at column {open} is never closed; expected `)`"),
            )),
            Tok::Comma if func.is_none() => Err((
                Some(col),
                format!("`,` at column {col} is outside a function's arguments; expected `)`"),
            )),
            t => Err((
                Some(col),
                format!(
                    "found {} at column {col}; expected an operator (+ - * / ^){} or `)`",
                    t.show(),
                    if func.is_some() { ", `,`" } else { "" }
                ),
            )),
        }
    }
}

fn signature(f: Func) -> &'static str {
    match f {
        Func::Atan2 => " (atan2(y, x))",
        Func::Pow => " (pow(x, y) = x^y)",
        Func::Min => " (min(x, y))",
        Func::Max => " (max(x, y))",
        _ => "",
    }
}

/// Parses one expression string.
pub(super) fn parse(text: &str) -> Result<Ast, SyntaxError> {
    if text.trim().is_empty() {
        return Err((None, "is empty; expected an expression".into()));
    }
    let chars = text.chars().count();
    if chars > MAX_CHARS {
        return Err((
            None,
            format!(
                "is {chars} characters long; an expression may have at most {MAX_CHARS}: split \
                 it into lets"
            ),
        ));
    }
    let toks = tokenize(text)?;
    let mut p = Parser { toks, pos: 0 };
    let ast = p.sum()?;
    let col = p.col();
    match p.peek() {
        Tok::End if ast.depth() > MAX_DEPTH => Err((
            None,
            format!(
                "nests {} levels deep (a sum of n terms is n deep); an expression may nest at \
                 most {MAX_DEPTH}: split it into lets",
                ast.depth()
            ),
        )),
        Tok::End => Ok(ast),
        Tok::Close => Err((
            Some(col),
            format!("`)` at column {col} has no matching `(`"),
        )),
        Tok::Comma => Err((
            Some(col),
            format!("`,` at column {col} is outside a function's arguments"),
        )),
        t => Err((
            Some(col),
            format!(
                "found {} at column {col}; expected an operator (+ - * / ^) or the end{}",
                t.show(),
                if matches!(t, Tok::Name(_) | Tok::Num(..) | Tok::Open) {
                    " (a product needs `*`, e.g. `2*x`)"
                } else {
                    ""
                }
            ),
        )),
    }
}
