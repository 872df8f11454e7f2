//! The formula engine against independent truths: every function's value against `std` and its
//! derivative against the closed form of the chain rule written by hand; total derivatives
//! against closed forms and, as an order test, against central differences; let chains in any
//! order; every kind of error with its key, column and message; non-finite values named.
//!
//! Tolerances: a value or rate computed by exmex is the same real-number expression as the one
//! written here with `std`, evaluated in another order, so they agree to a few ulps of the
//! largest term; 1e-12 relative (with 1e-12 absolute near zero) leaves three orders of margin
//! over that and still catches any wrong rule (a wrong sign or factor is an O(1) error).

use super::tape::Tape;
use super::*;

const TOL: f64 = 1e-12;

fn params() -> Params {
    Params {
        g: 9.81,
        l: 1.0,
        h: 0.2,
        m: 1.5,
        j: 0.02,
        a: 0.05,
        b: 0.03,
        omega: 3.7,
    }
}

const W: f64 = 3.7;
const TIMES: [f64; 5] = [0.1, 0.7, 1.3, 2.9, 4.4];

fn lets(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

fn source<'a>(theta: &'a str, phi: &'a str, lets: &'a [(String, String)]) -> Source<'a> {
    Source {
        key: "solvers.formula.test",
        theta,
        phi,
        theta_dot: None,
        phi_dot: None,
        lets,
    }
}

fn compile(theta: &str, l: &[(&str, &str)]) -> Result<Formula, FormulaError> {
    let l = lets(l);
    let f = Formula::compile(&source(theta, "0", &l))?;
    // Every expression exmex printed, value or partial, was read into the tape and agreed
    // with exmex at the probe point: none is left to exmex's own (slower) evaluation.
    assert_eq!(f.tape.exmex_count(), 0, "{theta}");
    Ok(f)
}

/// theta and its derived rate at `t`.
fn theta_at(f: &Formula, t: f64) -> (f64, f64) {
    let s = f.bind(&params()).state(t).unwrap();
    (s[0], s[2])
}

fn close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= TOL * want.abs().max(1.0),
        "{what}: got {got:e}, want {want:e}"
    );
}

fn error(theta: &str, l: &[(&str, &str)]) -> FormulaError {
    compile(theta, l).expect_err(theta)
}

// u(t) = 0.3 + 0.2 sin(w t) in [0.1, 0.5] (inside every function's domain), v(t) = 0.3 +
// 0.2 cos(w t): both move, and they cross, so min and max switch branches across TIMES.
fn u(t: f64) -> (f64, f64) {
    (0.3 + 0.2 * (W * t).sin(), 0.2 * W * (W * t).cos())
}
fn v(t: f64) -> (f64, f64) {
    (0.3 + 0.2 * (W * t).cos(), -0.2 * W * (W * t).sin())
}
const U: &str = "(0.3 + 0.2*sin(tau))";
const V: &str = "(0.3 + 0.2*cos(tau))";

