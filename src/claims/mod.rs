//! The paper's claims, checked: a claims file ([`spec`]) names scenarios (the paper's rods, in
//! the order a trend is judged), worlds (solver ids: the physics is `reference`, the paper's
//! ODE `paper-ode`, its printed series `series-printed`) and claims, each a measure of every
//! world's run (an amplitude, a wave count, an error against another world, a Floquet
//! multiplier, a group) with a trend over the scenarios or a bound. [`evaluate`] runs each
//! scenario once with the union of the worlds and judges every claim in every world: the
//! ledger `render::claims` writes.
//!
//! The worlds' trajectories are held whole while a scenario's measures are taken (the wave
//! count needs the run's mean first): the paper's runs are 1801 samples.

pub mod measure;
pub mod read;
pub mod spec;

use serde::Serialize;

use crate::analysis::{self, Collect};
use crate::error::{InputError, SolveError};
use crate::model::State;
use crate::periodic;
use crate::solvers::Trajectory;
use crate::solvers::paper_ode_consistent::ConsistentSystem;
use crate::solvers::system::PaperSystem;
use crate::spec::{SolverId, SolverKind};

pub use read::read;
pub use spec::{Claim, ClaimsFile, Measure, Test, Trend};

/// One claim in one world: a value per scenario (`None` where the measure does not exist
/// there, `note` says why), and whether the claim holds (`None`: not decidable in this world).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InWorld {
    pub values: Vec<Option<f64>>,
    pub holds: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// One claim in every world, in the file's world order.
#[derive(Clone, Debug, PartialEq)]
pub struct Judged {
    pub claim: Claim,
    pub worlds: Vec<(SolverId, InWorld)>,
}

/// A scenario as the ledger shows it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenarioInfo {
    pub name: String,
    /// As the claims file gives it.
    pub file: String,
    /// |O2 C|, m: the paper's parameter of its trends.
    pub h_m: f64,
}

/// Every claim judged in every world.
#[derive(Clone, Debug)]
pub struct Ledger {
    pub name: String,
    pub file: String,
    pub source: String,
    pub description: Option<String>,
    pub scenarios: Vec<ScenarioInfo>,
    pub worlds: Vec<SolverId>,
    pub judged: Vec<Judged>,
    pub unchecked: Vec<spec::Unchecked>,
}

impl Ledger {
    /// (holds, fails, undecided) in `world`.
    pub fn count(&self, world: SolverId) -> (usize, usize, usize) {
        let mut n = (0, 0, 0);
        for j in &self.judged {
            match j
                .worlds
                .iter()
                .find(|(w, _)| *w == world)
                .and_then(|(_, r)| r.holds)
            {
                Some(true) => n.0 += 1,
                Some(false) => n.1 += 1,
                None => n.2 += 1,
            }
        }
        n
    }
}

/// Why the claims could not be judged: a bad input (exit 2) or a reference that failed (exit
/// 1; a failing world is only that world's `n/a`).
#[derive(Debug, thiserror::Error)]
pub enum ClaimsError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Solve(#[from] SolveError),
}

/// One scenario's runs, measured.
struct Runs {
    trajectories: Vec<(SolverId, Result<Trajectory, String>)>,
    floquet: Vec<(SolverId, Result<f64, String>)>,
    groups: crate::model::Groups,
}

impl Runs {
    fn trajectory(&self, id: SolverId) -> Result<&Trajectory, String> {
        match self.trajectories.iter().find(|(w, _)| *w == id) {
            Some((_, Ok(t))) => Ok(t),
            Some((_, Err(e))) => Err(e.clone()),
            None => Err(format!("{id} did not run")),
        }
    }

    fn measure(&self, m: &Measure, world: SolverId) -> Result<f64, String> {
        let column = |t: &Trajectory, q: crate::spec::Quantity| -> Vec<f64> {
            t.states.iter().map(|x: &State| x[q.index()]).collect()
        };
        match *m {
            Measure::Amplitude { quantity } => Ok(measure::amplitude(&column(
                self.trajectory(world)?,
                quantity,
            ))),
            Measure::Waves { quantity } => {
                Ok(measure::waves(&column(self.trajectory(world)?, quantity)))
            }
            Measure::Error { quantity, against } => Ok(measure::relative_error(
                &column(self.trajectory(world)?, quantity),
                &column(self.trajectory(against)?, quantity),
            )),
            Measure::Floquet => match self.floquet.iter().find(|(w, _)| *w == world) {
                Some((_, r)) => r.clone(),
                None => Err(format!("{world} did not run")),
            },
            Measure::Group { group } => Ok(group.of(&self.groups)),
        }
    }
}

