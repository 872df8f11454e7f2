//! Validation: raw scenario -> [`Scenario`], all checks in one pass before anything runs.
//! Every rule produces an [`InputError::Invalid`] naming the file, the key path, the value and
//! the rule, so a user can fix the file without reading code.

use super::body::body;
use super::checks;
use super::raw::{
    FixedFrom, InitialFrom, RawBox2d, RawInitial, RawMujoco, RawRapier, RawScenario, RawSolvers,
};
use super::rules::Check;
use super::series;
use super::{Initial, Scenario, SeriesRefusal};
use crate::error::InputError;
use crate::model::{Groups, Params};
use crate::spec::{
    CONVERGENCE_LEVELS, EngineConfig, EngineModel, EngineName, Integrator, Precision, SolverId,
    SolverSpec, StringModel, TimeGrid, Tolerances,
};

/// Gravity when the file gives none, m/s^2.
pub const DEFAULT_G: f64 = 9.81;
/// The reference's tolerances when `[solvers].reference` is absent.
pub const DEFAULT_REFERENCE: Tolerances = Tolerances {
    rtol: 1e-12,
    atol: 1e-14,
};
/// At most this many output samples per solver.
pub const MAX_SAMPLES: f64 = 1e7;
/// At most this many fixed steps per solver.
pub const MAX_STEPS: f64 = 1e9;

/// How a series that does not exist at the scenario's parameters is treated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Guard {
    /// The scenario is refused (a scenario file).
    Strict,
    /// The series is dropped from the solvers and returned as a refusal (a sweep point, where
    /// a refused series is a result); a refused initial series is returned too, and the
    /// scenario must then not be run.
    Defer,
}

pub(super) fn validate(
    raw: RawScenario,
    file: &str,
    stem: Option<&str>,
    guard: Guard,
) -> Result<(Scenario, Vec<SeriesRefusal>), InputError> {
    let c = Check { file };
    let name = name(&c, raw.name, stem)?;
    let g = c.positive("g", raw.g.unwrap_or(DEFAULT_G))?;
    let l = c.positive("string.length", raw.string.length)?;
    let (body, m, j, h) = body(&c, raw.body)?;
    let a = c.non_negative("anchor.a", raw.anchor.a)?;
    let b = c.non_negative("anchor.b", raw.anchor.b)?;
    let omega = c.positive("anchor.omega", raw.anchor.omega)?;
    let series_config = series::config(&c, raw.solvers.as_ref().and_then(|s| s.series.as_ref()))?;
    let initial = initial(&c, raw.initial, series_config.order)?;

    let duration = c.positive("time.duration", raw.time.duration)?;
    let sample = c.positive("time.sample", raw.time.sample)?;
    if sample > duration {
        return Err(c.invalid(
            "time.sample",
            sample,
            format!("must be <= time.duration = {duration}"),
        ));
    }
    let n_intervals = c.whole_ratio(duration, sample).ok_or_else(|| {
        c.invalid(
            "time.duration",
            duration,
            format!(
                "must be a whole multiple of time.sample = {sample} (duration/sample = {})",
                duration / sample
            ),
        )
    })?;
    if n_intervals + 1.0 > MAX_SAMPLES {
        return Err(c.invalid(
            "time.sample",
            sample,
            format!(
                "gives {} samples over time.duration = {duration}; at most {MAX_SAMPLES:e} are allowed",
                n_intervals + 1.0
            ),
        ));
    }
    let time = TimeGrid {
        sample_s: sample,
        n_intervals: n_intervals as usize,
    };
    let mut raw_solvers = raw.solvers.unwrap_or_default();
    let formulas = super::user::formulas(&c, &raw_solvers.formula)?;
    if let Initial::Formula { formula } = initial
        && !formulas.iter().any(|f| f.id() == formula)
    {
        let defined: Vec<_> = formulas.iter().map(|f| f.id().to_string()).collect();
        return Err(c.invalid(
            "initial.from",
            format!("\"{formula}\""),
            format!(
                "names no formula of this scenario: define [solvers.formula.{}] (defined: {})",
                formula.user_name().unwrap_or_default(),
                if defined.is_empty() {
                    "none".to_string()
                } else {
                    defined.join(", ")
                }
            ),
        ));
    }
    let imported = std::mem::take(&mut raw_solvers.imported);
    let mut solvers = solvers(&c, raw_solvers, time)?;
    solvers.extend(series_config.specs.iter().map(|s| SolverSpec::Series(*s)));
    solvers.extend(formulas);

    let params = Params {
        g,
        l,
        h,
        m,
        j,
        a,
        b,
        omega,
    };
    derived(&c, &params)?;
    let groups = Groups::new(&params);
    solvers.extend(super::user::imports(&c, &imported, time, omega)?);
    // Every solver runs and is reported in registry order, whatever order the file uses.
    solvers.sort_by_key(|s| s.id());
    let mut deferred = Vec::new();
    for r in series::guard(&groups, &series_config, &initial) {
        match guard {
            Guard::Strict => return Err(r.error(&c)),
            Guard::Defer if r.key == "initial.from" => deferred.push(SeriesRefusal {
                solver: None,
                message: format!("initial.from = \"{}\": {}", r.spec.variant, r.rule),
            }),
            Guard::Defer => {
                let solver = SolverId::series(r.spec.variant);
                solvers.retain(|s| s.id() != solver);
                deferred.push(SeriesRefusal {
                    solver: Some(solver),
                    message: format!("{} = \"{}\": {}", r.key, r.spec.variant, r.rule),
                });
            }
        }
    }
    let checks = checks::checks(&c, raw.check, &solvers)?;
    let mut scenario = Scenario {
        name,
        description: raw.description,
        source: file.to_string(),
        groups,
        params,
        body,
        initial,
        time,
        solvers,
        checks,
        convergence_levels: None,
    };
    scenario.convergence_levels = convergence(
        &c,
        "convergence.levels",
        raw.convergence.map(|r| r.levels),
        &scenario,
    )?;
    Ok((scenario, deferred))
}

