//! Sharded runs and results as they finish: `--shard I/N` does the goals i ≡ I (mod N)
//! of a run, with the same per-goal seeds as the whole run; `--results FILE.jsonl`
//! appends one JSON line per finished goal (flushed, so a killed job keeps what it did);
//! `--resume` skips the goals already in the file; `gdmi merge` reads the shards' files
//! and prints the whole run's report.
//!
//! The same holds for the scenarios of `evaluate --scenarios` and the training scenarios
//! `gdmi simulate` writes for `gdmi train --dataset`.
//!
//! A results file is JSON lines (docs/cluster.md):
//! - `{"line": "header", ...}` first: the format, gdmi's version, the command, the spec
//!   (its path and a hash of its text and problem), the run's settings and the shard;
//! - `{"line": "method", "method", "training"}` once per method, after its training;
//!   `{"line": "limits", ...}`, the detection limits of a threshold prior;
//! - one line per finished item, every number as it was computed (non-finite ones as
//!   `"NaN"`, `"inf"`, `"-inf"`): `{"line": "goal", "method", "item", "result"}`,
//!   `{"line": "scenario", "item", "scenario", "diagnosis"}` or
//!   `{"line": "simulated", "item", "calls", "scenario", "symptoms"}`;
//! - `{"line": "end", "wall_seconds": {method: seconds}}` when the shard finished.

mod append;
mod file;
mod merged;
mod stored;

pub use file::{spec_hash_of, Header, Line};
pub use merged::{merge, Merged};
pub use stored::{Item, Record};

use anyhow::{bail, Context};
use gdmi_core::TrainingReport;
use gdmi_diagnosis::threshold::DetectionLimits;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Mutex;

/// The results file's format version.
pub const FORMAT: u32 = 1;

/// Which work items a process does: item i when i mod `count` = `index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// The whole run.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// The items of `n` this shard does, in order.
    pub fn items(&self, n: usize) -> Vec<usize> {
        (self.index..n).step_by(self.count).collect()
    }

    pub fn is_all(&self) -> bool {
        self.count == 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// `--shard` as given: `I/N`, or `auto/N` (I from the array runner's environment).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardArg {
    Fixed(Shard),
    Auto { count: usize },
}

/// The most shards a run may be cut into.
pub const MAX_SHARDS: usize = 1_000_000;

/// Parses `I/N` or `auto/N` (clap's value parser).
pub fn parse_shard(s: &str) -> Result<ShardArg, crate::cli::FlagValueError> {
    let usage = "expected I/N (this is shard I of N, I from 0 to N-1) or auto/N";
    let (i, n) = s.split_once('/').ok_or_else(|| format!("`{s}`: {usage}"))?;
    let n: usize = n
        .trim()
        .parse()
        .ok()
        .filter(|n| (1..=MAX_SHARDS).contains(n))
        .ok_or_else(|| format!("`{s}`: N must be a whole number from 1 to {MAX_SHARDS}"))?;
    if i.trim() == "auto" {
        return Ok(ShardArg::Auto { count: n });
    }
    let i: usize = i.trim().parse().map_err(|_| format!("`{s}`: {usage}"))?;
    if i >= n {
        return Err(format!(
            "`{s}`: shard {i} of {n} does not exist (shards are numbered 0 to {})",
            n - 1
        )
        .into());
    }
    Ok(ShardArg::Fixed(Shard { index: i, count: n }))
}

/// The environment variables `auto/N` reads, in order, with the runner they come from.
pub const AUTO_VARIABLES: [(&str, &str); 3] = [
    ("GDMI_SHARD_INDEX", "gdmi"),
    ("SLURM_ARRAY_TASK_ID", "a Slurm job array"),
    ("JOB_COMPLETION_INDEX", "a Kubernetes Indexed Job"),
];

impl ShardArg {
    /// The shard, `auto` read from `env` (the process environment in use): for Slurm,
    /// the task id less `SLURM_ARRAY_TASK_MIN`, so `--array=1-4` is shards 0 to 3.
    pub fn resolve(self, env: &dyn Fn(&str) -> Option<String>) -> anyhow::Result<Shard> {
        let count = match self {
            ShardArg::Fixed(s) => return Ok(s),
            ShardArg::Auto { count } => count,
        };
        for (var, runner) in AUTO_VARIABLES {
            let Some(value) = env(var) else { continue };
            let id: usize = value.trim().parse().with_context(|| {
                format!("--shard auto/{count}: {var}=`{value}` is not a whole number")
            })?;
            let min = match var {
                "SLURM_ARRAY_TASK_ID" => env("SLURM_ARRAY_TASK_MIN")
                    .and_then(|m| m.trim().parse::<usize>().ok())
                    .unwrap_or(0),
                _ => 0,
            };
            let index = id
                .checked_sub(min)
                .filter(|i| *i < count)
                .with_context(|| {
                    format!(
                    "--shard auto/{count}: {var}={id} (from {runner}) is not a shard of {count} \
                     (the array must run {count} tasks, numbered from {min})"
                )
                })?;
            return Ok(Shard { index, count });
        }
        let names: Vec<&str> = AUTO_VARIABLES.iter().map(|(v, _)| *v).collect();
        bail!(
            "--shard auto/{count}: none of {} is set; give the shard as I/{count}",
            names.join(", ")
        )
    }
}

