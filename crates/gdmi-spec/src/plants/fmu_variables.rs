//! The variables of an FMU plant, each checked against the model description: the one
//! each action sets, the inputs that follow a schedule, what each goal component reads.

use super::fmu::{run, RawFmu};
use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::raw::RawEncoding;
use gdmi_core::Component;
use gdmi_fmu::{Description, Experiment, Feature, Outcome, ValueKind};

/// Inputs by name, each with its `(time, value)` steps.
pub(crate) type Schedules = Vec<(String, Vec<(f64, f64)>)>;

impl Checker<'_> {
    /// Refuses a key of the mapping at `at` that names none of `names`.
    fn only_names<'k>(
        &self,
        at: &FieldPath,
        keys: impl IntoIterator<Item = &'k String>,
        names: &[&str],
        what: &str,
    ) -> R<()> {
        match keys.into_iter().find(|k| !names.contains(&k.as_str())) {
            Some(extra) => Err(self.err_key(
                &at.key(extra),
                format!(
                    "`{extra}` is not {what}; expected one of {}",
                    names.join(", ")
                ),
            )),
            None => Ok(()),
        }
    }

    /// The variable each action sets (`bind`, by default its own name): settable, its
    /// range within the declared bounds, not also fixed.
    pub(crate) fn fmu_actions(
        &self,
        plant: &RawFmu,
        d: &Description,
        actions: &[Component],
        encodings: &[Option<RawEncoding>],
        fixed: &[(String, f64)],
    ) -> R<Vec<String>> {
        let at = FieldPath::root().key("plant");
        let names: Vec<&str> = actions.iter().map(|c| c.name.as_str()).collect();
        if let Some(bind) = &plant.bind {
            self.only_names(&at.key("bind"), bind.keys(), &names, "an action component")?;
        }
        let mut vars = vec![];
        for (i, c) in actions.iter().enumerate() {
            let name = c.name.as_str();
            let (var, place) = match plant.bind.as_ref().and_then(|b| b.get(name)) {
                Some(v) => (v.clone(), at.key("bind").key(name)),
                None => (
                    name.to_string(),
                    FieldPath::root().key("actions").index(i).key("name"),
                ),
            };
            let v = gdmi_fmu::settable(d, &var).map_err(|e| self.err(&place, e.to_string()))?;
            let kind = v.kind.unwrap_or(ValueKind::Float64);
            let e_at = FieldPath::root().key("actions").index(i).key("encoding");
            match (encodings.get(i).copied().flatten(), kind) {
                (Some(RawEncoding::Boolean), ValueKind::Boolean) => {}
                (Some(RawEncoding::Integer), k) if k.is_integer() => {}
                (Some(RawEncoding::Integer | RawEncoding::Boolean), k) => {
                    let want = if k == ValueKind::Boolean {
                        "boolean"
                    } else if k.is_integer() {
                        "integer"
                    } else {
                        "linear, log, angle or sincos"
                    };
                    return Err(self.err(
                        &e_at,
                        format!("`{var}` is {k}: its action takes `encoding: {want}`"),
                    ));
                }
                (_, ValueKind::Boolean) => {
                    return Err(self.err(
                        &place,
                        format!("`{var}` is Boolean: declare the action `encoding: boolean` (range [0, 1]; at or above 0.5 sets true)"),
                    ))
                }
                (_, k) if k.is_integer() => {
                    return Err(self.err(
                        &place,
                        format!("`{var}` is {k}: declare the action `encoding: integer` (rounded to the nearest whole number before it is set)"),
                    ))
                }
                _ => {}
            }
            let (lo, hi) = v.bounds();
            if c.lo < lo || c.hi > hi {
                return Err(self.err(
                    &FieldPath::root().key("actions").index(i).key("range"),
                    format!(
                        "[{}, {}] leaves the range [{lo}, {hi}] the FMU declares for `{var}`",
                        c.lo, c.hi
                    ),
                ));
            }
            if let Some((n, _)) = fixed.iter().find(|(n, _)| *n == var) {
                return Err(self.err_key(
                    &at.key("set").key(n),
                    format!("`{n}` is set by action `{name}`; it cannot also be fixed"),
                ));
            }
            vars.push(var);
        }
        Ok(vars)
    }

    /// `schedule`: inputs that change during the run, neither actions nor fixed.
    pub(crate) fn fmu_schedules(
        &self,
        plant: &RawFmu,
        d: &Description,
        action_vars: &[String],
        fixed: &[(String, f64)],
        experiment: &Experiment,
    ) -> R<Schedules> {
        let at = FieldPath::root().key("plant").key("schedule");
        let mut schedules = vec![];
        for (name, steps) in plant.schedule.iter().flatten() {
            let s_at = at.key(name);
            let var =
                gdmi_fmu::schedulable(d, name).map_err(|e| self.err_key(&s_at, e.to_string()))?;
            let (lo, hi) = var.bounds();
            if action_vars.contains(name) || fixed.iter().any(|(n, _)| n == name) {
                return Err(self.err_key(
                    &s_at,
                    format!("`{name}` is already set by an action or by `set`"),
                ));
            }
            if steps.is_empty() {
                return Err(self.err(&s_at, "expected at least one [time, value] step"));
            }
            let mut checked: Vec<(f64, f64)> = vec![];
            for (k, p) in steps.iter().enumerate() {
                let t = self.finite(&s_at.index(k).index(0), p.0)?;
                let v = self.finite(&s_at.index(k).index(1), p.1)?;
                if !(lo..=hi).contains(&v) {
                    return Err(self.err(
                        &s_at.index(k).index(1),
                        format!(
                            "{v} is outside the range [{lo}, {hi}] the FMU declares for `{name}`"
                        ),
                    ));
                }
                self.within(&s_at.index(k).index(0), t, &run(experiment))?;
                if checked.last().is_some_and(|&(last, _)| t < last) {
                    return Err(self.err(
                        &s_at.index(k).index(0),
                        format!("the step at {t} s comes before the one above it"),
                    ));
                }
                checked.push((t, v));
            }
            schedules.push((name.clone(), checked));
        }
        Ok(schedules)
    }

    /// What each goal component reads: a feature of a readable variable (by default the
    /// final value of the variable of its own name).
    pub(crate) fn fmu_outcomes(
        &self,
        plant: &RawFmu,
        d: &Description,
        goal_names: &[&str],
        experiment: &Experiment,
    ) -> R<Vec<Outcome>> {
        let at = FieldPath::root().key("plant").key("outcomes");
        if let Some(outcomes) = &plant.outcomes {
            self.only_names(&at, outcomes.keys(), goal_names, "a goal component")?;
        }
        let mut outcomes = vec![];
        for (i, name) in goal_names.iter().enumerate() {
            let raw = plant.outcomes.as_ref().and_then(|o| o.get(*name));
            let o_at = at.key(name);
            let (variable, place) = match raw.and_then(|r| r.variable.clone()) {
                Some(v) => (v, o_at.key("variable")),
                None => (
                    name.to_string(),
                    FieldPath::root().key("goal").index(i).key("name"),
                ),
            };
            gdmi_fmu::readable(d, &variable).map_err(|e| self.err(&place, e.to_string()))?;
            let feature = match raw {
                Some(r) => self.feature(&o_at, r, &run(experiment))?,
                None => Feature::Final,
            };
            outcomes.push(Outcome { variable, feature });
        }
        Ok(outcomes)
    }
}