type Unary = (&'static str, fn(f64) -> f64, fn(f64) -> f64);

#[test]
fn every_unary_function_has_std_value_and_chain_rule_rate() {
    let cases: &[Unary] = &[
        ("sin", f64::sin, f64::cos),
        ("cos", f64::cos, |x| -x.sin()),
        ("tan", f64::tan, |x| 1.0 / (x.cos() * x.cos())),
        ("asin", f64::asin, |x| 1.0 / (1.0 - x * x).sqrt()),
        ("acos", f64::acos, |x| -1.0 / (1.0 - x * x).sqrt()),
        ("atan", f64::atan, |x| 1.0 / (1.0 + x * x)),
        ("sinh", f64::sinh, f64::cosh),
        ("cosh", f64::cosh, f64::sinh),
        ("tanh", f64::tanh, |x| 1.0 - x.tanh() * x.tanh()),
        ("exp", f64::exp, f64::exp),
        ("ln", f64::ln, |x| 1.0 / x),
        ("log", f64::ln, |x| 1.0 / x),
        ("sqrt", f64::sqrt, |x| 0.5 / x.sqrt()),
        ("abs", f64::abs, f64::signum),
    ];
    for &(name, value, slope) in cases {
        let f = compile(&format!("{name}({U})"), &[]).unwrap();
        // abs on an argument that changes sign: both branches.
        let g = compile(&format!("{name}({U} - 0.3)"), &[]).unwrap();
        for t in TIMES {
            let (x, dx) = u(t);
            let (val, rate) = theta_at(&f, t);
            close(val, value(x), &format!("{name} at {t}"));
            close(rate, slope(x) * dx, &format!("d/dt {name} at {t}"));
            if name == "abs" {
                let (val, rate) = theta_at(&g, t);
                close(val, (x - 0.3).abs(), &format!("abs at {t}"));
                close(rate, (x - 0.3).signum() * dx, &format!("d/dt abs at {t}"));
            }
        }
    }
}

type Binary = (
    &'static str,
    fn(f64, f64) -> f64,
    fn(f64, f64, f64, f64) -> f64,
);

#[test]
fn every_binary_function_has_std_value_and_chain_rule_rate() {
    let cases: &[Binary] = &[
        ("atan2", f64::atan2, |y, x, dy, dx| {
            (x * dy - y * dx) / (x * x + y * y)
        }),
        ("pow", f64::powf, |x, y, dx, dy| {
            x.powf(y) * (y * dx / x + x.ln() * dy)
        }),
        ("min", f64::min, |x, y, dx, dy| if x < y { dx } else { dy }),
        ("max", f64::max, |x, y, dx, dy| if x > y { dx } else { dy }),
    ];
    let mut branches = [false; 2];
    for &(name, value, rate_of) in cases {
        let f = compile(&format!("{name}({U}, {V})"), &[]).unwrap();
        for t in TIMES {
            let ((x, dx), (y, dy)) = (u(t), v(t));
            branches[usize::from(x < y)] = true;
            let (val, rate) = theta_at(&f, t);
            close(val, value(x, y), &format!("{name} at {t}"));
            close(rate, rate_of(x, y, dx, dy), &format!("d/dt {name} at {t}"));
        }
    }
    assert_eq!(branches, [true, true], "min and max meet both branches");
    // x^y is pow(x, y), and ^ with a constant exponent on a negative base (no log taken).
    let f = compile(&format!("{U}^{V}"), &[]).unwrap();
    let g = compile("(sin(tau) - 2)^3", &[]).unwrap();
    for t in TIMES {
        let ((x, dx), (y, dy)) = (u(t), v(t));
        let (val, rate) = theta_at(&f, t);
        close(val, x.powf(y), "x^y");
        close(rate, x.powf(y) * (y * dx / x + x.ln() * dy), "d/dt x^y");
        let s = (W * t).sin() - 2.0;
        let (val, rate) = theta_at(&g, t);
        close(val, s.powi(3), "(sin - 2)^3");
        close(rate, 3.0 * s * s * W * (W * t).cos(), "d/dt (sin - 2)^3");
    }
}

#[test]
fn kinks_take_the_right_derivative() {
    // abs(sin(tau)) at t = 0: |u'| = w; min/max of tau and 0 at t = 0: min(w, 0), max(w, 0).
    for (theta, want) in [
        ("abs(sin(tau))", W),
        ("min(tau, 0)", 0.0),
        ("max(tau, 0)", W),
        ("min(0, -tau)", -W),
    ] {
        let f = compile(theta, &[]).unwrap();
        assert_eq!(theta_at(&f, 0.0).1, want, "{theta}");
    }
}

#[test]
fn total_derivatives_match_closed_forms() {
    for t in TIMES {
        let (s, c) = (W * t).sin_cos();
        let cases: [(&str, f64, f64); 6] = [
            // d/dt sin(tau)^2 = 2 w sin cos.
            ("sin(tau)^2", s * s, 2.0 * W * s * c),
            ("t^3", t.powi(3), 3.0 * t * t),
            // Both t and tau: d/dt (t sin(tau)) = sin(tau) + w t cos(tau).
            ("t*sin(tau)", t * s, s + W * t * c),
            (
                "exp(-t)*cos(tau)",
                (-t).exp() * c,
                -(-t).exp() * (c + W * s),
            ),
            (
                "2*pi*t + e",
                2.0 * std::f64::consts::PI * t + std::f64::consts::E,
                2.0 * std::f64::consts::PI,
            ),
            // w is a constant: d/dt (w t) = w, as d/dt tau.
            ("w*t - tau", 0.0, 0.0),
        ];
        for (theta, value, rate) in cases {
            let f = compile(theta, &[]).unwrap();
            let (got, got_rate) = theta_at(&f, t);
            close(got, value, theta);
            close(got_rate, rate, &format!("d/dt {theta}"));
        }
    }
}

#[test]
fn lets_chain_in_any_order_through_the_chain_rule() {
    // C uses B, written after it; B uses A, written after it; A uses t and tau.
    let l = [
        ("C", "B*B + A"),
        ("B", "A*t"),
        ("A", "sin(tau)"),
        ("K", "delta*eps/(omega_n^2 - 1)"),
    ];
    let f = compile("C + K*t", &l).unwrap();
    let p = params();
    let gr = Groups::new(&p);
    let k = gr.delta * gr.eps / (gr.omega_n2 - 1.0);
    for t in TIMES {
        let (a, da) = ((W * t).sin(), W * (W * t).cos());
        let (b, db) = (a * t, da * t + a);
        let (c, dc) = (b * b + a, 2.0 * b * db + da);
        let (val, rate) = theta_at(&f, t);
        close(val, c + k * t, "C + K t");
        close(rate, dc + k, "d/dt (C + K t)");
    }
    // K does not depend on time: it is evaluated at bind, once (and so is phi = 0).
    let names = |l: &[(String, usize)]| l.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&f.lets_fixed), ["let K"]);
    assert_eq!(names(&f.lets_timed), ["let A", "let B", "let C"]);
}

