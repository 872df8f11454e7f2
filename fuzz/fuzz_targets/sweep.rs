//! Fuzz target: any bytes as a sweep file over a fixed, valid base scenario (the shipped
//! moderate.toml). Reading and planning must return a plan or a refusal, never panic. The
//! harness skips files whose axes could hold more than 1000 points, so that one input cannot
//! take minutes (a sweep of 10^6 points is valid, only slow to validate).
#![no_main]

use libfuzzer_sys::fuzz_target;
use solidpend::sweep::{self, Record};

const BASE: &str = include_str!("../../scenarios/moderate.toml");

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if text.len() > 4096 || too_many_points(text) {
        return;
    }
    let record = Record {
        solidpend: sweep::build(),
        sweep_file: "fuzz-sweep.toml".into(),
        sweep_text: text.to_string(),
        base_file: "moderate.toml".into(),
        base_text: BASE.to_string(),
    };
    if let Ok(plan) = sweep::plan(record) {
        let n = plan.sweep.len();
        assert!(n >= 1);
        if n <= 1000 {
            for i in [1, n] {
                let p = plan.point(i);
                assert_eq!(p.index, i);
                assert_eq!(p.coords.len(), plan.sweep.axes.len());
            }
        }
    }
});

/// Whether the axes as written could hold more than 1000 points (each axis counted by its
/// longest `values` list or largest `points`).
fn too_many_points(text: &str) -> bool {
    let Ok(doc) = text.parse::<toml::Table>() else {
        return false;
    };
    let Some(axes) = doc.get("axis").and_then(|a| a.as_array()) else {
        return false;
    };
    let mut product: f64 = 1.0;
    for axis in axes {
        let mut n: f64 = 1.0;
        if let Some(v) = axis.get("values").and_then(|v| v.as_array()) {
            n = n.max(v.len() as f64);
        }
        for k in ["lin", "log"] {
            if let Some(p) = axis
                .get(k)
                .and_then(|r| r.get("points"))
                .and_then(|p| p.as_integer())
            {
                n = n.max(p as f64);
            }
        }
        product *= n;
    }
    product > 1000.0
}
