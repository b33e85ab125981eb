//! The `gdmi` command line. Each command parses its arguments, calls one library
//! function, and renders the result as text or JSON; nothing here decides how a goal is
//! solved.
//!
//! Exit codes: 0 success; 1 the run worked but a goal was not reached; 2 bad input
//! (a malformed spec, a bad flag, an unreadable or unwritable file).

mod cli;
mod compare;
mod evaluate;
mod output;
mod plot;
mod progress;
mod solve;
mod success_plot;

use clap::Parser;
use std::process::ExitCode;

pub use cli::Cli;

/// Runs the command line and maps its outcome to an exit code.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        cli::Command::Check(args) => check(&args.spec),
        cli::Command::Solve(args) => solve::run(args),
        cli::Command::Evaluate(args) => evaluate::run(args),
        cli::Command::Compare(args) => compare::run(args),
    }
}

/// `gdmi check SPEC`: load and validate; the spec's own message on failure.
fn check(path: &std::path::Path) -> anyhow::Result<ExitCode> {
    match gdmi_spec::load(path) {
        Ok(spec) => {
            println!(
                "{}: ok — {} ({} actions, {} goal components, {} goals)",
                path.display(),
                spec.problem.plant.describe(),
                spec.problem.action_dim(),
                spec.problem.goal_dim(),
                spec.goals.len()
            );
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => {
            eprintln!("{e}");
            Ok(ExitCode::from(2))
        }
    }
}

/// Loads a spec, printing its error and giving exit code 2 when it is malformed.
pub(crate) fn load_spec(path: &std::path::Path) -> Result<gdmi_spec::Spec, ExitCode> {
    gdmi_spec::load(path).map_err(|e| {
        eprintln!("{e}");
        ExitCode::from(2)
    })
}
