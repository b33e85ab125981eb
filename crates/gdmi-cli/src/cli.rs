//! The command line's shape (clap). Flags are turned into checked values here or in the
//! command that uses them, before anything runs.
//!
//! Here: the commands and their arguments; [`flags`] holds the flags several commands
//! share, [`values`] the parsers of numeric flag values.

use clap::{Args, Parser, Subcommand, ValueEnum};
use gdmi_spec::limits;
use std::path::PathBuf;

mod experiment;
mod flags;
mod fmu;
mod values;

pub use experiment::*;
pub use flags::{BatchFlags, CapFlags, JobsFlags, MethodFlags, RunFlags, ShardFlags, StartFlags};
pub use fmu::*;
use values::count;
pub(crate) use values::{seconds, FlagValueError};

/// gdmi — learn the inverse of a black-box plant with Goal Directed Model Inversion.
///
/// Exit status: 0 on success; 1 when the run worked but some goal was not reached;
/// 2 on bad input (a malformed spec, a bad flag, an unreadable or unwritable file);
/// 3 when the run went through but plant calls failed (a crash, a hang, an error
/// status: the goals or scenarios they served are reported as plant_failed); 130 when
/// interrupted (Ctrl-C; what finished is still reported).
#[derive(Debug, Parser)]
#[command(name = "gdmi", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check a spec: exit 0 when valid, else `SPEC:LINE:COL: message` and exit 2.
    Check(CheckArgs),
    /// Solve the spec's goals (or those given with --goal), one after another.
    ///
    /// Exit 0 when every goal was reached, 1 when some were not, 2 on bad input.
    Solve(SolveArgs),
    /// Solve many random reachable goals, each from a fresh learner, in parallel; on a
    /// diagnosis spec with --scenarios, diagnose sampled fault scenarios instead.
    ///
    /// Results are identical whatever --jobs is (latencies aside). Exit 0 when the evaluation ran
    /// (whatever its success rate), 2 on bad input.
    Evaluate(EvaluateArgs),
    /// Train one learner on a stream of goals (amortized GDMI) and save it as a model;
    /// on a diagnosis spec, train a diagnoser on simulated fault scenarios.
    ///
    /// `gdmi solve --model` and `gdmi evaluate --model` then start every goal from it.
    Train(TrainArgs),
    /// Diagnose observed symptoms on a diagnosis spec: ranked fault candidates, groups of
    /// causes the symptoms cannot tell apart, a fault probability per cause, and whether
    /// a fault was detected at all.
    ///
    /// Exit 0 when the diagnosis ran (whatever it found), 2 on bad input.
    Diagnose(DiagnoseArgs),
    /// Run several methods on the same random goals and compare their plant calls.
    ///
    /// Every method gets the same goals (those `evaluate` draws with the same seed).
    /// Methods with a training phase (direct, indirect, gdmi-amortized) spend --training-calls plant
    /// calls on it once, reported apart from the per-goal calls. Results are identical
    /// whatever --jobs is. Exit 0 when the comparison ran (whatever the success rates),
    /// 2 on bad input.
    Compare(CompareArgs),
    /// Simulate a diagnosis spec's training scenarios, the plant-bound part of `gdmi
    /// train`, in shards if need be; `gdmi train --dataset` trains on them.
    ///
    /// The spec is a diagnosis spec; --calls is the training budget, as `gdmi train
    /// --calls`: the scenarios it pays for are simulated, and the healthy machine and the
    /// sensitivity probes are left to `gdmi train --dataset`. The model trained on the
    /// shards' files is the one `gdmi train` makes with the same seed and --calls, bit for
    /// bit. Exit 0, 2 on bad input.
    Simulate(SimulateArgs),
    /// Merge the results files of a sharded `evaluate` (goals or --scenarios),
    /// `compare` or `experiment` (--shard I/N --results FILE) into the whole run's
    /// report, the same as the unsharded run's but for wall times (summed over the
    /// shards) and latencies.
    ///
    /// A missing, duplicated or unfinished shard, or one of another run (spec, seed,
    /// method, gdmi version), is refused by name. Exit 0, 2 on bad input.
    Merge(MergeArgs),
    /// The seed's experiments (section 4): A→B→A, a joint frozen mid-run, hidden units.
    ///
    /// Each trial runs on its own stream of the seed: results are identical whatever
    /// --jobs is. Methods: gdmi-paper (the default, the seed's loop) or gdmi, with
    /// overrides. Exit 0 when the experiment ran (whatever it found), 2 on bad input.
    #[command(subcommand)]
    Experiment(ExperimentCommand),
    /// Inspect or simulate an FMU (FMI 2.0 or 3.0, co-simulation).
    #[command(subcommand)]
    Fmu(FmuCommand),
    /// The plant host: serves the spec's plant (an FMU) over the plant protocol on
    /// descriptors 3 and 4 (docs/plant-protocol.md). gdmi starts it itself.
    #[command(hide = true)]
    Worker(WorkerArgs),
}