/// The largest Floquet multiplier modulus of `world`'s own equations' periodic orbit.
fn floquet(world: SolverId, prepared: &analysis::Prepared) -> Result<f64, String> {
    let sc = &prepared.scenario;
    let (p, g) = (&sc.params, &sc.groups);
    match world {
        // The exact equations: the orbit every numerical solver of them starts on.
        SolverId::Reference | SolverId::Rk4 => match &prepared.orbit {
            Some(o) => Ok(o.max_modulus),
            None => periodic::find(p, g)
                .map(|o| o.max_modulus)
                .map_err(|e| e.message),
        },
        SolverId::PaperOde => periodic::find_for(
            &PaperSystem {
                params: p,
                groups: g,
            },
            p.period(),
            prepared.initial,
        )
        .map(|o| o.max_modulus)
        .map_err(|e| format!("the paper's ODE has no periodic orbit here: {e}")),
        SolverId::PaperOdeConsistent => periodic::find_for(
            &ConsistentSystem {
                params: p,
                groups: g,
            },
            p.period(),
            prepared.initial,
        )
        .map(|o| o.max_modulus)
        .map_err(|e| format!("the consistent ODE has no periodic orbit here: {e}")),
        _ => Err(match world.kind() {
            SolverKind::Engine(_) => {
                "the engine never sees the equations: it has no monodromy matrix".to_string()
            }
            SolverKind::Series(_) => {
                "a series is a closed form, not a dynamical system: it has no monodromy matrix"
                    .to_string()
            }
            SolverKind::Formula => {
                "a formula is a closed form, not a dynamical system: it has no monodromy matrix"
                    .to_string()
            }
            SolverKind::Imported => {
                "an imported trajectory is data, not a dynamical system: it has no monodromy \
                 matrix"
                    .to_string()
            }
            _ => format!("{world}: no Floquet multipliers defined"),
        }),
    }
}

/// Whether `values` pass `test` (`None` when one of them is missing).
pub fn judge(test: &Test, values: &[Option<f64>]) -> Option<bool> {
    let v: Vec<f64> = values.iter().copied().collect::<Option<Vec<f64>>>()?;
    if v.iter().any(|x| !x.is_finite()) {
        return None;
    }
    Some(match *test {
        Test::Trend { trend, tolerance } => measure::trend_holds(trend, tolerance, &v),
        Test::Bound { min, max } => v
            .iter()
            .all(|&x| min.is_none_or(|m| x >= m) && max.is_none_or(|m| x <= m)),
    })
}

/// Runs every scenario of `file` once with the union of its worlds (and the worlds its errors
/// compare against), without convergence studies, and judges every claim in every world.
/// `on_scenario` is called with each scenario's name before it runs.
pub fn evaluate(file: ClaimsFile, on_scenario: &dyn Fn(&str)) -> Result<Ledger, ClaimsError> {
    let mut ids: Vec<SolverId> = file.worlds.clone();
    for c in &file.claims {
        if let Measure::Error { against, .. } = c.measure
            && !ids.contains(&against)
        {
            ids.push(against);
        }
    }
    let needs_floquet = file.claims.iter().any(|c| c.measure == Measure::Floquet);
    let mut per_scenario: Vec<Runs> = Vec::new();
    let mut infos = Vec::new();
    // Everything is prepared (and refused) before anything runs.
    let prepared = file
        .scenarios
        .iter()
        .map(|(_, sc)| {
            let sc = sc.clone().with_convergence(None, "claims")?;
            analysis::prepare(sc, Some(&ids))
        })
        .collect::<Result<Vec<_>, InputError>>()?;
    for ((path, _), p) in file.scenarios.iter().zip(prepared) {
        on_scenario(&p.scenario.name);
        infos.push(ScenarioInfo {
            name: p.scenario.name.clone(),
            file: path.clone(),
            h_m: p.scenario.params.h,
        });
        let floquet: Vec<(SolverId, Result<f64, String>)> = if needs_floquet {
            file.worlds.iter().map(|&w| (w, floquet(w, &p))).collect()
        } else {
            Vec::new()
        };
        let groups = p.scenario.groups;
        let kept = Collect::default();
        let a = analysis::execute(p, &|_| {}, &kept)?;
        // Every world and every `against` world (the reference among them when compared with).
        let trajectories = ids
            .iter()
            .map(|&id| {
                let failed = a.failed.iter().find(|f| f.solver == id);
                let t = match (failed, kept.trajectory(id.as_str())) {
                    (Some(f), _) => Err(f.sentence()),
                    (None, Some(t)) => Ok(t),
                    (None, None) => Err(format!("{id} did not run")),
                };
                (id, t)
            })
            .collect();
        per_scenario.push(Runs {
            trajectories,
            floquet,
            groups,
        });
    }
    let judged = file
        .claims
        .iter()
        .map(|c| {
            let worlds = file
                .worlds
                .iter()
                .map(|&w| {
                    let results: Vec<Result<f64, String>> = per_scenario
                        .iter()
                        .map(|r| r.measure(&c.measure, w))
                        .collect();
                    let note = results.iter().find_map(|r| r.as_ref().err().cloned());
                    let values: Vec<Option<f64>> = results.into_iter().map(Result::ok).collect();
                    let holds = judge(&c.test, &values);
                    (
                        w,
                        InWorld {
                            values,
                            holds,
                            note,
                        },
                    )
                })
                .collect();
            Judged {
                claim: c.clone(),
                worlds,
            }
        })
        .collect();
    Ok(Ledger {
        name: file.name,
        file: file.file,
        source: file.source,
        description: file.description,
        scenarios: infos,
        worlds: file.worlds,
        judged,
        unchecked: file.unchecked,
    })
}
