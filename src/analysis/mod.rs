//! The analysis stage: one scenario in, one [`Analysis`] out, without I/O of its own (each
//! solver's samples go to the caller's [`Streams`] as they are made). [`prepare`] resolves
//! the initial state (Newton shooting for the periodic orbit) and the solver selection, so that
//! everything that can be refused is refused before any solver runs; [`execute`] runs the
//! solvers and computes everything downstream needs: every solver's error metrics against the
//! reference, the diagnostics' summaries, the warnings and the evaluated `[check]` bounds.
//! The report, summary.json, the console table, JUnit and `check` only render an `Analysis`;
//! none of them recomputes a metric.

pub mod checks;
pub mod convergence;
pub mod engines;
pub mod fold;
pub mod metrics;
mod prepare;
pub mod streams;
pub mod verdict;
pub mod warnings;

use serde::Serialize;

use crate::error::{InputError, SolveError};
use crate::model::State;
use crate::periodic::PeriodicOrbit;
use crate::scenario::Scenario;
use crate::solvers::{self, Cost, Problem, Samples};
use crate::spec::{SolverId, SolverSpec};

pub use checks::{CheckResult, CheckStatus};
pub use convergence::{Convergence, Finding};
pub use engines::{EnergyBudget, EnginePair, EngineRun, Engines};
pub use fold::{DiagnosticSummary, Fold, Row, Shown};
pub use metrics::{ErrorMetrics, QuantityError};
pub use prepare::{Prepared, prepare, prepare_as};
pub use streams::{Collect, Nowhere, Streams};
pub use verdict::Class;
pub use warnings::Warning;

/// One solver's run: what it spent, its diagnostics' summaries and what the figures show of
/// it. Its samples themselves went to the caller's [`Streams`] as they were made.
#[derive(Clone, Debug)]
pub struct SolverRun {
    pub spec: SolverSpec,
    pub cost: Cost,
    pub diagnostics: DiagnosticSummary,
    pub shown: Shown,
}

impl SolverRun {
    pub fn id(&self) -> SolverId {
        self.spec.id()
    }

    /// The run of `spec` that cost `cost`, from its fold (whose figure rows it takes).
    fn folded(spec: &SolverSpec, cost: Cost, f: &mut fold::Folded) -> SolverRun {
        SolverRun {
            spec: spec.clone(),
            cost,
            diagnostics: f.diagnostics,
            shown: std::mem::take(&mut f.shown),
        }
    }
}

/// The reference's run and the states every other solver is measured against.
#[derive(Clone, Debug)]
pub struct ReferenceRun {
    pub run: SolverRun,
    pub states: Vec<State>,
    /// max |quantity| per quantity: the response amplitudes relative errors use.
    pub amplitudes: [f64; 4],
}

impl ReferenceRun {
    /// Runs the reference `spec` on `problem`, its samples also going to `tee`.
    pub fn run<'a>(
        spec: &SolverSpec,
        problem: &'a Problem,
        tee: Option<Box<dyn Samples + Send + 'a>>,
    ) -> Result<ReferenceRun, SolveError> {
        let mut fold = Fold::reference(problem.params, problem.grid.n_samples(), tee);
        let cost = solvers::stream(spec, problem, &mut fold)?;
        let mut f = fold.finish(None);
        Ok(ReferenceRun {
            run: SolverRun::folded(spec, cost, &mut f),
            states: f.states.expect("the reference keeps its states"),
            amplitudes: f.amplitudes,
        })
    }

    /// Runs `spec` on `problem` against this reference, its samples also going to `tee`.
    pub fn compare<'a>(
        &'a self,
        spec: &SolverSpec,
        problem: &'a Problem,
        tee: Option<Box<dyn Samples + Send + 'a>>,
    ) -> Result<(SolverRun, ErrorMetrics), SolveError> {
        let mut fold = self.fold(spec, problem, tee);
        let cost = solvers::stream(spec, problem, &mut fold)?;
        let mut f = fold.finish(Some(&self.amplitudes));
        Ok((SolverRun::folded(spec, cost, &mut f), f.error))
    }

    fn fold<'a>(
        &'a self,
        spec: &SolverSpec,
        problem: &'a Problem,
        tee: Option<Box<dyn Samples + Send + 'a>>,
    ) -> Fold<'a> {
        Fold::new(
            problem.params,
            Some(&self.states),
            matches!(spec, SolverSpec::Engine(_)),
            problem.grid.n_samples(),
            tee,
        )
    }
}

