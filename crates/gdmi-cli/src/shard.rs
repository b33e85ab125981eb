//! Sharded runs and results as they finish: `--shard I/N` does the goals i ≡ I (mod N)
//! of a run, with the same per-goal seeds as the whole run; `--results FILE.jsonl`
//! appends one JSON line per finished goal (flushed, so a killed job keeps what it did);
//! `--resume` skips the goals already in the file; `gdmi merge` reads the shards' files
//! and prints the whole run's report.
//!
//! A results file is JSON lines (docs/cluster.md):
//! - `{"line": "header", ...}` first: the format, gdmi's version, the command, the spec
//!   (its path and a hash of its text and problem), the run's settings and the shard;
//! - `{"line": "method", "method", "training"}` once per method, after its training;
//! - `{"line": "goal", "method", "item", "result"}` per finished goal, every number as
//!   it was computed (non-finite ones as `"NaN"`, `"inf"`, `"-inf"`);
//! - `{"line": "end", "wall_seconds": {method: seconds}}` when the shard finished.

use anyhow::{bail, Context};
use gdmi_core::{GoalOutcome, GoalResult, TrainingReport};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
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
pub fn parse_shard(s: &str) -> Result<ShardArg, String> {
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
        ));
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
                "SLURM_ARRAY_TASK_MIN" | "SLURM_ARRAY_TASK_ID" => env("SLURM_ARRAY_TASK_MIN")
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

/// A number as it was computed: finite ones as JSON numbers (read back to the bit),
/// others as the strings `NaN`, `inf`, `-inf`.
#[derive(Debug, Clone, Copy)]
struct Num(f64);

impl Serialize for Num {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let x = self.0;
        if x.is_finite() {
            s.serialize_f64(x)
        } else if x.is_nan() {
            s.serialize_str("NaN")
        } else if x > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Repr {
            N(f64),
            S(String),
        }
        match Repr::deserialize(d)? {
            Repr::N(x) => Ok(Num(x)),
            Repr::S(s) => match s.as_str() {
                "NaN" => Ok(Num(f64::NAN)),
                "inf" => Ok(Num(f64::INFINITY)),
                "-inf" => Ok(Num(f64::NEG_INFINITY)),
                _ => Err(serde::de::Error::custom(format!(
                    "`{s}` is not a number (expected a number, NaN, inf or -inf)"
                ))),
            },
        }
    }
}

fn nums(v: &[f64]) -> Vec<Num> {
    v.iter().copied().map(Num).collect()
}

fn floats(v: Vec<Num>) -> Vec<f64> {
    v.into_iter().map(|n| n.0).collect()
}

/// A goal's result as stored: everything [`GoalResult`] holds.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredResult {
    goal: Vec<Num>,
    outcome: GoalOutcome,
    plant_calls: usize,
    error: Num,
    action: Vec<Num>,
    reached_outcome: Vec<Num>,
    extras: Vec<(String, usize)>,
}

/// A counter's name as a `&'static str`, as methods name theirs: each distinct name is
/// kept once for the process.
fn intern(name: String) -> &'static str {
    static NAMES: Mutex<Vec<&'static str>> = Mutex::new(Vec::new());
    let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(n) = names.iter().find(|n| **n == name) {
        return n;
    }
    let leaked: &'static str = Box::leak(name.into_boxed_str());
    names.push(leaked);
    leaked
}

impl StoredResult {
    fn of(r: &GoalResult) -> Self {
        StoredResult {
            goal: nums(&r.goal),
            outcome: r.outcome.clone(),
            plant_calls: r.plant_calls,
            error: Num(r.error),
            action: nums(&r.action),
            reached_outcome: nums(&r.reached_outcome),
            extras: r
                .extras
                .0
                .iter()
                .map(|(k, v)| (k.to_string(), *v))
                .collect(),
        }
    }

    fn into_result(self) -> GoalResult {
        GoalResult {
            goal: floats(self.goal),
            outcome: self.outcome,
            plant_calls: self.plant_calls,
            error: self.error.0,
            action: floats(self.action),
            reached_outcome: floats(self.reached_outcome),
            extras: gdmi_core::Extras(
                self.extras
                    .into_iter()
                    .map(|(k, v)| (intern(k), v))
                    .collect(),
            ),
        }
    }
}

