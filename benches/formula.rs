//! The formula engine's cost (criterion): a first-harmonic model of about 30 expression nodes
//! evaluated per sample (theta 18, phi 9, the time-dependent let E 7; the lets A1, B1, P1, Q1
//! on the groups only are evaluated once, at bind), with both rates derived (the exact total
//! time derivatives through exmex's partials and the chain rule over the lets), at 10^6 times,
//! bound once. The target is under 0.5 s on one core for the 10^6 states (measured 0.18 s; with
//! exmex evaluating each expression and partial itself it was 0.69 s, which is why the engine
//! runs its own tape), and the one-off compile.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

use solidpend::formula::{Formula, Source};
use solidpend::scenario::Scenario;

fn benches(c: &mut Criterion) {
    let sc = Scenario::embedded_default();
    let lets: Vec<(String, String)> = [
        ("A1", "delta*eps/(omega_n^2 - 1)"),
        ("B1", "sigma*mu/(Omega^2 - 1)"),
        ("P1", "delta*(omega_n^2 - mu)/D1"),
        ("Q1", "sigma*gamma/D1"),
        ("E", "0.01*exp(-0.05*t)"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    let src = Source {
        key: "solvers.formula.first-harmonic",
        theta: "A1*sin(tau) + B1*cos(tau) + E*sin(nu_slow*tau + 0.3)",
        phi: "P1*sin(tau) + Q1*cos(tau)",
        theta_dot: None,
        phi_dot: None,
        lets: &lets,
    };
    let formula = Formula::compile(&src).unwrap();
    let mut bound = formula.bind(&sc.params);
    let mut group = c.benchmark_group("formula, first harmonic");
    group.sample_size(10);
    group.bench_function("10^6 states with derived rates", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for k in 0..1_000_000 {
                let s = bound.state(black_box(k as f64 * 1e-4)).unwrap();
                sum += s[0] + s[1] + s[2] + s[3];
            }
            black_box(sum)
        })
    });
    group.bench_function("compile", |b| {
        b.iter(|| Formula::compile(black_box(&src)).unwrap())
    });
    group.finish();
}

criterion_group!(formula, benches);
criterion_main!(formula);
