//! The default run on a worker pool (criterion): every solver of the embedded paper-h200
//! scenario with its convergence study, analysed (no files written), on 1 and on 2 workers.
//! The target on a 2-core machine: the 2-worker time at most 0.6 of the 1-worker time. The
//! results are identical either way (a test compares the written bytes).

use criterion::{Criterion, criterion_group, criterion_main};

use solidpend::analysis;
use solidpend::scenario::Scenario;

fn benches(c: &mut Criterion) {
    let prepared = analysis::prepare(Scenario::embedded_default(), None).unwrap();
    let mut group = c.benchmark_group("default run");
    group.sample_size(10);
    for jobs in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs)
            .build()
            .unwrap();
        group.bench_function(format!("{jobs} worker(s)"), |b| {
            b.iter(|| {
                pool.install(|| analysis::execute(prepared.clone(), &|_| {}, &analysis::Nowhere))
                    .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(run_jobs, benches);
criterion_main!(run_jobs);