/// What identifies a run: a shard of it may be resumed, or merged with the others, only
/// when all of this but the shard's index agrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// [`FORMAT`].
    pub gdmi_results: u32,
    pub gdmi_version: String,
    /// `evaluate` or `compare`: whose report `gdmi merge` prints.
    pub command: String,
    /// The spec's path as the command was given it.
    pub spec: String,
    /// FNV-1a over the spec's text and its problem's fingerprint.
    pub spec_hash: String,
    /// The methods, in the order of the report (as the user named them).
    pub methods: Vec<String>,
    /// Everything else the results depend on: seed, goals, caps, settings, a model.
    pub run: serde_json::Value,
    pub shard: Shard,
}

impl Header {
    pub fn new(
        command: &str,
        spec_path: &Path,
        spec: &gdmi_spec::Spec,
        methods: Vec<String>,
        run: serde_json::Value,
        shard: Shard,
    ) -> anyhow::Result<Self> {
        let text = std::fs::read(spec_path)
            .with_context(|| format!("cannot read {}", spec_path.display()))?;
        Ok(Header {
            gdmi_results: FORMAT,
            gdmi_version: env!("CARGO_PKG_VERSION").to_string(),
            command: command.to_string(),
            spec: spec_path.display().to_string(),
            spec_hash: spec_hash(&text, spec),
            methods,
            run,
            shard,
        })
    }

    /// The number of goals of the whole run.
    pub fn goals(&self) -> usize {
        self.run["goals"].as_u64().unwrap_or(0) as usize
    }

    /// What differs from `other`, in words, the shard's index aside when `index` is false.
    fn differences(&self, other: &Header, index: bool) -> Vec<String> {
        let mut d = vec![];
        let mut field = |name: &str, a: String, b: String| {
            if a != b {
                d.push(format!("{name} `{a}` against `{b}`"));
            }
        };
        field(
            "format",
            self.gdmi_results.to_string(),
            other.gdmi_results.to_string(),
        );
        field(
            "gdmi version",
            self.gdmi_version.clone(),
            other.gdmi_version.clone(),
        );
        field("command", self.command.clone(), other.command.clone());
        field(
            "spec (hash of its text and problem)",
            self.spec_hash.clone(),
            other.spec_hash.clone(),
        );
        field("methods", self.methods.join(","), other.methods.join(","));
        if self.run != other.run {
            if let (Some(a), Some(b)) = (self.run.as_object(), other.run.as_object()) {
                for (k, v) in a {
                    let w = b.get(k).cloned().unwrap_or(serde_json::Value::Null);
                    field(k, v.to_string(), w.to_string());
                }
                for (k, w) in b {
                    if !a.contains_key(k) {
                        field(k, "null".into(), w.to_string());
                    }
                }
            }
        }
        field(
            "shard count",
            self.shard.count.to_string(),
            other.shard.count.to_string(),
        );
        if index {
            field(
                "shard",
                self.shard.index.to_string(),
                other.shard.index.to_string(),
            );
        }
        d
    }
}

/// FNV-1a (64 bit) over the spec file's bytes and its problem's fingerprint hash.
fn spec_hash(text: &[u8], spec: &gdmi_spec::Spec) -> String {
    let fingerprint = gdmi_spec::model::Fingerprint::of(spec).hash;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.iter().copied().chain([0]).chain(fingerprint.bytes()) {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "line", rename_all = "snake_case", deny_unknown_fields)]
enum Line {
    Header(Header),
    Method {
        method: String,
        training: Option<TrainingReport>,
    },
    Goal {
        method: String,
        item: usize,
        result: StoredResult,
    },
    End {
        wall_seconds: BTreeMap<String, f64>,
    },
}

/// One shard's file as read: its header, each method's training and goals by item.
pub struct ShardFile {
    pub path: PathBuf,
    pub header: Header,
    pub training: BTreeMap<String, Option<TrainingReport>>,
    pub goals: BTreeMap<(String, usize), GoalResult>,
    /// Wall seconds per method, summed over the sessions that finished.
    pub wall_seconds: BTreeMap<String, f64>,
    pub finished: bool,
    /// Bytes up to the end of the last whole line (a killed writer may leave a part).
    whole: u64,
}

