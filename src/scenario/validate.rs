//! Validation: raw scenario -> [`Scenario`], all checks in one pass before anything runs.
//! Every rule produces an [`InputError::Invalid`] naming the file, the key path, the value and
//! the rule, so a user can fix the file without reading code.

use std::fmt::Display;

use super::body::body;
use super::checks;
use super::raw::{RawFixedStep, RawInitial, RawRapier, RawScenario, RawSolvers};
use super::series;
use super::{Initial, Scenario};
use crate::error::InputError;
use crate::model::{Groups, Params};
use crate::solvers::engine::{EngineConfig, Precision, StringModel};
use crate::solvers::{SolverSpec, TimeGrid, Tolerances};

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
/// How close to an integer sample/dt and duration/sample must be, relative.
pub const MULTIPLE_TOL: f64 = 1e-9;

pub(super) struct Check<'a> {
    pub(super) file: &'a str,
}

impl Check<'_> {
    pub(super) fn invalid(
        &self,
        key: &str,
        value: impl Display,
        rule: impl Into<String>,
    ) -> InputError {
        InputError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    pub(super) fn finite(&self, key: &str, v: f64) -> Result<f64, InputError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be a finite number"))
        }
    }

    pub(super) fn positive(&self, key: &str, v: f64) -> Result<f64, InputError> {
        if self.finite(key, v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be > 0"))
        }
    }

    pub(super) fn non_negative(&self, key: &str, v: f64) -> Result<f64, InputError> {
        if self.finite(key, v)? >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be >= 0"))
        }
    }

    pub(super) fn point(&self, key: &str, p: [f64; 2]) -> Result<[f64; 2], InputError> {
        for v in p {
            if !v.is_finite() {
                return Err(self.invalid(key, format!("[{}, {}]", p[0], p[1]), "must be finite"));
            }
        }
        Ok(p)
    }

    /// `n` when `numerator / denominator` is a whole number n >= 1 to MULTIPLE_TOL.
    pub(super) fn whole_ratio(&self, numerator: f64, denominator: f64) -> Option<f64> {
        let r = numerator / denominator;
        let n = r.round();
        (n >= 1.0 && (r - n).abs() <= MULTIPLE_TOL * r).then_some(n)
    }
}

pub(super) fn validate(
    raw: RawScenario,
    file: &str,
    stem: Option<&str>,
) -> Result<Scenario, InputError> {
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
    let mut solvers = solvers(&c, raw.solvers, time)?;
    solvers.extend(
        series_config
            .variants
            .iter()
            .map(|v| SolverSpec::Series(*v)),
    );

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
    let groups = Groups::new(&params);
    series::guard(&c, &groups, &series_config, &initial)?;
    let checks = checks::checks(&c, raw.check, &solvers)?;
    Ok(Scenario {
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
    })
}

fn name(c: &Check, name: Option<String>, stem: Option<&str>) -> Result<String, InputError> {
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
    match raw.from.as_deref().unwrap_or("state") {
        "state" => {
            let mut state = [0.0; 4];
            for (slot, (key, v)) in state.iter_mut().zip(values) {
                *slot = c.finite(key, v.unwrap_or(0.0))?;
            }
            Ok(Initial::State { state })
        }
        from => {
            let chosen = match from {
                "periodic" => Initial::Periodic,
                _ => match from
                    .strip_prefix("series-")
                    .and_then(|v| series::variant(v, order))
                {
                    Some(series) => Initial::Series { series },
                    None => {
                        return Err(c.invalid(
                            "initial.from",
                            format!("{from:?}"),
                            "must be one of \"state\", \"periodic\", \"series-printed\", \
                             \"series-corrected\", \"series-small-forcing\"",
                        ));
                    }
                },
            };
            if let Some((key, Some(v))) = values.iter().find(|(_, v)| v.is_some()) {
                return Err(c.invalid(
                    key,
                    v,
                    format!("cannot be given with initial.from = {from:?}, which fixes the state"),
                ));
            }
            Ok(chosen)
        }
    }
}

fn solvers(
    c: &Check,
    raw: Option<RawSolvers>,
    time: TimeGrid,
) -> Result<Vec<SolverSpec>, InputError> {
    let raw = raw.unwrap_or(RawSolvers {
        reference: None,
        rk4: None,
        paper_ode: None,
        rapier: None,
        series: None,
    });
    let reference = match raw.reference {
        Some(t) => Tolerances {
            rtol: c.positive("solvers.reference.rtol", t.rtol)?,
            atol: c.positive("solvers.reference.atol", t.atol)?,
        },
        None => DEFAULT_REFERENCE,
    };
    let mut specs = vec![SolverSpec::Reference(reference)];
    let fixed = |key: &str, step: &RawFixedStep| -> Result<f64, InputError> {
        let dt = c.positive(key, step.dt)?;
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
    if let Some(s) = &raw.rk4 {
        specs.push(SolverSpec::Rk4 {
            dt_s: fixed("solvers.rk4.dt", s)?,
        });
    }
    if let Some(s) = &raw.paper_ode {
        specs.push(SolverSpec::PaperOde {
            dt_s: fixed("solvers.paper-ode.dt", s)?,
        });
    }
    if let Some(e) = &raw.rapier {
        let dt_s = fixed("solvers.rapier.dt", &RawFixedStep { dt: e.dt })?;
        specs.extend(engine(c, e, dt_s)?);
    }
    Ok(specs)
}

/// Substeps above this are far past where the engine's error stops improving.
pub const MAX_SUBSTEPS: i64 = 1000;

fn engine(c: &Check, raw: &RawRapier, dt_s: f64) -> Result<Vec<SolverSpec>, InputError> {
    let substeps = raw.substeps.unwrap_or(4);
    if !(1..=MAX_SUBSTEPS).contains(&substeps) {
        return Err(c.invalid(
            "solvers.rapier.substeps",
            substeps,
            format!("must be a whole number from 1 to {MAX_SUBSTEPS}"),
        ));
    }
    let precision = match raw.precision.as_deref().unwrap_or("f64") {
        "f64" => Precision::F64,
        "f32" => Precision::F32,
        other => {
            return Err(c.invalid(
                "solvers.rapier.precision",
                format!("{other:?}"),
                "must be \"f64\" or \"f32\"",
            ));
        }
    };
    let names = raw
        .strings
        .clone()
        .unwrap_or_else(|| vec!["distance".into()]);
    if names.is_empty() {
        return Err(c.invalid(
            "solvers.rapier.strings",
            "[]",
            "must name at least one formulation",
        ));
    }
    let mut specs: Vec<SolverSpec> = Vec::new();
    for (i, name) in names.iter().enumerate() {
        let key = format!("solvers.rapier.strings[{i}]");
        let Some(&(_, string)) = StringModel::ALL.iter().find(|(n, _)| n == name) else {
            return Err(c.invalid(
                &key,
                format!("{name:?}"),
                "must be one of \"distance\", \"rope\", \"multibody\"",
            ));
        };
        if names[..i].contains(name) {
            return Err(c.invalid(&key, format!("{name:?}"), "is listed twice"));
        }
        specs.push(SolverSpec::Engine(EngineConfig {
            dt_s,
            substeps: substeps as usize,
            string,
            precision,
        }));
    }
    Ok(specs)
}
