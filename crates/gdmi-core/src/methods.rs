//! The methods users choose by name, each with its typed settings: one enum arm per
//! method, checked by the settings' own `validate` beside their definition, built into a
//! [`Method`] here. A new method is one file and one arm.
//!
//! Settings are set by name, `key=value` with a JSON value (`gdmi-paper` with
//! `learning_rate=0.1`; `gdmi-amortized` also takes `train.<field>`); a name may carry
//! them, `gdmi[replay_steps=0;learned_steps=false]`, for ablations in one argument.

use crate::amortized::{GdmiAmortized, TrainingSettings};
use crate::baselines::{
    Direct, DirectSettings, Dls, DlsSettings, Indirect, IndirectSettings, Lm, LmSettings,
};
use crate::gdmi::{Gdmi, GdmiSettings};
use crate::gdmi_paper::{GdmiPaper, PaperSettings};
use crate::method::Method;
use crate::sampler::GoalSampler;
use serde::de::DeserializeOwned;
use serde::Serialize;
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

/// A method and its settings.
#[derive(Debug, Clone, PartialEq)]
pub enum MethodSettings {
    /// The seed's loop.
    GdmiPaper(PaperSettings),
    Gdmi(GdmiSettings),
    /// `gdmi` behind an amortized training phase on goals from the spec's sampler.
    GdmiAmortized {
        gdmi: GdmiSettings,
        train: TrainingSettings,
    },
    Direct(DirectSettings),
    Indirect(IndirectSettings),
    Dls(DlsSettings),
    Lm(LmSettings),
}

impl MethodSettings {
    /// The names users select methods by, the default first.
    pub const NAMES: [&'static str; 7] = [
        "gdmi",
        "gdmi-amortized",
        "gdmi-paper",
        "direct",
        "indirect",
        "dls",
        "lm",
    ];

    /// The method called `name` with its default settings.
    pub fn defaults(name: &str) -> Result<Self, SettingsError> {
        Ok(match name {
            "gdmi" => MethodSettings::Gdmi(GdmiSettings::default()),
            "gdmi-amortized" => MethodSettings::GdmiAmortized {
                gdmi: GdmiSettings::default(),
                train: TrainingSettings::default(),
            },
            "gdmi-paper" => MethodSettings::GdmiPaper(PaperSettings::default()),
            "direct" => MethodSettings::Direct(DirectSettings::default()),
            "indirect" => MethodSettings::Indirect(IndirectSettings::default()),
            "dls" => MethodSettings::Dls(DlsSettings::default()),
            "lm" => MethodSettings::Lm(LmSettings::default()),
            other => {
                return Err(SettingsError::new(
                    "",
                    format!(
                        "unknown method `{other}`, expected one of {}",
                        Self::NAMES.join(", ")
                    ),
                ))
            }
        })
    }

    /// `name` or `name[key=value;...]`: the method with its defaults, then the settings.
    pub fn parse(text: &str) -> Result<Self, SettingsError> {
        let (name, sets) = split_settings(text)?;
        let mut settings = Self::defaults(name)?;
        for (key, value) in sets {
            settings.set(key, value)?;
        }
        Ok(settings)
    }