/// Every derived quantity a solver computes with, checked finite once here, so that inputs
/// that are each finite but whose products overflow (a mass of 1e300 under g = 1e10) are
/// refused by name instead of turning into NaN mid-run.
fn derived(c: &Check, p: &Params) -> Result<(), InputError> {
    let k2 = p.j / p.m;
    let gr = Groups::new(p);
    let quantities = [
        ("m g h (the body's gravity torque scale)", p.m * p.g * p.h),
        ("m g l (the string's gravity torque scale)", p.m * p.g * p.l),
        (
            "J + m h^2 (the body's inertia about O2)",
            p.j + p.m * p.h * p.h,
        ),
        ("m l h (the coupling inertia)", p.m * p.l * p.h),
        ("m l^2", p.m * p.l * p.l),
        ("J/m + h^2", k2 + p.h * p.h),
        (
            "a w^2 (the anchor's horizontal acceleration)",
            p.a * p.omega * p.omega,
        ),
        (
            "b w^2 (the anchor's vertical acceleration)",
            p.b * p.omega * p.omega,
        ),
        (
            "m (a + b) w^2 (the anchor's force scale)",
            p.m * (p.a + p.b) * p.omega * p.omega,
        ),
        ("omega_n^2 = g / (l w^2)", gr.omega_n2),
        ("Omega^2 = g h / ((h^2 + J/m) w^2)", gr.big_omega2),
        ("gamma = l^2 / (h^2 + J/m)", gr.gamma),
        ("mu = h^2 / (h^2 + J/m)", gr.mu),
        ("the mode frequencies", gr.nu_slow + gr.nu_fast),
    ];
    for (name, v) in quantities {
        if !v.is_finite() {
            return Err(c.invalid(
                "(derived)",
                format!("{name} = {v}"),
                format!(
                    "overflows or is undefined for g = {}, l = {}, m = {}, J = {}, h = {}, a = {}, \
                     b = {}, w = {}: the inputs are out of a representable range",
                    p.g, p.l, p.m, p.j, p.h, p.a, p.b, p.omega
                ),
            ));
        }
    }
    Ok(())
}

