//! Building a sweep's points: the base scenario's TOML with `[set]` applied, then each point's
//! axis values written into it (a dotted key as given; a group by rewriting the physical
//! parameters that define it, holding the base's other groups fixed), then validated as a
//! scenario. A point that breaks a rule is named by its index and coordinates.

use crate::error::InputError;
use crate::model::Groups;
use crate::scenario::{Scenario, SeriesRefusal};
use crate::spec::Body;

use super::spec::{Group, Sweep, Target};

/// One point of a sweep, built and validated.
#[derive(Clone, Debug)]
pub struct Point {
    /// 1-based, in axis order (the last axis varies fastest).
    pub index: usize,
    /// One value per axis.
    pub coords: Vec<f64>,
    pub scenario: Scenario,
    /// The series that do not exist here, and whether the initial state is one of them.
    pub refused: Vec<SeriesRefusal>,
}

impl Point {
    pub fn groups(&self) -> &Groups {
        &self.scenario.groups
    }
}

/// The base scenario with `[set]` applied: what every point starts from.
#[derive(Clone, Debug)]
pub struct Base {
    /// The TOML, without `[check]` and `[convergence]`.
    table: toml::Table,
    /// The base's groups, held fixed by group axes.
    groups: Groups,
}

/// Sets `key` (dotted) in `table` to `value`, creating tables on the way.
fn set_key(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts.pop().expect("split yields at least one part");
    let mut t = table;
    let mut path = String::new();
    for p in parts {
        path = if path.is_empty() {
            p.to_string()
        } else {
            format!("{path}.{p}")
        };
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(inner) => inner,
            other => return Err(format!("`{path}` is {}, not a table", other.type_str())),
        };
    }
    t.insert(last.to_string(), value);
    Ok(())
}

fn get_number(table: &toml::Table, key: &str) -> Option<f64> {
    let mut parts = key.split('.').peekable();
    let mut t = table;
    while let Some(p) = parts.next() {
        let v = t.get(p)?;
        if parts.peek().is_none() {
            return match v {
                toml::Value::Float(f) => Some(*f),
                toml::Value::Integer(i) => Some(*i as f64),
                _ => None,
            };
        }
        t = v.as_table()?;
    }
    None
}

impl Base {
    /// Reads the base scenario text, applies `[set]` and checks that the result is a valid
    /// scenario that configures every solver of the sweep; `file` is the sweep file, `label`
    /// names the base in messages.
    pub fn new(sweep: &Sweep, file: &str, text: &str, label: &str) -> Result<Base, InputError> {
        // Through the one TOML reader, whose messages quote a clipped excerpt of a line only.
        let mut table: toml::Table = crate::scenario::from_toml(text, label)?;
        table.remove("check");
        table.remove("convergence");
        for (key, value) in &sweep.set {
            set_key(&mut table, key, value.clone()).map_err(|rule| InputError::Invalid {
                file: file.to_string(),
                key: format!("set.\"{key}\""),
                value: value.to_string(),
                rule,
            })?;
        }
        // A file holds one run at one set of parameters: it cannot follow the points. Blamed on
        // the sweep's [set] when that is where it came from, else on the base.
        if let Some(name) = table
            .get("solvers")
            .and_then(|s| s.get("imported"))
            .and_then(toml::Value::as_table)
            .and_then(|t| t.keys().next())
        {
            let from_set = sweep.set.keys().find(|k| {
                *k == "solvers" || *k == "solvers.imported" || k.starts_with("solvers.imported.")
            });
            let (in_file, key) = match from_set {
                Some(k) => (file, format!("set.\"{k}\"")),
                None => (label, format!("solvers.imported.{name}")),
            };
            return Err(InputError::Invalid {
                file: in_file.to_string(),
                key,
                value: "(an imported trajectory)".into(),
                rule: format!(
                    "a sweep cannot use an imported trajectory: its file holds one run at one set \
                     of parameters, and the sweep {file} changes them at every point; sweep \
                     without [solvers.imported.{name}]"
                ),
            });
        }
        let source = format!("{label} with the sweep's [set]");
        let text = toml::to_string(&table).expect("a parsed table serializes");
        let scenario = Scenario::parse(&text, &source, Some(&sweep.name))?;
        for (i, id) in sweep.solvers.iter().enumerate() {
            if scenario.find_solver(*id).is_none() {
                return Err(InputError::Invalid {
                    file: file.to_string(),
                    key: format!("solvers[{i}]"),
                    value: format!("\"{id}\""),
                    rule: format!(
                        "the base scenario {label} does not configure it: add it to the base's \
                         [solvers] table, or to the sweep's [set]"
                    ),
                });
            }
        }
        if let Some(g) = sweep.groups().next()
            && matches!(scenario.body, Body::Shape(_))
        {
            return Err(InputError::Invalid {
                file: file.to_string(),
                key: "axis".into(),
                value: format!("\"{g}\""),
                rule: format!(
                    "a group axis rewrites body.mass, body.inertia and body.com_distance; the base \
                     {label} gives a [body.shape] instead"
                ),
            });
        }
        Ok(Base {
            table,
            groups: scenario.groups,
        })
    }

