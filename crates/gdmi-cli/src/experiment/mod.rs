//! `gdmi experiment aba|frozen|hidden`: the seed's experiments, one command each. This
//! file holds what they share: the checked flags, the method, output helpers.

mod aba;
mod frozen;
mod hidden;
mod plot;

use crate::cli::{ExperimentArgs, ExperimentCommand};
use crate::output::{emit, fixed, write_atomic};
use crate::resolve::{Overrides, RunArgs};
use crate::shard::{Header, Item, Line, Sink};
use anyhow::bail;
use gdmi_core::experiment::{ExperimentSettings, JobStore, LegSummary};
use gdmi_core::{Method, MethodSettings};
use gdmi_spec::Spec;
use serde_json::{json, Value};
use std::process::ExitCode;

pub fn run(command: ExperimentCommand) -> anyhow::Result<ExitCode> {
    match command {
        ExperimentCommand::Aba(args) => with_setup(
            args,
            |a| &a.common,
            |a, s| {
                widths(&s.spec, &a.hidden)?;
                aba::run(a, s)
            },
        ),
        ExperimentCommand::Frozen(args) => with_setup(args, |a| &a.common, frozen::run),
        ExperimentCommand::Hidden(args) => with_setup(
            args,
            |a| &a.common,
            |a, s| {
                widths(&s.spec, &a.hidden)?;
                hidden::run(a, s)
            },
        ),
    }
}

/// `--hidden`: each width's net (one hidden layer between the spec's learner inputs and
/// outputs) within [`gdmi_spec::limits::MAX_PARAMETERS`].
fn widths(spec: &Spec, hidden: &[usize]) -> anyhow::Result<()> {
    let l = &spec.problem.learner;
    for &h in hidden {
        gdmi_spec::limits::net_size(&[l.inputs, h, l.outputs])
            .map_err(|e| anyhow::anyhow!("--hidden {h}: {e}"))?;
    }
    Ok(())
}

/// Runs an experiment on its [`Setup`].
fn with_setup<A>(
    args: A,
    common: impl Fn(&A) -> &ExperimentArgs,
    run: impl FnOnce(A, Setup) -> anyhow::Result<ExitCode>,
) -> anyhow::Result<ExitCode> {
    let s = setup(common(&args))?;
    run(args, s)
}

/// The command a results file of experiment jobs names.
pub(crate) const EXPERIMENT: &str = "experiment";

/// Where an experiment's jobs run: all here; a shard's here, each written to its
/// `--results` file as it finishes (those the file holds from before not run again); or,
/// for `gdmi merge`, none, every record read from the shards' files.
pub(crate) enum Jobs {
    Here(Sink),
    Merged(MergedJobs),
}

/// The records of every shard of an experiment, for `gdmi merge`.
#[derive(Debug, Default)]
pub struct MergedJobs {
    pub records: std::collections::BTreeMap<usize, Value>,
    /// The first record that did not read back as the experiment's (its job would be
    /// missing from the report: the merge fails instead).
    unreadable: std::sync::Mutex<Option<(usize, String)>>,
}

impl MergedJobs {
    pub fn new(records: std::collections::BTreeMap<usize, Value>) -> Self {
        MergedJobs {
            records,
            unreadable: Default::default(),
        }
    }
}

impl JobStore for Jobs {
    fn runs(&self, job: usize) -> bool {
        match self {
            Jobs::Here(sink) => job % sink.shard.count == sink.shard.index,
            Jobs::Merged(_) => false,
        }
    }

    fn held(&self, job: usize) -> Option<Value> {
        match self {
            Jobs::Here(sink) => match sink.held("", job) {
                Some(Item::Job(v)) => Some(v.clone()),
                _ => None,
            },
            Jobs::Merged(m) => m.records.get(&job).cloned(),
        }
    }

    fn record(&self, job: usize, record: Value) {
        if let Jobs::Here(sink) = self {
            sink.write(&Line::Job { item: job, record });
        }
    }

    fn unreadable(&self, job: usize, error: String) {
        // A resumed shard runs the job again; a merge cannot, and says so at the end.
        if let Jobs::Merged(m) = self {
            let mut first = m.unreadable.lock().unwrap_or_else(|e| e.into_inner());
            first.get_or_insert((job, error));
        }
    }
}

