//! Reading a claims file: its TOML form, and the checks of every key that turn it into a
//! [`ClaimsFile`], with the file, the key and the value named when one is refused.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use strum::VariantNames;

use super::spec::{
    Claim, ClaimsFile, DEFAULT_TOLERANCE, GroupName, Measure, MeasureKind, Test, Trend, Unchecked,
};
use crate::error::InputError;
use crate::scenario::{self, MAX_NAME, Scenario};
use crate::spec::{Quantity, SolverId};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBound {
    min: Option<f64>,
    max: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClaim {
    id: String,
    text: String,
    section: Option<String>,
    quantity: Option<Quantity>,
    measure: MeasureKind,
    against: Option<SolverId>,
    group: Option<GroupName>,
    trend: Option<Trend>,
    tolerance: Option<f64>,
    bound: Option<RawBound>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUnchecked {
    text: String,
    section: Option<String>,
    why: String,
}

/// The claims file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: String,
    source: String,
    description: Option<String>,
    scenarios: Vec<String>,
    worlds: Vec<SolverId>,
    #[serde(rename = "claim")]
    claims: Vec<RawClaim>,
    #[serde(default)]
    unchecked: Vec<RawUnchecked>,
}

fn invalid(file: &str, key: String, value: impl std::fmt::Display, rule: &str) -> InputError {
    InputError::Invalid {
        file: file.to_string(),
        key,
        value: value.to_string(),
        rule: rule.to_string(),
    }
}

/// Reads and validates the claims file `path` and every scenario it names (paths relative to
/// the file). Nothing is run.
pub fn read(path: &Path) -> Result<ClaimsFile, InputError> {
    let file = path.display().to_string();
    let text = scenario::read_input(path)?;
    let raw: RawFile = scenario::from_toml(&text, &file)?;
    let f = file.as_str();
    if !is_name(&raw.name) {
        return Err(invalid(
            f,
            "name".into(),
            format!("{:?}", raw.name),
            &format!(
                "must be 1 to {MAX_NAME} letters, digits, '-' or '_' (it names the folder \
                 claims-<name>)"
            ),
        ));
    }
    if raw.scenarios.is_empty() {
        return Err(invalid(
            f,
            "scenarios".into(),
            "[]",
            "must list at least one scenario",
        ));
    }
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut scenarios = Vec::new();
    for (i, s) in raw.scenarios.iter().enumerate() {
        let p: PathBuf = dir.join(s);
        let sc = Scenario::load(&p).map_err(|e| InputError::Unsatisfiable {
            file: file.clone(),
            key: format!("scenarios[{i}] = {s:?}"),
            message: e.to_string(),
        })?;
        scenarios.push((s.clone(), sc));
    }
    if raw.worlds.is_empty() {
        return Err(invalid(
            f,
            "worlds".into(),
            "[]",
            "must list at least one solver id",
        ));
    }
    for (i, w) in raw.worlds.iter().enumerate() {
        if raw.worlds[..i].contains(w) {
            return Err(invalid(f, format!("worlds[{i}]"), w, "is listed twice"));
        }
        for (s, sc) in &scenarios {
            if sc.find_solver(*w).is_none() {
                return Err(invalid(
                    f,
                    format!("worlds[{i}]"),
                    w,
                    &format!("scenario {s} does not configure it: add it to its [solvers]"),
                ));
            }
        }
    }
    if raw.claims.is_empty() {
        return Err(invalid(
            f,
            "claim".into(),
            "[]",
            "must hold at least one [[claim]]",
        ));
    }
    let mut claims: Vec<Claim> = Vec::new();
    for (i, c) in raw.claims.into_iter().enumerate() {
        if !is_name(&c.id) {
            return Err(invalid(
                f,
                format!("claim[{i}].id"),
                format!("{:?}", c.id),
                "must be letters, digits, '-' or '_' (it names the claim's figure)",
            ));
        }
        if claims.iter().any(|d| d.id == c.id) {
            let key = format!("claim[{i}] ({}).id", c.id);
            return Err(invalid(f, key, &c.id, "is used by another claim"));
        }
        claims.push(claim(f, i, c, &scenarios)?);
    }
    Ok(ClaimsFile {
        name: raw.name,
        file,
        source: raw.source,
        description: raw.description,
        scenarios,
        worlds: raw.worlds,
        claims,
        unchecked: raw
            .unchecked
            .into_iter()
            .map(|u| Unchecked {
                text: u.text,
                section: u.section,
                why: u.why,
            })
            .collect(),
    })
}

/// 1 to [`MAX_NAME`] letters, digits, '-' or '_': usable in a file name.
fn is_name(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= MAX_NAME
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

/// The `i`-th `[[claim]]` of file `f`, validated against its `scenarios` (all but its id,
/// which the caller checks).
fn claim(
    f: &str,
    i: usize,
    c: RawClaim,
    scenarios: &[(String, Scenario)],
) -> Result<Claim, InputError> {
    let key = |k: &str| format!("claim[{i}] ({}).{k}", c.id);
    let needs_quantity = matches!(
        c.measure,
        MeasureKind::Amplitude | MeasureKind::Waves | MeasureKind::Error
    );
    let quantity = match (needs_quantity, c.quantity) {
        (true, Some(q)) => Some(q),
        (true, None) => {
            return Err(invalid(
                f,
                key("quantity"),
                "(missing)",
                &format!(
                    "measure = \"{}\" needs a quantity: one of {}",
                    c.measure,
                    Quantity::VARIANTS.join(", ")
                ),
            ));
        }
        (false, Some(q)) => {
            return Err(invalid(
                f,
                key("quantity"),
                q,
                &format!(
                    "measure = \"{}\" is not of one quantity: remove the key",
                    c.measure
                ),
            ));
        }
        (false, None) => None,
    };
    if let Some(a) = c.against
        && c.measure != MeasureKind::Error
    {
        return Err(invalid(
            f,
            key("against"),
            a,
            "only measure = \"error\" compares with another world",
        ));
    }
    if let Some(g) = c.group
        && c.measure != MeasureKind::Group
    {
        return Err(invalid(
            f,
            key("group"),
            g,
            "only measure = \"group\" names a group",
        ));
    }
    let measure = match c.measure {
        MeasureKind::Amplitude => Measure::Amplitude {
            quantity: quantity.expect("checked"),
        },
        MeasureKind::Waves => Measure::Waves {
            quantity: quantity.expect("checked"),
        },
        MeasureKind::Error => {
            let against = c.against.unwrap_or(SolverId::Reference);
            for (s, sc) in scenarios {
                if sc.find_solver(against).is_none() {
                    return Err(invalid(
                        f,
                        key("against"),
                        against,
                        &format!("scenario {s} does not configure it"),
                    ));
                }
            }
            Measure::Error {
                quantity: quantity.expect("checked"),
                against,
            }
        }
        MeasureKind::Floquet => Measure::Floquet,
        MeasureKind::Group => Measure::Group {
            group: c.group.ok_or_else(|| {
                invalid(
                    f,
                    key("group"),
                    "(missing)",
                    &format!(
                        "measure = \"group\" needs a group: one of {}",
                        GroupName::VARIANTS.join(", ")
                    ),
                )
            })?,
        },
    };
    let test = test(f, &key, c.trend, c.tolerance, c.bound, scenarios.len())?;
    Ok(Claim {
        id: c.id,
        text: c.text,
        section: c.section,
        measure,
        test,
    })
}

/// A claim's test: its `trend` (with `tolerance`) or its `bound`, over `n_scenarios`; `key`
/// names a key of the claim.
fn test(
    f: &str,
    key: &dyn Fn(&str) -> String,
    trend: Option<Trend>,
    tolerance: Option<f64>,
    bound: Option<RawBound>,
    n_scenarios: usize,
) -> Result<Test, InputError> {
    Ok(match (trend, bound) {
        (Some(trend), None) => {
            if n_scenarios < 2 {
                return Err(invalid(
                    f,
                    key("trend"),
                    trend,
                    "a trend needs at least two scenarios",
                ));
            }
            let tolerance = match (trend, tolerance) {
                (Trend::Constant, None) => DEFAULT_TOLERANCE,
                (Trend::Constant, Some(t)) if t.is_finite() && t > 0.0 && t < 1.0 => t,
                (Trend::Constant, Some(t)) => {
                    return Err(invalid(
                        f,
                        key("tolerance"),
                        t,
                        "must be in (0, 1): the allowed spread over the largest value",
                    ));
                }
                (_, Some(t)) => {
                    return Err(invalid(
                        f,
                        key("tolerance"),
                        t,
                        "only trend = \"constant\" takes a tolerance",
                    ));
                }
                (_, None) => 0.0,
            };
            Test::Trend { trend, tolerance }
        }
        (None, Some(b)) => {
            if let Some(t) = tolerance {
                return Err(invalid(
                    f,
                    key("tolerance"),
                    t,
                    "only trend = \"constant\" takes a tolerance",
                ));
            }
            for (k, v) in [("min", b.min), ("max", b.max)] {
                if let Some(v) = v
                    && !v.is_finite()
                {
                    return Err(invalid(f, key(&format!("bound.{k}")), v, "must be finite"));
                }
            }
            match (b.min, b.max) {
                (None, None) => {
                    return Err(invalid(f, key("bound"), "{}", "needs min, max or both"));
                }
                (Some(lo), Some(hi)) if lo > hi => {
                    return Err(invalid(
                        f,
                        key("bound"),
                        format!("{{ min = {lo}, max = {hi} }}"),
                        "min must not exceed max",
                    ));
                }
                _ => {}
            }
            Test::Bound {
                min: b.min,
                max: b.max,
            }
        }
        (Some(_), Some(_)) => {
            return Err(invalid(
                f,
                key("trend"),
                "and bound",
                "a claim has a trend or a bound, not both",
            ));
        }
        (None, None) => {
            return Err(invalid(
                f,
                key("trend"),
                "(missing)",
                &format!(
                    "a claim needs a trend ({}) or a bound ({{ min, max }})",
                    Trend::VARIANTS.join(", ")
                ),
            ));
        }
    })
}