#[test]
fn given_rates_are_used_as_written() {
    let l = lets(&[]);
    let src = Source {
        theta_dot: Some("42*t"),
        phi_dot: Some("Omega"),
        ..source("sin(tau)", "t^2", &l)
    };
    let f = Formula::compile(&src).unwrap();
    let s = f.bind(&params()).state(2.0).unwrap();
    assert_eq!(s[2], 84.0);
    assert_eq!(s[3], Groups::new(&params()).big_omega());
    assert_eq!(s[1], 4.0);
}

#[test]
fn every_variable_has_its_value() {
    let p = params();
    let gr = Groups::new(&p);
    let t = 1.3;
    let want = [
        t,
        W * t,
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
        gr.omega_n2.sqrt(),
        gr.big_omega2.sqrt(),
        gr.nu_slow,
        gr.nu_fast,
        gr.resonance[0],
        gr.resonance[1],
        gr.resonance[2],
        std::f64::consts::PI,
        std::f64::consts::E,
    ];
    assert_eq!(Formula::variables().len(), want.len());
    for (name, want) in Formula::variables().iter().zip(want) {
        let f = compile(name, &[]).unwrap();
        assert_eq!(theta_at(&f, t).0, want, "{name}");
    }
}

#[test]
fn the_usual_precedence_not_exmexs() {
    // exmex alone reads -x^2 as (-x)^2; here it is -(x^2). ^ is right-associative.
    for (theta, want) in [
        ("-t^2", -4.0),
        ("2^-1", 0.5),
        ("2^3^2", 512.0),
        ("-2*t + 1", -3.0),
        ("1 - t - 1", -2.0),
        ("8/t/2", 2.0),
        ("+t", 2.0),
        ("1.5e-3*t", 3e-3),
        ("2E+1", 20.0),
        ("1e-300*t*1e300", 2.0),
        (".5*t", 1.0),
        ("-sin(t)^2", -(2f64.sin().powi(2))),
        ("2*e", 2.0 * std::f64::consts::E),
    ] {
        let f = compile(theta, &[]).unwrap();
        close(theta_at(&f, 2.0).0, want, theta);
    }
}