impl Jobs {
    /// The store of experiment `name` of `total` jobs run with `c`: the merge's when
    /// `gdmi merge` runs it, else this process's shard (all of it without `--shard`)
    /// with its `--results` file opened.
    fn open(c: &ExperimentArgs, spec: &Spec, name: &str, total: usize) -> anyhow::Result<Jobs> {
        if let Some(merged) = c.merged.take_merged() {
            return Ok(Jobs::Merged(merged));
        }
        let argv: Vec<String> = std::env::args().skip(1).collect();
        let sink = Sink::open(&c.shards, |shard| {
            let mut h = Header::new(
                EXPERIMENT,
                spec,
                vec![],
                json!({"experiment": name, "jobs": total, "command": identity(&argv)}),
                shard,
            )?;
            h.argv = Some(argv.clone());
            Ok(h)
        })?;
        Ok(Jobs::Here(sink))
    }

    /// After the experiment: the results file ended, or (a merge) every record read.
    fn finish(&self) -> anyhow::Result<()> {
        match self {
            Jobs::Here(sink) => sink.finish(),
            Jobs::Merged(m) => match m
                .unreadable
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .take()
            {
                Some((job, error)) => {
                    bail!("the record of job {job} does not read back as the experiment's: {error}")
                }
                None => Ok(()),
            },
        }
    }

    /// A shard's report sums up its own trials: said on stderr, the report unchanged.
    fn note(&self) {
        if let Jobs::Here(sink) = self {
            if !sink.shard.is_all() {
                eprintln!(
                    "note: shard {}: the report sums up this shard's trials (the jobs i with i mod {} = {}); gdmi merge reports the whole experiment",
                    sink.shard, sink.shard.count, sink.shard.index
                );
            }
        }
    }
}

/// Runs experiment `name`'s `total` trials in the setup's pool with a progress bar: `trials` runs
/// them, given what to call as each ends and the store of its jobs ([`Jobs::open`]).
/// After them the store is finished and a shard says that its report sums up its own
/// trials; trials that fail (`Err`) end the experiment there.
impl Setup {
    fn run_trials<T: Send>(
        &self,
        c: &ExperimentArgs,
        name: &str,
        total: usize,
        trials: impl FnOnce(&(dyn Fn() + Sync), &Jobs) -> anyhow::Result<T> + Send,
    ) -> anyhow::Result<T> {
        let jobs = Jobs::open(c, &self.spec, name, total)?;
        let bar = crate::progress::bar(total, "trials");
        let report = self.pool.install(|| trials(&|| bar.inc(1), &jobs))?;
        bar.finish_and_clear();
        jobs.finish()?;
        jobs.note();
        Ok(report)
    }
}

/// What identifies an experiment's run for resuming and merging: its command line but
/// the flags that do not change a trial (the shard and its file, threads, the output's
/// form and figure).
fn identity(argv: &[String]) -> Vec<String> {
    const WITH_VALUE: [&str; 5] = ["--shard", "--results", "--jobs", "--format", "--plot"];
    let mut kept = vec![];
    let mut args = argv.iter();
    while let Some(a) = args.next() {
        let flag = a.split('=').next().unwrap_or(a);
        if a == "--resume" {
            continue;
        }
        if WITH_VALUE.contains(&flag) {
            if !a.contains('=') {
                args.next();
            }
            continue;
        }
        kept.push(a.clone());
    }
    kept
}

/// Where `gdmi merge` hands an experiment the shards' records (not a flag).
#[derive(Debug, Default)]
pub struct MergeSlot(std::sync::Mutex<Option<MergedJobs>>);

impl MergeSlot {
    pub fn new(merged: MergedJobs) -> Self {
        MergeSlot(std::sync::Mutex::new(Some(merged)))
    }

    fn take_merged(&self) -> Option<MergedJobs> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).take()
    }
}

/// What every experiment has once its flags are checked.
struct Setup {
    spec: Spec,
    method: Box<dyn Method>,
    settings: ExperimentSettings,
    pool: rayon::ThreadPool,
}