/// A solver other than the reference, with its errors against the reference.
#[derive(Clone, Debug)]
pub struct Compared {
    pub run: SolverRun,
    pub error: ErrorMetrics,
    /// The convergence study of a fixed-step solver, when the scenario asks for one.
    pub convergence: Option<Convergence>,
}

/// A solver that failed while the others ran on: which, when, and why (the message names the
/// quantity that stopped being finite, or the integrator's reason).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolverFailure {
    pub solver: SolverId,
    /// The sample time at which it failed, s.
    pub t_s: f64,
    pub message: String,
}

impl SolverFailure {
    fn of(e: SolveError, solver: SolverId) -> SolverFailure {
        match e {
            SolveError::Failed { t_s, message, .. } => SolverFailure {
                solver,
                t_s,
                message,
            },
        }
    }

    /// One sentence for the report, the console and a failed check.
    pub fn sentence(&self) -> String {
        format!(
            "{} failed at t = {} s: {}",
            self.solver, self.t_s, self.message
        )
    }
}

/// Everything known about one finished scenario.
#[derive(Clone, Debug)]
pub struct Analysis {
    pub scenario: Scenario,
    /// The state every numerical solver started from.
    pub initial: State,
    pub orbit: Option<PeriodicOrbit>,
    /// The yardstick (its states are not kept past the analysis).
    pub reference: SolverRun,
    /// The reference's max |quantity|, per quantity: the response amplitudes.
    pub amplitudes: [f64; 4],
    /// Every other solver that ran, in registry order.
    pub compared: Vec<Compared>,
    /// The solvers that failed; the others' results are complete without them.
    pub failed: Vec<SolverFailure>,
    /// The paper's own ODE against its printed series, when both ran: how closely the paper's
    /// two solutions agree with each other (their own "full agreement").
    pub paper_ode_vs_printed: Option<ErrorMetrics>,
    /// Model warnings plus the trajectory warnings (slack string).
    pub warnings: Vec<Warning>,
    pub checks: Vec<CheckResult>,
    /// With a convergence study: the reference against itself at 100x tighter tolerances
    /// (max angle difference, rad), the yardstick's own accuracy.
    pub yardstick: Option<f64>,
    /// The engines against each other, and each engine's energy budget.
    pub engines: Engines,
}

impl Analysis {
    /// The reference, then every compared solver.
    pub fn runs(&self) -> impl Iterator<Item = &SolverRun> {
        std::iter::once(&self.reference).chain(self.compared.iter().map(|c| &c.run))
    }

    /// The compared solver `id`, if it ran.
    pub fn find(&self, id: SolverId) -> Option<&Compared> {
        self.compared.iter().find(|c| c.run.id() == id)
    }
}

/// One solver's task in [`execute`]: its run, and with `[convergence]` its study.
struct TaskResult {
    run: SolverRun,
    error: ErrorMetrics,
    companion: Option<ErrorMetrics>,
    study: Option<Result<convergence::Measured, SolveError>>,
    /// The states of an engine solver with a partner of another engine in the run.
    states: Option<Vec<State>>,
}

