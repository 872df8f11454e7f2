//! The plots of a convergence study: `convergence.svg` (error against dt, log-log) and
//! `work-precision.svg` (error against wall time for rk4 and every engine formulation).

use super::report::plot::{Curve, Panel, svg};
use super::style;
use crate::analysis::convergence::Level;
use crate::convergence::Study;
use crate::spec::SolverId;

/// convergence.svg (error against dt) and work-precision.svg (error against wall time).
pub fn figures(study: &Study) -> Vec<(String, Vec<u8>)> {
    let curve = |id: SolverId, levels: &[Level], x: fn(&Level) -> f64| Curve {
        name: id.to_string(),
        style: style::of(id),
        points: levels.iter().map(|l| (x(l), l.error)).collect(),
    };
    let mut conv = Panel::new(
        &format!("{}: error against dt", study.solver),
        "dt [s]",
        "max angle error [rad]",
        vec![curve(study.solver, &study.convergence.levels, |l| l.dt_s)],
    );
    conv.log_x = true;
    conv.log_y = true;
    let mut work = Panel::new(
        "work-precision",
        "wall time [s]",
        "max angle error [rad]",
        study
            .work
            .iter()
            .map(|(id, c)| curve(*id, &c.levels, |l| l.wall_s.max(1e-7)))
            .collect(),
    );
    work.log_x = true;
    work.log_y = true;
    vec![
        (
            "convergence.svg".into(),
            svg(&[conv], 1, (700, 500)).into_bytes(),
        ),
        (
            "work-precision.svg".into(),
            svg(&[work], 1, (700, 500)).into_bytes(),
        ),
    ]
}
