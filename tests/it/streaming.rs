//! The analysis folds each solver's samples as they arrive instead of holding trajectories
//! (issue 12: memory flat in duration). These tests hold the whole trajectories anyway
//! (`analysis::Collect`) and check the fold against them, computed the other way: metrics over
//! whole arrays (`metrics::against`), diagnostics' summaries by direct scans, the figures'
//! kept rows against every sample's extremes, and the extrapolated trajectory against the two
//! finest levels run on their own.

use solidpend::analysis::{self, Collect, fold, metrics};
use solidpend::scenario::Scenario;
use solidpend::solvers::{self, Trajectory};
use solidpend::spec::{SolverId, SolverSpec};

use crate::helpers::shipped;

/// moderate.toml with `[time]`, `[solvers]` and `[convergence]` replaced by `time`, `solvers`.
fn moderate_with(time: &str, solvers: &str) -> Scenario {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/moderate.toml"
    ))
    .unwrap();
    let head = &text[..text.find("[time]").unwrap()];
    let text = format!("{head}[time]\n{time}\n[solvers]\n{solvers}\n");
    Scenario::parse(&text, "moderate-long.toml", Some("moderate")).unwrap_or_else(|e| panic!("{e}"))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

#[test]
fn the_folded_metrics_and_summaries_are_those_of_the_whole_trajectories() {
    let sc = shipped("moderate").with_convergence(None, "test").unwrap();
    let kept = Collect::default();
    let a = analysis::execute(analysis::prepare(sc, None).unwrap(), &|_| {}, &kept).unwrap();
    let reference = kept.trajectory("reference").unwrap();
    let amplitudes = metrics::amplitudes(&reference.states);
    assert_eq!(a.amplitudes, amplitudes);
    for c in &a.compared {
        let t = kept.trajectory(c.run.id().as_str()).unwrap();
        // Bit for bit: the same sums in the same order.
        assert_eq!(
            c.error,
            metrics::against(&reference.states, &t.states, &amplitudes),
            "{}",
            c.run.id()
        );
        let d = &c.run.diagnostics;
        let tension = t.diagnostics.tension.as_ref();
        assert_eq!(
            d.min_tension_n,
            tension.map(|v| v.iter().copied().fold(f64::INFINITY, f64::min))
        );
        assert_eq!(
            d.max_abs_drift_m,
            t.diagnostics.drift.as_deref().map(max_abs)
        );
        assert_eq!(
            d.max_abs_energy_residual_j,
            t.diagnostics.energy_residual.as_deref().map(max_abs)
        );
        // A short run shows every sample, with its difference from the reference.
        assert_eq!(c.run.shown.rows.len(), t.t.len());
        for (row, (x, r)) in c
            .run
            .shown
            .rows
            .iter()
            .zip(t.states.iter().zip(&reference.states))
        {
            assert_eq!(row.state, *x);
            assert_eq!(row.error, std::array::from_fn(|q| x[q] - r[q]));
        }
    }
}