impl ShardFile {
    /// Reads a results file; a last line cut short (the writer was killed mid-line) is
    /// left out, any other line that does not read is an error naming it.
    pub fn read(path: &Path) -> anyhow::Result<ShardFile> {
        let file = File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
        let mut reader = BufReader::new(file);
        let (mut header, mut training, mut goals, mut walls) =
            (None, BTreeMap::new(), BTreeMap::new(), BTreeMap::new());
        let (mut finished, mut whole, mut number) = (false, 0u64, 0usize);
        let mut buf = String::new();
        loop {
            buf.clear();
            let n = reader
                .read_line(&mut buf)
                .with_context(|| format!("cannot read {}", path.display()))?;
            if n == 0 {
                break;
            }
            number += 1;
            let complete = buf.ends_with('\n');
            let parsed: Result<Line, _> = serde_json::from_str(buf.trim_end());
            let line = match parsed {
                Ok(line) if complete => line,
                // The writer was killed while writing its last line.
                _ if !complete => break,
                Ok(_) => unreachable!(),
                Err(e) => bail!(
                    "{}:{number}: not a line of a gdmi results file: {e}",
                    path.display()
                ),
            };
            whole += n as u64;
            let at = || format!("{}:{number}", path.display());
            match line {
                Line::Header(h) if header.is_none() && number == 1 => header = Some(h),
                Line::Header(_) => bail!("{}: a second header", at()),
                _ if header.is_none() => {
                    bail!("{}: the file does not start with a header line", at())
                }
                Line::Method {
                    method,
                    training: t,
                } => {
                    training.insert(method, t);
                }
                Line::Goal {
                    method,
                    item,
                    result,
                } => {
                    let h = header.as_ref().expect("checked");
                    if !h.methods.contains(&method) {
                        bail!("{}: method `{method}` is not one of the run's", at());
                    }
                    if item >= h.goals() || item % h.shard.count != h.shard.index {
                        bail!(
                            "{}: goal {item} is not one of shard {}'s goals",
                            at(),
                            h.shard
                        );
                    }
                    if goals
                        .insert((method.clone(), item), result.into_result())
                        .is_some()
                    {
                        bail!("{}: goal {item} of {method} a second time", at());
                    }
                }
                Line::End { wall_seconds } => {
                    finished = true;
                    for (m, w) in wall_seconds {
                        *walls.entry(m).or_insert(0.0) += w;
                    }
                }
            }
        }
        let header =
            header.with_context(|| format!("{}: empty, no header line", path.display()))?;
        Ok(ShardFile {
            path: path.to_path_buf(),
            header,
            training,
            goals,
            wall_seconds: walls,
            finished,
            whole,
        })
    }

    /// The goals of the shard that the file lacks, per method.
    fn missing(&self) -> Vec<(String, usize)> {
        let items = self.header.shard.items(self.header.goals());
        let mut missing = vec![];
        for m in &self.header.methods {
            for &i in &items {
                if !self.goals.contains_key(&(m.clone(), i)) {
                    missing.push((m.clone(), i));
                }
            }
        }
        missing
    }
}

/// Where a run appends its lines, one write and a flush per line, from any thread.
pub struct Writer {
    file: Mutex<File>,
    path: PathBuf,
}

impl Writer {
    fn line(&self, line: &Line) -> anyhow::Result<()> {
        let mut text = serde_json::to_string(line)?;
        text.push('\n');
        let mut f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(text.as_bytes())
            .and_then(|()| f.flush())
            .with_context(|| format!("cannot write {}", self.path.display()))
    }

    pub fn method(&self, method: &str, training: Option<TrainingReport>) -> anyhow::Result<()> {
        self.line(&Line::Method {
            method: method.to_string(),
            training,
        })
    }

    pub fn goal(&self, method: &str, item: usize, result: &GoalResult) -> anyhow::Result<()> {
        self.line(&Line::Goal {
            method: method.to_string(),
            item,
            result: StoredResult::of(result),
        })
    }

