//! The `solidpend` binary: parses the command line, runs the command, and maps errors to exit
//! codes (0 success, 1 run-time failure, 2 bad input). All the work is in the library and in
//! [`cli`].

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::main() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
