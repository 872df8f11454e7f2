//! What `run` prints per scenario: where its folder went, the initial state (with the orbit's
//! residual and largest Floquet multiplier), and one row per solver with its cost and its
//! max-abs errors.

use std::fmt::Write as _;
use std::path::Path;

use super::report::verdict::convergence_sentence;
use super::table::{Cell, Table};
use crate::analysis::Analysis;
use crate::periodic::Stability;
use crate::spec::Quantity;

/// The lines `run` prints for one scenario written to `dir`.
pub fn run_text(a: &Analysis, dir: &Path) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}  ->  {}", a.scenario.name, dir.display());
    for f in &a.failed {
        let _ = writeln!(s, "  FAILED: {}", f.sentence());
    }
    let x = a.initial;
    match &a.orbit {
        Some(o) => {
            let _ = writeln!(
                s,
                "  initial: periodic orbit theta = {:.6e}, phi = {:.6e} rad, theta_dot = {:.6e}, phi_dot = {:.6e} rad/s",
                x[0], x[1], x[2], x[3]
            );
            let _ = writeln!(
                s,
                "           residual {:.1e} after {} Newton iterations; max |Floquet multiplier| = {:.9} ({})",
                o.residual,
                o.iterations,
                o.max_modulus,
                match o.stability {
                    Stability::Stable => "stable",
                    Stability::Unstable => "UNSTABLE",
                }
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  initial: theta = {}, phi = {} rad, theta_dot = {}, phi_dot = {} rad/s",
                x[0], x[1], x[2], x[3]
            );
        }
    }
    let mut t = Table::new(&[
        "solver",
        "wall [s]",
        "steps",
        "rhs evals",
        "theta",
        "phi",
        "theta_dot",
        "phi_dot",
    ]);
    for r in a.runs() {
        let c = r.cost;
        let mut row: Vec<Cell> = vec![
            r.id().as_str().into(),
            format!("{:.3}", c.wall_s).into(),
            c.steps.to_string().into(),
            c.rhs_evals
                .map_or("-".to_string(), |n| n.to_string())
                .into(),
        ];
        match a.find(r.id()) {
            Some(cmp) => row.extend(
                Quantity::ALL.map(|q| Cell::from(format!("{:.3e}", cmp.error.get(q).max_abs))),
            ),
            None => row.extend(["-"; 4].map(Cell::from)),
        }
        t.row(row);
    }
    s.push_str(&t.text("  "));
    let _ = writeln!(
        s,
        "  (errors: max |solver - reference| in rad and rad/s; the reference is the yardstick)"
    );
    for c in &a.compared {
        if let Some(study) = &c.convergence {
            let _ = writeln!(s, "  {}", convergence_sentence(c.run.id(), study));
        }
    }
    s
}