    pub fn end(&self, wall_seconds: BTreeMap<String, f64>) -> anyhow::Result<()> {
        self.line(&Line::End { wall_seconds })?;
        let f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        f.sync_all()
            .with_context(|| format!("cannot write {}", self.path.display()))
    }
}

/// A run's results file, opened: new (its header written), or resumed (what it holds).
pub struct Opened {
    pub writer: Writer,
    /// The goals done before, by method and item (empty for a new file).
    pub done: BTreeMap<(String, usize), GoalResult>,
}

/// Opens `path` for a run with `header`: a new file, or with `resume` an existing one
/// whose header must be this run's (another spec, seed, method, shard or version is
/// refused, naming what differs); a last line cut short is cut off. Without `resume` an
/// existing file is refused: nothing in it is lost.
pub fn open(path: &Path, header: &Header, resume: bool) -> anyhow::Result<Opened> {
    let exists = path.exists();
    if exists && !resume {
        bail!(
            "{} exists: give --resume to go on with it, or another --results file",
            path.display()
        );
    }
    let mut done = BTreeMap::new();
    let file = if exists {
        let old = ShardFile::read(path)?;
        let d = old.header.differences(header, true);
        if !d.is_empty() {
            bail!(
                "{}: cannot resume another run's results: {}",
                path.display(),
                d.join("; ")
            );
        }
        done = old.goals;
        let f = OpenOptions::new()
            .write(true)
            .open(path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        f.set_len(old.whole)
            .with_context(|| format!("cannot write {}", path.display()))?;
        drop(f);
        OpenOptions::new()
            .append(true)
            .open(path)
            .with_context(|| format!("cannot write {}", path.display()))?
    } else {
        OpenOptions::new()
            .append(true)
            .create_new(true)
            .open(path)
            .with_context(|| format!("cannot create {}", path.display()))?
    };
    let writer = Writer {
        file: Mutex::new(file),
        path: path.to_path_buf(),
    };
    if !exists {
        writer.line(&Line::Header(header.clone()))?;
    }
    Ok(Opened { writer, done })
}

/// The shards of one run, checked whole: every shard once, each complete, all of the
/// same run.
pub struct Merged {
    pub header: Header,
    pub training: BTreeMap<String, Option<TrainingReport>>,
    /// Per method, in the header's order: every goal's result in goal order.
    pub results: Vec<(String, Vec<GoalResult>)>,
    pub wall_seconds: BTreeMap<String, f64>,
}

/// Reads and checks the shards' files: refuses a missing, duplicated or unfinished
/// shard and one of another run (another spec, seed, method or gdmi version), naming it.
pub fn merge(paths: &[PathBuf]) -> anyhow::Result<Merged> {
    let files = paths
        .iter()
        .map(|p| ShardFile::read(p))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let Some(first) = files.first() else {
        bail!("name the shards' results files");
    };
    let count = first.header.shard.count;
    let mut by_index: Vec<Option<&ShardFile>> = vec![None; count];
    for f in &files {
        let d = f.header.differences(&first.header, false);
        if !d.is_empty() {
            bail!(
                "{} is not a shard of the run of {}: {}",
                f.path.display(),
                first.path.display(),
                d.join("; ")
            );
        }
        let i = f.header.shard.index;
        if let Some(other) = by_index[i] {
            bail!(
                "shard {} twice: {} and {}",
                f.header.shard,
                other.path.display(),
                f.path.display()
            );
        }
        by_index[i] = Some(f);
    }
    let absent: Vec<String> = (0..count)
        .filter(|i| by_index[*i].is_none())
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !absent.is_empty() {
        let (noun, verb) = if absent.len() == 1 {
            ("shard", "is")
        } else {
            ("shards", "are")
        };
        bail!(
            "{noun} {} of the run of {} {verb} missing (no results file of {} was named)",
            absent.join(", "),
            first.path.display(),
            if absent.len() == 1 { "it" } else { "them" }
        );
    }
    for f in &files {
        let missing = f.missing();
        if let Some((m, i)) = missing.first() {
            bail!(
                "{} (shard {}) is not finished: {} goals are missing, the first goal {i} of {m}; \
                 run the shard again with --resume",
                f.path.display(),
                f.header.shard,
                missing.len()
            );
        }
        if !f.finished {
            bail!(
                "{} (shard {}) holds all its goals but no end line; run the shard again with --resume",
                f.path.display(),
                f.header.shard
            );
        }
        for (m, t) in &f.training {
            if first.training.get(m) != Some(t) {
                bail!(
                    "{} and {} trained {m} differently (the runs are not the same)",
                    f.path.display(),
                    first.path.display()
                );
            }
        }
    }
    let header = first.header.clone();
    let n = header.goals();
    let mut results = vec![];
    for m in &header.methods {
        let list = (0..n)
            .map(|i| {
                let f = by_index[i % count].expect("every shard is there");
                f.goals[&(m.clone(), i)].clone()
            })
            .collect();
        results.push((m.clone(), list));
    }
    let mut walls = BTreeMap::new();
    for f in &files {
        for (m, w) in &f.wall_seconds {
            *walls.entry(m.clone()).or_insert(0.0) += w;
        }
    }
    Ok(Merged {
        header,
        training: first.training.clone(),
        results,
        wall_seconds: walls,
    })
}

/// A command's shard and its `--results` file, once opened.
pub struct Sink {
    pub shard: Shard,
    opened: Option<Opened>,
    walls: Mutex<BTreeMap<String, f64>>,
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
            Some(path) => Some(open(path, &header(shard)?, flags.resume)?),
            None => None,
        };
        Ok(Sink {
            shard,
            opened,
            walls: Mutex::new(BTreeMap::new()),
        })
    }

    /// Records a method's training (before its goals).
    pub fn training(&self, method: &str, training: Option<TrainingReport>) -> anyhow::Result<()> {
        match &self.opened {
            Some(o) => o.writer.method(method, training),
            None => Ok(()),
        }
    }

    /// This shard's goals of `method` out of `n`, in goal order: those the results file
    /// already holds are taken from it, `solve` runs the others (the items it is given,
    /// calling its callback with each finished one, which is then written). A goal cut
    /// short by Ctrl-C is not written: a resumed run does it again.
    pub fn goals(
        &self,
        method: &str,
        n: usize,
        solve: impl FnOnce(&[usize], &(dyn Fn(usize, &GoalResult) + Sync)) -> Vec<GoalResult>,
    ) -> anyhow::Result<Vec<GoalResult>> {
        let start = std::time::Instant::now();
        let items = self.shard.items(n);
        let done = self.opened.as_ref().map(|o| &o.done);
        let held = |i: &usize| done.and_then(|d| d.get(&(method.to_string(), *i)));
        let todo: Vec<usize> = items
            .iter()
            .copied()
            .filter(|i| held(i).is_none())
            .collect();
        let failed: Mutex<Option<anyhow::Error>> = Mutex::new(None);
        let record = |i: usize, r: &GoalResult| {
            let Some(o) = &self.opened else { return };
            if matches!(r.outcome, GoalOutcome::Interrupted) {
                return;
            }
            if let Err(e) = o.writer.goal(method, i, r) {
                let mut f = failed.lock().unwrap_or_else(|e| e.into_inner());
                f.get_or_insert(e);
                gdmi_core::status::interrupt();
            }
        };
        let fresh = solve(&todo, &record);
        if let Some(e) = failed.into_inner().unwrap_or_else(|e| e.into_inner()) {
            return Err(e);
        }
        let mut fresh = todo.iter().copied().zip(fresh).collect::<BTreeMap<_, _>>();
        *self
            .walls
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .entry(method.to_string())
            .or_insert(0.0) += start.elapsed().as_secs_f64();
        Ok(items
            .iter()
            .map(|i| match held(i) {
                Some(r) => r.clone(),
                None => fresh.remove(i).expect("solved"),
            })
            .collect())
    }

    /// Ends the results file (when the run was not interrupted): its end line with the
    /// wall seconds spent per method in this session.
    pub fn finish(&self) -> anyhow::Result<()> {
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
