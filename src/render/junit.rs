//! `[check]` results as JUnit XML: one test suite per scenario, one test case per bound, so a
//! CI system shows every bound as a test; with `--baseline`, the diff's suites after them.

use std::fmt::Write as _;

use super::xml;
use crate::analysis::CheckResult;

/// The test case's name: `solver quantity metric bound`.
pub fn case_name(r: &CheckResult) -> String {
    format!(
        "{} {} {} {}",
        r.bound.solver,
        r.bound.quantity,
        r.bound.metric,
        r.bound.text()
    )
}

/// JUnit XML for `(scenario, results)` in order.
pub fn render(scenarios: &[(&str, &[CheckResult])]) -> String {
    render_with(scenarios, (0, 0, String::new()))
}

/// [`render`] with more suites after the bounds' (`check --baseline`'s diff, from
/// `render::diff::junit_suites`): their test cases, failures and XML.
pub fn render_with(
    scenarios: &[(&str, &[CheckResult])],
    (more_cases, more_failures, more): (usize, usize, String),
) -> String {
    let all: Vec<&CheckResult> = scenarios.iter().flat_map(|(_, r)| r.iter()).collect();
    let failures = all.iter().filter(|r| !r.passed()).count() + more_failures;
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        s,
        "<testsuites name=\"solidpend check\" tests=\"{}\" failures=\"{failures}\">",
        all.len() + more_cases
    );
    for (name, cases) in scenarios {
        let fails = cases.iter().filter(|r| !r.passed()).count();
        let _ = writeln!(
            s,
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{fails}\">",
            xml(name),
            cases.len()
        );
        for r in cases.iter() {
            let _ = write!(
                s,
                "    <testcase classname=\"{}\" name=\"{}\"",
                xml(name),
                xml(&case_name(r))
            );
            if r.passed() {
                s.push_str("/>\n");
            } else {
                // The status as the failure's type (fail, undefined, cannot-fail), so a CI
                // system can tell a bound that was exceeded from one that must be rewritten.
                let message = match (r.note(), r.measured) {
                    (Some(note), _) => format!("{note}; bound {}", r.bound.text()),
                    (None, m) => format!(
                        "measured {}, bound {}",
                        m.map_or("nothing (not run)".into(), |v| format!("{v:e}")),
                        r.bound.text()
                    ),
                };
                let _ = writeln!(
                    s,
                    ">\n      <failure message=\"{}\" type=\"{}\"/>\n    </testcase>",
                    xml(&message),
                    r.status.name()
                );
            }
        }
        s.push_str("  </testsuite>\n");
    }
    s.push_str(&more);
    s.push_str("</testsuites>\n");
    s
}
