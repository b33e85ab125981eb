//! The flags of `gdmi fmu info`, `gdmi fmu simulate`, and of the hidden plant host
//! `gdmi worker`.

use clap::{Args, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct WorkerArgs {
    /// The spec whose plant to serve.
    #[arg(long, required_unless_present = "probe_library")]
    pub spec: Option<PathBuf>,
    /// Only load this library and exit: the main process tries an FMU's library so
    /// before it loads it, so that a crash in its initialisers is reported, not suffered.
    #[arg(long, conflicts_with = "spec")]
    pub probe_library: Option<PathBuf>,
}

#[derive(Debug, Subcommand)]
pub enum FmuCommand {
    /// FMI version, model name, generating tool, interfaces, default experiment and
    /// the variables (name, causality, variability, start, unit).
    Info(FmuInfoArgs),
    /// Simulate an FMU from start to stop; the outputs at every output interval as CSV
    /// in FMPy's layout (`"time","<output>",...`, one row per t = start + i·h).
    ///
    /// Exit 0 when the run completed, 1 when the FMU failed during it, 2 on bad input.
    Simulate(FmuSimulateArgs),
}

#[derive(Debug, Args)]
pub struct FmuInfoArgs {
    /// The FMU file.
    pub fmu: PathBuf,
}

#[derive(Debug, Args)]
pub struct FmuSimulateArgs {
    /// The FMU file.
    pub fmu: PathBuf,
    /// Values set before initialisation (parameters and inputs; inputs are held for the
    /// whole run).
    #[arg(long = "start-values", value_name = "NAME=VALUE", num_args = 1..)]
    pub start_values: Vec<String>,
    /// Start time [s] (default: the FMU's default experiment, else 0).
    #[arg(long, allow_hyphen_values = true, value_parser = super::seconds)]
    pub start_time: Option<f64>,
    /// Stop time [s] (default: the FMU's default experiment, else start + 1).
    #[arg(long, allow_hyphen_values = true, value_parser = super::seconds)]
    pub stop_time: Option<f64>,
    /// Output interval = communication step [s] (default: as FMPy chooses it). A run
    /// of more than 10^7 steps, or that records more than 2.5·10^7 numbers, is refused
    /// (exit 2; docs/fmu.md, "Limits").
    #[arg(long, allow_hyphen_values = true, value_parser = super::seconds)]
    pub output_interval: Option<f64>,
    /// Write the CSV here (default: standard output).
    #[arg(long, value_name = "FILE.csv")]
    pub output: Option<PathBuf>,
    /// Variables to record, by name, any type FMPy records (default: FMPy's choice: the
    /// outputs, else the continuous states, else the first variables).
    #[arg(
        long = "output-variables",
        value_name = "A,B,...",
        value_delimiter = ','
    )]
    pub output_variables: Option<Vec<String>>,
    /// Input signals in FMPy's CSV format (`"time","u",...`): reals interpolated
    /// linearly, discrete inputs held, a repeated time stamp an event.
    #[arg(long = "input-file", value_name = "FILE.csv")]
    pub input_file: Option<PathBuf>,
    /// Wall-clock limit of the run [s]: a run past it is stopped, exit 1.
    #[arg(long, value_parser = positive_seconds)]
    pub timeout: Option<f64>,
    /// Run the FMU in this process (default: in a child process, so that a crash, abort
    /// or hang inside the FMU is reported, exit 1, and not gdmi's own end). Within this
    /// process, --timeout is checked between communication steps only.
    #[arg(long)]
    pub in_process: bool,
    /// With --in-process, as gdmi runs it for itself: write the CSV to this file, and
    /// only when the run finished.
    #[arg(long, hide = true, requires = "in_process")]
    pub result_file: Option<PathBuf>,
}

/// A time limit in seconds: finite and positive.
fn positive_seconds(s: &str) -> Result<f64, super::values::FlagValueError> {
    let x: f64 = s
        .parse()
        .map_err(|_| format!("expected a positive number of seconds, found `{s}`"))?;
    if x.is_finite() && x > 0.0 && std::time::Duration::try_from_secs_f64(x).is_ok() {
        Ok(x)
    } else {
        Err(format!("expected a positive number of seconds, found `{s}`").into())
    }
}