/// Runs every selected solver and analyses the results; `on_solver` is called with each id
/// before it starts, and each solver's samples go to `streams` as they are made. After the
/// reference, the solvers (each with its convergence study) run in parallel on the current
/// rayon pool (the caller sets its size; `--jobs`): each is a pure function of the scenario,
/// so the results are the same bytes as a sequential run.
///
/// Memory does not grow with the number of samples beyond the reference's states (32 bytes a
/// sample), those of each engine solver with a partner of another engine (the same, until the
/// pairs are measured after the runs) and, per study in progress, one level's (see
/// [`convergence::study`]): every other solver is folded as it runs.
pub fn execute(
    prepared: Prepared,
    on_solver: &(dyn Fn(SolverId) + Sync),
    streams: &dyn Streams,
) -> Result<Analysis, SolveError> {
    use rayon::prelude::*;
    let problem = prepared.problem();
    let (reference_spec, others) = prepared
        .specs
        .split_first()
        .expect("the reference always runs (prepare puts it first)");
    // Without the reference nothing can be compared: its failure is the scenario's.
    on_solver(reference_spec.id());
    let reference = ReferenceRun::run(
        reference_spec,
        &problem,
        streams.open(reference_spec.id().as_str()),
    )
    .inspect_err(|_| streams.discard(reference_spec.id().as_str()))?;
    let amplitudes = reference.amplitudes;
    let levels = prepared.scenario.convergence_levels;
    let printed = others
        .iter()
        .find(|s| s.id() == SolverId::SeriesPrinted)
        .and_then(|s| match s {
            SolverSpec::Series(spec) => Some(*spec),
            _ => None,
        });
    let sc = &prepared.scenario;
    let ids: Vec<SolverId> = others.iter().map(SolverSpec::id).collect();
    let partnered = engines::partnered(&ids);
    let task = |spec: &SolverSpec| -> Result<TaskResult, SolveError> {
        let id = spec.id();
        on_solver(id);
        let mut fold = reference.fold(spec, &problem, streams.open(id.as_str()));
        if partnered.contains(&id) {
            fold = fold.keeping_states();
        }
        if let (SolverId::PaperOde, Some(printed)) = (id, printed) {
            fold = fold.with_companion(fold::Companion {
                harmonics: crate::series::harmonics(printed, &sc.params, &sc.groups),
                omega: sc.params.omega,
            });
        }
        let (cost, study) = match (levels, spec.dt_s()) {
            (Some(levels), Some(_)) => {
                on_solver(id);
                let name = format!("{id}.extrapolated");
                let open = || streams.open(&name);
                let extrapolation = streams.scratch().map(|scratch| convergence::Extrapolation {
                    scratch,
                    open: &open,
                });
                let (cost, study) = convergence::study(
                    &problem,
                    &reference.states,
                    &amplitudes,
                    spec,
                    levels,
                    &mut fold,
                    extrapolation,
                )?;
                (cost, Some(study))
            }
            _ => (solvers::stream(spec, &problem, &mut fold)?, None),
        };
        let mut f = fold.finish(Some(&amplitudes));
        Ok(TaskResult {
            run: SolverRun::folded(spec, cost, &mut f),
            error: f.error,
            companion: f.companion,
            study,
            states: f.states.take(),
        })
    };
    // Dearest first, so that the longest does not start last: a study costs about 7 runs, an
    // engine step far more than an RK4 step. Scheduling order does not change any result.
    let mut order: Vec<usize> = (0..others.len()).collect();
    let dearness = |s: &SolverSpec| {
        let studied = levels.is_some() && s.dt_s().is_some();
        let engine = matches!(s, SolverSpec::Engine(_));
        (studied, engine, s.dt_s().map_or(0.0, |dt| 1.0 / dt))
    };
    order.sort_by(|&a, &b| {
        let (x, y) = (dearness(&others[a]), dearness(&others[b]));
        (y.0, y.1).cmp(&(x.0, x.1)).then(y.2.total_cmp(&x.2))
    });
    // The yardstick (the reference against itself at tighter tolerances) needs only the
    // reference: it runs beside the other solvers.
    let (yardstick, results) = rayon::join(
        || match levels {
            Some(_) => {
                convergence::yardstick(&problem, reference_spec, &reference.states).map(Some)
            }
            None => Ok(None),
        },
        || {
            let mut done: Vec<(usize, Result<TaskResult, SolveError>)> = order
                .par_iter()
                .with_max_len(1)
                .map(|&i| (i, task(&others[i])))
                .collect();
            // In registry order, whatever order they finish in.
            done.sort_by_key(|(i, _)| *i);
            done
        },
    );
    let yardstick = yardstick?;
    let mut failed = Vec::new();
    let mut compared: Vec<Compared> = Vec::with_capacity(others.len());
    let mut paper_ode_vs_printed = None;
    let mut kept: Vec<(SolverId, Vec<State>)> = Vec::new();
    for (i, result) in results {
        let id = others[i].id();
        match result {
            Ok(r) => {
                let convergence = match r.study {
                    Some(Ok(m)) => Some(m.conclude(&amplitudes, yardstick.unwrap_or(0.0))),
                    // The run itself holds; only its refinement failed: keep the run.
                    Some(Err(e)) => {
                        streams.discard(&format!("{id}.extrapolated"));
                        let mut f = SolverFailure::of(e, id);
                        f.message = format!("its convergence study failed: {}", f.message);
                        failed.push(f);
                        None
                    }
                    None => None,
                };
                if id == SolverId::PaperOde {
                    paper_ode_vs_printed = r.companion;
                }
                if let Some(states) = r.states {
                    kept.push((id, states));
                }
                compared.push(Compared {
                    run: r.run,
                    error: r.error,
                    convergence,
                });
            }
            Err(e) => {
                streams.discard(id.as_str());
                streams.discard(&format!("{id}.extrapolated"));
                failed.push(SolverFailure::of(e, id));
            }
        }
    }
    let errors: Vec<(SolverId, ErrorMetrics)> =
        compared.iter().map(|c| (c.run.id(), c.error)).collect();
    let engines = Engines::measure(
        &prepared.scenario.params,
        &prepared.initial,
        prepared.scenario.time.duration_s(),
        &reference.run.diagnostics,
        &amplitudes,
        &compared,
        &kept,
    );
    drop(kept);
    let reference = reference.run;
    let mut all_warnings = prepared.warnings.clone();
    all_warnings.extend(
        std::iter::once(&reference)
            .chain(compared.iter().map(|c| &c.run))
            // The taut-string model's tension: the engine's own is its joint's, shown in its
            // columns (a rope's slack flag), not a statement about the model.
            .filter(|r| !matches!(r.spec, SolverSpec::Engine(_)))
            .filter_map(|r| warnings::slack_warning(r.id(), &r.diagnostics)),
    );
    all_warnings.extend(compared.iter().filter_map(|c| {
        warnings::rope_substeps_warning(
            &c.run.spec,
            reference.diagnostics.min_tension_n,
            &prepared.scenario.params,
        )
    }));
    let checks = checks::evaluate(&prepared.scenario.checks, &errors, &failed, &amplitudes);
    Ok(Analysis {
        scenario: prepared.scenario,
        initial: prepared.initial,
        orbit: prepared.orbit,
        reference,
        amplitudes,
        compared,
        failed,
        paper_ode_vs_printed,
        warnings: all_warnings,
        checks,
        yardstick,
        engines,
    })
}

