//! Cost benchmarks (criterion): one RK4 step of the exact equations (the brief's target is an
//! allocation-free step of about 0.1 us), one right-hand side of the paper's ODE, a whole
//! `rk4` and `reference` run of the default scenario, the Newton shooting for its orbit, and
//! 1000 engine steps (1 s at dt = 1e-3, 4 substeps) of `moderate.toml` for every string
//! formulation and precision: the engine's cost per step is the reported time / 1000; and the
//! time the report (Markdown, HTML, SVG) adds to a run.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

use solidpend::periodic;
use solidpend::scenario::Scenario;
use solidpend::solvers::system::{ExactSystem, OdeSystem, PaperSystem};
use solidpend::solvers::{self, Problem, rk4};
use solidpend::spec::{EngineConfig, Precision, SolverSpec, StringModel, TimeGrid};

fn benches(c: &mut Criterion) {
    let sc = Scenario::embedded_default();
    let p = sc.params;
    let exact = ExactSystem { params: &p };
    let paper = PaperSystem {
        params: &p,
        groups: &sc.groups,
    };
    let y = [0.01, -0.02, 0.003, -0.001, 0.0];
    c.bench_function("rk4 step, exact equations", |b| {
        b.iter(|| rk4::step(&exact, black_box(1.3), black_box(&y), 1e-3))
    });
    c.bench_function("rhs, paper ode", |b| {
        b.iter(|| paper.rhs(black_box(1.3), black_box(&y)))
    });
    let orbit = periodic::find(&p, &sc.groups).unwrap();
    let problem = Problem {
        params: &p,
        groups: &sc.groups,
        body: &sc.body,
        initial: orbit.initial,
        grid: sc.time,
    };
    let mut group = c.benchmark_group("paper-h200, 90 s");
    group.sample_size(20);
    for spec in &sc.solvers {
        group.bench_function(spec.id().as_str(), |b| {
            b.iter(|| solvers::run(spec, &problem).unwrap())
        });
    }
    group.bench_function("periodic orbit", |b| {
        b.iter(|| periodic::find(&p, &sc.groups).unwrap())
    });
    group.finish();

    let moderate = Scenario::parse(
        include_str!("../scenarios/moderate.toml"),
        "moderate.toml",
        Some("moderate"),
    )
    .unwrap();
    let problem = Problem {
        params: &moderate.params,
        groups: &moderate.groups,
        body: &moderate.body,
        initial: [0.05, 0.05, 0.0, 0.0],
        grid: TimeGrid {
            sample_s: 0.05,
            n_intervals: 20,
        },
    };
    // What the report adds to a run: rendering report.md, report.html and the SVG figures of
    // the default scenario with every solver (nine trajectories of 1801 samples).
    let prepared = solidpend::analysis::prepare(Scenario::embedded_default(), None).unwrap();
    let outcome =
        solidpend::analysis::execute(prepared, &|_| {}, &solidpend::analysis::Nowhere).unwrap();
    let mut group = c.benchmark_group("report");
    group.sample_size(10);
    group.bench_function("render paper-h200, all solvers", |b| {
        b.iter(|| solidpend::render::report::render(&outcome, &[]))
    });
    group.finish();

    let mut group = c.benchmark_group("engine, 1000 steps");
    group.sample_size(20);
    for string in [
        StringModel::Distance,
        StringModel::Rope,
        StringModel::Multibody,
    ] {
        for precision in [Precision::F64, Precision::F32] {
            let spec = SolverSpec::Engine(EngineConfig {
                dt_s: 1e-3,
                substeps: 4,
                string,
                precision,
            });
            group.bench_function(format!("{string:?} {precision:?}"), |b| {
                b.iter(|| solvers::run(&spec, &problem).unwrap())
            });
        }
    }
    group.finish();
}

criterion_group!(solver_benches, benches);
criterion_main!(solver_benches);