    /// The method's name.
    pub fn name(&self) -> &'static str {
        match self {
            MethodSettings::GdmiPaper(_) => "gdmi-paper",
            MethodSettings::Gdmi(_) => "gdmi",
            MethodSettings::GdmiAmortized { .. } => "gdmi-amortized",
            MethodSettings::Direct(_) => "direct",
            MethodSettings::Indirect(_) => "indirect",
            MethodSettings::Dls(_) => "dls",
            MethodSettings::Lm(_) => "lm",
        }
    }

    /// Sets `key` to `value` (JSON text: `0.1`, `false`, `null`), checking the result.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), SettingsError> {
        let v: serde_json::Value = serde_json::from_str(value).map_err(|_| {
            SettingsError::new(
                key,
                format!("setting `{key}`: `{value}` is not a value: write a number (0.1), true or false, null, or a string in double quotes"),
            )
        })?;
        self.set_value(key, v)
    }

    /// Sets `key` to the JSON value `v`, checking the result.
    pub fn set_value(&mut self, key: &str, v: serde_json::Value) -> Result<(), SettingsError> {
        let name = self.name();
        let set = match self {
            MethodSettings::GdmiPaper(s) => set_field(s, key, v, ""),
            MethodSettings::Gdmi(s) => set_field(s, key, v, ""),
            MethodSettings::Direct(s) => set_field(s, key, v, ""),
            MethodSettings::Indirect(s) => set_field(s, key, v, ""),
            MethodSettings::Dls(s) => set_field(s, key, v, ""),
            MethodSettings::Lm(s) => set_field(s, key, v, ""),
            MethodSettings::GdmiAmortized { gdmi, train } => {
                let set = match key.strip_prefix("train.") {
                    // The budget is the command's `--training-calls`: a setting here
                    // would be overwritten, unused.
                    Some("calls") => Err(SetError::Bad(SettingsError::new(
                        key,
                        "setting `train.calls`: the training budget is the command's --training-calls, not a setting",
                    ))),
                    Some(field) => set_field(train, field, v, "train."),
                    None => set_field(gdmi, key, v, ""),
                };
                match set {
                    Err(SetError::Unknown(_)) => {
                        let mut fields = field_names(gdmi, "");
                        fields.extend(
                            field_names(train, "train.")
                                .into_iter()
                                .filter(|f| f != "train.calls"),
                        );
                        Err(SetError::Unknown(fields))
                    }
                    other => other,
                }
            }
        };
        match set {
            Ok(()) => self.validate(),
            Err(SetError::Bad(e)) => Err(e),
            Err(SetError::Unknown(fields)) => Err(SettingsError {
                unknown: true,
                ..SettingsError::new(
                    key,
                    format!(
                        "method `{name}` has no setting `{key}`; its settings are {}",
                        fields.join(", ")
                    ),
                )
            }),
        }
    }

    /// Checks every setting.
    pub fn validate(&self) -> Result<(), SettingsError> {
        match self {
            MethodSettings::GdmiPaper(s) => s.validate(),
            MethodSettings::Gdmi(s) => s.validate(),
            MethodSettings::GdmiAmortized { gdmi, train } => {
                gdmi.validate()?;
                train.validate()
            }
            MethodSettings::Direct(s) => s.validate(),
            MethodSettings::Indirect(s) => s.validate(),
            MethodSettings::Dls(s) => s.validate(),
            MethodSettings::Lm(s) => s.validate(),
        }
    }

    /// The learner's step size, for methods with one on-line rate.
    pub fn learning_rate(&self) -> Option<f64> {
        match self {
            MethodSettings::GdmiPaper(s) => Some(s.learning_rate),
            MethodSettings::Gdmi(s) => Some(s.learning_rate),
            MethodSettings::GdmiAmortized { gdmi, .. } => Some(gdmi.learning_rate),
            MethodSettings::Direct(_)
            | MethodSettings::Indirect(_)
            | MethodSettings::Dls(_)
            | MethodSettings::Lm(_) => None,
        }
    }

    /// Whether the method learns as it goes, goal after goal, from its own calls (the
    /// seed's experiments are about those).
    pub fn learns_as_it_goes(&self) -> bool {
        match self {
            MethodSettings::GdmiPaper(_) | MethodSettings::Gdmi(_) => true,
            MethodSettings::GdmiAmortized { .. }
            | MethodSettings::Direct(_)
            | MethodSettings::Indirect(_)
            | MethodSettings::Dls(_)
            | MethodSettings::Lm(_) => false,
        }
    }

    /// The method, ready to run; `sampler` draws the training goals of `gdmi-amortized`.
    pub fn build(&self, sampler: &GoalSampler) -> Box<dyn Method> {
        match self {
            MethodSettings::GdmiPaper(s) => Box::new(GdmiPaper {
                settings: s.clone(),
            }),
            MethodSettings::Gdmi(s) => Box::new(Gdmi {
                settings: s.clone(),
            }),
            MethodSettings::GdmiAmortized { gdmi, train } => Box::new(GdmiAmortized {
                gdmi: Gdmi {
                    settings: gdmi.clone(),
                },
                sampler: sampler.clone(),
                settings: train.clone(),
            }),
            MethodSettings::Direct(s) => Box::new(Direct {
                settings: s.clone(),
            }),
            MethodSettings::Indirect(s) => Box::new(Indirect::new(s.clone())),
            MethodSettings::Dls(s) => Box::new(Dls {
                settings: s.clone(),
            }),
            MethodSettings::Lm(s) => Box::new(Lm {
                settings: s.clone(),
            }),
        }
    }
}

