//! Cooperative interruption (`solidpend::interrupt`), in a test binary of its own: the flag is
//! process-wide, so setting it beside the main suite's tests would stop them too. A pending
//! interruption unwinds a run with the `Interrupted` payload at its first sample (the
//! reference's), and once cleared the same run completes.

use std::panic::{AssertUnwindSafe, catch_unwind};

use solidpend::analysis::{self, Nowhere};
use solidpend::interrupt;
use solidpend::scenario::Scenario;
use solidpend::spec::SolverId;

fn run() -> std::thread::Result<usize> {
    catch_unwind(AssertUnwindSafe(|| {
        let sc = Scenario::embedded_default();
        let p = analysis::prepare(sc, Some(&[SolverId::Rk4])).expect("the default prepares");
        let a = analysis::execute(p, &|_| {}, &Nowhere).expect("the default runs");
        a.runs().count()
    }))
}

#[test]
fn a_pending_interruption_unwinds_a_run_and_clearing_it_lets_runs_complete() {
    interrupt::request();
    let payload = run().expect_err("interrupted");
    assert!(interrupt::is_interrupted(payload.as_ref()));
    assert!(interrupt::requested());
    interrupt::clear();
    assert_eq!(run().expect("runs once cleared"), 2);
}
