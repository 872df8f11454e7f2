//! Sweep files: the TOML that names a base scenario, the solvers to compare, the metric and one
//! to three axes (documented key by key in `docs/sweeps.md`), parsed with unknown keys refused
//! and validated into a [`Sweep`] whose axes hold their resolved values. Every rejection names
//! the file, the key, the value and the rule.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::spec::{Metric, SolverId};

/// At most this many axes: one gives curves, two a map, three a row of maps.
pub const MAX_AXES: usize = 3;
/// At most this many points in one sweep (a row each per solver in points.csv).
pub const MAX_POINTS: usize = 1_000_000;
/// At most this many values on one axis.
pub const MAX_AXIS_POINTS: usize = 10_000;

/// A group axis: one of the paper's dimensionless groups, set by rewriting the physical
/// parameters that define it (`docs/sweeps.md` gives the rule).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, strum::Display)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Group {
    /// eps = h / l: sets h = eps l, and with it J, a and b at the other groups.
    Eps,
    /// mu = h^2 / (h^2 + J/m): sets J = m h^2 (1/mu - 1).
    Mu,
    /// delta = a / h: sets a = delta h.
    Delta,
    /// sigma = b / h: sets b = sigma h.
    Sigma,
}

impl Group {
    pub const ALL: [Group; 4] = [Group::Eps, Group::Mu, Group::Delta, Group::Sigma];

    /// The scenario keys this group rewrites: an axis or `[set]` key among them conflicts.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            Group::Eps => &["body.com_distance", "body.inertia", "anchor.a", "anchor.b"],
            Group::Mu => &["body.inertia"],
            Group::Delta => &["anchor.a"],
            Group::Sigma => &["anchor.b"],
        }
    }
}

/// What an axis sets.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Target {
    /// One or more dotted scenario keys, all set to the axis value.
    Keys(Vec<String>),
    Group(Group),
}

/// One validated axis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Axis {
    /// The column and label: the key, or `name` when given.
    pub name: String,
    pub target: Target,
    /// The values as TOML writes them into the scenario (an integer stays an integer).
    #[serde(skip)]
    pub values: Vec<toml::Value>,
    /// The same values as numbers, for the coordinates and the figures.
    #[serde(rename = "values")]
    pub coords: Vec<f64>,
    /// Drawn on decades: given by `log`, or positive values spanning at least a decade.
    pub log: bool,
}

/// A validated sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sweep {
    pub name: String,
    pub description: Option<String>,
    /// `base` as written in the sweep file.
    pub base: String,
    /// The compared solvers, in registry order (the reference runs at every point too).
    pub solvers: Vec<SolverId>,
    pub metric: Metric,
    pub axes: Vec<Axis>,
    /// `[set]`: dotted key -> value, applied to the base before the axes.
    #[serde(skip)]
    pub set: BTreeMap<String, toml::Value>,
}

impl Sweep {
    /// How many points the axes' product holds.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.coords.len()).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The axis indices of point `index` (1-based), the last axis varying fastest.
    pub fn indices(&self, index: usize) -> Vec<usize> {
        let mut rest = index - 1;
        let mut out = vec![0; self.axes.len()];
        for (slot, axis) in out.iter_mut().zip(&self.axes).rev() {
            *slot = rest % axis.coords.len();
            rest /= axis.coords.len();
        }
        out
    }

    /// The 1-based index of the point at axis indices `indices` (the inverse of
    /// [`Sweep::indices`]).
    pub fn point_of(&self, indices: &[usize]) -> usize {
        1 + self
            .axes
            .iter()
            .zip(indices)
            .fold(0, |acc, (a, &i)| acc * a.coords.len() + i)
    }

    /// Every solver with a row at each point: the reference, then the compared ones.
    pub fn row_solvers(&self) -> Vec<SolverId> {
        std::iter::once(SolverId::Reference)
            .chain(self.solvers.iter().copied())
            .collect()
    }

