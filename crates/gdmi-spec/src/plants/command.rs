//! `kind: command`: any simulator that speaks the plant protocol
//! (`docs/plant-protocol.md`) in a child process, one per job; a crash or a hang there
//! is a failed plant call, never gdmi's.

use super::{Bound, Components, Kind, PlantBinding, PlantWorker};
use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::Num;
use gdmi_worker::{WorkerFactory, WorkerSpec};
use serde::de::IgnoredAny;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Duration;

/// How long a worker has by default to say hello [s].
pub const STARTUP_TIMEOUT: f64 = 30.0;

/// `plant:` of `kind: command`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCommand {
    #[serde(rename = "kind")]
    _kind: IgnoredAny,
    /// The program and its arguments, e.g. `[python3, sim.py]` (the program is looked
    /// up on `PATH` unless it has a `/`).
    pub command: Option<Vec<String>>,
    /// The worker's working folder, relative to the spec's (default: the spec's).
    pub cwd: Option<String>,
    /// Variables added to the worker's environment.
    pub env: Option<BTreeMap<String, String>>,
    /// Limit of one plant call [s] (default: none).
    pub timeout: Option<Num>,
    /// Limit of a worker's start, up to its hello [s] (default 30).
    pub startup_timeout: Option<Num>,
}

/// What a spec says a command plant is.
#[derive(Debug, Clone)]
pub struct CommandPlantInfo {
    pub command: Vec<String>,
    pub cwd: std::path::PathBuf,
}

impl Kind for RawCommand {
    fn bind(self, c: &Checker, parts: &Components) -> R<Bound> {
        let at = FieldPath::root().key("plant");
        let command = match &self.command {
            Some(cmd) if !cmd.is_empty() && !cmd[0].is_empty() => cmd.clone(),
            Some(_) => {
                return Err(c.err(
                    &at.key("command"),
                    "expected the program and its arguments, e.g. [python3, sim.py]; found an empty command",
                ))
            }
            None => {
                return Err(c.err(
                    &at,
                    "a command plant needs `command`: the program and its arguments, e.g. [python3, sim.py]",
                ))
            }
        };
        let folder = c
            .file
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or_else(|| std::path::Path::new("."));
        let cwd = match &self.cwd {
            None => folder.to_path_buf(),
            Some(rel) => folder.join(rel),
        };
        if !cwd.is_dir() {
            return Err(c.err(
                &at.key(if self.cwd.is_some() { "cwd" } else { "command" }),
                format!("{}: not a folder", cwd.display()),
            ));
        }
        let seconds = |field: &str, v: Option<Num>| -> R<Option<Duration>> {
            v.map(|v| {
                let s = c.positive(&at.key(field), v)?;
                Duration::try_from_secs_f64(s)
                    .map_err(|_| c.err(&at.key(field), format!("{s} s is too long a time")))
            })
            .transpose()
        };
        let timeout = seconds("timeout", self.timeout)?;
        let startup_timeout = seconds("startup_timeout", self.startup_timeout)?
            .unwrap_or(Duration::from_secs_f64(STARTUP_TIMEOUT));
        let label = format!("command `{}`", command.join(" "));
        let factory = Arc::new(WorkerFactory::new(WorkerSpec {
            program: command[0].clone().into(),
            args: command[1..].iter().map(Into::into).collect(),
            cwd: Some(cwd.clone()),
            env: self
                .env
                .iter()
                .flatten()
                .map(|(k, v)| (k.into(), v.into()))
                .collect(),
            actions: parts.actions.iter().map(|a| a.name.clone()).collect(),
            outcomes: parts.goal_names.iter().map(|s| s.to_string()).collect(),
            fingerprint: None,
            timeout,
            grace: Duration::ZERO,
            startup_timeout,
            label,
        }));
        Ok(Bound {
            binding: PlantBinding::Command(Box::new(CommandPlantInfo { command, cwd })),
            factory: factory.clone(),
            state_dim: 0,
            worker: Some(PlantWorker {
                factory,
                at: c.err(&at.key("command"), ""),
            }),
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::{load_str, SpecError};
    use std::path::Path;

    const SPEC: &str = "plant:\n  kind: command\n  command: [python3, -c, 'import time']\n  timeout: 5\nactions:\n  - {name: a, range: [-1, 1]}\ngoal:\n  - {name: y, range: [-2, 2], tolerance: 0.01}\n";

    fn bad(text: &str) -> SpecError {
        match load_str(Path::new("c.yaml"), text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => e,
        }
    }

    #[test]
    fn fields_are_checked_where_they_are() {
        assert!(load_str(Path::new("c.yaml"), SPEC).is_ok());
        let e = bad(&SPEC.replace("timeout: 5", "timeout: -1"));
        assert_eq!(
            (e.field.as_str(), e.position),
            ("plant.timeout", Some((4, 12)))
        );
        let e = bad(&SPEC.replace("timeout: 5", "timeout: 1e30"));
        assert!(e.message.contains("too long a time"), "{e}");
        let e = bad(&SPEC.replace("timeout: 5", "startup_timeout: 0"));
        assert_eq!(e.field, "plant.startup_timeout");
        let e = bad(&SPEC.replace("[python3, -c, 'import time']", "[]"));
        assert!(e.message.contains("empty command"), "{e}");
        let e = bad(&SPEC.replace("  command: [python3, -c, 'import time']\n", ""));
        assert!(e.message.contains("needs `command`"), "{e}");
        let e = bad(&SPEC.replace("timeout: 5", "cwd: no/such/folder"));
        assert_eq!(e.field, "plant.cwd");
        let e = bad(&SPEC.replace("timeout: 5", "path: x.fmu"));
        assert!(
            e.message.contains("(`path` is a field of `kind: fmu`"),
            "{e}"
        );
    }
}
