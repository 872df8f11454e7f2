//! The `solidpend` binary: parses the command line, runs the command, and maps errors to exit
//! codes (0 success, 1 run-time failure, 2 bad input; 130 and 143 after SIGINT and SIGTERM,
//! their partial outputs removed). All the work is in the library and in
//! [`cli`].

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    // Output piped into a reader that stops early (`| head`) ends the process quietly, as
    // for any Unix tool, instead of a panic in println!.
    // SAFETY: restoring a signal's default disposition before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Large buffers (the reference's states, a study's coarse level: 32 bytes a sample) are
    // mapped and unmapped whole. Without a fixed threshold glibc raises it after the first
    // such buffer is freed and serves the next from a thread's arena, which keeps freed
    // memory resident: measured on a 10^6-sample paper-h200 run, 139 MB peak instead of 110.
    // SAFETY: mallopt only sets an allocator parameter; it is called before any thread starts.
    #[cfg(target_env = "gnu")]
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 20);
    }
    // SIGINT and SIGTERM remove the staging folders and partial files, then exit 130 / 143.
    if let Err(e) = solidpend::output::on_signals() {
        eprintln!(
            "warning: cannot handle SIGINT and SIGTERM ({e}); an interrupted run may leave staging entries, removed by the next run"
        );
    }
    match cli::main() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