    /// The group axes.
    pub fn groups(&self) -> impl Iterator<Item = Group> + '_ {
        self.axes.iter().filter_map(|a| match a.target {
            Target::Group(g) => Some(g),
            Target::Keys(_) => None,
        })
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSweep {
    name: Option<String>,
    description: Option<String>,
    pub base: String,
    solvers: Vec<SolverId>,
    metric: Option<Metric>,
    axis: Vec<RawAxis>,
    set: Option<toml::Table>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxis {
    key: OneOrMany,
    name: Option<String>,
    values: Option<Vec<toml::Value>>,
    lin: Option<RawRange>,
    log: Option<RawRange>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRange {
    from: f64,
    to: f64,
    points: i64,
}

/// Parses sweep text; `file` names it in messages.
pub(super) fn parse(text: &str, file: &str) -> Result<RawSweep, InputError> {
    crate::scenario::from_toml(text, file)
}

fn invalid(file: &str, key: &str, value: impl std::fmt::Display, rule: &str) -> InputError {
    InputError::Invalid {
        file: file.to_string(),
        key: key.to_string(),
        value: value.to_string(),
        rule: rule.to_string(),
    }
}

/// Validates everything a sweep file says by itself (the base scenario is checked by the
/// caller, point by point).
pub(super) fn validate(raw: RawSweep, file: &str, stem: Option<&str>) -> Result<Sweep, InputError> {
    let name = match (raw.name, stem) {
        (Some(n), _) => n,
        (None, Some(s)) => s.to_string(),
        (None, None) => String::new(),
    };
    if name.len() > crate::scenario::MAX_NAME {
        return Err(invalid(
            file,
            "name",
            format!("{} characters", name.len()),
            &format!(
                "must be at most {} characters (it names the output folder)",
                crate::scenario::MAX_NAME
            ),
        ));
    }
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return Err(invalid(
            file,
            "name",
            format!("{name:?}"),
            "must match [A-Za-z0-9_-]+ (it names the output folder)",
        ));
    }
    if raw.solvers.is_empty() {
        return Err(invalid(
            file,
            "solvers",
            "[]",
            "must name at least one solver",
        ));
    }
    let mut solvers = Vec::new();
    for (i, id) in raw.solvers.iter().enumerate() {
        let key = format!("solvers[{i}]");
        if *id == SolverId::Reference {
            return Err(invalid(
                file,
                &key,
                "\"reference\"",
                "the reference runs at every point and is what the others are measured against; \
                 list only the compared solvers",
            ));
        }
        if solvers.contains(id) {
            return Err(invalid(file, &key, format!("\"{id}\""), "is listed twice"));
        }
        solvers.push(*id);
    }
    solvers.sort();
    if raw.axis.is_empty() || raw.axis.len() > MAX_AXES {
        return Err(invalid(
            file,
            "axis",
            format!("{} axes", raw.axis.len()),
            &format!("a sweep has 1 to {MAX_AXES} [[axis]] tables"),
        ));
    }
    let axes = raw
        .axis
        .into_iter()
        .enumerate()
        .map(|(i, a)| axis(file, i, a))
        .collect::<Result<Vec<_>, _>>()?;
    names(file, &axes)?;
    let set: BTreeMap<String, toml::Value> = raw.set.unwrap_or_default().into_iter().collect();
    conflicts(file, &axes, &set)?;
    let points = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.coords.len()))
        .filter(|&n| n <= MAX_POINTS);
    if points.is_none() {
        let sizes: Vec<String> = axes.iter().map(|a| a.coords.len().to_string()).collect();
        return Err(invalid(
            file,
            "axis",
            sizes.join(" x "),
            &format!("the axes' product must hold at most {MAX_POINTS} points"),
        ));
    }
    Ok(Sweep {
        name,
        description: raw.description,
        base: raw.base,
        solvers,
        metric: raw.metric.unwrap_or(Metric::Relative),
        axes,
        set,
    })
}