    /// Builds and validates point `index` (1-based).
    pub fn point(&self, sweep: &Sweep, file: &str, index: usize) -> Result<Point, InputError> {
        let indices = sweep.indices(index);
        let coords: Vec<f64> = sweep
            .axes
            .iter()
            .zip(&indices)
            .map(|(a, &i)| a.coords[i])
            .collect();
        let described: Vec<String> = sweep
            .axes
            .iter()
            .zip(&coords)
            .map(|(a, v)| format!("{} = {v}", a.name))
            .collect();
        let source = format!("{file}: point {index} ({})", described.join(", "));
        let mut table = self.table.clone();
        let mut groups = [
            (Group::Eps, self.groups.eps),
            (Group::Mu, self.groups.mu),
            (Group::Delta, self.groups.delta),
            (Group::Sigma, self.groups.sigma),
        ];
        let mut changed: Vec<Group> = Vec::new();
        for (axis, &i) in sweep.axes.iter().zip(&indices) {
            match &axis.target {
                Target::Keys(keys) => {
                    for key in keys {
                        set_key(&mut table, key, axis.values[i].clone()).map_err(|rule| {
                            InputError::Invalid {
                                file: source.clone(),
                                key: key.clone(),
                                value: axis.values[i].to_string(),
                                rule,
                            }
                        })?;
                    }
                }
                Target::Group(g) => {
                    for slot in groups.iter_mut().filter(|(h, _)| h == g) {
                        slot.1 = axis.coords[i];
                    }
                    changed.push(*g);
                }
            }
        }
        if !changed.is_empty() {
            apply_groups(&mut table, &groups, &changed, &source)?;
        }
        table.insert(
            "name".into(),
            toml::Value::String(format!("{}-{index}", sweep.name)),
        );
        let text = toml::to_string(&table).expect("a built table serializes");
        let (scenario, refused) = Scenario::parse_point(&text, &source, None)?;
        Ok(Point {
            index,
            coords,
            scenario,
            refused,
        })
    }
}

/// Rewrites the parameters behind the `changed` groups; `groups` holds every group's value at
/// this point (the axis's where it sweeps one, the base's elsewhere).
fn apply_groups(
    table: &mut toml::Table,
    groups: &[(Group, f64); 4],
    changed: &[Group],
    source: &str,
) -> Result<(), InputError> {
    let value = |g: Group| {
        groups
            .iter()
            .find(|(h, _)| *h == g)
            .map(|(_, v)| *v)
            .expect("every group has a value")
    };
    let need = |key: &str| {
        get_number(table, key).ok_or_else(|| InputError::Invalid {
            file: source.to_string(),
            key: key.to_string(),
            value: "(missing)".into(),
            rule: "a group axis needs it as a number".into(),
        })
    };
    let (l, m) = (need("string.length")?, need("body.mass")?);
    let mut h = need("body.com_distance")?;
    let mut writes: Vec<(&str, f64)> = Vec::new();
    let eps = changed.contains(&Group::Eps);
    if eps {
        h = value(Group::Eps) * l;
        writes.push(("body.com_distance", h));
    }
    if eps || changed.contains(&Group::Mu) {
        writes.push(("body.inertia", m * h * h * (1.0 / value(Group::Mu) - 1.0)));
    }
    if eps || changed.contains(&Group::Delta) {
        writes.push(("anchor.a", value(Group::Delta) * h));
    }
    if eps || changed.contains(&Group::Sigma) {
        writes.push(("anchor.b", value(Group::Sigma) * h));
    }
    for (key, v) in writes {
        set_key(table, key, toml::Value::Float(v)).map_err(|rule| InputError::Invalid {
            file: source.to_string(),
            key: key.to_string(),
            value: v.to_string(),
            rule,
        })?;
    }
    Ok(())
}
