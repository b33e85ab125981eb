//! Action and goal components: names, ranges, encodings, and what a goal component asks
//! of the outcome (a target within a tolerance, or a one-sided bound).

use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::Pair;
use crate::raw::{RawEncoding, RawGoalComponent};
use gdmi_core::{Component, Encoding, GoalComponent};

impl Checker<'_> {
    pub(crate) fn component(
        &self,
        at: &FieldPath,
        name: &str,
        unit: &str,
        range: Pair,
        encoding: Option<RawEncoding>,
    ) -> R<Component> {
        if name.trim().is_empty() {
            return Err(self.err(&at.key("name"), "expected a non-empty name"));
        }
        let (lo, hi) = self.range(&at.key("range"), range)?;
        let raw_encoding = encoding.unwrap_or(RawEncoding::Linear);
        let encoding = match raw_encoding {
            RawEncoding::Linear => Encoding::Linear,
            RawEncoding::Angle => Encoding::Angle,
            RawEncoding::Sincos => Encoding::Sincos,
            RawEncoding::Log => Encoding::Log,
            // The network codes them linearly; an FMU plant rounds them before it sets
            // the variable (`fmu.rs`).
            RawEncoding::Integer | RawEncoding::Boolean => Encoding::Linear,
        };
        if raw_encoding == RawEncoding::Boolean && (lo < 0.0 || hi > 1.0) {
            return Err(self.err(
                &at.key("range"),
                format!("a boolean encoding takes a range within [0, 1], found [{lo}, {hi}]"),
            ));
        }
        if encoding == Encoding::Log && lo <= 0.0 {
            return Err(self.err(
                &at.key("range"),
                format!("a log encoding needs a range above 0, found lower end {lo}"),
            ));
        }
        Ok(Component {
            name: name.to_string(),
            unit: unit.to_string(),
            lo,
            hi,
            encoding,
            healthy: None,
            posture_weight: 1.0,
            quantum: raw_encoding.is_rounded().then_some(1.0),
        })
    }

    /// An action's `posture_weight` is read by `gdmi`'s pull toward home only: a spec
    /// whose method does not pull (`posture` 0, or another method) is told so.
    pub(crate) fn posture_weights_read(
        &self,
        raw: &crate::raw::RawSpec,
        method: &gdmi_core::MethodSettings,
    ) -> R<()> {
        let Some(i) = raw.actions.iter().position(|c| c.posture_weight.is_some()) else {
            return Ok(());
        };
        if method.posture() > 0.0 {
            return Ok(());
        }
        Err(self.err_key(
            &FieldPath::root()
                .key("actions")
                .index(i)
                .key("posture_weight"),
            format!(
                "`posture_weight` weighs an action in `gdmi`'s pull toward home, which `solver: {{method: {}}}` does not make here: set `solver.settings.posture` above 0 (method gdmi or gdmi-amortized), or leave `posture_weight` out",
                method.name()
            ),
        ))
    }

    /// A cause's `healthy:` value: read by diagnosis specs only, and within the range.
    pub(crate) fn healthy(
        &self,
        at: &FieldPath,
        raw: &crate::raw::RawComponent,
        c: &Component,
        diagnosis: bool,
    ) -> R<Option<f64>> {
        let Some(v) = raw.healthy else {
            return Ok(None);
        };
        let at = at.key("healthy");
        if !diagnosis {
            return Err(self.err_key(
                &at,
                "`healthy` is read by diagnosis specs only (it says which value of a cause is no fault); add a `diagnosis:` block, or leave `healthy` out",
            ));
        }
        let h = self.finite(&at, v)?;
        if !(c.lo..=c.hi).contains(&h) {
            return Err(self.err(
                &at,
                format!(
                    "expected a healthy value within the cause's range [{}, {}], found {h}",
                    c.lo, c.hi
                ),
            ));
        }
        // The default rule's value (`c` declares none yet) is no declaration: a model
        // trained without it fits.
        Ok((h != gdmi_diagnosis::scenario::healthy(c)).then_some(h))
    }

    /// A target (`tolerance:`) or a one-sided component (`min:` or `max:`, with an
    /// optional slack `tolerance:`).
    pub(crate) fn goal_component(
        &self,
        at: &FieldPath,
        g: &RawGoalComponent,
        c: Component,
    ) -> R<GoalComponent> {
        use gdmi_core::GoalKind;
        let kind = match (g.min, g.max) {
            (Some(_), Some(_)) => {
                return Err(self.err(
                    &at.key("max"),
                    "a goal component is `min:` or `max:`, not both (give two components)",
                ))
            }
            (Some(v), None) => GoalKind::Min(self.finite(&at.key("min"), v)?),
            (None, Some(v)) => GoalKind::Max(self.finite(&at.key("max"), v)?),
            (None, None) => GoalKind::Target,
        };
        let tolerance = match (kind, g.tolerance) {
            (GoalKind::Target, Some(t)) => self.positive(&at.key("tolerance"), t)?,
            (GoalKind::Target, None) => {
                return Err(self.err(
                    at,
                    "missing field `tolerance` (a target needs one; `min:` or `max:` make a one-sided component)",
                ))
            }
            (_, Some(t)) => self.non_negative(&at.key("tolerance"), t)?,
            (_, None) => 0.0,
        };
        if let Some(v) = kind.bound() {
            let bound_at = at.key(if g.min.is_some() { "min" } else { "max" });
            if v < c.lo || v > c.hi {
                return Err(self.err(
                    &bound_at,
                    format!(
                        "expected a bound within the component's range [{}, {}], found {v}",
                        c.lo, c.hi
                    ),
                ));
            }
            if c.period().is_some() {
                return Err(self.err(
                    &bound_at,
                    "an angle has no `min:` or `max:` (it wraps); give it a target with a tolerance",
                ));
            }
        }
        Ok(GoalComponent {
            component: c,
            tolerance,
            kind,
        })
    }

    pub(crate) fn unique(&self, at: &FieldPath, names: &[&str]) -> R<()> {
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(self.err(
                    &at.index(i).key("name"),
                    format!("the name `{n}` is used twice; component names must be unique"),
                ));
            }
        }
        Ok(())
    }
}