/// How many workers `--jobs` may ask for, per core of this machine. The workers run solvers,
/// which are CPU-bound: past the cores, more workers only hold more solver runs (each with
/// its trajectory) in memory at once, and `--jobs 18446744073709551615` spawned threads until
/// the machine stalled. Four per core leaves room for oversubscribing on purpose.
pub const JOBS_PER_CORE: usize = 4;

/// The worker pool of `--jobs N` (default: the machine's cores). N = 0 and N above
/// [`JOBS_PER_CORE`] x the cores are refused, and so is a pool that cannot be started (a
/// thread or memory limit): a refusal naming `flag` (`--jobs`, or the binding's `jobs`), before any work.
pub fn pool(jobs: Option<usize>, flag: &str) -> Result<rayon::ThreadPool, InputError> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let refuse = |message: String| Err(InputError::Argument { message });
    let cap = cores.saturating_mul(JOBS_PER_CORE);
    let n = match jobs {
        Some(0) => return refuse(format!("{flag} 0: at least one worker is needed")),
        Some(n) if n > cap => return Err(too_many_jobs(n, flag)),
        Some(n) => n,
        None => cores,
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .or_else(|e| refuse(pool_failure(n, flag, jobs.is_some(), &e)))
}

/// The refusal of `n` workers, more than [`JOBS_PER_CORE`] x this machine's cores (`n` any
/// number: the Python binding's may not fit a usize).
pub fn too_many_jobs(n: impl std::fmt::Display, flag: &str) -> InputError {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cap = cores.saturating_mul(JOBS_PER_CORE);
    InputError::Argument {
        message: format!(
            "{flag} {n}: at most {cap} workers ({JOBS_PER_CORE} x this machine's {cores} cores): \
             the solvers are CPU-bound, so more workers only hold more runs in memory at once"
        ),
    }
}

/// Why a pool of `n` workers did not start, as a refusal naming `--jobs` (given or not: the
/// default is the machine's cores) and the way out.
fn pool_failure(n: usize, flag: &str, given: bool, e: &rayon::ThreadPoolBuildError) -> String {
    format!(
        "{flag} {n}{}: cannot start {n} worker thread(s): {e}; a limit on threads or memory \
         (ulimit -u, ulimit -v, a container's) is in the way: give a smaller {flag} or raise \
         the limit",
        if given {
            ""
        } else {
            " (the default, this machine's cores)"
        }
    )
}
