//! Every file a command reads and writes, checked before any work: an output that is an
//! input (the spec, a model, symptoms, an input file) would be destroyed by the run; an
//! output that is a folder, or in a folder that is missing or not writable, would be
//! found out only after the run, with its results lost.

use crate::cli::{Command, ExperimentCommand, FmuCommand};
use std::path::{Path, PathBuf};

/// A file a command names, and the flag that names it.
pub struct Named<'a> {
    pub flag: &'static str,
    pub path: &'a Path,
}

fn named<'a>(flag: &'static str, path: &'a Path) -> Named<'a> {
    Named { flag, path }
}

/// The files `command` reads and writes, by flag.
pub fn files(command: &Command) -> (Vec<Named<'_>>, Vec<Named<'_>>) {
    let (mut inputs, mut outputs) = (vec![], vec![]);
    fn out<'a>(outputs: &mut Vec<Named<'a>>, flag: &'static str, p: &'a Option<PathBuf>) {
        if let Some(p) = p {
            outputs.push(named(flag, p));
        }
    }
    match command {
        Command::Check(a) => inputs.push(named("SPEC", &a.spec)),
        Command::Solve(a) => {
            inputs.push(named("SPEC", &a.spec));
            inputs.extend(a.start.model.as_deref().map(|m| named("--model", m)));
            out(&mut outputs, "--trace", &a.trace);
            out(&mut outputs, "--plot", &a.plot);
        }
        Command::Evaluate(a) => {
            inputs.push(named("SPEC", &a.spec));
            inputs.extend(a.start.model.as_deref().map(|m| named("--model", m)));
            out(&mut outputs, "--csv", &a.csv);
            out(&mut outputs, "--scenario-csv", &a.scenario_csv);
            out(&mut outputs, "--results", &a.shards.results);
        }
        Command::Train(a) => {
            inputs.push(named("SPEC", &a.job.spec));
            inputs.extend(a.dataset.iter().map(|f| named("--dataset", f)));
            outputs.push(named("--out", &a.out));
            out(&mut outputs, "--plot", &a.plot);
        }
        Command::Compare(a) => {
            inputs.push(named("SPEC", &a.spec));
            out(&mut outputs, "--plot", &a.plot);
            out(&mut outputs, "--csv", &a.csv);
            out(&mut outputs, "--results", &a.shards.results);
        }
        Command::Merge(a) => {
            inputs.extend(a.files.iter().map(|f| named("FILE", f)));
            inputs.extend(a.spec.as_deref().map(|s| named("--spec", s)));
            inputs.extend(a.model.as_deref().map(|m| named("--model", m)));
            out(&mut outputs, "--csv", &a.csv);
            out(&mut outputs, "--plot", &a.plot);
            out(&mut outputs, "--scenario-csv", &a.scenario_csv);
        }
        Command::Simulate(a) => {
            inputs.push(named("SPEC", &a.job.spec));
            outputs.push(named("--out", &a.out));
        }
        Command::Diagnose(a) => {
            inputs.push(named("SPEC", &a.spec));
            inputs.extend(a.model.as_deref().map(|m| named("--model", m)));
            inputs.extend(a.symptoms.as_deref().map(|m| named("--symptoms", m)));
        }
        Command::Experiment(e) => {
            let a = match e {
                ExperimentCommand::Aba(a) => &a.common,
                ExperimentCommand::Frozen(a) => &a.common,
                ExperimentCommand::Hidden(a) => &a.common,
            };
            inputs.push(named("SPEC", &a.spec));
            out(&mut outputs, "--plot", &a.plot);
            out(&mut outputs, "--results", &a.shards.results);
        }
        Command::Fmu(FmuCommand::Info(a)) => inputs.push(named("FMU", &a.fmu)),
        Command::Fmu(FmuCommand::Simulate(a)) => {
            inputs.push(named("FMU", &a.fmu));
            inputs.extend(a.input_file.as_deref().map(|m| named("--input-file", m)));
            out(&mut outputs, "--output", &a.output);
        }
        Command::Worker(a) => inputs.extend(a.spec.as_deref().map(|s| named("--spec", s))),
    }
    (inputs, outputs)
}

/// The file itself (device and inode) when it exists, else its absolute path.
#[derive(PartialEq)]
enum Identity {
    Inode(u64, u64),
    Path(PathBuf),
}