/// A convergence study's level count: within [`CONVERGENCE_LEVELS`], and its finest level
/// within every fixed-step solver's step budget.
pub(super) fn convergence(
    c: &Check,
    key: &str,
    levels: Option<i64>,
    sc: &Scenario,
) -> Result<Option<u32>, InputError> {
    let Some(levels) = levels else {
        return Ok(None);
    };
    let range = CONVERGENCE_LEVELS;
    if !(i64::from(*range.start())..=i64::from(*range.end())).contains(&levels) {
        return Err(c.invalid(
            key,
            levels,
            format!(
                "must be a whole number from {} to {} (dt, dt/2, ... dt/2^(levels-1))",
                range.start(),
                range.end()
            ),
        ));
    }
    finest_steps(c, key, levels as u32, sc.time.duration_s(), &sc.solvers)?;
    Ok(Some(levels as u32))
}

/// `v` to four significant digits, trailing zeros dropped (`1.6e9`, not the
/// `1.5999999999999998e9` that 1000 s / 2e-5 s x 32 gives in binary).
fn significant(v: f64) -> String {
    let s = format!("{v:.3e}");
    match s.split_once('e') {
        Some((m, e)) if m.contains('.') => {
            format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
        }
        _ => s,
    }
}

/// The step limit of a convergence study of `levels` levels: each refined solver's finest
/// level, at dt/2^(levels-1), may take at most [`MAX_STEPS`] steps over `duration_s`.
pub(super) fn finest_steps<'a>(
    c: &Check,
    key: &str,
    levels: u32,
    duration_s: f64,
    solvers: impl IntoIterator<Item = &'a SolverSpec>,
) -> Result<(), InputError> {
    let finest = 2f64.powi(levels.saturating_sub(1).min(1023) as i32);
    for s in solvers {
        if let Some(dt) = s.dt_s() {
            let steps = duration_s / dt * finest;
            if steps > MAX_STEPS {
                return Err(c.invalid(
                    key,
                    levels,
                    format!(
                        "gives {} {} steps at its finest dt = {:e} s; at most {MAX_STEPS:e} are allowed",
                        s.id(),
                        significant(steps),
                        dt / finest
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The longest scenario or sweep name: it names a folder, and a file name may hold 255
/// bytes, of which the staging folder's `.<name>.partial-<pid>-<random>` takes about 40 more.
pub const MAX_NAME: usize = 200;

fn name(c: &Check, name: Option<String>, stem: Option<&str>) -> Result<String, InputError> {
    if let Some(n) = name.as_deref().or(stem)
        && n.len() > MAX_NAME
    {
        return Err(c.invalid(
            "name",
            format!(
                "\"{}...\" ({} characters)",
                n.chars().take(20).collect::<String>(),
                n.len()
            ),
            format!(
                "must be at most {MAX_NAME} characters: it names the output folder{}",
                if name.is_none() {
                    " (taken from the file stem; set `name`)"
                } else {
                    ""
                }
            ),
        ));
    }
    let valid = |s: &str| {
        !s.is_empty()
            && s.chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-')
    };
    match (name, stem) {
        (Some(n), _) if valid(&n) => Ok(n),
        (Some(n), _) => Err(c.invalid("name", format!("{n:?}"), "must match [A-Za-z0-9_-]+")),
        (None, Some(s)) if valid(s) => Ok(s.to_string()),
        (None, s) => Err(c.invalid(
            "name",
            format!("{:?} (the file stem)", s.unwrap_or("")),
            "must match [A-Za-z0-9_-]+; set `name` in the file",
        )),
    }
}

fn initial(c: &Check, raw: Option<RawInitial>, order: u8) -> Result<Initial, InputError> {
    let Some(raw) = raw else {
        return Ok(Initial::State { state: [0.0; 4] });
    };
    let values = [
        ("initial.theta", raw.theta),
        ("initial.phi", raw.phi),
        ("initial.theta_dot", raw.theta_dot),
        ("initial.phi_dot", raw.phi_dot),
    ];
    let from = raw.from.unwrap_or(InitialFrom::Fixed(FixedFrom::State));
    if from == InitialFrom::Fixed(FixedFrom::State) {
        let mut state = [0.0; 4];
        for (slot, (key, v)) in state.iter_mut().zip(values) {
            *slot = c.finite(key, v.unwrap_or(0.0))?;
        }
        return Ok(Initial::State { state });
    }
    if let Some((key, Some(v))) = values.iter().find(|(_, v)| v.is_some()) {
        return Err(c.invalid(
            key,
            v,
            format!("cannot be given with initial.from = \"{from}\", which fixes the state"),
        ));
    }
    Ok(match (from, from.series()) {
        (InitialFrom::Formula(formula), _) => Initial::Formula { formula },
        (_, Some(variant)) => Initial::Series {
            series: crate::spec::SeriesSpec { variant, order },
        },
        (_, None) => Initial::Periodic,
    })
}

fn solvers(c: &Check, raw: RawSolvers, time: TimeGrid) -> Result<Vec<SolverSpec>, InputError> {
    let reference = match raw.reference {
        Some(t) => Tolerances {
            rtol: tolerance(c, "solvers.reference.rtol", t.rtol, MIN_RTOL)?,
            atol: tolerance(c, "solvers.reference.atol", t.atol, 0.0)?,
        },
        None => DEFAULT_REFERENCE,
    };
    let mut specs = vec![SolverSpec::Reference(reference)];
    let fixed = |key: &str, dt: f64| -> Result<f64, InputError> {
        let dt = c.positive(key, dt)?;
        let per_sample = c.whole_ratio(time.sample_s, dt).ok_or_else(|| {
            c.invalid(
                key,
                dt,
                format!(
                    "must divide time.sample = {} a whole number of times (sample/dt = {})",
                    time.sample_s,
                    time.sample_s / dt
                ),
            )
        })?;
        let steps = per_sample * time.n_intervals as f64;
        if steps > MAX_STEPS {
            return Err(c.invalid(
                key,
                dt,
                format!("gives {steps:e} steps; at most {MAX_STEPS:e} are allowed"),
            ));
        }
        Ok(dt)
    };
    for (id, step) in &raw.fixed {
        specs.push(SolverSpec::FixedStep {
            id: *id,
            dt_s: fixed(&format!("solvers.{id}.dt"), step.dt)?,
        });
    }
    if let Some(e) = &raw.rapier {
        let dt_s = fixed("solvers.rapier.dt", e.dt)?;
        specs.extend(engine(c, e, dt_s)?);
    }
    if let Some(e) = &raw.box2d {
        let dt_s = fixed("solvers.box2d.dt", e.dt)?;
        specs.extend(box2d(c, e, dt_s)?);
    }
    if let Some(e) = &raw.mujoco {
        let dt_s = fixed("solvers.mujoco.dt", e.dt)?;
        specs.extend(mujoco(c, e, dt_s)?);
    }
    Ok(specs)
}

/// The tightest reference rtol: doubles carry 1.1e-16 of relative round-off, DOP853 cannot
/// control its error much below 100 of those, and the convergence yardstick reruns the
/// reference at rtol/100. (At 1e-300 the crate's first step computes to zero.)
pub const MIN_RTOL: f64 = 1e-14;
/// The loosest reference tolerance: past this the reference is no yardstick.
pub const MAX_TOL: f64 = 1e-2;

fn tolerance(c: &Check, key: &str, v: f64, min: f64) -> Result<f64, InputError> {
    let v = c.positive(key, v)?;
    if v < min {
        return Err(c.invalid(
            key,
            super::rules::num(v),
            format!(
                "must be at least {min:e}: doubles carry 1.1e-16 of relative round-off, and the \
                 reference cannot control its error below about 100 of those"
            ),
        ));
    }
    if v > MAX_TOL {
        return Err(c.invalid(
            key,
            super::rules::num(v),
            format!("must be at most {MAX_TOL:e}: a looser reference is no yardstick"),
        ));
    }
    Ok(v)
}

/// Substeps above this are far past where the engine's error stops improving.
pub const MAX_SUBSTEPS: i64 = 1000;

/// An engine table's `substeps` (default 4), checked.
fn substeps(c: &Check, key: &str, raw: Option<i64>) -> Result<usize, InputError> {
    let substeps = raw.unwrap_or(4);
    if !(1..=MAX_SUBSTEPS).contains(&substeps) {
        return Err(c.invalid(
            key,
            substeps,
            format!("must be a whole number from 1 to {MAX_SUBSTEPS}"),
        ));
    }
    Ok(substeps as usize)
}

/// Every string model the `box2d` table asks for (distance, rope; default distance).
fn box2d(c: &Check, raw: &RawBox2d, dt_s: f64) -> Result<Vec<SolverSpec>, InputError> {
    let substeps = substeps(c, "solvers.box2d.substeps", raw.substeps)?;
    let strings = raw
        .strings
        .clone()
        .unwrap_or_else(|| vec![StringModel::Distance]);
    c.distinct("solvers.box2d.strings", &strings)?;
    strings
        .iter()
        .enumerate()
        .map(|(i, &string)| {
            let model = EngineModel {
                engine: EngineName::Box2d,
                string,
                precision: Precision::F32,
                integrator: Integrator::Euler,
            };
            SolverId::engine(model)
                .map(|_| SolverSpec::Engine(EngineConfig::new(model, dt_s, substeps)))
                .ok_or_else(|| {
                    c.invalid(
                        &format!("solvers.box2d.strings[{i}]"),
                        format!("\"{string}\""),
                        "is not a Box2D formulation: Box2D has \"distance\" and \"rope\" \
                         (a revolute chain through a light link cannot hold the mass ratio; \
                         docs/engine.md); reduced coordinates are rapier's \"multibody\" and \
                         [solvers].mujoco",
                    )
                })
        })
        .collect()
}

/// Every integrator the `mujoco` table asks for (rk4, euler; default rk4). Refused in a build
/// without the `mujoco` feature, with how to get one.
fn mujoco(c: &Check, raw: &RawMujoco, dt_s: f64) -> Result<Vec<SolverSpec>, InputError> {
    if !cfg!(feature = "mujoco") {
        return Err(c.invalid(
            "solvers.mujoco",
            "{ ... }",
            "needs MuJoCo, which this build of solidpend does not have: fetch the library \
             with `deploy/mujoco/fetch.sh`, then build with `cargo run --release --features \
             mujoco -- ...` (README, \"MuJoCo\"); or remove the key",
        ));
    }
    let integrators = raw
        .integrators
        .clone()
        .unwrap_or_else(|| vec![Integrator::Rk4]);
    c.distinct("solvers.mujoco.integrators", &integrators)?;
    Ok(integrators
        .iter()
        .map(|&integrator| {
            let model = EngineModel {
                engine: EngineName::Mujoco,
                string: StringModel::Multibody,
                precision: Precision::F64,
                integrator,
            };
            SolverSpec::Engine(EngineConfig::new(model, dt_s, 1))
        })
        .collect())
}

/// Every (string model, precision) pair the `rapier` table asks for.
fn engine(c: &Check, raw: &RawRapier, dt_s: f64) -> Result<Vec<SolverSpec>, InputError> {
    let substeps = substeps(c, "solvers.rapier.substeps", raw.substeps)?;
    let strings = raw
        .strings
        .clone()
        .unwrap_or_else(|| vec![StringModel::Distance]);
    let precisions = raw
        .precision
        .as_ref()
        .map_or_else(|| vec![Precision::F64], |p| p.0.clone());
    c.distinct("solvers.rapier.strings", &strings)?;
    c.distinct("solvers.rapier.precision", &precisions)?;
    Ok(precisions
        .iter()
        .flat_map(|&precision| {
            strings.iter().map(move |&string| {
                let model = EngineModel {
                    engine: EngineName::Rapier,
                    string,
                    precision,
                    integrator: Integrator::Euler,
                };
                SolverSpec::Engine(EngineConfig::new(model, dt_s, substeps))
            })
        })
        .collect())
}
