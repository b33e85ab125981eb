//! `gdmi merge`'s reading: the files of a run's shards, checked to be every shard once,
//! each finished and all of one run, merged into the whole run's items.

use super::file::{Header, ShardFile};
use super::stored::Item;
use anyhow::bail;
use gdmi_core::TrainingReport;
use gdmi_diagnosis::threshold::DetectionLimits;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The shards of one run, checked whole: every shard once, each complete, all of the
/// same run.
pub struct Merged {
    pub header: Header,
    pub training: BTreeMap<String, Option<TrainingReport>>,
    pub limits: Option<DetectionLimits>,
    /// Per key (method), in the header's order: every item in order.
    pub items: Vec<(String, Vec<Item>)>,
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
            let of = if m.is_empty() {
                String::new()
            } else {
                format!(" of {m}")
            };
            let which = match missing.len() {
                1 => format!("1 item is missing, item {i}{of}"),
                n => format!("{n} items are missing, the first item {i}{of}"),
            };
            bail!(
                "{} (shard {}) is not finished: {which}; run the shard again with --resume",
                f.path.display(),
                f.header.shard,
            );
        }
        if !f.finished {
            bail!(
                "{} (shard {}) holds all its items but no end line; run the shard again with --resume",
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
    if files.iter().any(|f| f.limits != first.limits) {
        bail!("the shards measured other detection limits (the runs are not the same)");
    }
    let header = first.header.clone();
    let n = header.items();
    let mut items = vec![];
    for m in header.keys() {
        let list = (0..n)
            .map(|i| {
                let f = by_index[i % count].expect("every shard is there");
                f.items[&(m.clone(), i)].clone()
            })
            .collect();
        items.push((m, list));
    }
    let mut walls = BTreeMap::new();
    for f in &files {
        for (m, w) in &f.wall_seconds {
            *walls.entry(m.clone()).or_insert(0.0) += w;
        }
    }
    // The plant failures the shards met count for the exit code, as in the whole run.
    let failures = items
        .iter()
        .flat_map(|(_, l)| l)
        .filter(|i: &&Item| i.plant_failed())
        .count()
        + first
            .training
            .values()
            .flatten()
            .map(|t| t.plant_failures)
            .sum::<usize>();
    for _ in 0..failures {
        gdmi_core::status::note_failed_call();
    }
    Ok(Merged {
        header,
        training: first.training.clone(),
        limits: first.limits.clone(),
        items,
        wall_seconds: walls,
    })
}
