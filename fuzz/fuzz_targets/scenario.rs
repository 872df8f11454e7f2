//! Fuzz target: any bytes as a scenario file. Parsing and validation must return a scenario
//! or a refusal, never panic, hang or overflow; a scenario they accept must have finite
//! derived groups and a sample grid within its stated limits. The corpus seeds are the
//! shipped scenarios and `tests/data/bad/` (see the README's fuzzing section).
#![no_main]

use libfuzzer_sys::fuzz_target;
use solidpend::scenario::{MAX_SAMPLES, Scenario};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for parse in [Scenario::parse, |t: &str, s: &str, n: Option<&str>| {
        Scenario::parse_point(t, s, n).map(|(sc, _)| sc)
    }] {
        if let Ok(sc) = parse(text, "fuzz.toml", Some("fuzz")) {
            let g = sc.groups;
            assert!(
                [
                    g.eps,
                    g.delta,
                    g.sigma,
                    g.mu,
                    g.gamma,
                    g.omega_n2,
                    g.big_omega2
                ]
                .iter()
                .all(|v| v.is_finite()),
                "accepted a scenario with a non-finite group: {g:?}"
            );
            assert!((sc.time.n_intervals as f64) < MAX_SAMPLES);
        }
    }
});