/// `key=value` pairs, as written.
pub type Sets<'a> = Vec<(&'a str, &'a str)>;

/// Splits `gdmi[a=1;b=true]` into `gdmi` and its `key=value` settings.
pub fn split_settings(text: &str) -> Result<(&str, Sets<'_>), SettingsError> {
    let Some((name, rest)) = text.split_once('[') else {
        return Ok((text.trim(), vec![]));
    };
    let inner = rest.strip_suffix(']').ok_or_else(|| {
        SettingsError::new(
            "",
            format!("method `{text}`: expected `name[key=value;...]`"),
        )
    })?;
    let sets = inner
        .split(';')
        .filter(|kv| !kv.trim().is_empty())
        .map(|kv| {
            split_setting(kv).map_err(|e| SettingsError::new("", format!("method `{text}`: {e}")))
        })
        .collect::<Result<Sets<'_>, _>>()?;
    for (i, (key, _)) in sets.iter().enumerate() {
        if sets[..i].iter().any(|(k, _)| k == key) {
            return Err(SettingsError::new(
                key,
                format!("method `{text}`: setting `{key}` is given twice"),
            ));
        }
    }
    Ok((name.trim(), sets))
}

/// Splits `key=value`.
pub fn split_setting(kv: &str) -> Result<(&str, &str), SettingsError> {
    match kv.split_once('=') {
        Some((k, v)) => Ok((k.trim(), v.trim())),
        None => Err(SettingsError::new(
            kv.trim(),
            format!("`{}` is not `key=value`", kv.trim()),
        )),
    }
}

/// The field names of `settings`, each after `prefix`.
fn field_names<T: Serialize>(settings: &T, prefix: &str) -> Vec<String> {
    match serde_json::to_value(settings) {
        Ok(serde_json::Value::Object(m)) => m.keys().map(|k| format!("{prefix}{k}")).collect(),
        _ => vec![],
    }
}

/// Why a setting could not be set.
enum SetError {
    /// The settings have no such field; these are theirs.
    Unknown(Vec<String>),
    /// The value does not fit the field.
    Bad(SettingsError),
}

/// Sets field `field` of `settings` to `v` (reported as `prefix` + `field`).
fn set_field<T: Serialize + DeserializeOwned>(
    settings: &mut T,
    field: &str,
    v: serde_json::Value,
    prefix: &str,
) -> Result<(), SetError> {
    let key = format!("{prefix}{field}");
    let bad = |e: serde_json::Error| {
        SetError::Bad(SettingsError::new(
            &key,
            format!("setting `{key}`: {}", in_words(&e.to_string())),
        ))
    };
    let mut value = serde_json::to_value(&*settings).map_err(bad)?;
    match value.as_object_mut() {
        Some(map) if map.contains_key(field) => {
            map.insert(field.to_string(), v);
        }
        _ => return Err(SetError::Unknown(field_names(settings, prefix))),
    }
    *settings = serde_json::from_value(value).map_err(bad)?;
    Ok(())
}

/// serde's `message` with the Rust types it names (`expected usize`) in a user's words
/// (`expected a whole number of at least 0`): for settings and for specs.
pub fn in_words(message: &str) -> String {
    let mut message = message.to_string();
    for (rust, words) in [
        (
            "expected usize",
            "expected a whole number of at least 0 (digits, like 2000)",
        ),
        (
            "expected u64",
            "expected a whole number of at least 0 (digits, like 7)",
        ),
        (
            "expected u32",
            "expected a whole number of at least 0 (digits, like 7)",
        ),
        ("expected f64", "expected a number"),
    ] {
        if let Some(at) = message.find(rust) {
            let next = message[at + rust.len()..].chars().next();
            if !matches!(next, Some(c) if c.is_alphanumeric()) {
                message.replace_range(at..at + rust.len(), words);
            }
        }
    }
    message
}

#[cfg(test)]
#[path = "methods_tests.rs"]
mod tests;
