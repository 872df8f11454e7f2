//! `solidpend explain`: derived groups, mode frequencies, resonance distances and every
//! warning, without running anything.

use std::fmt::Write as _;

use solidpend::analysis::warnings;
use solidpend::scenario::{Initial, Scenario};

use super::Format;

pub(super) fn explain(sc: &Scenario, format: Format) -> String {
    let gr = &sc.groups;
    let p = &sc.params;
    let warnings = warnings::scenario_warnings(sc);
    if format == Format::Json {
        let v = solidpend::render::explain::value(sc);
        return serde_json::to_string_pretty(&v).expect("serializable") + "\n";
    }
    let mut s = String::new();
    let _ = writeln!(s, "{} ({})", sc.name, sc.source);
    if let Some(d) = &sc.description {
        let _ = writeln!(s, "  {d}");
    }
    let _ = writeln!(
        s,
        "inputs: g = {} m/s^2, l = {} m, h = {} m, m = {} kg, J = {} kg m^2, a = {} m, b = {} m, w = {} rad/s",
        p.g, p.l, p.h, p.m, p.j, p.a, p.b, p.omega
    );
    let _ = writeln!(
        s,
        "forcing period 2 pi/w = {:.6} s; {} samples every {} s",
        p.period(),
        sc.time.n_intervals + 1,
        sc.time.sample_s
    );
    let _ = writeln!(s, "groups:");
    let rows = [
        ("eps = h/l", gr.eps),
        ("delta = a/h", gr.delta),
        ("sigma = b/h", gr.sigma),
        ("mu = h^2/(h^2 + J/m)", gr.mu),
        ("gamma = l^2/(h^2 + J/m)", gr.gamma),
        ("omega_n^2 = g/(l w^2)", gr.omega_n2),
        ("Omega^2 = g h/((h^2 + J/m) w^2)", gr.big_omega2),
    ];
    for (k, v) in rows {
        let _ = writeln!(s, "  {k:<34} {v:.6e}");
    }
    let _ = writeln!(
        s,
        "modes (units of w): nu_slow = {:.6}, nu_fast = {:.6}",
        gr.nu_slow, gr.nu_fast
    );
    let _ = writeln!(
        s,
        "resonance distances: D1 = {:.6e}, D2 = {:.6e}, D3 = {:.6e}",
        gr.resonance[0], gr.resonance[1], gr.resonance[2]
    );
    let initial = match sc.initial {
        Initial::Periodic => "the exact periodic orbit (Newton shooting)".to_string(),
        Initial::Series { series } => format!("the {} series at t = 0", series.variant),
        Initial::Formula { formula } => format!("the state of {formula} at t = 0"),
        Initial::State { state } => format!("{state:?}"),
    };
    let _ = writeln!(s, "initial state: {initial}");
    let ids: Vec<_> = sc.solvers.iter().map(|s| s.id().as_str()).collect();
    let _ = writeln!(s, "solvers: {}", ids.join(", "));
    if warnings.is_empty() {
        let _ = writeln!(s, "warnings: none");
    } else {
        for w in &warnings {
            let _ = writeln!(s, "warning: {}", w.message);
        }
    }
    s
}
