//! The `solver:` block and the methods a spec or a command line may name, with their
//! `name[key=value]` setting overrides.

use crate::error::FieldPath;
use crate::load::{Checker, Spec, R};
use crate::raw::RawSolver;
use gdmi_core::{Direct, Dls, GdmiPaper, Indirect, Method, PaperSettings, StuckThreshold};

/// The methods a spec or a command line may name.
pub const METHODS: [&str; 6] = [
    "gdmi",
    "gdmi-amortized",
    "gdmi-paper",
    "direct",
    "indirect",
    "dls",
];

impl Spec {
    /// The method called `name`, configured from this spec. A name may carry setting
    /// overrides for ablations, `gdmi[replay_steps=0;learned_steps=false]`: keys are the
    /// fields of the method's settings (`GdmiSettings`, `PaperSettings`; for
    /// `gdmi-amortized` also `train.<field>` of `TrainingSettings`), values JSON.
    pub fn method_named(&self, name: &str) -> Result<Box<dyn Method>, String> {
        let (base, overrides) = split_overrides(name)?;
        let unsupported = || {
            if overrides.is_empty() {
                Ok(())
            } else {
                Err(format!("method `{base}` takes no setting overrides"))
            }
        };
        match base {
            "gdmi" => Ok(Box::new(gdmi_core::Gdmi {
                settings: with_overrides(gdmi_core::GdmiSettings::default(), &overrides, "")?,
            })),
            "gdmi-amortized" => Ok(Box::new(gdmi_core::amortized::GdmiAmortized {
                gdmi: gdmi_core::Gdmi {
                    settings: with_overrides(gdmi_core::GdmiSettings::default(), &overrides, "")?,
                },
                sampler: self.sampler.clone(),
                settings: with_overrides(Default::default(), &overrides, "train.")?,
            })),
            "gdmi-paper" => Ok(Box::new(GdmiPaper {
                settings: with_overrides(self.paper.clone(), &overrides, "")?,
            })),
            // The baselines take their defaults: the spec's solver settings are GDMI's.
            "direct" => unsupported().map(|()| Box::new(Direct::default()) as Box<dyn Method>),
            "indirect" => unsupported().map(|()| Box::new(Indirect::default()) as Box<dyn Method>),
            "dls" => unsupported().map(|()| Box::new(Dls::default()) as Box<dyn Method>),
            other => Err(format!(
                "unknown method `{other}`, expected one of {}",
                METHODS.join(", ")
            )),
        }
    }
}

/// `key=value` setting overrides of a method name.
type Overrides = Vec<(String, String)>;

/// Splits `gdmi[a=1;b=true]` into `gdmi` and its `key=value` overrides.
fn split_overrides(name: &str) -> Result<(&str, Overrides), String> {
    let Some((base, rest)) = name.split_once('[') else {
        return Ok((name, vec![]));
    };
    let inner = rest
        .strip_suffix(']')
        .ok_or_else(|| format!("method `{name}`: expected `name[key=value;...]`"))?;
    let overrides = inner
        .split(';')
        .filter(|kv| !kv.trim().is_empty())
        .map(|kv| match kv.split_once('=') {
            Some((k, v)) => Ok((k.trim().to_string(), v.trim().to_string())),
            None => Err(format!("method `{name}`: `{kv}` is not `key=value`")),
        })
        .collect::<Result<_, _>>()?;
    Ok((base, overrides))
}

