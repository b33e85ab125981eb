//! What an outcome reads of a simulated run: a feature (final value, value at an instant,
//! mean, min, max, rms, integral, crossing) of one signal, checked against the run's time
//! span. FMU plants and the built-in diagnosis plants read outcomes alike.

use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::{Num, Pair};
use gdmi_core::features::{Direction, Feature, Window};
use serde::Deserialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawFeature {
    Final,
    At,
    Mean,
    Min,
    Max,
    Rms,
    Integral,
    Crossing,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawDirection {
    Up,
    Down,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutcome {
    /// The variable or signal (default: the goal component's name).
    pub variable: Option<String>,
    /// Default `final`.
    pub feature: Option<RawFeature>,
    /// at: the time [s].
    pub time: Option<Num>,
    /// mean, min, max, rms, integral, crossing: the window [from, to] in s.
    pub window: Option<Pair>,
    /// crossing: the level, and which way (default up).
    pub threshold: Option<Num>,
    pub direction: Option<RawDirection>,
}

/// The simulated time span of one plant call [s]: where features may read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Run {
    pub start: f64,
    pub stop: f64,
}

impl Checker<'_> {
    pub(crate) fn feature(&self, at: &FieldPath, r: &RawOutcome, e: &Run) -> R<Feature> {
        let kind = r.feature.unwrap_or(RawFeature::Final);
        let name = format!("{kind:?}").to_lowercase();
        let refuse = |field: &str, present: bool, for_: &str| -> R<()> {
            if present {
                Err(self.err_key(
                    &at.key(field),
                    format!("`{field}` applies to {for_}, not to feature `{name}`"),
                ))
            } else {
                Ok(())
            }
        };
        let windowed = !matches!(kind, RawFeature::Final | RawFeature::At);
        refuse(
            "time",
            r.time.is_some() && kind != RawFeature::At,
            "feature `at`",
        )?;
        refuse(
            "threshold",
            r.threshold.is_some() && kind != RawFeature::Crossing,
            "feature `crossing`",
        )?;
        refuse(
            "direction",
            r.direction.is_some() && kind != RawFeature::Crossing,
            "feature `crossing`",
        )?;
        refuse(
            "window",
            r.window.is_some() && !windowed,
            "features mean, min, max, rms, integral and crossing",
        )?;
        let window = match r.window {
            Some(w) => {
                let (from, to) = self.range(&at.key("window"), w)?;
                self.within(&at.key("window").index(0), from, e)?;
                self.within(&at.key("window").index(1), to, e)?;
                Window {
                    from: Some(from),
                    to: Some(to),
                }
            }
            None => Window::default(),
        };
        Ok(match kind {
            RawFeature::Final => Feature::Final,
            RawFeature::At => {
                let Some(t) = r.time else {
                    return Err(self.err(at, "feature `at` needs `time`: the instant, in s"));
                };
                let t = self.finite(&at.key("time"), t)?;
                self.within(&at.key("time"), t, e)?;
                Feature::At(t)
            }
            RawFeature::Mean => Feature::Mean(window),
            RawFeature::Min => Feature::Min(window),
            RawFeature::Max => Feature::Max(window),
            RawFeature::Rms => Feature::Rms(window),
            RawFeature::Integral => Feature::Integral(window),
            RawFeature::Crossing => {
                let Some(th) = r.threshold else {
                    return Err(self.err(at, "feature `crossing` needs `threshold`: the level"));
                };
                Feature::Crossing {
                    threshold: self.finite(&at.key("threshold"), th)?,
                    direction: match r.direction.unwrap_or(RawDirection::Up) {
                        RawDirection::Up => Direction::Up,
                        RawDirection::Down => Direction::Down,
                    },
                    window,
                }
            }
        })
    }

    pub(crate) fn within(&self, at: &FieldPath, t: f64, e: &Run) -> R<()> {
        if t < e.start || t > e.stop {
            Err(self.err(
                at,
                format!("{t} s is outside the run, from {} to {} s", e.start, e.stop),
            ))
        } else {
            Ok(())
        }
    }
}
