//! The spec's `solver:` block: the method with its settings (checked against that
//! method, by the method's own rules in gdmi-core), the plant-call cap and the seed.
//!
//! ```yaml
//! solver:
//!   method: gdmi-paper
//!   settings: {learning_rate: 0.2, patience: 100}
//!   max_calls: 2000
//!   seed: 1
//! ```

use crate::error::{FieldPath, SpecError};
use crate::load::{Checker, Spec, R};
use crate::raw::RawSolver;
use gdmi_core::methods::split_setting;
use gdmi_core::{Method, MethodSettings, SettingsError};

impl Spec {
    /// The spec's method, or the one `choice` names (`name` or `name[key=value;...]`),
    /// with the settings `sets` (`key=value`, JSON values) applied: the spec's own
    /// settings when the name is the spec's method, else the named method's defaults.
    pub fn method(
        &self,
        choice: Option<&str>,
        sets: &[String],
    ) -> Result<MethodSettings, SettingsError> {
        choose(&self.method, choice, sets)
    }

    /// The method `text` names, ready to run (see [`Spec::method`]).
    pub fn method_named(&self, text: &str) -> Result<Box<dyn Method>, SettingsError> {
        Ok(self.method(Some(text), &[])?.build(&self.sampler))
    }
}

/// What `solver:` declares, checked.
pub(crate) struct Solver {
    pub method: MethodSettings,
    pub max_calls: usize,
    pub seed: u64,
}

/// The seed loop's settings, once fields of `solver:` itself.
const MOVED: [&str; 5] = ["learning_rate", "stuck", "perturbation", "patience", "jolt"];

impl Checker<'_> {
    pub(crate) fn solver(&self, raw: &RawSolver) -> R<Solver> {
        let at = FieldPath::root().key("solver");
        for (field, present) in MOVED.iter().zip(raw.moved()) {
            if present {
                return Err(self.err_key(
                    &at.key(field),
                    format!(
                        "the method's settings go under `solver.settings` and are checked \
                         against `solver.method`: write `solver: {{method: gdmi-paper, \
                         settings: {{{field}: ...}}}}` for the seed's loop"
                    ),
                ));
            }
        }
        let name = raw.method.as_deref().unwrap_or("gdmi");
        let mut method =
            MethodSettings::defaults(name).map_err(|e| self.err(&at.key("method"), e.message))?;
        if let Some(settings) = &raw.settings {
            let at = at.key("settings");
            for (key, value) in flatten(settings, "") {
                let value = serde_json::to_value(&value).map_err(|e| {
                    self.err(&field_at(&at, &key), format!("not a settings value: {e}"))
                })?;
                method
                    .set_value(&key, value)
                    .map_err(|e| self.settings_err(&at, &key, e))?;
            }
        }
        let max_calls = raw.max_calls.unwrap_or(2000);
        if max_calls == 0 {
            return Err(self.err(
                &at.key("max_calls"),
                "expected a plant-call cap of at least 1",
            ));
        }
        crate::limits::at_most(
            max_calls,
            crate::limits::MAX_CALLS_PER_GOAL,
            "plant calls per goal",
        )
        .map_err(|e| self.err(&at.key("max_calls"), e))?;
        Ok(Solver {
            method,
            max_calls,
            seed: raw.seed.unwrap_or(1),
        })
    }

    /// A settings error at the setting it names (the key itself when it is unknown).
    fn settings_err(&self, at: &FieldPath, key: &str, e: SettingsError) -> SpecError {
        let field = field_at(at, if e.key.is_empty() { key } else { &e.key });
        if e.unknown {
            self.err_key(&field, e.message)
        } else {
            self.err(&field, e.message)
        }
    }
}

/// The spec's method, or the one `choice` names (`name` or `name[key=value;...]`), with
/// the settings `sets` (`key=value`) applied: the spec's own settings when the name is
/// the spec's method, else the named method's defaults.
pub fn choose(
    spec_method: &MethodSettings,
    choice: Option<&str>,
    sets: &[String],
) -> Result<MethodSettings, SettingsError> {
    let mut given: Vec<&str> = vec![];
    let mut method = match choice {
        None => spec_method.clone(),
        Some(text) => {
            let (name, inline) = gdmi_core::methods::split_settings(text)?;
            given.extend(inline.iter().map(|(k, _)| *k));
            let mut method = if name == spec_method.name() {
                spec_method.clone()
            } else {
                MethodSettings::defaults(name)?
            };
            for (key, value) in inline {
                method.set(key, value)?;
            }
            method
        }
    };
    for kv in sets {
        let (key, value) = split_setting(kv)?;
        if given.contains(&key) {
            return Err(SettingsError::new(
                key,
                format!("setting `{key}` is given twice (`--set {kv}`)"),
            ));
        }
        given.push(key);
        method.set(key, value)?;
    }
    Ok(method)
}

/// `settings:` as `(dotted key, value)` pairs: a mapping under `train:` (the training
/// settings of `gdmi-amortized`) becomes `train.<field>`; other values stay whole.
fn flatten(map: &serde_yaml::Mapping, prefix: &str) -> Vec<(String, serde_yaml::Value)> {
    let mut out = vec![];
    for (k, v) in map {
        let key = format!("{prefix}{}", k.as_str().unwrap_or_default());
        match v {
            serde_yaml::Value::Mapping(inner) if key == "train" => {
                out.extend(flatten(inner, "train."));
            }
            _ => out.push((key, v.clone())),
        }
    }
    out
}

/// The path of a dotted settings key under `at`.
fn field_at(at: &FieldPath, key: &str) -> FieldPath {
    key.split('.').fold(at.clone(), |p, k| p.key(k))
}
