//! Sweep throughput (criterion): the same 64-point sweep (rk4 and the reference on
//! `moderate.toml` over 64 values of anchor.a, 20 s each, about 5 ms a point) on 1 and on 2
//! workers. The speed-up is the ratio of the two reported times; the target on a 2-core
//! machine is at least 1.8. Points are validated once, outside the timing; running them
//! (each built by its worker) is measured.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use criterion::{Criterion, criterion_group, criterion_main};

use solidpend::sweep;

fn benches(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let base = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/moderate.toml");
    let file = dir.path().join("bench.toml");
    std::fs::write(
        &file,
        format!(
            "name = \"bench\"\nbase = {base:?}\nsolvers = [\"rk4\"]\n[[axis]]\nkey = \"anchor.a\"\n\
             lin = {{ from = 0.02, to = 0.15, points = 64 }}\n[set]\n\"time.duration\" = 20.0\n"
        ),
    )
    .unwrap();
    let plan = sweep::plan(sweep::read(&file).unwrap()).unwrap();
    let points: Vec<usize> = (1..=plan.sweep.len()).collect();
    let mut group = c.benchmark_group("sweep 64 points");
    group.sample_size(10);
    for jobs in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs)
            .build()
            .unwrap();
        group.bench_function(format!("{jobs} worker(s)"), |b| {
            b.iter(|| {
                let done = AtomicUsize::new(0);
                let stop = AtomicBool::new(false);
                pool.install(|| {
                    sweep::run(&plan, &points, &stop, &|o| {
                        done.fetch_add(o.rows.len(), Ordering::Relaxed);
                    })
                });
                assert_eq!(done.into_inner(), 128);
            })
        });
    }
    group.finish();
}

criterion_group!(sweeps, benches);
criterion_main!(sweeps);
