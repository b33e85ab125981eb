//! The one error type of specs: it names the file, the place, the field and what was
//! expected, so that a user can fix the spec without reading our code.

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
        if self.field.is_empty() {
            write!(f, ": {}", self.message)
        } else {
            write!(f, ": {}: {}", self.field, self.message)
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