/// `settings` with the overrides whose key starts with `prefix` applied (the rest are
/// for another part of the method; a key no part knows is an error).
fn with_overrides<T: serde::Serialize + serde::de::DeserializeOwned + Check>(
    settings: T,
    overrides: &[(String, String)],
    prefix: &str,
) -> Result<T, String> {
    let mut value = serde_json::to_value(&settings).map_err(|e| e.to_string())?;
    let fields: Vec<String> = value
        .as_object()
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default();
    for (key, raw) in overrides {
        let Some(field) = key.strip_prefix(prefix) else {
            continue;
        };
        if prefix.is_empty() && key.contains('.') {
            continue; // for another part (`train.…`)
        }
        if !fields.iter().any(|f| f == field) {
            return Err(format!(
                "setting `{key}` is not one of {}",
                fields
                    .iter()
                    .map(|f| format!("{prefix}{f}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        let v: serde_json::Value = serde_json::from_str(raw)
            .map_err(|_| format!("setting `{key}`: `{raw}` is not a JSON value"))?;
        if v.as_f64().is_some_and(|x| x < 0.0) {
            return Err(format!(
                "setting `{key}`: expected a value of at least 0, found {raw}"
            ));
        }
        value[field] = v;
    }
    let settings: T =
        serde_json::from_value(value).map_err(|e| format!("setting overrides: {e}"))?;
    settings.check()?;
    Ok(settings)
}

/// Settings that overrides may change, checked once they are applied.
trait Check {
    fn check(&self) -> Result<(), String>;
}

fn positive(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!(
            "setting `{name}`: expected a number greater than 0, found {v}"
        ))
    }
}

fn at_least_one(name: &str, v: usize) -> Result<(), String> {
    if v >= 1 {
        Ok(())
    } else {
        Err(format!("setting `{name}`: expected at least 1"))
    }
}

impl Check for gdmi_core::GdmiSettings {
    fn check(&self) -> Result<(), String> {
        positive("learning_rate", self.learning_rate)?;
        positive("trust", self.trust)?;
        positive("probe", self.probe)?;
        positive("damping", self.damping)
    }
}

impl Check for gdmi_core::amortized::TrainingSettings {
    fn check(&self) -> Result<(), String> {
        at_least_one("train.calls_per_goal", self.calls_per_goal)?;
        at_least_one("train.window", self.window)?;
        positive("train.learning_rate", self.learning_rate)
    }
}

impl Check for PaperSettings {
    fn check(&self) -> Result<(), String> {
        positive("learning_rate", self.learning_rate)?;
        positive("perturbation", self.perturbation)?;
        positive("jolt", self.jolt)
    }
}

impl Checker<'_> {
    pub(crate) fn solver(&self, raw: &RawSolver) -> R<(String, PaperSettings, usize, u64)> {
        let at = FieldPath::root().key("solver");
        let method = raw.method.clone().unwrap_or_else(|| "gdmi".to_string());
        if !METHODS.contains(&method.as_str()) {
            return Err(self.err(
                &at.key("method"),
                format!(
                    "unknown method `{method}`, expected one of {}",
                    METHODS.join(", ")
                ),
            ));
        }
        let mut s = PaperSettings::default();
        if let Some(v) = raw.learning_rate {
            s.learning_rate = self.positive(&at.key("learning_rate"), v)?;
        }
        if let Some(st) = &raw.stuck {
            s.stuck = StuckThreshold {
                absolute: self.non_negative(&at.key("stuck").key("absolute"), st.absolute)?,
                relative: self.non_negative(&at.key("stuck").key("relative"), st.relative)?,
            };
        }
        if let Some(v) = raw.perturbation {
            s.perturbation = self.positive(&at.key("perturbation"), v)?;
        }
        if let Some(v) = raw.patience {
            s.patience = v;
        }
        if let Some(v) = raw.jolt {
            s.jolt = self.positive(&at.key("jolt"), v)?;
        }
        let max_calls = raw.max_calls.unwrap_or(2000);
        if max_calls == 0 {
            return Err(self.err(
                &at.key("max_calls"),
                "expected a plant-call cap of at least 1",
            ));
        }
        Ok((method, s, max_calls, raw.seed.unwrap_or(1)))
    }
}

#[cfg(test)]
mod tests {
    use crate::load_str;
    use std::path::Path;

    const ARM2: &str = "plant: {kind: arm, links: [1.0, 0.5]}\nactions:\n  - {name: q1, unit: rad, range: [-pi, pi]}\n  - {name: q2, unit: rad, range: [-pi, pi]}\ngoal:\n  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}\n";

    #[test]
    fn methods_take_setting_overrides_for_ablations() {
        let spec = load_str(Path::new("a.yaml"), ARM2).unwrap();
        for name in [
            "gdmi",
            "gdmi[replay_steps=0]",
            "gdmi[learned_steps=false; patience=1000]",
            "gdmi-amortized[train.replay_steps=8;trust=0.25]",
            "gdmi-paper[learning_rate=0.5]",
            "dls",
        ] {
            assert!(spec.method_named(name).is_ok(), "{name}");
        }
        let err = |name: &str| spec.method_named(name).err().unwrap_or_default();
        assert!(
            err("gdmi[replay=0]").contains("not one of"),
            "{}",
            err("gdmi[replay=0]")
        );
        assert!(err("gdmi[replay_steps=0").contains("expected `name[key=value;...]`"));
        assert!(err("gdmi[replay_steps]").contains("not `key=value`"));
        assert!(err("gdmi[learned_steps=maybe]").contains("not a JSON value"));
        assert!(err("gdmi[trust=-1]").contains("at least 0"));
        assert!(err("gdmi[replay_steps=true]").contains("setting overrides"));
        assert!(err("dls[damping=1]").contains("takes no setting overrides"));
        assert!(err("gdmi-amortized[train.nope=1]").contains("train.calls"));
        assert!(err("gdmi-amortized[train.window=0]").contains("at least 1"));
        assert!(err("gdmi[learning_rate=0]").contains("greater than 0"));
    }
}
