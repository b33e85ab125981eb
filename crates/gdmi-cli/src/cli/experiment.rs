//! The flags of `gdmi experiment aba|frozen|hidden`, the seed's experiments.

use super::{count, CapFlags, JobsFlags, RunFlags};
use clap::{Args, Subcommand, ValueEnum};
use gdmi_spec::limits;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum ExperimentCommand {
    /// Goals A, B, then A again with one learner, per hidden-layer width (the seed's
    /// 4.2 and figure 7): success, mean and std of plant calls per leg, cut-off legs.
    #[command(mut_arg("trials", |a| a.help("Trials per hidden-layer width, each one A→B→A run")))]
    Aba(AbaArgs),
    /// A joint jams mid-run (the seed's 4.3), on goals still reachable with it stuck,
    /// against a control run on the same goals from the same learners with no fault.
    #[command(mut_arg("trials", |a| a.help("Trials: goals, each run jammed and as a control")))]
    Frozen(FrozenArgs),
    /// Success and plant calls against hidden units, at the method's learning rate and
    /// with the rate scaled by the spec's width over the layer's width.
    #[command(mut_arg("trials", |a| a.help("Trials: random goals, the same at every width and rate")))]
    Hidden(HiddenArgs),
}

/// What every experiment takes. A leg that spends the plant-call cap is cut off.
#[derive(Debug, Args)]
pub struct ExperimentArgs {
    /// The spec file (YAML).
    pub spec: PathBuf,
    /// Trials (each experiment says what one is).
    #[arg(long, default_value_t = 100, value_parser = count(1, limits::MAX_GOALS, "trials"))]
    pub trials: usize,
    #[command(flatten)]
    pub run: RunFlags,
    /// gdmi-paper (default) or gdmi, optionally with overrides (`gdmi-paper[jolt=1]`).
    #[arg(long, default_value = "gdmi-paper")]
    pub method: String,
    /// A setting of the method, `key=value` (JSON value); repeat for several. Settings
    /// of another method are refused.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    #[command(flatten)]
    pub jobs: JobsFlags,
    #[command(flatten)]
    pub cap: CapFlags,
    /// A cut-off leg with no better error in its last N calls is a limit cycle (else a
    /// spiral); a leg with N calls in a row without a better error has stalled.
    #[arg(long, default_value_t = 100, value_parser = count(1, limits::MAX_CALLS_PER_GOAL, "plant calls"))]
    pub stall_window: usize,
    /// Draw the experiment's figure (SVG, written atomically).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub shards: super::ShardFlags,
    /// The shards' records when `gdmi merge` runs the experiment.
    #[arg(skip)]
    pub merged: crate::experiment::MergeSlot,
}

#[derive(Debug, Args)]
pub struct AbaArgs {
    #[command(flatten)]
    pub common: ExperimentArgs,
    /// Hidden-layer widths, comma-separated (one hidden layer each).
    #[arg(long, value_delimiter = ',', default_value = "15,30,45", value_parser = count(1, limits::MAX_PARAMETERS, "hidden units"))]
    pub hidden: Vec<usize>,
    /// Draw a new A and B for every trial from the spec's `evaluation.sample` instead
    /// of the spec's first two goals (the default, as the seed: one A, one B).
    #[arg(long)]
    pub random_goals: bool,
}

#[derive(Debug, Args)]
pub struct FrozenArgs {
    #[command(flatten)]
    pub common: ExperimentArgs,
    /// The joint that jams: an action component's name (`q2`) or its position counting
    /// from 1.
    #[arg(long)]
    pub joint: String,
    /// The joint jams after this many plant calls (0: from the start). Default: halfway
    /// through each trial's control run.
    #[arg(long, value_parser = count(0, limits::MAX_CALLS_PER_GOAL, "plant calls"))]
    pub at_call: Option<usize>,
    /// Where the joint jams: `current`, at the angle it has then (goals that leaves out
    /// of reach are counted apart), or `reaching`, at the angle of the configuration the
    /// goal was drawn from (every goal stays reachable).
    #[arg(long, value_enum, default_value_t = JamAngleArg::Current)]
    pub jam_angle: JamAngleArg,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum JamAngleArg {
    Current,
    Reaching,
}

#[derive(Debug, Args)]
pub struct HiddenArgs {
    #[command(flatten)]
    pub common: ExperimentArgs,
    /// Hidden-layer widths, comma-separated (one hidden layer each).
    #[arg(long, value_delimiter = ',', default_value = "5,15,30,45,100", value_parser = count(1, limits::MAX_PARAMETERS, "hidden units"))]
    pub hidden: Vec<usize>,
}
