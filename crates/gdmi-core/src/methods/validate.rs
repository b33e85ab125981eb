//! The settings' checks: the error a setting at fault gives, the [`Validate`] every
//! method's settings implement, the checks they share and the limits of docs/limits.md.

use thiserror::Error;

/// A setting that is not one of the method's, or a value it cannot take.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{message}")]
pub struct SettingsError {
    /// The setting at fault (`learning_rate`, `train.window`), empty for the method name.
    pub key: String,
    /// The method has no setting `key` (else the value is what is wrong).
    pub unknown: bool,
    pub message: String,
}

impl SettingsError {
    pub fn new(key: &str, message: impl Into<String>) -> Self {
        SettingsError {
            key: key.to_string(),
            unknown: false,
            message: message.into(),
        }
    }
}

/// Settings a method checks before any work: each value within what it can take.
pub trait Validate {
    fn validate(&self) -> Result<(), SettingsError>;
}

/// `key` must be a finite number greater than 0.
pub fn positive(key: &str, v: f64) -> Result<(), SettingsError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SettingsError::new(
            key,
            format!("setting `{key}`: expected a number greater than 0, found {v}"),
        ))
    }
}

/// `key` must be a finite number of at least 0.
pub fn non_negative(key: &str, v: f64) -> Result<(), SettingsError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SettingsError::new(
            key,
            format!("setting `{key}`: expected a number of at least 0, found {v}"),
        ))
    }
}

/// `key` must be at least 1.
pub fn at_least_one(key: &str, v: usize) -> Result<(), SettingsError> {
    if v >= 1 {
        Ok(())
    } else {
        Err(SettingsError::new(
            key,
            format!("setting `{key}`: expected at least 1"),
        ))
    }
}

/// The most steps of work a setting may ask for per plant call or per training sample
/// (`replay_steps`, `inner_steps`, ...): far above any default (20 at most), low enough
/// that a call cannot be made to run for days.
pub const MAX_STEPS: usize = 1_000_000;
/// The most passes over a training set (`epochs`, `forward_epochs`, ...).
pub const MAX_EPOCHS: usize = 100_000;
/// The most pairs a learner keeps (`memory`): about 1 GiB of them.
pub const MAX_MEMORY_PAIRS: usize = 10_000_000;
/// The most plant calls of a training phase (`train.calls`).
pub const MAX_TRAINING_CALLS: usize = 100_000_000;

/// `key` must be at most `max` (the limit named in the message, see docs/limits.md).
pub fn at_most(key: &str, v: usize, max: usize) -> Result<(), SettingsError> {
    if v <= max {
        Ok(())
    } else {
        Err(SettingsError::new(
            key,
            format!("setting `{key}`: {v} is more than the limit of {max} (docs/limits.md)"),
        ))
    }
}
