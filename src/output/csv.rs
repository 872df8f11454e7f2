//! A trajectory as CSV: `t,theta,phi,theta_dot,phi_dot` (s, rad, rad, rad/s, rad/s) then the
//! solver's diagnostic columns. Numbers are written in ryu's shortest round-trip form
//! (`0.05`, `2.0914661524395018e-16`), so each parses back to the same f64.

use crate::compare::QUANTITIES;
use crate::solvers::Trajectory;

/// The CSV bytes of `trajectory`.
pub fn render(trajectory: &Trajectory) -> Vec<u8> {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    let mut header = vec!["t"];
    header.extend(QUANTITIES);
    header.extend(trajectory.columns.iter().map(|c| c.name));
    w.write_record(&header)
        .expect("writing to memory cannot fail");
    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for (k, (t, x)) in trajectory.t.iter().zip(&trajectory.states).enumerate() {
        row.clear();
        row.push(number(*t));
        row.extend(x.iter().map(|&v| number(v)));
        row.extend(trajectory.columns.iter().map(|c| number(c.values[k])));
        w.write_record(&row).expect("writing to memory cannot fail");
    }
    w.into_inner().expect("flushing to memory cannot fail")
}

/// The shortest decimal that parses back to `v` exactly.
fn number(v: f64) -> String {
    ryu::Buffer::new().format(v).to_string()
}
