//! The user's analytic model as a solver (`formula-<name>`): its expressions, compiled by
//! [`crate::formula`], evaluated at every sample time with the scenario's parameters and
//! groups bound once; the rates are the expressions the user gave or the exact time
//! derivatives. A value that is not finite (a zero denominator at a resonance) fails the
//! solver, naming the time, the quantity and the value.

use std::sync::Arc;

use super::{Cost, Problem, Sample, Samples, Solver};
use crate::error::SolveError;
use crate::formula::{Formula, NonFinite, Source};
use crate::model::{Params, State};
use crate::spec::{FormulaSpec, SolverId};

pub struct FormulaSolver {
    pub spec: Arc<FormulaSpec>,
}

/// The compiler's view of a formula spec, under the key path that names it in messages.
pub fn source<'a>(spec: &'a FormulaSpec, key: &'a str, lets: &'a [(String, String)]) -> Source<'a> {
    Source {
        key,
        theta: &spec.theta,
        phi: &spec.phi,
        theta_dot: spec.theta_dot.as_deref(),
        phi_dot: spec.phi_dot.as_deref(),
        lets,
    }
}

/// The failure of formula `id` at time `t_s`, s.
fn fail(id: SolverId, t_s: f64, message: String) -> SolveError {
    SolveError::Failed {
        solver: id.to_string(),
        t_s,
        message,
    }
}

/// `spec` compiled. Validation compiled the same text, so this fails only for a spec that was
/// never validated.
fn compile(spec: &FormulaSpec) -> Result<Formula, SolveError> {
    let key = format!(
        "solvers.formula.{}",
        spec.id.user_name().unwrap_or_default()
    );
    let lets: Vec<(String, String)> = spec
        .lets
        .iter()
        .map(|l| (l.name.clone(), l.expression.clone()))
        .collect();
    Formula::compile(&source(spec, &key, &lets))
        .map_err(|e| fail(spec.id, 0.0, format!("{}: {}", e.key, e.message)))
}

/// The state of formula `spec` at time `t` (s), with the parameters `p`: `initial.from`.
pub fn state_at(spec: &FormulaSpec, p: &Params, t: f64) -> Result<State, SolveError> {
    let formula = compile(spec)?;
    let mut bound = formula.bind(p);
    bound.state(t).map_err(|e| not_finite(spec.id, t, e))
}

fn not_finite(id: SolverId, t: f64, e: NonFinite) -> SolveError {
    fail(id, t, format!("{} = {} is not finite", e.quantity, e.value))
}

impl Solver for FormulaSolver {
    fn solve(&self, problem: &Problem, out: &mut dyn Samples) -> Result<Cost, SolveError> {
        let formula = compile(&self.spec)?;
        let mut bound = formula.bind(problem.params);
        let grid = problem.grid;
        for k in 0..grid.n_samples() {
            let t = grid.time(k);
            let state = bound.state(t).map_err(|e| not_finite(self.spec.id, t, e))?;
            out.push(&Sample::bare(k, t, state));
        }
        Ok(Cost {
            wall_s: 0.0,
            steps: 0,
            rhs_evals: None,
        })
    }
}