#[test]
fn the_rate_converges_at_order_two_against_central_differences() {
    // A formula with lets, t and tau together and a lifted call. The central difference
    // (f(t+h) - f(t-h)) / 2h differs from the exact f'(t) by f'''(t) h^2 / 6 + O(h^4); so if
    // the automatic rate is exact the difference shrinks as h^2 and the fitted order is 2 (a
    // wrong rate would leave a constant gap: order 0). h from 1e-2 down to 6.25e-4 keeps the
    // truncation error (>~ 1e-8) far above the rounding error (~1e-16 / h <~ 2e-13), and the
    // h^4 term (~1e-8 relative at h = 1e-2) far below the h^2 term: the band [1.9, 2.1].
    let l = [
        ("A", "eps*sin(tau)/(1 + t^2)"),
        ("B", "exp(-0.1*t)*atan2(A, 0.7)"),
    ];
    let f = compile("A*cos(2*tau) + B^2 + sqrt(1 + t)", &l).unwrap();
    let mut bound = f.bind(&params());
    let t = 0.9;
    let exact = bound.state(t).unwrap()[2];
    let steps: Vec<f64> = (0..5).map(|k| 1e-2 / 2f64.powi(k)).collect();
    let errors: Vec<f64> = steps
        .iter()
        .map(|&h| {
            let d = (bound.state(t + h).unwrap()[0] - bound.state(t - h).unwrap()[0]) / (2.0 * h);
            (d - exact).abs()
        })
        .collect();
    // Least-squares slope of log error against log h.
    let (x, y): (Vec<f64>, Vec<f64>) = steps
        .iter()
        .zip(&errors)
        .map(|(h, e)| (h.ln(), e.ln()))
        .unzip();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let slope = x
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - mx) * (b - my))
        .sum::<f64>()
        / x.iter().map(|a| (a - mx).powi(2)).sum::<f64>();
    assert!(
        (1.9..=2.1).contains(&slope),
        "observed order {slope} from errors {errors:?}"
    );
}

#[test]
fn non_finite_values_are_named() {
    let at = |theta: &str, l: &[(&str, &str)], t: f64| {
        compile(theta, l)
            .unwrap()
            .bind(&params())
            .state(t)
            .unwrap_err()
    };
    let e = at("ln(t - 1)", &[], 0.5);
    assert_eq!(e.quantity, "theta");
    assert!(e.value.is_nan());
    // A let is named before what uses it.
    let e = at("2*A1", &[("A1", "1/(t - 1)")], 1.0);
    assert_eq!(
        e,
        NonFinite {
            quantity: "let A1".into(),
            value: f64::INFINITY
        }
    );
    // A let that does not depend on time, at every time.
    let e = at("A1*t", &[("A1", "1/(eps - eps)")], 3.0);
    assert_eq!(e.quantity, "let A1");
    // The value is finite, the derived rate is not: d/dt sqrt(t) = 1/(2 sqrt(t)).
    let e = at("sqrt(t)", &[], 0.0);
    assert_eq!(
        e,
        NonFinite {
            quantity: "theta_dot".into(),
            value: f64::INFINITY
        }
    );
    // A NaN inside min or max is not hidden.
    assert!(at("min(ln(t - 1), 0)", &[], 0.5).value.is_nan());
}

#[test]
fn a_formula_is_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Formula>();
    check::<FormulaError>();
}

/// The key, column and message of the error for `theta` with lets `l`.
fn failing(theta: &str, l: &[(&str, &str)]) -> (String, Option<usize>, String) {
    let e = error(theta, l);
    (e.key, e.column, e.message)
}

