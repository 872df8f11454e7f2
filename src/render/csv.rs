//! A trajectory as CSV: `t,theta,phi,theta_dot,phi_dot` (s, rad, rad, rad/s, rad/s) then the
//! solver's diagnostics (`tension` N, `energy_residual` J, `drift` m, `slack` 0/1, whichever it
//! provides). Numbers are written in ryu's shortest round-trip form
//! (`0.05`, `2.0914661524395018e-16`), so each parses back to the same f64.

use crate::model::State;
use crate::solvers::Trajectory;
use crate::spec::Quantity;

/// The CSV bytes of `trajectory`.
pub fn render(trajectory: &Trajectory) -> Vec<u8> {
    table(
        &trajectory.t,
        &trajectory.states,
        &trajectory.diagnostics.columns(),
    )
}

/// The CSV bytes of bare states at times `t` (an extrapolated trajectory has no diagnostics).
pub fn states(t: &[f64], states: &[State]) -> Vec<u8> {
    table(t, states, &[])
}

fn table(
    t: &[f64],
    states: &[State],
    columns: &[(&'static str, &'static str, Vec<f64>)],
) -> Vec<u8> {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    let mut header = vec!["t"];
    header.extend(Quantity::ALL.map(Quantity::name));
    header.extend(columns.iter().map(|c| c.0));
    w.write_record(&header)
        .expect("writing to memory cannot fail");
    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for (k, (t, x)) in t.iter().zip(states).enumerate() {
        row.clear();
        row.push(number(*t));
        row.extend(x.iter().map(|&v| number(v)));
        row.extend(columns.iter().map(|c| number(c.2[k])));
        w.write_record(&row).expect("writing to memory cannot fail");
    }
    w.into_inner().expect("flushing to memory cannot fail")
}

/// The shortest decimal that parses back to `v` exactly.
fn number(v: f64) -> String {
    ryu::Buffer::new().format(v).to_string()
}