#[test]
fn a_long_run_shows_every_buckets_extremes_and_every_frame_in_bounded_rows() {
    // 60 001 samples, well above what a run keeps whole (fold::KEEP_ALL).
    let sc = moderate_with(
        "duration = 60.0\nsample = 1e-3",
        "reference = { rtol = 1e-12, atol = 1e-14 }\nrk4 = { dt = 1e-3 }\n\
         rapier = { dt = 1e-3, substeps = 4, strings = [\"distance\"], precision = \"f64\" }",
    );
    let n = sc.time.n_samples();
    assert!(n > fold::KEEP_ALL);
    let kept = Collect::default();
    let a = analysis::execute(analysis::prepare(sc, None).unwrap(), &|_| {}, &kept).unwrap();
    let reference = kept.trajectory("reference").unwrap();
    let bucket = n.div_ceil(fold::BUCKETS);
    let stride = fold::frame_stride(n);
    for run in a.runs() {
        let rows = &run.shown.rows;
        let t = &kept.trajectory(run.id().as_str()).unwrap();
        // At most the two extremes of 12 channels per bucket, the frames and the ends.
        assert!(
            rows.len() <= fold::BUCKETS * 24 + fold::FRAMES + 2,
            "{}: {}",
            run.id(),
            rows.len()
        );
        assert!(rows.len() < n / 4, "{}: {} rows kept", run.id(), rows.len());
        assert!(rows.windows(2).all(|w| w[0].k < w[1].k), "rows in order");
        for k in (0..n).step_by(stride).chain([n - 1]) {
            let row = run.shown.at(k).unwrap_or_else(|| panic!("frame {k} kept"));
            assert_eq!(row.state, t.states[k]);
        }
        // Every bucket's largest and smallest value of each drawn quantity is among the rows.
        let channels: Vec<Box<dyn Fn(usize) -> f64>> = (0..4)
            .map(|q| Box::new(move |k: usize| t.states[k][q]) as Box<dyn Fn(usize) -> f64>)
            .chain((0..4).map(|q| {
                let r = &reference;
                Box::new(move |k: usize| t.states[k][q] - r.states[k][q])
                    as Box<dyn Fn(usize) -> f64>
            }))
            .chain(
                t.diagnostics
                    .tension
                    .as_ref()
                    .map(|v| Box::new(move |k: usize| v[k]) as Box<dyn Fn(usize) -> f64>),
            )
            .collect();
        for start in (0..n).step_by(bucket) {
            let end = (start + bucket).min(n);
            let shown: Vec<usize> = rows
                .iter()
                .filter(|r| (start..end).contains(&r.k))
                .map(|r| r.k)
                .collect();
            for f in &channels {
                let all = (start..end).map(f);
                let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                    (l.min(v), h.max(v))
                });
                assert!(
                    shown.iter().any(|&k| f(k) == lo),
                    "{} bucket {start}",
                    run.id()
                );
                assert!(
                    shown.iter().any(|&k| f(k) == hi),
                    "{} bucket {start}",
                    run.id()
                );
            }
        }
    }
}

#[test]
fn the_extrapolated_trajectory_is_the_richardson_combination_of_the_two_finest_levels() {
    // Written from the finest level spilled to a scratch file and read back once its order
    // is known; here recomputed from the two levels run on their own.
    let sc = moderate_with(
        "duration = 20.0\nsample = 0.05",
        "reference = { rtol = 1e-12, atol = 1e-14 }\nrk4 = { dt = 5e-3 }",
    )
    .with_convergence(Some(3), "test")
    .unwrap();
    let prepared = analysis::prepare(sc, None).unwrap();
    let problem_owner = prepared.clone();
    let problem = problem_owner.problem();
    let kept = Collect::default();
    let a = analysis::execute(prepared, &|_| {}, &kept).unwrap();
    let study = a.find(SolverId::Rk4).unwrap().convergence.as_ref().unwrap();
    let e = study
        .extrapolated
        .as_ref()
        .expect("rk4 converges at order 4");
    assert_eq!(e.order, 4);
    let level = |dt: f64| -> Trajectory {
        let spec = SolverSpec::FixedStep {
            id: SolverId::Rk4,
            dt_s: dt,
        };
        solvers::run(&spec, &problem).unwrap()
    };
    let (coarse, fine) = (level(2.5e-3), level(1.25e-3));
    let written = kept.trajectory("rk4.extrapolated").unwrap();
    assert_eq!(written.t, problem.grid.times());
    let factor = 1.0 / (2f64.powi(e.order as i32) - 1.0);
    for (k, x) in written.states.iter().enumerate() {
        let (c, f) = (coarse.states[k], fine.states[k]);
        let expected: [f64; 4] = std::array::from_fn(|q| f[q] + (f[q] - c[q]) * factor);
        assert_eq!(*x, expected, "sample {k}");
    }
    let reference = kept.trajectory("reference").unwrap();
    let amplitudes = metrics::amplitudes(&reference.states);
    assert_eq!(
        e.metrics,
        metrics::against(&reference.states, &written.states, &amplitudes)
    );
    // The level errors and differences, from the levels themselves.
    let angle = |a: &Trajectory, b: &Trajectory| {
        a.states.iter().zip(&b.states).fold(0.0_f64, |m, (x, y)| {
            m.max((x[0] - y[0]).abs()).max((x[1] - y[1]).abs())
        })
    };
    let base = level(5e-3);
    assert_eq!(
        study.differences,
        vec![angle(&base, &coarse), angle(&coarse, &fine)]
    );
    let errors: Vec<f64> = [&base, &coarse, &fine]
        .iter()
        .map(|t| angle(t, &reference))
        .collect();
    assert_eq!(
        study.levels.iter().map(|l| l.error).collect::<Vec<_>>(),
        errors
    );
}