fn identity(p: &Path) -> Identity {
    use std::os::unix::fs::MetadataExt;
    match std::fs::metadata(p) {
        Ok(m) => Identity::Inode(m.dev(), m.ino()),
        Err(_) => Identity::Path(std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())),
    }
}

/// Why an output cannot be written where the command line puts it (`flag` names it).
#[derive(Debug)]
pub enum OutputError {
    /// The output is a file the command reads (`what` says which).
    IsInput {
        flag: &'static str,
        path: PathBuf,
        what: String,
        input: PathBuf,
    },
    /// The output is also the output of `other`.
    IsAnotherOutput {
        flag: &'static str,
        path: PathBuf,
        other: &'static str,
    },
    IsFolder {
        flag: &'static str,
        path: PathBuf,
    },
    NoFolder {
        flag: &'static str,
        path: PathBuf,
        folder: PathBuf,
    },
    NotAFileName {
        flag: &'static str,
        path: PathBuf,
    },
    /// `target` (the output, or its folder) cannot be written.
    NotWritable {
        flag: &'static str,
        path: PathBuf,
        target: PathBuf,
        error: std::io::Error,
    },
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OutputError::IsInput {
                flag,
                path,
                what,
                input,
            } => write!(
                f,
                "{flag} {}: is {what} (`{}`); writing it would destroy it",
                path.display(),
                input.display()
            ),
            OutputError::IsAnotherOutput { flag, path, other } => write!(
                f,
                "{flag} {}: is also the {other} file; give each output a file of its own",
                path.display()
            ),
            OutputError::IsFolder { flag, path } => {
                write!(f, "{flag} {}: is a folder; expected a file", path.display())
            }
            OutputError::NoFolder { flag, path, folder } => write!(
                f,
                "{flag} {}: the folder {} does not exist",
                path.display(),
                folder.display()
            ),
            OutputError::NotAFileName { flag, path } => {
                write!(f, "{flag} {}: not a file name", path.display())
            }
            OutputError::NotWritable {
                flag,
                path,
                target,
                error,
            } => write!(
                f,
                "{flag} {}: {} cannot be written ({error})",
                path.display(),
                target.display()
            ),
        }
    }
}

impl std::error::Error for OutputError {}

/// Checks every output: not an input, not another output, not a folder, in a folder
/// that exists and can be written. A special file (a FIFO, `/dev/null`) is written in
/// place, so it may be an output.
pub fn check(inputs: &[Named], outputs: &[Named]) -> Result<(), OutputError> {
    for (i, o) in outputs.iter().enumerate() {
        let (flag, path) = (o.flag, o.path.to_path_buf());
        let id = identity(o.path);
        if let Some(input) = inputs.iter().find(|n| identity(n.path) == id) {
            let what = match input.flag {
                "SPEC" => "the spec this command reads".to_string(),
                f if f.starts_with("plant.") => format!("the spec's `{f}`"),
                _ => "the file this command reads".to_string(),
            };
            return Err(OutputError::IsInput {
                flag,
                path,
                what,
                input: input.path.to_path_buf(),
            });
        }
        if let Some(other) = outputs[..i].iter().find(|n| identity(n.path) == id) {
            return Err(OutputError::IsAnotherOutput {
                flag,
                path,
                other: other.flag,
            });
        }
        if o.path.is_dir() {
            return Err(OutputError::IsFolder { flag, path });
        }
        let folder = match o.path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if !folder.is_dir() {
            return Err(OutputError::NoFolder {
                flag,
                path,
                folder: folder.to_path_buf(),
            });
        }
        let special = std::fs::metadata(o.path).is_ok_and(|m| !m.is_file());
        let target = if special { o.path } else { folder };
        let Ok(c) = std::ffi::CString::new(target.as_os_str().as_encoded_bytes()) else {
            return Err(OutputError::NotAFileName { flag, path });
        };
        // SAFETY: access() only reads the path given.
        if unsafe { libc::access(c.as_ptr(), libc::W_OK) } != 0 {
            let error = std::io::Error::last_os_error();
            return Err(OutputError::NotWritable {
                flag,
                path,
                target: target.to_path_buf(),
                error,
            });
        }
    }
    Ok(())
}