/// `evaluate --scenarios --prior`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScenarioPrior {
    Mix,
    Threshold,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Text,
    Json,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The spec file (YAML).
    pub spec: PathBuf,
}

#[derive(Debug, Args)]
pub struct SolveArgs {
    /// The spec file (YAML).
    pub spec: PathBuf,
    /// A goal as comma-separated values in the order of the spec's `goal:` components;
    /// repeat for several. Replaces the spec's own goals.
    #[arg(long = "goal", value_name = "X,Y", allow_hyphen_values = true)]
    pub goals: Vec<String>,
    #[command(flatten)]
    pub method: MethodFlags,
    #[command(flatten)]
    pub run: RunFlags,
    #[command(flatten)]
    pub cap: CapFlags,
    /// One learner walks all the goals in order instead of a fresh one per goal
    /// (the seed's A→B→A setting).
    #[arg(long)]
    pub keep_weights: bool,
    /// Write one CSV row per plant call.
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    #[command(flatten)]
    pub start: StartFlags,
    /// Draw the arm's learning sequence as SVG (the seed's figure 6).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// The spec file (YAML).
    pub spec: PathBuf,
    #[command(flatten)]
    pub batch: BatchFlags,
    #[command(flatten)]
    pub method: MethodFlags,
    #[command(flatten)]
    pub cap: CapFlags,
    #[command(flatten)]
    pub start: StartFlags,
    #[command(flatten)]
    pub shards: ShardFlags,
    /// Diagnosis specs: diagnose this many sampled fault scenarios (10 % healthy, 50 %
    /// single, 30 % double, 10 % triple faults) under the spec's measurement noise.
    /// With --model, the diagnosis model (default: train one first). The goals' flags
    /// (--goals, --method, --set, --max-calls) do not go with it.
    #[arg(
        long,
        group = "diagnosis_source",
        value_parser = count(1, limits::MAX_SCENARIOS, "scenarios"),
        conflicts_with_all = ["goals", "method", "sets", "max_calls"]
    )]
    pub scenarios: Option<usize>,
    /// Diagnosis specs: diagnose the measured traces in DIR (its `.csv` files but
    /// `faults.csv`, read as --trace reads them) and score the diagnoses as --scenarios
    /// does, against the true faults in DIR/faults.csv: a header `trace,<cause>,...` and
    /// a row per trace, its file name and the causes' values (a cause the header leaves
    /// out is healthy).
    #[arg(
        long,
        value_name = "DIR",
        group = "diagnosis_source",
        conflicts_with_all = ["goals", "method", "sets", "max_calls", "shard", "results"]
    )]
    pub traces: Option<PathBuf>,
    /// With --scenarios or --traces: plant calls each diagnosis may spend refining
    /// (default: the spec's `diagnosis.refine_calls`, 100 when it gives none; 0 = the
    /// trained net alone).
    #[arg(long, requires = "diagnosis_source", value_parser = count(0, limits::MAX_CALLS_PER_GOAL, "refine calls"))]
    pub refine_calls: Option<usize>,
    /// Write a CSV file: with goals, one row per goal (the goal, whether it was reached,
    /// its plant calls and error, as `compare --csv`); with --scenarios or --traces, the
    /// confusion matrix (true single cause × top cause).
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// With --scenarios or --traces: write one CSV row per scenario — its true causes,
    /// the top candidate's, the weight of the true fault set, residual, plant calls, error.
    #[arg(long, value_name = "FILE.csv", requires = "diagnosis_source")]
    pub scenario_csv: Option<PathBuf>,
    /// With --scenarios: where the faults' sizes come from. `mix`: the training mix,
    /// uniform from 5 % to all of each cause's range. `threshold`: log-uniform from each
    /// cause's detection limit (the size the detection test finds half the time, measured
    /// on the plant) to all of its range, the results also given by band: the smallest
    /// fault below 2×, 2–10× and above 10× its limit.
    #[arg(long, value_enum, default_value_t = ScenarioPrior::Mix, requires = "scenarios")]
    pub prior: ScenarioPrior,
}