#[test]
fn syntax_errors_say_where_and_what_was_expected() {
    let theta = "solvers.formula.test.theta";
    for (text, column, says) in [
        ("", None, "is empty; expected an expression"),
        ("   ", None, "is empty; expected an expression"),
        (
            "sin(tau) # 2",
            Some(10),
            "unexpected character `#` at column 10; expected",
        ),
        (
            "(t + 1",
            Some(1),
            "`(` at column 1 is never closed; expected `)`",
        ),
        (
            "sin(t + 1",
            Some(4),
            "`(` at column 4 is never closed; expected `)`",
        ),
        ("t + 1)", Some(6), "`)` at column 6 has no matching `(`"),
        (
            "t + * 2",
            Some(5),
            "found `*` at column 5 right after `+` at column 3; expected a number",
        ),
        (
            "t +",
            Some(3),
            "the expression ends after `+` at column 3; expected a number",
        ),
        ("()", Some(2), "found `)` at column 2; expected a number"),
        (
            "2 t",
            Some(3),
            "found the name `t` at column 3; expected an operator (+ - * / ^) or the end (a product needs `*`",
        ),
        (
            "t, 1",
            Some(2),
            "`,` at column 2 is outside a function's arguments",
        ),
        (
            "(t, 1)",
            Some(3),
            "`,` at column 3 is outside a function's arguments; expected `)`",
        ),
        (
            "t ** 2",
            Some(3),
            "`**` at column 3 is not an operator; write `^` for a power",
        ),
        (
            "sin + 1",
            Some(1),
            "`sin` at column 1 is a function; expected `(` after it",
        ),
        (
            "1 + sinn(t)",
            Some(5),
            "`sinn` at column 5 is not a function (did you mean `sin`?); functions: sin, cos",
        ),
        ("tau(1)", Some(1), "`tau` at column 1 is not a function"),
        (
            "atan2(t)",
            Some(1),
            "`atan2` at column 1 takes 2 arguments, found 1 (atan2(y, x))",
        ),
        (
            "sin(t, 1)",
            Some(1),
            "`sin` at column 1 takes 1 argument, found 2",
        ),
        (
            "min(t 1)",
            Some(7),
            "found the number `1` at column 7; expected an operator (+ - * / ^), `,` or `)`",
        ),
        (
            "1e999",
            Some(1),
            "the number `1e999` at column 1 is too large",
        ),
    ] {
        let (key, col, message) = failing(text, &[]);
        assert_eq!((key.as_str(), col), (theta, column), "{text:?}: {message}");
        assert!(message.contains(says), "{text:?}: {message}");
    }
    // Other fields carry their own key.
    let l = lets(&[]);
    let src = Source {
        phi_dot: Some("1 +"),
        ..source("t", "t", &l)
    };
    assert_eq!(
        Formula::compile(&src).unwrap_err().key,
        "solvers.formula.test.phi_dot"
    );
    let (key, col, _) = failing("t", &[("A1", "t + (")]);
    assert_eq!(
        (key.as_str(), col),
        ("solvers.formula.test.let.A1", Some(5))
    );
}

#[test]
fn unknown_names_get_a_suggestion_and_the_list() {
    let (key, col, message) = failing("eps*sin(tau) + Omge", &[]);
    assert_eq!(key, "solvers.formula.test.theta");
    assert_eq!(col, Some(16));
    assert!(
        message.starts_with(
            "unknown name `Omge` at column 16; did you mean `Omega`? known names: t, tau, g, l, \
             h, m, J, a, b, w, eps,"
        ),
        "{message}"
    );
    // Case matters, and the nearest by case comes first; lets are known names too.
    let (key, col, message) = failing("A1 + omega", &[("A1", "2*Tau")]);
    assert_eq!(
        (key.as_str(), col),
        ("solvers.formula.test.let.A1", Some(3))
    );
    assert!(
        message.contains("`Tau` at column 3; did you mean `tau`?"),
        "{message}"
    );
    assert!(message.ends_with("pi, e, A1"), "{message}");
    let (_, col, message) = failing("A1 + omega", &[("A1", "2")]);
    assert_eq!(col, Some(6));
    assert!(message.contains("did you mean `Omega`?"), "{message}");
    // A let's name is suggested; nothing near: no suggestion.
    let (_, _, message) = failing("first_harmonic", &[("first_harmonik", "2")]);
    assert!(
        message.contains("did you mean `first_harmonik`?"),
        "{message}"
    );
    let (_, _, message) = failing("zzzzzz", &[]);
    assert!(
        message.starts_with("unknown name `zzzzzz` at column 1; known names: t,"),
        "{message}"
    );
}