/// A command's shard and its `--results` file, once opened.
pub struct Sink {
    pub shard: Shard,
    opened: Option<append::Opened>,
    walls: Mutex<BTreeMap<String, f64>>,
    /// The first line that could not be written (the run was then stopped).
    failed: Mutex<Option<anyhow::Error>>,
}

impl Sink {
    /// The shard of `flags` (auto resolved from the environment) and its results file,
    /// opened with the header `header` makes for the shard.
    pub fn open(
        flags: &crate::cli::ShardFlags,
        header: impl FnOnce(Shard) -> anyhow::Result<Header>,
    ) -> anyhow::Result<Sink> {
        let shard = match flags.shard {
            Some(arg) => arg.resolve(&|v| std::env::var(v).ok())?,
            None => Shard::ALL,
        };
        let opened = match &flags.results {
            Some(path) => Some(append::open(path, &header(shard)?, flags.resume)?),
            None => None,
        };
        Ok(Sink {
            shard,
            opened,
            walls: Mutex::new(BTreeMap::new()),
            failed: Mutex::new(None),
        })
    }

    /// Records a method's training (before its goals).
    pub fn training(&self, method: &str, training: Option<TrainingReport>) -> anyhow::Result<()> {
        self.line(Line::Method {
            method: method.to_string(),
            training,
        })
    }

    /// The detection limits a resumed file holds (measured by the run before).
    pub fn held_limits(&self) -> Option<&DetectionLimits> {
        self.opened.as_ref().and_then(|o| o.limits.as_ref())
    }

    /// Records the detection limits of a threshold prior (once per file).
    pub fn limits(&self, limits: &DetectionLimits) -> anyhow::Result<()> {
        if self.held_limits().is_some() {
            return Ok(());
        }
        self.line(Line::Limits {
            limits: limits.clone(),
        })
    }

    fn line(&self, line: Line) -> anyhow::Result<()> {
        match &self.opened {
            Some(o) => o.writer.line(&line),
            None => Ok(()),
        }
    }

    /// This shard's items of `n` (under `key`: a goal's method, else empty), in order:
    /// those the results file already holds are taken from it, `solve` runs the others
    /// (the items it is given, calling its callback with each finished one, which is then
    /// written). Nothing finishing after Ctrl-C is written: a resumed run does it again.
    pub fn items<T: Record>(
        &self,
        key: &str,
        n: usize,
        solve: impl FnOnce(&[usize], &(dyn Fn(usize, &T) + Sync)) -> Vec<T>,
    ) -> anyhow::Result<Vec<T>> {
        let start = std::time::Instant::now();
        let items = self.shard.items(n);
        let held = |i: &usize| self.held(key, *i).and_then(T::of_item);
        let todo: Vec<usize> = items
            .iter()
            .copied()
            .filter(|i| held(i).is_none())
            .collect();
        let record = |i: usize, r: &T| {
            if let Some(line) = r.line(key, i) {
                self.write(&line);
            }
        };
        let fresh = solve(&todo, &record);
        if let Some(e) = self.failed.lock().unwrap_or_else(|e| e.into_inner()).take() {
            return Err(e);
        }
        let mut fresh = todo.iter().copied().zip(fresh).collect::<BTreeMap<_, _>>();
        *self
            .walls
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .entry(key.to_string())
            .or_insert(0.0) += start.elapsed().as_secs_f64();
        Ok(items
            .iter()
            .map(|i| match held(i) {
                Some(r) => {
                    if r.plant_failed() {
                        gdmi_core::status::note_failed_call();
                    }
                    r.clone()
                }
                None => fresh.remove(i).expect("solved"),
            })
            .collect())
    }

    /// The item a results file held from before under `key`, index `i`.
    pub fn held(&self, key: &str, i: usize) -> Option<&Item> {
        self.opened
            .as_ref()
            .and_then(|o| o.done.get(&(key.to_string(), i)))
    }

    /// Writes `line` (nothing without a results file, or once the run was stopped);
    /// a line that cannot be written stops the run, and [`Self::finish`] reports it.
    pub fn write(&self, line: &Line) {
        let Some(o) = &self.opened else { return };
        if gdmi_core::status::interrupted() {
            return;
        }
        if let Err(e) = o.writer.line(line) {
            let mut f = self.failed.lock().unwrap_or_else(|e| e.into_inner());
            f.get_or_insert(e);
            gdmi_core::status::interrupt();
        }
    }

    /// Ends the results file (when the run was not interrupted): its end line with the
    /// wall seconds spent per method in this session.
    pub fn finish(&self) -> anyhow::Result<()> {
        if let Some(e) = self.failed.lock().unwrap_or_else(|e| e.into_inner()).take() {
            return Err(e);
        }
        match &self.opened {
            Some(o) if !gdmi_core::status::interrupted() => {
                let walls = self.walls.lock().unwrap_or_else(|e| e.into_inner()).clone();
                o.writer.end(walls)
            }
            _ => Ok(()),
        }
    }
}

/// FNV-1a (64 bit, hex) over a file's bytes: a model a run starts from is part of what
/// identifies the run.
pub fn file_hash(path: &Path) -> anyhow::Result<String> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    Ok(format!("{h:016x}"))
}
