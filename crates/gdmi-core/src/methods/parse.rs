//! Settings by name, as users write them: `name[key=value;...]` split, a field of a
//! method's settings set from its JSON value, and serde's messages in a user's words.

use super::SettingsError;
use serde::de::DeserializeOwned;
use serde::Serialize;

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
pub(super) fn field_names<T: Serialize>(settings: &T, prefix: &str) -> Vec<String> {
    match serde_json::to_value(settings) {
        Ok(serde_json::Value::Object(m)) => m.keys().map(|k| format!("{prefix}{k}")).collect(),
        _ => vec![],
    }
}

/// Why a setting could not be set.
pub(super) enum SetError {
    /// The settings have no such field; these are theirs.
    Unknown(Vec<String>),
    /// The value does not fit the field.
    Bad(SettingsError),
}

/// Sets field `field` of `settings` to `v` (reported as `prefix` + `field`).
pub(super) fn set_field<T: Serialize + DeserializeOwned>(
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