#[derive(Debug, Args)]
pub struct DiagnoseArgs {
    /// The diagnosis spec (YAML).
    pub spec: PathBuf,
    /// The diagnosis model (`gdmi train SPEC`); default: train one first.
    #[arg(long, value_name = "MODEL")]
    pub model: Option<PathBuf>,
    /// The observed symptoms: YAML or JSON (`{name: value}`) or CSV (a header row of
    /// names and a row of values, or `name,value` rows). Default: the spec's own
    /// `diagnosis.symptoms` sets, each in turn.
    #[arg(long, value_name = "FILE", conflicts_with = "trace")]
    pub symptoms: Option<PathBuf>,
    /// Measured runs of the machine to diagnose, each in turn: CSV files in FMPy's layout
    /// (`"time","y1",...`, one row per recorded time), or folders of them (every `.csv`
    /// inside). The symptoms are read off each with the spec's own features; the trace
    /// must be recorded on the spec's time grid (its start, stop and step).
    /// Give it once per file or folder (`--trace a.csv --trace b.csv`).
    #[arg(long, value_name = "FILE.csv|DIR", action = clap::ArgAction::Append)]
    pub trace: Vec<PathBuf>,
    /// Plant calls to spend refining the candidates on the plant (default: the spec's
    /// `diagnosis.refine_calls`, 100 when it gives none; 0 = the trained net alone, no
    /// plant call).
    #[arg(long, value_parser = count(0, limits::MAX_CALLS_PER_GOAL, "refine calls"))]
    pub refine_calls: Option<usize>,
    #[command(flatten)]
    pub run: RunFlags,
}

/// What `train` and `simulate` share: `simulate` writes the scenarios that `train` with
/// the same spec, budget and run flags would simulate, so the two take them alike.
#[derive(Debug, Args)]
pub struct TrainingJob {
    /// The spec file (YAML).
    pub spec: PathBuf,
    /// Training budget in plant calls.
    #[arg(long, default_value_t = 10_000, value_parser = count(1, limits::MAX_TRAINING_CALLS, "training calls"))]
    pub calls: usize,
    #[command(flatten)]
    pub run: RunFlags,
}

#[derive(Debug, Args)]
pub struct TrainArgs {
    #[command(flatten)]
    pub job: TrainingJob,
    /// Where to write the model (JSON; written atomically).
    #[arg(long, value_name = "MODEL")]
    pub out: PathBuf,
    /// Diagnosis specs: train on the training scenarios `gdmi simulate` wrote (every
    /// shard's file, of the same spec, seed and --calls) instead of simulating them.
    #[arg(long, value_name = "FILE.jsonl", num_args = 1..)]
    pub dataset: Vec<PathBuf>,
    /// Draw the learning curve (median one-call error against training calls) as SVG.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The spec file (YAML).
    pub spec: PathBuf,
    /// The methods to compare, comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "gdmi-paper,direct,indirect,dls,lm"
    )]
    pub methods: Vec<String>,
    #[command(flatten)]
    pub batch: BatchFlags,
    /// Plant calls each learned baseline may spend on training before any goal.
    #[arg(long, default_value_t = 2000, value_parser = count(0, limits::MAX_TRAINING_CALLS, "training calls"))]
    pub training_calls: usize,
    #[command(flatten)]
    pub cap: CapFlags,
    /// Draw the fraction of goals reached against plant calls per goal, one curve per
    /// method (SVG).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write one CSV row per goal and method.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    #[command(flatten)]
    pub shards: ShardFlags,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' --results files (one per shard, each finished).
    #[arg(required = true, value_name = "FILE.jsonl")]
    pub files: Vec<PathBuf>,
    /// The spec, where it is not at the path the shards were given (it must be the
    /// same spec: its hash is checked).
    #[arg(long, value_name = "SPEC")]
    pub spec: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write one CSV row per goal and method, as the run's --csv.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// compare's runs: draw the cumulative success plot, as compare --plot (SVG).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// evaluate --scenarios runs: write one CSV row per scenario, as its --scenario-csv.
    #[arg(long, value_name = "FILE.csv")]
    pub scenario_csv: Option<PathBuf>,
    /// evaluate --scenarios runs: the diagnosis model, where it is not at the path the
    /// shards were given (it must be the same file: its hash is checked).
    #[arg(long, value_name = "MODEL")]
    pub model: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    // The same spec, budget and seed as the `gdmi train --dataset` that reads the
    // scenarios (a flattened field's doc comment does not reach --help).
    #[command(flatten)]
    pub job: TrainingJob,
    #[command(flatten)]
    pub jobs: JobsFlags,
    /// Simulate shard I of N only: the scenarios i with i mod N = I (`auto/N` as for
    /// evaluate --shard).
    #[arg(long, value_name = "I/N", value_parser = crate::shard::parse_shard)]
    pub shard: Option<crate::shard::ShardArg>,
    /// Where the scenarios go: one JSON line per scenario, flushed as it is simulated.
    /// An existing file is refused unless --resume.
    #[arg(long, value_name = "FILE.jsonl")]
    pub out: PathBuf,
    /// Go on with the --out file of an earlier run of the same spec, seed, calls and
    /// shard: its scenarios are not simulated again.
    #[arg(long)]
    pub resume: bool,
}
