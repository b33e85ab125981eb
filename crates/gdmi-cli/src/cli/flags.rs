//! The flags several commands share, flattened into their arguments.

use super::values::{count, seed};
use super::Format;
use clap::Args;
use gdmi_spec::limits;
use std::path::PathBuf;

/// The method of `solve` and `evaluate` and its settings.
#[derive(Debug, Args)]
pub struct MethodFlags {
    /// The method (default: the spec's `solver.method`).
    #[arg(long)]
    pub method: Option<String>,
    /// A setting of the method, `key=value` (JSON value); repeat for several. Settings
    /// of another method are refused.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

/// Flags of every command that runs a spec.
#[derive(Debug, Args)]
pub struct RunFlags {
    /// Seed of every random choice: goals, scenarios, training, learners (default: the
    /// spec's `solver.seed`).
    #[arg(long, value_parser = seed)]
    pub seed: Option<u64>,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// How a run of many goals is cut into shards and where its results go as they finish
/// (docs/cluster.md).
#[derive(Debug, Args)]
pub struct ShardFlags {
    /// Do shard I of N only: the work items (goals, scenarios, an experiment's trials) i
    /// with i mod N = I, each exactly as the whole run does it. `auto/N` takes I from GDMI_SHARD_INDEX, SLURM_ARRAY_TASK_ID (less
    /// SLURM_ARRAY_TASK_MIN) or JOB_COMPLETION_INDEX (a Kubernetes Indexed Job). Needs
    /// --results; `gdmi merge` reports the whole run from the shards' files.
    #[arg(long, value_name = "I/N", value_parser = crate::shard::parse_shard, requires = "results")]
    pub shard: Option<crate::shard::ShardArg>,
    /// Append one JSON line per finished item to this file, flushed as each finishes, so
    /// a killed job keeps what it did. An existing file is refused unless --resume.
    #[arg(long, value_name = "FILE.jsonl")]
    pub results: Option<PathBuf>,
    /// Go on with the --results file of an earlier run of the same command, spec, seed
    /// and shard (anything else is refused): its goals are not run again.
    #[arg(long, requires = "results")]
    pub resume: bool,
}

/// The plant-call cap of the commands that solve goals.
#[derive(Debug, Args)]
pub struct CapFlags {
    /// Plant-call cap per goal (default: the spec's `solver.max_calls`).
    #[arg(long, value_parser = count(1, limits::MAX_CALLS_PER_GOAL, "plant calls per goal"))]
    pub max_calls: Option<usize>,
}

/// The worker threads of the commands that run in parallel.
#[derive(Debug, Args)]
pub struct JobsFlags {
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long, value_parser = count(1, limits::MAX_JOBS, "worker threads"))]
    pub jobs: Option<usize>,
}

/// A batch of random goals, as `evaluate` and `compare` run it: how many, the run's
/// flags and the worker threads.
#[derive(Debug, Args)]
pub struct BatchFlags {
    /// Number of random goals (default: the spec's `evaluation.goals`).
    #[arg(long, value_parser = count(1, limits::MAX_GOALS, "goals"))]
    pub goals: Option<usize>,
    #[command(flatten)]
    pub run: RunFlags,
    #[command(flatten)]
    pub jobs: JobsFlags,
}

/// What the goals of `solve` and `evaluate` start from.
#[derive(Debug, Args)]
pub struct StartFlags {
    /// Start every goal from a trained model (`gdmi train`) instead of a fresh learner.
    #[arg(long, value_name = "MODEL")]
    pub model: Option<PathBuf>,
    /// Plant calls a method with a training phase (direct, indirect, gdmi-amortized)
    /// spends on it before the goals; reported apart from the goals' calls.
    #[arg(long, default_value_t = 2000, value_parser = count(0, limits::MAX_TRAINING_CALLS, "training calls"))]
    pub training_calls: usize,
}