/// Keys a sweep may not set: the point's name is the sweep's, and `[check]` and
/// `[convergence]` belong to a single scenario (a point drops them).
const RESERVED: [&str; 3] = ["name", "check", "convergence"];

fn key_rule(key: &str) -> Option<&'static str> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Some(
            "must be a dotted scenario key such as `string.length` or a group (eps, mu, delta, sigma)",
        );
    }
    if RESERVED.contains(&parts[0]) {
        return Some(
            "cannot be set by a sweep: a point takes its name from the sweep and drops [check] and [convergence]",
        );
    }
    None
}

fn axis(file: &str, i: usize, raw: RawAxis) -> Result<Axis, InputError> {
    let at = |k: &str| format!("axis[{i}].{k}");
    let keys = match raw.key {
        OneOrMany::One(k) => vec![k],
        OneOrMany::Many(ks) => ks,
    };
    if keys.is_empty() {
        return Err(invalid(
            file,
            &at("key"),
            "[]",
            "must name a key or a group",
        ));
    }
    let group: Option<Group> = keys
        .first()
        .and_then(|k| Group::ALL.into_iter().find(|g| g.to_string() == k.as_str()));
    let target = match group {
        Some(g) if keys.len() == 1 => Target::Group(g),
        Some(g) => {
            return Err(invalid(
                file,
                &at("key"),
                format!("{keys:?}"),
                &format!("the group `{g}` sets several parameters itself; give it alone"),
            ));
        }
        None => {
            for (j, k) in keys.iter().enumerate() {
                let key = if keys.len() == 1 {
                    at("key")
                } else {
                    format!("axis[{i}].key[{j}]")
                };
                if let Some(rule) = key_rule(k) {
                    return Err(invalid(file, &key, format!("{k:?}"), rule));
                }
                if Group::ALL.iter().any(|g| g.to_string() == k.as_str()) {
                    return Err(invalid(
                        file,
                        &key,
                        format!("{k:?}"),
                        "a group sets several parameters itself; give it alone",
                    ));
                }
                if keys[..j].contains(k) {
                    return Err(invalid(file, &key, format!("{k:?}"), "is listed twice"));
                }
            }
            Target::Keys(keys.clone())
        }
    };
    let name = match (raw.name, keys.len()) {
        (Some(n), _) => n,
        (None, 1) => keys[0].clone(),
        (None, _) => {
            return Err(invalid(
                file,
                &at("name"),
                "(missing)",
                "is required when `key` lists several keys: it names the axis's column",
            ));
        }
    };
    let given = [raw.values.is_some(), raw.lin.is_some(), raw.log.is_some()];
    if given.iter().filter(|&&g| g).count() != 1 {
        return Err(invalid(
            file,
            &format!("axis[{i}]"),
            format!("axis `{name}`"),
            "give exactly one of `values`, `lin = {{ from, to, points }}` or `log = {{ from, to, points }}`",
        ));
    }
    let (values, log) = if let Some(values) = raw.values {
        if values.is_empty() {
            return Err(invalid(
                file,
                &at("values"),
                "[]",
                "must hold at least one value",
            ));
        }
        for (j, v) in values.iter().enumerate() {
            let finite = match v {
                toml::Value::Integer(_) => true,
                toml::Value::Float(f) => f.is_finite(),
                _ => false,
            };
            if !finite {
                return Err(invalid(
                    file,
                    &format!("axis[{i}].values[{j}]"),
                    v,
                    "must be a finite number",
                ));
            }
            if values[..j].contains(v) {
                return Err(invalid(
                    file,
                    &format!("axis[{i}].values[{j}]"),
                    v,
                    "is listed twice",
                ));
            }
        }
        // Drawn on decades when positive and spanning at least a factor of 10.
        let coords: Vec<f64> = values.iter().map(number).collect();
        let (lo, hi) = coords
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(l, h), &v| (l.min(v), h.max(v)));
        (values, coords.iter().all(|&v| v > 0.0) && hi >= 10.0 * lo)
    } else if let Some(r) = raw.lin {
        (range(file, &at("lin"), &r, false)?, false)
    } else {
        let r = raw.log.expect("one of the three is given");
        (range(file, &at("log"), &r, true)?, true)
    };
    if values.len() > MAX_AXIS_POINTS {
        return Err(invalid(
            file,
            &at("points"),
            values.len(),
            &format!("an axis holds at most {MAX_AXIS_POINTS} values"),
        ));
    }
    let coords: Vec<f64> = values.iter().map(number).collect();
    if let Target::Group(g) = target {
        let (ok, rule): (fn(f64) -> bool, &str) = match g {
            Group::Eps => (|v| v > 0.0, "eps = h/l must be > 0"),
            Group::Mu => (
                |v| v > 0.0 && v < 1.0,
                "mu = h^2/(h^2 + J/m) lies in (0, 1): 1 would be a point mass, J = 0",
            ),
            Group::Delta | Group::Sigma => (|v| v >= 0.0, "a forcing amplitude must be >= 0"),
        };
        if let Some(j) = coords.iter().position(|&v| !ok(v)) {
            return Err(invalid(
                file,
                &format!("axis[{i}].values[{j}]"),
                coords[j],
                rule,
            ));
        }
    }
    Ok(Axis {
        name,
        target,
        values,
        coords,
        log,
    })
}

