//! The methods users choose by name, each with its typed settings: one enum arm per
//! method, checked by the settings' own `validate` beside their definition, built into a
//! [`Method`] here. A new method is one file and one arm.
//!
//! Settings are set by name, `key=value` with a JSON value (`gdmi-paper` with
//! `learning_rate=0.1`; `gdmi-amortized` also takes `train.<field>`); a name may carry
//! them, `gdmi[replay_steps=0;learned_steps=false]`, for ablations in one argument.
//!
//! Here: the enum of methods and what it does by arm; `validate` holds the settings'
//! errors, checks and limits, `parse` the settings by name (`name[key=value;...]`, a
//! field set from its JSON value).

mod parse;
mod validate;

pub use parse::{in_words, split_setting, split_settings, Sets};
pub use validate::{
    at_least_one, at_most, non_negative, positive, SettingsError, Validate, MAX_EPOCHS,
    MAX_MEMORY_PAIRS, MAX_STEPS, MAX_TRAINING_CALLS,
};

use crate::amortized::{GdmiAmortized, TrainingSettings};
use crate::baselines::{
    Direct, DirectSettings, Dls, DlsSettings, Indirect, IndirectSettings, Lm, LmSettings,
};
use crate::gdmi::{Gdmi, GdmiSettings};
use crate::gdmi_paper::{GdmiPaper, PaperSettings};
use crate::method::Method;
use crate::sampler::GoalSampler;
use parse::{field_names, set_field, SetError};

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

    /// How strongly the method pulls its steps toward the home posture (`gdmi`'s
    /// `posture`): 0 for a method that does not, which then reads no action's
    /// `posture_weight`.
    pub fn posture(&self) -> f64 {
        match self {
            MethodSettings::Gdmi(s) => s.posture,
            MethodSettings::GdmiAmortized { gdmi, .. } => gdmi.posture,
            MethodSettings::GdmiPaper(_)
            | MethodSettings::Direct(_)
            | MethodSettings::Indirect(_)
            | MethodSettings::Dls(_)
            | MethodSettings::Lm(_) => 0.0,
        }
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

#[cfg(test)]
#[path = "methods_tests.rs"]
mod tests;
