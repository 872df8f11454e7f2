//! The engine adapters' unit tests share these: `moderate.toml`'s and `paper-h200.toml`'s
//! parameters, the cases the rate estimators are measured on, and the max error of an engine
//! run against the reference on them. (The integration tests load the scenario files instead;
//! these tests sit inside the crate, below the scenario layer.)

use crate::model::{Groups, Params, State};
use crate::solvers::{Problem, Trajectory};
use crate::spec::{Body, SolverSpec, TimeGrid, Tolerances};

/// `moderate.toml`'s parameters.
pub const MODERATE: Params = Params {
    g: 9.81,
    l: 1.0,
    h: 2.0,
    m: 2.0,
    j: 0.5,
    a: 0.1,
    b: 0.08,
    omega: 2.0,
};

/// `paper-h200.toml`'s parameters: a uniform rod of length 2h hung from its end, J = m h^2/3.
pub const PAPER_H200: Params = Params {
    g: 9.81,
    l: 1.0,
    h: 200.0,
    m: 10.0,
    j: 10.0 * 200.0 * 200.0 / 3.0,
    a: 0.5,
    b: 0.4,
    omega: 0.7004,
};

/// (name, params, initial state, duration in s): paper-h200 on its periodic orbit for 90 s and
/// moderate from theta = phi = 0.05 for 60 s.
pub fn rate_cases() -> Vec<(&'static str, Params, State, f64)> {
    let w = PAPER_H200.omega;
    // paper-h200's periodic orbit at t = 0 (docs/model.md, d/dtau times w).
    let orbit = [0.0, 0.0, 4.6451300e-3 * w, -2.0466479e-3 * w];
    vec![
        ("paper-h200", PAPER_H200, orbit, 90.0),
        ("moderate", MODERATE, [0.05, 0.05, 0.0, 0.0], 60.0),
    ]
}

/// max |engine - reference| over `seconds` sampled every 0.05 s, per quantity [theta, phi,
/// theta_dot, phi_dot], with the engine run by `engine` into the trajectory it is given.
pub fn max_errors(
    p: &Params,
    x0: State,
    seconds: f64,
    engine: impl FnOnce(&Problem, &mut Trajectory),
) -> [f64; 4] {
    let groups = Groups::new(p);
    let problem = Problem {
        params: p,
        groups: &groups,
        body: &Body::MassProperties,
        initial: x0,
        grid: TimeGrid {
            sample_s: 0.05,
            n_intervals: (seconds / 0.05).round() as usize,
        },
    };
    let tol = Tolerances {
        rtol: 1e-12,
        atol: 1e-14,
    };
    let reference = crate::solvers::run(&SolverSpec::Reference(tol), &problem).unwrap();
    let mut run = Trajectory::default();
    engine(&problem, &mut run);
    std::array::from_fn(|q| {
        run.states
            .iter()
            .zip(&reference.states)
            .fold(0.0_f64, |m, (a, b)| m.max((a[q] - b[q]).abs()))
    })
}
