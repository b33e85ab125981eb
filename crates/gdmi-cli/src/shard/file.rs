//! The results file: JSON lines, a header first (docs/cluster.md), and one file read
//! back. [`super::append`] writes one (new, or resumed); [`super::merged`] checks and
//! merges the files of a run's shards.

use super::stored::{item_of, Item, Num, StoredDiagnosis, StoredResult, StoredScenario};
use super::{Shard, FORMAT};
use anyhow::{bail, Context};
use gdmi_core::TrainingReport;
use gdmi_diagnosis::threshold::DetectionLimits;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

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
    /// An experiment's command line as this shard was given it (for `gdmi merge` to run
    /// the experiment again on the records); not part of the run's identity, which is
    /// `run.command`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub argv: Option<Vec<String>>,
}

impl Header {
    pub fn new(
        command: &str,
        spec: &gdmi_spec::Spec,
        methods: Vec<String>,
        run: serde_json::Value,
        shard: Shard,
    ) -> anyhow::Result<Self> {
        Ok(Header {
            gdmi_results: FORMAT,
            gdmi_version: env!("CARGO_PKG_VERSION").to_string(),
            command: command.to_string(),
            spec: spec.path.display().to_string(),
            spec_hash: spec_hash_of(spec)?,
            methods,
            run,
            shard,
            argv: None,
        })
    }

    /// The number of items of the whole run: its goals, or its scenarios.
    pub fn items(&self) -> usize {
        let n = &self.run;
        n["goals"]
            .as_u64()
            .or(n["scenarios"].as_u64())
            .or(n["jobs"].as_u64())
            .unwrap_or(0) as usize
    }

    /// The keys the run's items are under: its methods for goals, one empty key else.
    pub fn keys(&self) -> Vec<String> {
        if self.methods.is_empty() {
            vec![String::new()]
        } else {
            self.methods.clone()
        }
    }

    /// What differs from `other`, in words, the shard's index aside when `index` is false.
    pub(super) fn differences(&self, other: &Header, index: bool) -> Vec<String> {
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

/// [`spec_hash`] of a loaded spec, its text read again from where it was loaded.
pub fn spec_hash_of(spec: &gdmi_spec::Spec) -> anyhow::Result<String> {
    let text = std::fs::read(&spec.path)
        .with_context(|| format!("cannot read {}", spec.path.display()))?;
    Ok(spec_hash(&text, spec))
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

/// One line of a results file.
#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "line", rename_all = "snake_case", deny_unknown_fields)]
pub enum Line {
    Header(Header),
    /// A method's training, before its goals.
    Method {
        method: String,
        training: Option<TrainingReport>,
    },
    /// The detection limits an evaluation's threshold prior draws from.
    Limits {
        limits: DetectionLimits,
    },
    Goal {
        method: String,
        item: usize,
        result: StoredResult,
    },
    /// A diagnosed scenario (`diagnosis` absent when it could not be simulated).
    Scenario {
        item: usize,
        scenario: StoredScenario,
        diagnosis: Option<StoredDiagnosis>,
    },
    /// A simulated training scenario (`scenario` absent when it failed).
    Simulated {
        item: usize,
        calls: usize,
        scenario: Option<StoredScenario>,
        symptoms: Option<Vec<Num>>,
    },
    /// A job of an experiment (a trial, or a cell's trial): its record.
    Job {
        item: usize,
        record: serde_json::Value,
    },
    End {
        wall_seconds: BTreeMap<String, f64>,
    },
}

/// One shard's file as read: its header, each method's training, its items by key and
/// index.
pub struct ShardFile {
    pub path: PathBuf,
    pub header: Header,
    pub training: BTreeMap<String, Option<TrainingReport>>,
    pub limits: Option<DetectionLimits>,
    pub items: BTreeMap<(String, usize), Item>,
    /// Wall seconds per method, summed over the sessions that finished.
    pub wall_seconds: BTreeMap<String, f64>,
    pub finished: bool,
    /// Bytes up to the end of the last whole line (a killed writer may leave a part).
    pub(super) whole: u64,
}

impl ShardFile {
    /// Reads a results file; a last line cut short (the writer was killed mid-line) is
    /// left out, any other line that does not read is an error naming it.
    pub fn read(path: &Path) -> anyhow::Result<ShardFile> {
        let file = File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
        let mut reader = BufReader::new(file);
        let (mut header, mut training, mut items, mut walls) =
            (None, BTreeMap::new(), BTreeMap::new(), BTreeMap::new());
        let mut limits = None;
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
                Line::Limits { limits: l } => limits = Some(l),
                Line::End { wall_seconds } => {
                    finished = true;
                    for (m, w) in wall_seconds {
                        *walls.entry(m).or_insert(0.0) += w;
                    }
                }
                line => {
                    let h = header.as_ref().expect("checked");
                    let (key, item, value) = item_of(line).expect("an item's line");
                    if !h.keys().contains(&key) {
                        bail!("{}: method `{key}` is not one of the run's", at());
                    }
                    if item >= h.items() || item % h.shard.count != h.shard.index {
                        bail!("{}: item {item} is not one of shard {}'s", at(), h.shard);
                    }
                    let what = if key.is_empty() {
                        String::new()
                    } else {
                        format!(" of {key}")
                    };
                    if items.insert((key, item), value).is_some() {
                        bail!("{}: item {item}{what} a second time", at());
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
            limits,
            items,
            wall_seconds: walls,
            finished,
            whole,
        })
    }

    /// The items of the shard that the file lacks, per key.
    pub(super) fn missing(&self) -> Vec<(String, usize)> {
        let items = self.header.shard.items(self.header.items());
        let mut missing = vec![];
        for m in &self.header.keys() {
            for &i in &items {
                if !self.items.contains_key(&(m.clone(), i)) {
                    missing.push((m.clone(), i));
                }
            }
        }
        missing
    }
}
