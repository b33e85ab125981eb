//! Reading a model file: its size, text, format, version and checksum.

use super::{Model, CHECKSUM_PREFIX, FORMAT, MAX_BYTES, VERSION};
use crate::error::ModelError;
use serde::de::IgnoredAny;
use serde::Deserialize;
use serde_json::Value;
use std::io::Read;
use std::path::Path;

impl Model {
    /// Reads the model file at `path`: its format, version and checksum (not yet whether
    /// it fits a spec: [`Model::check`]).
    pub fn read(path: &Path) -> Result<Model, ModelError> {
        let unreadable = |source| ModelError::Unreadable {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::open(path).map_err(unreadable)?;
        let mut bytes = vec![];
        file.take(MAX_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(unreadable)?;
        if bytes.len() as u64 > MAX_BYTES {
            return Err(ModelError::TooLarge {
                path: path.to_path_buf(),
                limit_mib: MAX_BYTES >> 20,
            });
        }
        Self::parse(path, &bytes)
    }

    /// [`Model::read`] of a file's content, `bytes`; `path` names it in messages.
    pub fn parse(path: &Path, bytes: &[u8]) -> Result<Model, ModelError> {
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let text = std::str::from_utf8(bytes).map_err(|e| {
            let (line, column) = position(&bytes[..e.valid_up_to()]);
            ModelError::NotText {
                path: path.to_path_buf(),
                line,
                column,
            }
        })?;
        let not_a_model = |e: serde_json::Error| {
            // The position leads the message, as in a spec's errors.
            let message = e.to_string();
            let suffix = format!(" at line {} column {}", e.line(), e.column());
            ModelError::NotAModel {
                path: path.to_path_buf(),
                line: e.line(),
                column: e.column(),
                message: message
                    .strip_suffix(&suffix)
                    .unwrap_or(&message)
                    .to_string(),
            }
        };
        let start = text.trim_start_matches([' ', '\t', '\n', '\r']);
        if start.is_empty() {
            return Err(ModelError::Empty {
                path: path.to_path_buf(),
            });
        }
        if !start.starts_with('{') {
            serde_json::from_str::<IgnoredAny>(text).map_err(not_a_model)?;
            let (line, column) = position(&bytes[..bytes.len() - start.len()]);
            return Err(ModelError::NotAnObject {
                path: path.to_path_buf(),
                line,
                column,
            });
        }
        let header: Header = serde_json::from_str(text).map_err(not_a_model)?;
        let format = match &header.format {
            Some(Value::String(f)) if f == FORMAT => f,
            other => {
                return Err(ModelError::Format {
                    path: path.to_path_buf(),
                    found: match other {
                        None => "a JSON file without a `format` field".into(),
                        Some(f) => format!("a file of format {f}"),
                    },
                })
            }
        };
        match header.version.as_ref().and_then(Value::as_u64) {
            Some(v) if v == u64::from(VERSION) => {}
            Some(1) => {
                return Err(ModelError::Version1 {
                    path: path.to_path_buf(),
                })
            }
            _ => {
                return Err(ModelError::Format {
                    path: path.to_path_buf(),
                    found: match &header.version {
                        None => format!("a `{format}` file without a `version` field"),
                        Some(v) => format!("a `{format}` file of version {v}"),
                    },
                })
            }
        }
        let mut model: Model = serde_json::from_str(text).map_err(not_a_model)?;
        let Some(stored) = model.checksum.take() else {
            return Err(ModelError::NoChecksum {
                path: path.to_path_buf(),
            });
        };
        let well_formed = stored.strip_prefix(CHECKSUM_PREFIX).is_some_and(|h| {
            h.len() == 64
                && h.bytes()
                    .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        });
        if !well_formed {
            return Err(ModelError::Field {
                path: path.to_path_buf(),
                field: "checksum".into(),
                expected: format!("`{CHECKSUM_PREFIX}` and 64 lowercase hexadecimal digits"),
                found: format!("{stored:?}"),
            });
        }
        if model.checksum() != stored {
            return Err(ModelError::ChecksumMismatch {
                path: path.to_path_buf(),
            });
        }
        Ok(model)
    }
}

/// The 1-based line and column just past `before` (columns count characters).
fn position(before: &[u8]) -> (usize, usize) {
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    let column = 1 + String::from_utf8_lossy(&before[line_start..])
        .chars()
        .count();
    (line, column)
}

/// The fields read before the rest: whether this is a model file of this version at all.
#[derive(Deserialize)]
struct Header {
    #[serde(default)]
    format: Option<Value>,
    #[serde(default)]
    version: Option<Value>,
}
