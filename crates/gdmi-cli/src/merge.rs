//! `gdmi merge`: the shards' results files of one `evaluate` or `compare` run, checked
//! whole (crate::shard::merge), reported as the unsharded run reports itself.

use crate::cli::MergeArgs;
use anyhow::{bail, Context};
use std::path::PathBuf;
use std::process::ExitCode;

pub fn run(args: MergeArgs) -> anyhow::Result<ExitCode> {
    let merged = crate::shard::merge(&args.files)?;
    let h = &merged.header;
    let path = args.spec.clone().unwrap_or_else(|| PathBuf::from(&h.spec));
    let spec = gdmi_spec::load(&path).map_err(|e| crate::resolve::AsIs(e.to_string()))?;
    let again = crate::shard::Header::new(
        &h.command,
        &path,
        &spec,
        h.methods.clone(),
        h.run.clone(),
        h.shard,
    )?;
    if again.spec_hash != h.spec_hash {
        bail!(
            "{} is not the spec the shards ran (its text or problem differs); give that one with --spec",
            path.display()
        );
    }
    let (seed, max_calls) = (h.run["seed"].as_u64(), h.run["max_calls"].as_u64());
    let (Some(seed), Some(max_calls)) = (seed, max_calls) else {
        bail!(
            "{}: the header has no seed or max_calls",
            args.files[0].display()
        );
    };
    let max_calls = max_calls as usize;
    let wall = |m: &str| merged.wall_seconds.get(m).copied().unwrap_or(0.0);
    let training = |m: &str| merged.training.get(m).copied().flatten();
    match h.command.as_str() {
        "evaluate" => {
            let (method, results) = &merged.results[0];
            let head = crate::evaluate::Head {
                method,
                seed,
                max_calls,
                training: training(method),
                shard: None,
            };
            crate::evaluate::report(
                &spec,
                &head,
                results,
                wall(method),
                args.format,
                args.csv.as_deref(),
            )?;
        }
        "compare" => {
            let rows: Vec<crate::compare::Row> = merged
                .results
                .into_iter()
                .map(|(method, results)| crate::compare::Row {
                    training_calls: training(&method).map_or(0, |t| t.plant_calls),
                    training: training(&method),
                    wall_seconds: wall(&method),
                    method,
                    results,
                })
                .collect();
            let head = crate::compare::Head {
                goals: h.goals(),
                seed,
                max_calls,
                shard: None,
            };
            crate::compare::report(
                &spec,
                &head,
                &rows,
                args.format,
                args.csv.as_deref(),
                args.plot.as_deref(),
            )?;
        }
        other => {
            return Err(anyhow::anyhow!("`{other}` runs cannot be merged"))
                .with_context(|| format!("{}", args.files[0].display()))
        }
    }
    Ok(ExitCode::SUCCESS)
}