#[test]
fn let_cycles_are_named() {
    let (key, col, message) = failing("A1", &[("A1", "2 + B1"), ("B1", "A1*2")]);
    assert_eq!(
        (key.as_str(), col),
        ("solvers.formula.test.let.A1", Some(5))
    );
    assert!(
        message.contains("the lets form a cycle: A1 -> B1 -> A1"),
        "{message}"
    );
    // Reached from a let outside the cycle: the cycle alone is named.
    let (key, _, message) = failing("C", &[("C", "B"), ("B", "A + 1"), ("A", "t*B")]);
    assert_eq!(key, "solvers.formula.test.let.B");
    assert!(message.contains("cycle: B -> A -> B"), "{message}");
    let (key, col, message) = failing("A", &[("A", "t + A")]);
    assert_eq!((key.as_str(), col), ("solvers.formula.test.let.A", Some(5)));
    assert!(message.contains("cycle: A -> A"), "{message}");
}

#[test]
fn lets_may_not_shadow_or_take_function_names() {
    let (key, col, message) = failing("eps", &[("eps", "2")]);
    assert_eq!((key.as_str(), col), ("solvers.formula.test.let.eps", None));
    assert!(
        message.contains("the let `eps` would shadow the variable `eps`"),
        "{message}"
    );
    let (key, _, message) = failing("t", &[("sin", "2")]);
    assert_eq!(key, "solvers.formula.test.let.sin");
    assert!(message.contains("has the name of a function"), "{message}");
    let (key, _, message) = failing("t", &[("A 1", "2")]);
    assert_eq!(key, "solvers.formula.test.let.A 1");
    assert!(message.contains("is not a valid let name"), "{message}");
}

#[test]
fn nearest_names() {
    let known = ["t", "tau", "Omega", "omega_n", "eps"];
    let near = |n| nearest(n, known.iter().copied());
    assert_eq!(near("Omge"), Some("Omega"));
    assert_eq!(near("omega"), Some("Omega"));
    assert_eq!(near("omegan"), Some("omega_n"));
    assert_eq!(near("tua"), Some("tau"));
    assert_eq!(near("x"), None);
    assert_eq!(near("epsilon"), None);
}

#[test]
fn the_tape_reads_exmex_text_with_exmexs_priorities() {
    // Texts in exmex's own syntax (not ours): its unary minus binds before `^`, `/` before
    // `*`, ties left to right. Each must be read into the tape (no fallback) and agree with
    // exmex's evaluation at the probe point, and at a second point checked here.
    let reg_of: HashMap<String, usize> = [("x", 2), ("y", 3), ("z", 4)]
        .map(|(n, r)| (n.to_string(), r))
        .into();
    for text in [
        "-{x}^2",
        "{x}-{y}-{z}",
        "{x}/{y}*{z}",
        "{x}*{y}/{z}",
        "{x}^{y}^{z}",
        "2.0*3.0+{x}-0.0015",
        "sin(cos({x}))*(-({y}+{z}))",
        "-sin({x})^2",
        "-(sin({x}))*{y}^2.0/{z}-{x}",
        "{x}+{y}*{z}^2.0-{x}/{y}",
    ] {
        let f = Fx::parse(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        let mut tape = Tape::new();
        let r = tape.expression(&f, &reg_of);
        assert_eq!(tape.exmex_count(), 0, "{text} was not read");
        let mut regs = vec![0.0; tape.n_regs()];
        regs[2..5].copy_from_slice(&[1.7, 0.3, -0.9]);
        tape.run(&(0..tape.ins.len()).collect::<Vec<_>>(), &mut regs);
        let names = f.var_names().to_vec();
        let args: Vec<f64> = names.iter().map(|n| regs[reg_of[n]]).collect();
        assert_eq!(regs[r], f.eval(&args).unwrap(), "{text}");
    }
}
