//! A trajectory in memory ([`super::from_arrays`]) read into the same [`Table`] a file's rows
//! make: the columns' lengths, every value and the times checked as `read` checks a file's,
//! converted the same way, and hashed (the columns' little-endian bytes).

use sha2::{Digest, Sha256};

use super::read::{Table, units};
use super::{Angles, ImportError, TimeVar};

/// The table of a trajectory in memory ([`super::from_arrays`]): the columns' lengths, every
/// value and the times checked as a file's rows are, converted the same way, hashed.
pub(super) fn read(
    a: &super::Arrays,
    shown: &str,
    time: TimeVar,
    angles: Angles,
    omega: f64,
) -> Result<Table, ImportError> {
    let err = |message: String| ImportError {
        file: shown.to_string(),
        line: None,
        column: None,
        message,
    };
    let time_name = match time {
        TimeVar::T => "t",
        TimeVar::Tau => "tau",
    };
    let mut columns: Vec<(&str, &[f64])> =
        vec![(time_name, a.time), ("theta", a.theta), ("phi", a.phi)];
    if let Some([td, pd]) = a.rates {
        columns.extend([("theta_dot", td), ("phi_dot", pd)]);
    }
    let n = a.time.len();
    if let Some((name, c)) = columns.iter().find(|(_, c)| c.len() != n) {
        return Err(err(format!(
            "`{name}` has {} values but `{time_name}` has {n}: every column needs one value a \
             sample",
            c.len()
        )));
    }
    let (angle, time_div, rate_mul) = units(time, angles, omega).map_err(err)?;
    let mut hasher = Sha256::new();
    for (name, c) in &columns {
        if let Some(k) = c.iter().position(|v| !v.is_finite()) {
            return Err(err(format!(
                "`{name}[{k}]` = {} is not a finite number",
                c[k]
            )));
        }
        for v in c.iter() {
            hasher.update(v.to_le_bytes());
        }
    }
    let t: Vec<f64> = a.time.iter().map(|v| v / time_div).collect();
    if let Some(k) = (1..n).find(|&k| t[k] <= t[k - 1]) {
        return Err(err(format!(
            "`{time_name}[{k}]` = {} does not follow `{time_name}[{}]` = {}: times must \
             increase strictly",
            a.time[k],
            k - 1,
            a.time[k - 1]
        )));
    }
    let scaled = |c: &[f64], by: f64| c.iter().map(|v| v * by).collect::<Vec<f64>>();
    Ok(Table {
        t,
        theta: scaled(a.theta, angle),
        phi: scaled(a.phi, angle),
        rates: a
            .rates
            .map(|[td, pd]| [scaled(td, rate_mul), scaled(pd, rate_mul)]),
        sha256: format!("{:x}", hasher.finalize()),
        bytes: 8 * (n * columns.len()) as u64,
        lines: None,
    })
}
