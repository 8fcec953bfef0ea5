//! `thesis`: runs the examples of the robotics crate and writes a report (see `thesis --help`
//! and the crate's README).

use std::process::ExitCode;

use clap::Parser;
use thesis::cli::{run, Cli};

fn main() -> ExitCode {
    match run(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
