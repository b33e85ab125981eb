//! The one error type of specs: it names the file, the place, the field and what was
//! expected, so that a user can fix the spec without reading our code.

use crate::model::{FORMAT, VERSION};
use std::fmt;
use std::path::PathBuf;

/// A segment of a path into the spec's YAML tree.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Seg {
    Key(String),
    Index(usize),
}

/// A path like `actions[1].range`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FieldPath(pub Vec<Seg>);

impl FieldPath {
    pub fn root() -> Self {
        FieldPath(vec![])
    }

    pub fn key(&self, k: &str) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Key(k.to_string()));
        p
    }

    pub fn index(&self, i: usize) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Index(i));
        p
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, seg) in self.0.iter().enumerate() {
            match seg {
                Seg::Key(k) if i == 0 => write!(f, "{k}")?,
                Seg::Key(k) => write!(f, ".{k}")?,
                Seg::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// What is wrong with a spec, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecError {
    pub file: PathBuf,
    /// 1-based line and column, where the YAML has a place for the error.
    pub position: Option<(usize, usize)>,
    /// The field at fault (`actions[1].range`); empty for the whole file.
    pub field: String,
    pub message: String,
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, col)) = self.position {
            write!(f, ":{line}:{col}")?;
        }
        // The field and the message may quote the user's text: escaped, never obeyed.
        let printable = crate::yaml::printable;
        if self.field.is_empty() {
            write!(f, ": {}", printable(&self.message))
        } else {
            write!(
                f,
                ": {}: {}",
                printable(&self.field),
                printable(&self.message)
            )
        }
    }
}

impl std::error::Error for SpecError {}

/// A goal given on the command line that does not fit the spec's goal components.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "goal `{text}`: expected {} finite numbers separated by commas ({})",
    names.len(),
    names.join(",")
)]
pub struct GoalError {
    /// The goal as given.
    pub text: String,
    /// The goal components, in order.
    pub names: Vec<String>,
}

/// Why a model file cannot serve a spec.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("{}: cannot read the model: {source}", path.display())]
    Unreadable {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: larger than {limit_mib} MiB: not a gdmi model file", path.display())]
    TooLarge { path: PathBuf, limit_mib: u64 },
    #[error("{}:{line}:{column}: not a gdmi model file: not UTF-8 text", path.display())]
    NotText {
        path: PathBuf,
        line: usize,
        column: usize,
    },
    #[error("{}: an empty file, not a gdmi model file", path.display())]
    Empty { path: PathBuf },
    #[error("{}:{line}:{column}: not a gdmi model file: {message}", path.display())]
    NotAModel {
        path: PathBuf,
        line: usize,
        column: usize,
        /// serde_json's message, without its position.
        message: String,
    },
    #[error("{}:{line}:{column}: not a gdmi model file: expected a JSON object", path.display())]
    NotAnObject {
        path: PathBuf,
        line: usize,
        column: usize,
    },
    #[error("{}: {found}; this gdmi reads `{FORMAT}` version {VERSION}", path.display())]
    Format { path: PathBuf, found: String },
    #[error("{}: a `{FORMAT}` file of version 1, written before model files had a checksum: this gdmi cannot tell whether it was changed since, and reads version {VERSION}; train the model again (`gdmi train SPEC --out {}`)", path.display(), path.display())]
    Version1 { path: PathBuf },
    #[error("{}: no `checksum` field: a `{FORMAT}` version {VERSION} file ends with the checksum gdmi wrote; train the model again", path.display())]
    NoChecksum { path: PathBuf },
    #[error("{}: checksum mismatch: the file was changed after gdmi wrote it (its content does not hash to its `checksum`); restore it from a copy, or train the model again", path.display())]
    ChecksumMismatch { path: PathBuf },
    #[error("{}: `{field}`: expected {expected}, found {found}", path.display())]
    Field {
        path: PathBuf,
        /// A JSON path into the model file, such as `diagnosis.input_scale[3]`.
        field: String,
        expected: String,
        found: String,
    },
    #[error("{}: the model was trained on spec `{trained_on}` and does not fit {}: {}", path.display(), spec.display(), differences.join("; "))]
    Mismatch {
        path: PathBuf,
        trained_on: String,
        spec: PathBuf,
        differences: Vec<String>,
    },
    #[error("{}: a model for solving goals, not a diagnosis model; train one with `gdmi train {}`", path.display(), spec.display())]
    NotDiagnosis { path: PathBuf, spec: PathBuf },
    #[error("{}: a diagnosis model, but {} has no `diagnosis:` block", path.display(), spec.display())]
    NoDiagnosisBlock { path: PathBuf, spec: PathBuf },
    #[error("{}: trained under the noise {trained}, but {} declares {declared}; train again", path.display(), spec.display())]
    Noise {
        path: PathBuf,
        trained: String,
        spec: PathBuf,
        declared: String,
    },
    #[error("{}: a diagnosis model; run it with `gdmi diagnose {} --model {}`", path.display(), spec.display(), path.display())]
    IsDiagnosis { path: PathBuf, spec: PathBuf },
}