fn number(v: &toml::Value) -> f64 {
    match v {
        toml::Value::Integer(i) => *i as f64,
        toml::Value::Float(f) => *f,
        _ => f64::NAN,
    }
}

fn range(file: &str, key: &str, r: &RawRange, log: bool) -> Result<Vec<toml::Value>, InputError> {
    if !(r.from.is_finite() && r.to.is_finite()) {
        return Err(invalid(
            file,
            key,
            format!("{{ from = {}, to = {} }}", r.from, r.to),
            "from and to must be finite",
        ));
    }
    if r.from == r.to {
        return Err(invalid(
            file,
            &format!("{key}.to"),
            r.to,
            "must differ from `from` (a single value is `values = [..]`)",
        ));
    }
    if log && (r.from <= 0.0 || r.to <= 0.0) {
        return Err(invalid(
            file,
            key,
            format!("{{ from = {}, to = {} }}", r.from, r.to),
            "a log axis needs from > 0 and to > 0",
        ));
    }
    if !(2..=MAX_AXIS_POINTS as i64).contains(&r.points) {
        return Err(invalid(
            file,
            &format!("{key}.points"),
            r.points,
            &format!("must be a whole number from 2 to {MAX_AXIS_POINTS}"),
        ));
    }
    let n = r.points as usize;
    Ok((0..n)
        .map(|k| {
            let f = k as f64 / (n - 1) as f64;
            // The end points exactly as written; between them, evenly on the scale.
            let v = if k == 0 {
                r.from
            } else if k == n - 1 {
                r.to
            } else if log {
                (r.from.ln() + f * (r.to.ln() - r.from.ln())).exp()
            } else {
                r.from + f * (r.to - r.from)
            };
            toml::Value::Float(v)
        })
        .collect())
}