fn setup(c: &ExperimentArgs) -> anyhow::Result<Setup> {
    let overrides = Overrides {
        max_calls: c.cap.max_calls,
        jobs: c.jobs.jobs,
        ..Overrides::default()
    };
    let run = RunArgs::resolve(&c.spec, &c.run, overrides)?;
    let method = learning_settings(&run.spec, &c.method, &c.sets)?.build(&run.spec.sampler);
    let settings = ExperimentSettings {
        trials: c.trials,
        seed: run.seed,
        max_calls: run.max_calls,
        stall_window: c.stall_window,
    };
    let pool = run.pool(usize::MAX)?;
    Ok(Setup {
        spec: run.spec,
        method,
        settings,
        pool,
    })
}

/// The experiments are about methods that learn as they go, from the spec's network.
pub(crate) fn learning_settings(
    spec: &Spec,
    name: &str,
    sets: &[String],
) -> anyhow::Result<MethodSettings> {
    let settings = spec.method(Some(name), sets).map_err(anyhow::Error::msg)?;
    if !settings.learns_as_it_goes() {
        bail!(
            "--method {name}: the experiments run the methods that learn as they go, \
             gdmi-paper or gdmi (optionally with --set)"
        );
    }
    Ok(settings)
}

fn write_plot(c: &ExperimentArgs, svg: impl FnOnce() -> String) -> anyhow::Result<()> {
    match &c.plot {
        Some(path) => write_atomic(path, svg().as_bytes()),
        None => Ok(()),
    }
}

fn print_json(v: &Value) -> anyhow::Result<()> {
    emit(&format!("{}\n", serde_json::to_string_pretty(v)?))
}

/// Prints the JSON report of `experiment`: what it ran, then the fields of `results`.
fn print_report(
    experiment: &str,
    spec: &Spec,
    c: &ExperimentArgs,
    settings: &ExperimentSettings,
    results: Value,
) -> anyhow::Result<()> {
    let mut report = json!({
        "experiment": experiment,
        "spec": spec.name,
        "method": c.method,
        "trials": settings.trials,
        "seed": settings.seed,
        "max_calls": settings.max_calls,
        "stall_window": settings.stall_window,
    });
    if let (Value::Object(m), Value::Object(r)) = (&mut report, results) {
        m.extend(r);
    }
    print_json(&report)
}

/// A goal as `x 1.2, y 1.1`.
fn goal_text(spec: &Spec, goal: &[f64]) -> String {
    spec.problem
        .goal
        .iter()
        .zip(goal)
        .map(|(g, v)| format!("{} {v:.3}", g.component.name))
        .collect::<Vec<_>>()
        .join(", ")
}

fn goal_json(spec: &Spec, goal: &[f64]) -> Value {
    let names: Vec<String> = spec
        .problem
        .goal
        .iter()
        .map(|g| g.component.name.clone())
        .collect();
    crate::solve::named(&names, goal)
}

/// One text row of a leg summary (the header is [`SUMMARY_HEADER`]); a mean or median
/// of no reached legs as `—`.
fn summary_row(s: &LegSummary) -> String {
    format!(
        "{:>6.1} % {:>8} {:>8} {:>7} {:>9}   {:>3} ({}/{}) {:>6} {:>6} {:>7}   {}",
        100.0 * s.success_rate,
        fixed(s.mean_calls, 1),
        fixed(s.std_calls, 1),
        fixed(s.median_calls, 0),
        fixed(s.first_error.median, 3),
        s.cut_off,
        s.limit_cycles,
        s.spirals,
        s.plant_failures,
        s.jolted,
        s.stalled,
        if s.spiral_calls.median.is_finite() {
            format!(
                "{}/{}",
                fixed(s.spiral_calls.median, 0),
                fixed(s.spiral_calls.max, 0)
            )
        } else {
            "—".to_string()
        }
    )
}

const SUMMARY_HEADER: &str =
    " reached     mean      std  median 1st error   cut off (cycle/spiral) failed jolted stalled   spiral calls median/max";

fn cut_note(s: &LegSummary) -> Option<String> {
    match (s.cut_off, s.plant_failures) {
        (0, 0) => None,
        (c, 0) => Some(format!("{c} cut off")),
        (0, f) => Some(format!("{f} failed")),
        (c, f) => Some(format!("{c} cut off, {f} failed")),
    }
}
