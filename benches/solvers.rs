//! Cost benchmarks (criterion): one RK4 step of the exact equations (the brief's target is an
//! allocation-free step of about 0.1 us), one right-hand side of the paper's ODE, a whole
//! `rk4` and `reference` run of the default scenario, the Newton shooting for its orbit, and
//! 1000 engine steps (1 s at dt = 1e-3, 4 substeps) of `moderate.toml` for every string
//! formulation and precision: the engine's cost per step is the reported time / 1000; and the
//! time the report (Markdown, HTML, SVG) adds to a run.
//!
//! The reference is timed as the product runs it (`analysis::ReferenceRun::run`, as `sweep`
//! calls it and, with its samples written as CSV, as `run` does), and broken down: DOP853 on
//! the state alone, with the work integral (`ExactSystem`), then the per-sample diagnostics,
//! the fold and the CSV writer, each added in turn.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

use solidpend::analysis::ReferenceRun;
use solidpend::model::{Params, equations};
use solidpend::periodic;
use solidpend::render::csv::Csv;
use solidpend::scenario::Scenario;
use solidpend::solvers::system::{ExactSystem, OdeSystem, PaperSystem};
use solidpend::solvers::{self, Problem, Sample, Samples, dop853, rk4};
use solidpend::spec::{EngineConfig, Precision, SolverSpec, StringModel, TimeGrid};

/// The exact equations on the state alone, no work integral (what scipy integrates).
struct StateOnly<'a>(&'a Params);

impl OdeSystem<4> for StateOnly<'_> {
    fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let [a, b] = equations::accelerations(self.0, t, y);
        [y[2], y[3], a, b]
    }
}

/// A sink that keeps nothing.
struct Discard;

impl Samples for Discard {
    fn push(&mut self, s: &Sample) {
        black_box(s);
    }
}

/// The reference's integration alone: `system` from `y0` across `problem`'s grid.
fn integrate<S: OdeSystem<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    problem: &Problem,
    tol: solidpend::spec::Tolerances,
) {
    let grid = problem.grid;
    let times = (0..grid.n_samples()).map(|k| grid.time(k));
    let cost = dop853::solve_each(
        system,
        0.0,
        y0,
        times,
        grid.duration_s(),
        tol,
        1 << 20,
        |_, y| {
            black_box(y);
        },
    );
    black_box(cost.unwrap());
}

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
        match spec {
            // As `run` and `sweep` run it (see the breakdown below).
            SolverSpec::Reference(_) => group.bench_function("reference", |b| {
                b.iter(|| ReferenceRun::run(spec, &problem, None).unwrap())
            }),
            _ => group.bench_function(spec.id().as_str(), |b| {
                b.iter(|| solvers::run(spec, &problem).unwrap())
            }),
        };
    }
    group.bench_function("periodic orbit", |b| {
        b.iter(|| periodic::find(&p, &sc.groups).unwrap())
    });
    group.finish();

    // Where the reference's time goes, each line adding one piece of what `run` does.
    let reference = sc.solvers[0].clone();
    let SolverSpec::Reference(tol) = reference else {
        unreachable!("the reference comes first")
    };
    let x0 = problem.initial;
    let y0 = [x0[0], x0[1], x0[2], x0[3], 0.0];
    let csv = std::env::temp_dir().join(format!("solidpend-bench-{}.csv", std::process::id()));
    let mut group = c.benchmark_group("reference breakdown, paper-h200");
    group.sample_size(20);
    group.bench_function("1 dop853, state only", |b| {
        b.iter(|| integrate(&StateOnly(&p), x0, &problem, tol))
    });
    group.bench_function("2 + work integral, ExactSystem", |b| {
        b.iter(|| integrate(&exact, y0, &problem, tol))
    });
    group.bench_function("3 + per-sample diagnostics", |b| {
        b.iter(|| solvers::stream(&reference, &problem, &mut Discard).unwrap())
    });
    group.bench_function("4 + fold: as sweep runs it", |b| {
        b.iter(|| ReferenceRun::run(&reference, &problem, None).unwrap())
    });
    // The file is created outside the timing, as `run` opens its CSVs before the solve.
    group.bench_function("5 + CSV: as run runs it", |b| {
        b.iter_batched(
            || std::fs::File::create(&csv).unwrap(),
            |file| {
                let out = Csv::new(std::io::BufWriter::with_capacity(1 << 16, file));
                ReferenceRun::run(&reference, &problem, Some(Box::new(out))).unwrap()
            },
            criterion::BatchSize::PerIteration,
        )
    });
    group.finish();
    std::fs::remove_file(&csv).ok();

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
            let spec = SolverSpec::Engine(EngineConfig::rapier(string, precision, 1e-3, 4));
            group.bench_function(format!("{string:?} {precision:?}"), |b| {
                b.iter(|| solvers::run(&spec, &problem).unwrap())
            });
        }
    }
    group.finish();
}

criterion_group!(solver_benches, benches);
criterion_main!(solver_benches);