/// Each axis's name is its own column of points.csv: it may not be another column's, a derived
/// group's (unless the axis sweeps that group, whose column it then is) or a fixed one's,
/// which would write two columns of one name, or fill a group's column with another key's
/// values and fit slopes "in" a group that never varied.
fn names(file: &str, axes: &[Axis]) -> Result<(), InputError> {
    // What points.csv writes besides the axes: its header when no axis takes a column.
    let unnamed = Sweep {
        name: String::new(),
        description: None,
        base: String::new(),
        solvers: Vec::new(),
        metric: Metric::Relative,
        axes: Vec::new(),
        set: BTreeMap::new(),
    };
    let others = super::rows::header(&unnamed);
    let groups = super::rows::GROUP_COLUMNS;
    for (i, a) in axes.iter().enumerate() {
        let key = format!("axis[{i}].name");
        let value = format!(
            "\"{}\"",
            crate::scenario::excerpt(&a.name, crate::scenario::EXCERPT_CHARS)
        );
        let refuse = |rule: String| Err(invalid(file, &key, &value, &rule));
        if a.name.is_empty() {
            return refuse("must not be empty: it names the axis's column in points.csv".into());
        }
        let its_group = matches!(a.target, Target::Group(g) if g.to_string() == a.name);
        if groups.contains(&a.name.as_str()) && !its_group {
            return refuse(format!(
                "is the name of the derived group `{}`, a column of points.csv for every point; \
                 only an axis sweeping that group may take it (derived groups: {})",
                a.name,
                groups.join(", ")
            ));
        }
        if !groups.contains(&a.name.as_str()) && others.contains(&a.name) {
            let fixed: Vec<&str> = others
                .iter()
                .map(String::as_str)
                .filter(|c| !groups.contains(c))
                .collect();
            return refuse(format!(
                "is a fixed column of points.csv ({}); give the axis another name",
                fixed.join(", ")
            ));
        }
        if let Some(j) = axes[..i].iter().position(|b| b.name == a.name) {
            return refuse(format!(
                "axis[{j}] has this name too; each axis needs its own column"
            ));
        }
    }
    Ok(())
}

/// A key set twice (by two axes, or by an axis and `[set]`), or a key a group axis rewrites.
fn conflicts(
    file: &str,
    axes: &[Axis],
    set: &BTreeMap<String, toml::Value>,
) -> Result<(), InputError> {
    for key in set.keys() {
        if let Some(rule) = key_rule(key) {
            return Err(invalid(file, &format!("set.\"{key}\""), "", rule));
        }
        if Group::ALL.iter().any(|g| g.to_string() == key.as_str()) {
            return Err(invalid(
                file,
                &format!("set.\"{key}\""),
                "",
                "a group cannot be set in [set]: set the physical parameters, or make it an axis",
            ));
        }
    }
    // (key, who sets it, whether a group axis may set it too): group axes combine among
    // themselves by the group rule, and `[set]` applies to the base before the base's groups
    // are read, so neither conflicts with a group axis; a dotted axis key conflicts with any.
    let mut owners: Vec<(String, String, bool)> = set
        .keys()
        .map(|k| (k.clone(), "[set]".to_string(), true))
        .collect();
    for (i, a) in axes.iter().enumerate() {
        let (keys, is_group): (Vec<String>, bool) = match &a.target {
            Target::Keys(ks) => (ks.clone(), false),
            Target::Group(g) => (g.keys().iter().map(|k| k.to_string()).collect(), true),
        };
        let who = format!("axis[{i}] (`{}`)", a.name);
        if let Target::Group(g) = a.target
            && let Some(j) = axes[..i].iter().position(|b| b.target == Target::Group(g))
        {
            return Err(invalid(
                file,
                &format!("axis[{i}].key"),
                format!("\"{g}\""),
                &format!("axis[{j}] already sweeps `{g}`"),
            ));
        }
        for k in keys {
            if let Some((_, other, _)) = owners
                .iter()
                .find(|(o, _, combines)| *o == k && !(is_group && *combines))
            {
                let how = match a.target {
                    Target::Group(g) => {
                        format!("the group `{g}` sets `{k}`, which {other} sets too")
                    }
                    Target::Keys(_) => format!("`{k}` is already set by {other}"),
                };
                return Err(invalid(
                    file,
                    &format!("axis[{i}].key"),
                    format!("{:?}", a.name),
                    &how,
                ));
            }
            owners.push((k, who.clone(), is_group));
        }
    }
    Ok(())
}
