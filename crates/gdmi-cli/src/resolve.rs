//! Raw flags resolved once against the loaded spec (ripgrep's low and high arguments):
//! every value a flag leaves out is taken from the spec here and nowhere else, so a
//! command works with checked [`RunArgs`] only.
//!
//! Counts are checked once each: a flag's by clap (`at_least_one`), a spec field's by
//! gdmi-spec when the spec loads.

use crate::cli::{Format, RunFlags};
use anyhow::Context;
use gdmi_spec::{DiagnosisSpec, Spec};
use std::path::Path;

/// An error whose message is already what the user should read (a spec's
/// `FILE:LINE:COL: message`): printed as it is, without `error: `, and exit code 2.
#[derive(Debug)]
pub struct AsIs(pub String);

impl std::fmt::Display for AsIs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for AsIs {}

/// Loads and checks a spec; its error is printed as gdmi-spec words it.
/// A plant that runs out of process is started here, and its hello checked against the
/// spec, before any work: a worker that serves another plant is bad input; one that
/// crashes or hangs is the plant's failure, said as a warning (each call of the run then
/// tries a new worker, and reports the goals it cannot serve).
pub fn load_spec(path: &Path) -> anyhow::Result<Spec> {
    let spec = gdmi_spec::load(path).map_err(|e| AsIs(e.to_string()))?;
    match spec.start_plant() {
        Ok(_) => {}
        Err(e) if e.mismatch => return Err(AsIs(e.error.to_string()).into()),
        Err(e) => eprintln!("warning: {} (the run goes on)", e.error),
    }
    Ok(spec)
}

/// [`load_spec`] for `gdmi check`: a plant that does not start is an error too.
pub fn load_spec_strict(path: &Path) -> anyhow::Result<Spec> {
    let spec = gdmi_spec::load(path).map_err(|e| AsIs(e.to_string()))?;
    spec.start_plant().map_err(|e| AsIs(e.error.to_string()))?;
    Ok(spec)
}

/// The flags of a command that default to a value of the spec; `None` where the command
/// has no such flag or the user gave none.
#[derive(Debug, Default, Clone, Copy)]
pub struct Overrides {
    /// `--max-calls`: plant-call cap per goal.
    pub max_calls: Option<usize>,
    /// `--goals`: number of random goals.
    pub goals: Option<usize>,
    /// `--refine-calls`: plant calls a diagnosis may spend refining.
    pub refine_calls: Option<usize>,
    /// `--jobs`: worker threads.
    pub jobs: Option<usize>,
}

/// A command's arguments once resolved against its spec.
pub struct RunArgs {
    pub spec: Spec,
    /// `--seed`, else the spec's `solver.seed`.
    pub seed: u64,
    pub format: Format,
    /// `--max-calls`, else the spec's `solver.max_calls`.
    pub max_calls: usize,
    /// `--goals`, else the spec's `evaluation.goals`.
    pub goals: usize,
    /// `--refine-calls`, else the spec's `diagnosis.refine_calls` (0 without a
    /// `diagnosis:` block).
    pub refine_calls: usize,
    /// `--jobs` (`None`: one worker per core).
    pub jobs: Option<usize>,
}

impl RunArgs {
    /// Loads the spec at `path` and fills every flag left out from it.
    pub fn resolve(path: &Path, run: &RunFlags, o: Overrides) -> anyhow::Result<RunArgs> {
        let spec = load_spec(path)?;
        let spec_refine = spec.diagnosis.as_ref().map_or(0, |d| d.refine_calls);
        Ok(RunArgs {
            seed: run.seed.unwrap_or(spec.seed),
            format: run.format,
            max_calls: o.max_calls.unwrap_or(spec.max_calls),
            goals: o.goals.unwrap_or(spec.evaluation_goals),
            refine_calls: o.refine_calls.unwrap_or(spec_refine),
            jobs: o.jobs,
            spec,
        })
    }

    /// The worker pool: `jobs` threads, else one per core.
    /// The worker threads for `items` work items: `--jobs` (default: one per core), but
    /// never more threads than items (`--jobs 10000` for 4 goals starts 4).
    pub fn pool(&self, items: usize) -> anyhow::Result<rayon::ThreadPool> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads(self.jobs, items))
            .build()
            .context("cannot start the worker threads")
    }

    /// The diagnosis part of the spec, or an error saying it is not a diagnosis spec.
    pub fn diagnosis(&self) -> anyhow::Result<&DiagnosisSpec> {
        diagnosis_part(&self.spec)
    }

    /// The goals of `gdmi solve`: the `--goal` flags parsed in the order of the spec's
    /// goal components, else the spec's own goals; an error when there are none.
    pub fn solve_goals(&self, flags: &[String]) -> anyhow::Result<Vec<Vec<f64>>> {
        let spec = &self.spec;
        let goals = if flags.is_empty() {
            spec.goals.clone()
        } else {
            flags
                .iter()
                .map(|g| spec.parse_goal(g))
                .collect::<Result<Vec<_>, _>>()
                .map_err(anyhow::Error::msg)?
        };
        if goals.is_empty() {
            anyhow::bail!(
                "{}: the spec declares no goals; give one with --goal {}",
                spec.path.display(),
                spec.goal_names().join(",")
            );
        }
        Ok(goals)
    }
}

/// `--calls` or `--training-calls` within what training may keep in memory
/// ([`gdmi_spec::limits::training_memory`]), the flag named.
pub fn training_budget(spec: &Spec, calls: usize, flag: &str) -> anyhow::Result<()> {
    gdmi_spec::limits::training_memory(&spec.problem, calls)
        .map_err(|e| anyhow::anyhow!("{flag}: {e}"))
}

/// The diagnosis part of `spec`, or an error saying the spec is not a diagnosis spec.
pub fn diagnosis_part(spec: &Spec) -> anyhow::Result<&DiagnosisSpec> {
    spec.diagnosis.as_ref().with_context(|| {
        format!(
            "{} is not a diagnosis spec (it has no `diagnosis:` block)",
            spec.path.display()
        )
    })
}

/// Worker threads for `items` work items with `--jobs` `jobs` (default: one per core):
/// never more than the items, never none.
fn threads(jobs: Option<usize>, items: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    jobs.unwrap_or(cores).min(items).max(1)
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_more_threads_than_work_items() {
        assert_eq!(super::threads(Some(10_000), 4), 4);
        assert_eq!(super::threads(Some(3), 1000), 3);
        assert_eq!(super::threads(Some(8), 0), 1);
        assert!(super::threads(None, 1) == 1);
    }
}
