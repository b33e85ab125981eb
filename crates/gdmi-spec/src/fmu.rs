//! The `kind: fmu` plant: the FMU opened at load time and every binding checked against
//! its model description, with errors at the field of the spec that names the variable.

use crate::error::FieldPath;
use crate::load::{Checker, PlantBinding, R};
use crate::raw::{RawDirection, RawEncoding, RawFeature, RawOutcome, RawPlant, RawReset};
use gdmi_core::{Component, PlantFactory};
use gdmi_fmu::{
    Description, Direction, Experiment, Feature, Fmu, FmuBinding, FmuPlantFactory, Input, Outcome,
    ResetMode, ValueKind, Window,
};
use std::sync::Arc;
use std::time::Duration;

/// Inputs by name, each with its `(time, value)` steps.
type Schedules = Vec<(String, Vec<(f64, f64)>)>;

/// What a spec says an FMU plant is, kept for describing it.
#[derive(Debug, Clone)]
pub struct FmuPlantInfo {
    pub path: std::path::PathBuf,
    pub description: gdmi_fmu::Description,
    pub experiment: Experiment,
    /// What the model description breaks of the standard, said as warnings.
    pub warnings: Vec<String>,
}

impl Checker<'_> {
    pub(crate) fn fmu(
        &self,
        plant: &RawPlant,
        actions: &[Component],
        encodings: &[Option<RawEncoding>],
        goal_names: &[&str],
    ) -> R<(PlantBinding, Arc<dyn PlantFactory>, usize)> {
        let at = FieldPath::root().key("plant");
        self.foreign_fields(&plant.arm_fields(), "arm", "fmu")?;
        let Some(rel) = &plant.path else {
            return Err(self.err(
                &at,
                "an fmu plant needs `path`: the FMU file, relative to the spec",
            ));
        };
        let path = self
            .file
            .parent()
            .unwrap_or_else(|| std::path::Path::new("."))
            .join(rel);
        let fmu = Fmu::open(&path).map_err(|e| self.err(&at.key("path"), e.to_string()))?;
        let d = &fmu.description;
        let (experiment, time_limit) = self.fmu_experiment(plant, d)?;
        let fixed = self.fmu_fixed(plant, d)?;
        let action_vars = self.fmu_actions(plant, d, actions, encodings, &fixed)?;
        let schedules = self.fmu_schedules(plant, d, &action_vars, &fixed, &experiment)?;
        let outcomes = self.fmu_outcomes(plant, d, goal_names, &experiment)?;
        let input = match &plant.input_file {
            None => None,
            Some(rel) => {
                let file = self
                    .file
                    .parent()
                    .unwrap_or_else(|| std::path::Path::new("."))
                    .join(rel);
                let place = at.key("input_file");
                let text = std::fs::read_to_string(&file).map_err(|e| {
                    self.err(&place, format!("{}: cannot read: {e}", file.display()))
                })?;
                let input = Input::parse(&text, d)
                    .map_err(|e| self.err(&place, format!("{}:{e}", file.display())))?;
                if let Some(s) = input.signals.iter().find(|s| {
                    action_vars.contains(&s.name) || fixed.iter().any(|(n, _)| *n == s.name)
                }) {
                    return Err(self.err(
                        &place,
                        format!(
                            "{}: column `{}` drives a variable an action or `set` already sets",
                            file.display(),
                            s.name
                        ),
                    ));
                }
                Some(Arc::new(input))
            }
        };
        let reset = match plant.reset {
            None | Some(RawReset::Auto) => ResetMode::Auto,
            Some(RawReset::Reuse) => ResetMode::Reuse,
            Some(RawReset::Fresh) => ResetMode::Fresh,
        };
        let info = FmuPlantInfo {
            path,
            description: d.clone(),
            experiment,
            warnings: d.warnings.clone(),
        };
        let factory = FmuPlantFactory::new(FmuBinding {
            fmu: Arc::new(fmu),
            experiment,
            fixed,
            actions: action_vars,
            outcomes,
            time_limit,
            schedules,
            input,
            reset,
        })
        .map_err(|e| self.err(&at, e.to_string()))?;
        Ok((PlantBinding::Fmu(Box::new(info)), Arc::new(factory), 0))
    }

    /// Start, stop, communication step (defaults as FMPy takes them) and time limit.
    fn fmu_experiment(
        &self,
        plant: &RawPlant,
        d: &Description,
    ) -> R<(Experiment, Option<Duration>)> {
        let at = FieldPath::root().key("plant");
        let time = |field: &str, v: Option<crate::num::Num>| -> R<Option<f64>> {
            v.map(|v| self.finite(&at.key(field), v)).transpose()
        };
        let step = plant
            .step
            .map(|v| self.positive(&at.key("step"), v))
            .transpose()?;
        // A run that is wrong as a whole is the stop time's fault when the spec gives
        // one, else the FMU's default experiment's.
        let whole = at.key(if plant.stop_time.is_some() {
            "stop_time"
        } else {
            "path"
        });
        let experiment = Experiment::with_defaults(
            d,
            time("start_time", plant.start_time)?,
            time("stop_time", plant.stop_time)?,
            step,
        )
        .map_err(|e| self.err(&whole, e))?;
        experiment
            .check_step(d)
            .map_err(|e| self.err(&at.key("step"), e))?;
        experiment
            .check_effort(d)
            .map_err(|e| self.err(&whole, e))?;
        let time_limit = plant
            .timeout
            .map(|v| {
                self.positive(&at.key("timeout"), v)
                    .map(Duration::from_secs_f64)
            })
            .transpose()?;
        Ok((experiment, time_limit))
    }

    /// `set`: values fixed before initialisation, within their declared bounds.
    fn fmu_fixed(&self, plant: &RawPlant, d: &Description) -> R<Vec<(String, f64)>> {
        let at = FieldPath::root().key("plant").key("set");
        let mut fixed = vec![];
        for (name, &v) in plant.set.iter().flatten() {
            let f = at.key(name);
            let var = gdmi_fmu::settable(d, name).map_err(|e| self.err_key(&f, e.to_string()))?;
            let x = self.finite(&f, v)?;
            if let Some(kind) = var.kind {
                kind.check_settable(x)
                    .map_err(|e| self.err(&f, format!("`{name}` is {kind}: {e}")))?;
            }
            let (lo, hi) = var.bounds();
            if !(lo..=hi).contains(&x) {
                return Err(self.err(
                    &f,
                    format!("{x} is outside the range [{lo}, {hi}] the FMU declares for `{name}`"),
                ));
            }
            fixed.push((name.clone(), x));
        }
        Ok(fixed)
    }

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
    fn fmu_actions(
        &self,
        plant: &RawPlant,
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
    fn fmu_schedules(
        &self,
        plant: &RawPlant,
        d: &Description,
        action_vars: &[String],
        fixed: &[(String, f64)],
        experiment: &Experiment,
    ) -> R<Schedules> {
        let at = FieldPath::root().key("plant").key("schedule");
        let mut schedules = vec![];
        for (name, steps) in plant.schedule.iter().flatten() {
            let s_at = at.key(name);
            gdmi_fmu::schedulable(d, name).map_err(|e| self.err_key(&s_at, e.to_string()))?;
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
                self.within(&s_at.index(k).index(0), t, experiment)?;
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
    fn fmu_outcomes(
        &self,
        plant: &RawPlant,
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
                Some(r) => self.feature(&o_at, r, experiment)?,
                None => Feature::Final,
            };
            outcomes.push(Outcome { variable, feature });
        }
        Ok(outcomes)
    }

    pub(crate) fn feature(&self, at: &FieldPath, r: &RawOutcome, e: &Experiment) -> R<Feature> {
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

    fn within(&self, at: &FieldPath, t: f64, e: &Experiment) -> R<()> {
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

#[cfg(test)]
mod tests {
    use crate::{load_str, SpecError};
    use std::path::Path;

    fn spec(plant: &str) -> String {
        let all = gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
        let fmu = all.iter().find(|p| p.ends_with("three_tank.fmu")).unwrap();
        format!(
            "plant:\n  kind: fmu\n  path: {}\n  stop_time: 200\n  step: 20\n{plant}actions:\n  - {{name: Q1, range: [5, 35]}}\n  - {{name: Q2, range: [5, 35]}}\ngoal:\n  - {{name: y1, range: [0, 60], tolerance: 0.1}}\n  - {{name: h2, range: [0, 60], tolerance: 0.1}}\n",
            fmu.display()
        )
    }

    fn bad(text: &str) -> SpecError {
        match load_str(Path::new("specs/t.yaml"), text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => e,
        }
    }

    #[test]
    fn a_scheduled_input_reaches_the_plant() {
        let text = spec("  schedule: {h1_0: [[0, 1]]}\n");
        assert!(bad(&text).message.contains("causality `parameter`"));
        // Q2 follows a schedule; the second action binds to a fault instead.
        let text = spec("  schedule: {Q2: [[0, 0], [100, 30]]}\n  bind: {Q2: loss1}\n")
            .replace("name: Q2, range: [5, 35]", "name: Q2, range: [0, 1]");
        let s = load_str(Path::new("specs/t.yaml"), &text).unwrap();
        let mut o = [0.0; 2];
        s.problem
            .plant
            .build()
            .unwrap()
            .execute(&[25.0, 0.0], &mut o)
            .unwrap();
        let mut m = gdmi_three_tank::ThreeTank::new(Default::default(), Default::default());
        m.q = [25.0, 0.0];
        for k in 0..10 {
            if k == 5 {
                m.q[1] = 30.0;
            }
            m.step(20.0);
        }
        assert_eq!(o[1], m.levels()[1]);
    }

    #[test]
    fn a_bound_fmu_plant_runs_its_outcomes() {
        let s = load_str(
            Path::new("specs/t.yaml"),
            &spec("  set: {bias1: 1.0}\n  outcomes:\n    h2: {feature: max, window: [100, 200]}\n"),
        )
        .unwrap();
        assert!(s
            .problem
            .plant
            .describe()
            .contains("0 to 200 s in steps of 20 s"));
        let mut plant = s.problem.plant.build().unwrap();
        let mut o = [0.0; 2];
        plant.execute(&[25.0, 25.0], &mut o).unwrap();
        let mut m = gdmi_three_tank::ThreeTank::new(Default::default(), Default::default());
        m.q = [25.0, 25.0];
        for _ in 0..10 {
            m.step(20.0);
        }
        assert_eq!(
            o[0],
            m.levels()[0] + 5.0,
            "y1 reads the level plus the bias"
        );
        assert_eq!(
            o[1],
            m.levels()[1],
            "tank 2 fills: its maximum is at the end"
        );
    }

    #[test]
    fn unknown_variables_name_the_closest_ones_at_their_place() {
        let e = bad(&spec("  bind: {Q2: Q3}\n"));
        assert_eq!(e.field, "plant.bind.Q2");
        assert_eq!(e.position, Some((6, 14)), "at the value Q3");
        assert!(
            e.message
                .contains("no variable `Q3`; the closest names are Q1, Q2"),
            "{e}"
        );
        let e = bad(&spec("").replace("name: h2,", "name: h4,"));
        assert_eq!(e.field, "goal[1].name");
        assert!(e.message.contains("closest names are h1, h2, h3"), "{e}");
        let e = bad(&spec("  bind: {Q9: Q1}\n"));
        assert!(e.message.contains("`Q9` is not an action component"), "{e}");
        assert_eq!(e.position, Some((6, 10)));
    }

    #[test]
    fn causality_and_feature_violations_are_refused() {
        let e = bad(&spec("  set: {y1: 3}\n"));
        assert_eq!(e.field, "plant.set.y1");
        assert!(
            e.message.contains("causality `output`") && e.message.contains("cannot be set"),
            "{e}"
        );
        let e = bad(&spec("  outcomes:\n    h2: {variable: leak1}\n"));
        assert_eq!(e.field, "plant.outcomes.h2.variable");
        assert!(e.message.contains("outcomes read outputs"), "{e}");
        let e = bad(&spec("  set: {leak1: 2}\n"));
        assert_eq!(e.position, Some((6, 16)), "at the value");
        assert!(e.message.contains("2 is outside the range [0, 1]"), "{e}");
        let e = bad(&spec("  set: {Q1: 3}\n"));
        assert!(e.message.contains("set by action `Q1`"), "{e}");
        let e = bad(&spec("  outcomes:\n    h2: {feature: final, time: 3}\n"));
        assert!(e.message.contains("`time` applies to feature `at`"), "{e}");
        let e = bad(&spec("  outcomes:\n    h2: {feature: at, time: 900}\n"));
        assert!(
            e.message.contains("outside the run, from 0 to 200 s"),
            "{e}"
        );
        let e = bad(&spec("  outcomes:\n    h2: {feature: crossing}\n"));
        assert!(e.message.contains("needs `threshold`"), "{e}");
        let e = bad(&spec("").replace(
            "range: [5, 35]}\n  - {name: Q2",
            "range: [5, 200]}\n  - {name: Q2",
        ));
        assert_eq!(e.field, "actions[0].range");
        assert!(
            e.message
                .contains("leaves the range [0, 150] the FMU declares for `Q1`"),
            "{e}"
        );
        let e = bad(&spec("  schedule: {leak1: [[0, 0.1]]}\n"));
        assert!(e.message.contains("only inputs follow a schedule"), "{e}");
        let e = bad(&spec("  schedule: {Q1: [[0, 1]]}\n"));
        assert!(e.message.contains("already set by an action"), "{e}");
        let e = bad(&format!(
            "{}evaluation: {{sample: {{kind: disk}}}}\n",
            spec("")
        ));
        assert!(e.message.contains("needs its `center`"), "{e}");
        let e = bad(&spec("  links: [1.0]\n"));
        assert!(e.message.contains("field of `kind: arm`"), "{e}");
    }

    #[test]
    fn the_fmu_path_is_relative_to_the_spec_and_checked() {
        let text = "plant: {kind: fmu, path: no/such.fmu}\nactions:\n  - {name: Q1, range: [0, 1]}\ngoal:\n  - {name: y1, range: [0, 1], tolerance: 0.1}\n";
        let e = bad(text);
        assert_eq!(e.field, "plant.path");
        assert!(e.message.contains("specs/no/such.fmu"), "{e}");
        assert!(e.message.contains("cannot open"), "{e}");
        let e = bad(&text.replace(
            "kind: fmu, path: no/such.fmu",
            "kind: arm, links: [1], path: x",
        ));
        assert!(e.message.contains("field of `kind: fmu`"), "{e}");
    }
}
