//! From the spec as written to a ready problem: every check, in one pass.

use crate::error::{FieldPath, SpecError};
use crate::num::{Num, Pair};
use crate::raw::*;
use crate::yaml::{self, Locator};
use gdmi_arm::{ArmConfig, ArmFactory, ArmOutput, RuntimeFreeze};
use gdmi_core::{
    Activation, Component, Encoding, GoalComponent, GoalSampler, Method, MethodSettings, MlpConfig,
    Problem, SettingsError,
};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What the plant of a spec is, beyond the problem's plant factory (for drawing it).
#[derive(Debug, Clone)]
pub enum PlantBinding {
    Arm(ArmConfig),
    Fmu(Box<crate::fmu::FmuPlantInfo>),
    /// A built-in diagnosis plant (three-tank, dc-motor).
    Diagnosis(Box<crate::plants::DiagnosisPlantInfo>),
}

/// A checked spec, ready to run.
pub struct Spec {
    pub path: PathBuf,
    pub name: String,
    pub description: String,
    pub problem: Problem,
    pub plant: PlantBinding,
    /// The method named in the spec (`solver.method`) with its settings.
    pub method: MethodSettings,
    pub max_calls: usize,
    pub seed: u64,
    /// The spec's own goals (may be empty when it only declares how to sample them).
    pub goals: Vec<Vec<f64>>,
    pub evaluation_goals: usize,
    pub sampler: GoalSampler,
    /// The diagnosis part, when the spec is a diagnosis spec (`diagnosis:`).
    pub diagnosis: Option<crate::DiagnosisSpec>,
}

impl Spec {
    /// The spec's method, or the one `choice` names (`name` or `name[key=value;...]`),
    /// with the settings `sets` (`key=value`, JSON values) applied: the spec's own
    /// settings when the name is the spec's method, else the named method's defaults.
    pub fn method(
        &self,
        choice: Option<&str>,
        sets: &[String],
    ) -> Result<MethodSettings, SettingsError> {
        crate::solver::choose(&self.method, choice, sets)
    }

    /// The method `text` names, ready to run (see [`Spec::method`]).
    pub fn method_named(&self, text: &str) -> Result<Box<dyn Method>, SettingsError> {
        Ok(self.method(Some(text), &[])?.build(&self.sampler))
    }

    /// Parses a goal given on the command line, `v1,v2,...` in the order of `goal:`.
    pub fn parse_goal(&self, text: &str) -> Result<Vec<f64>, String> {
        let names: Vec<&str> = self
            .problem
            .goal
            .iter()
            .map(|g| g.component.name.as_str())
            .collect();
        let values: Result<Vec<f64>, _> =
            text.split(',').map(|v| v.trim().parse::<f64>()).collect();
        match values {
            Ok(v) if v.len() == names.len() && v.iter().all(|x| x.is_finite()) => Ok(v),
            _ => Err(format!(
                "goal `{text}`: expected {} finite numbers separated by commas ({})",
                names.len(),
                names.join(",")
            )),
        }
    }
}

/// Reads and checks the spec at `path`.
pub fn load(path: &Path) -> Result<Spec, SpecError> {
    let text = std::fs::read_to_string(path).map_err(|e| SpecError {
        file: path.to_path_buf(),
        position: None,
        field: String::new(),
        message: format!("cannot read the spec: {e}"),
    })?;
    load_str(path, &text)
}

/// Checks the spec `text`, read from `path` (relative paths inside it resolve against
/// the spec's folder).
pub fn load_str(path: &Path, text: &str) -> Result<Spec, SpecError> {
    let (raw, locator): (RawSpec, Locator) = yaml::read(path, text)?;
    Checker {
        file: path,
        locator: &locator,
    }
    .spec(raw)
}

pub(crate) struct Checker<'a> {
    pub(crate) file: &'a Path,
    locator: &'a Locator,
}

pub(crate) type R<T> = Result<T, SpecError>;

impl Checker<'_> {
    pub(crate) fn err(&self, at: &FieldPath, message: impl Into<String>) -> SpecError {
        SpecError {
            file: self.file.to_path_buf(),
            position: self.locator.position(at),
            field: at.to_string(),
            message: message.into(),
        }
    }

    /// Refuses the plant fields (present, name) that belong to kind `of`, in a plant
    /// of kind `not_of`.
    pub(crate) fn foreign_fields(&self, fields: &[(bool, &str)], of: &str, not_of: &str) -> R<()> {
        match fields.iter().find(|(present, _)| *present) {
            Some((_, field)) => Err(self.err_key(
                &FieldPath::root().key("plant").key(field),
                format!("`{field}` is a field of `kind: {of}`, not of `kind: {not_of}`"),
            )),
            None => Ok(()),
        }
    }

    /// An error about the key that names the node at `at` (an unknown name).
    pub(crate) fn err_key(&self, at: &FieldPath, message: impl Into<String>) -> SpecError {
        SpecError {
            position: self.locator.key_position(at),
            ..self.err(at, message)
        }
    }

    pub(crate) fn finite(&self, at: &FieldPath, v: Num) -> R<f64> {
        if v.0.is_finite() {
            Ok(v.0)
        } else {
            Err(self.err(at, format!("expected a finite number, found {}", v.0)))
        }
    }

    pub(crate) fn positive(&self, at: &FieldPath, v: Num) -> R<f64> {
        let x = self.finite(at, v)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.err(at, format!("expected a number greater than 0, found {x}")))
        }
    }

    fn non_negative(&self, at: &FieldPath, v: Num) -> R<f64> {
        let x = self.finite(at, v)?;
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(self.err(at, format!("expected a number of at least 0, found {x}")))
        }
    }

    pub(crate) fn range(&self, at: &FieldPath, r: Pair) -> R<(f64, f64)> {
        let lo = self.finite(&at.index(0), r.0)?;
        let hi = self.finite(&at.index(1), r.1)?;
        if lo < hi {
            Ok((lo, hi))
        } else {
            Err(self.err(
                at,
                format!("expected [lo, hi] with lo < hi, found [{lo}, {hi}]"),
            ))
        }
    }

    fn component(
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
        })
    }

    /// A target (`tolerance:`) or a one-sided component (`min:` or `max:`, with an
    /// optional slack `tolerance:`).
    fn goal_component(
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

    fn unique(&self, at: &FieldPath, names: &[&str]) -> R<()> {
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

    fn spec(&self, raw: RawSpec) -> R<Spec> {
        let root = FieldPath::root();
        // Actions.
        let at = root.key("actions");
        if raw.actions.is_empty() {
            return Err(self.err(&at, "expected at least one action component"));
        }
        let actions = raw
            .actions
            .iter()
            .enumerate()
            .map(|(i, c)| self.component(&at.index(i), &c.name, &c.unit, c.range, c.encoding))
            .collect::<R<Vec<_>>>()?;
        let action_names: Vec<&str> = actions.iter().map(|c| c.name.as_str()).collect();
        self.unique(&at, &action_names)?;

        // Goal components.
        let at = root.key("goal");
        if raw.goal.is_empty() {
            return Err(self.err(&at, "expected at least one goal component"));
        }
        let mut goal = Vec::with_capacity(raw.goal.len());
        for (i, g) in raw.goal.iter().enumerate() {
            let c = self.component(&at.index(i), &g.name, &g.unit, g.range, g.encoding)?;
            goal.push(self.goal_component(&at.index(i), g, c)?);
        }
        let goal_names: Vec<&str> = goal.iter().map(|g| g.component.name.as_str()).collect();
        self.unique(&at, &goal_names)?;

        // Rounded encodings set an FMU's discrete variables: actions of FMU plants only.
        let rounded = |e: Option<RawEncoding>| e.is_some_and(RawEncoding::is_rounded);
        if let Some(i) = raw.goal.iter().position(|g| rounded(g.encoding)) {
            return Err(self.err(
                &root.key("goal").index(i).key("encoding"),
                "encodings `integer` and `boolean` are for actions (an outcome is read as a number; code it `linear`)",
            ));
        }
        if raw.plant.kind != PlantKind::Fmu {
            if let Some(i) = raw.actions.iter().position(|a| rounded(a.encoding)) {
                return Err(self.err(
                    &root.key("actions").index(i).key("encoding"),
                    "encodings `integer` and `boolean` set an FMU's Integer and Boolean variables; this plant has none",
                ));
            }
        }

        // The plant, checked against the components.
        let (binding, factory, state_dim) = match raw.plant.kind {
            PlantKind::Arm => self.arm(&raw.plant, &actions, &goal_names)?,
            PlantKind::Fmu => {
                let encodings: Vec<_> = raw.actions.iter().map(|a| a.encoding).collect();
                self.fmu(&raw.plant, &actions, &encodings, &goal_names)?
            }
            PlantKind::ThreeTank | PlantKind::DcMotor => {
                self.diagnosis_plant(raw.plant.kind, &raw.plant, &actions, &goal_names)?
            }
        };

        let constraints = self.constraints(&raw.constraints, &actions)?;
        let learner = self.learner(&raw.learner)?;
        let crate::solver::Solver {
            method,
            max_calls,
            seed,
        } = self.solver(&raw.solver)?;
        let problem = Problem::new(
            factory,
            actions,
            goal,
            learner,
            raw.learner.state_input.unwrap_or(false),
            state_dim,
        )
        .constrained(constraints);
        let goals = self.goals(&raw.goals, &problem)?;
        let noise: Vec<Option<Num>> = raw.goal.iter().map(|g| g.noise).collect();
        let diagnosis = self.diagnosis(raw.diagnosis.as_ref(), &noise, &problem.goal)?;
        let (evaluation_goals, sampler) = self.evaluation(&raw.evaluation, &binding, &problem)?;
        Ok(Spec {
            path: self.file.to_path_buf(),
            name: raw.name.unwrap_or_else(|| {
                self.file
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            }),
            description: raw.description.unwrap_or_default(),
            problem,
            plant: binding,
            method,
            max_calls,
            seed,
            goals,
            evaluation_goals,
            sampler,
            diagnosis,
        })
    }

    fn arm(
        &self,
        plant: &RawPlant,
        actions: &[Component],
        goal_names: &[&str],
    ) -> R<(PlantBinding, Arc<dyn gdmi_core::PlantFactory>, usize)> {
        let at = FieldPath::root().key("plant");
        self.foreign_fields(
            &[
                (plant.path.is_some(), "path"),
                (plant.start_time.is_some(), "start_time"),
                (plant.stop_time.is_some(), "stop_time"),
                (plant.step.is_some(), "step"),
                (plant.timeout.is_some(), "timeout"),
                (plant.reset.is_some(), "reset"),
                (plant.input_file.is_some(), "input_file"),
                (plant.set.is_some(), "set"),
                (plant.schedule.is_some(), "schedule"),
                (plant.bind.is_some(), "bind"),
                (plant.outcomes.is_some(), "outcomes"),
            ],
            "fmu",
            "arm",
        )?;
        let links_at = at.key("links");
        let Some(raw_links) = &plant.links else {
            return Err(self.err(&at, "an arm needs `links`: the link lengths, base first"));
        };
        if raw_links.is_empty() {
            return Err(self.err(&links_at, "expected at least one link length"));
        }
        let links = raw_links
            .iter()
            .enumerate()
            .map(|(i, &l)| self.positive(&links_at.index(i), l))
            .collect::<R<Vec<_>>>()?;
        if actions.len() != links.len() {
            return Err(self.err(
                &FieldPath::root().key("actions"),
                format!(
                    "the arm has {} links, so it takes {} joint angles; found {} action components",
                    links.len(),
                    links.len(),
                    actions.len()
                ),
            ));
        }
        let mut config = ArmConfig::planar(links);
        config.limits = actions.iter().map(|c| (c.lo, c.hi)).collect();
        if let Some(base) = plant.base {
            let b = at.key("base");
            config.base = [
                self.finite(&b.index(0), base.0)?,
                self.finite(&b.index(1), base.1)?,
            ];
        }
        // `is_key`: the name is a mapping key (`frozen: {q3: 0}`), not a value.
        let names = actions
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        let joint = |name: &str, at: &FieldPath, is_key: bool| -> R<usize> {
            actions.iter().position(|c| c.name == name).ok_or_else(|| {
                let message =
                    format!("no action component is called `{name}`; expected one of {names}");
                if is_key {
                    self.err_key(at, message)
                } else {
                    self.err(at, message)
                }
            })
        };
        if let Some(frozen) = &plant.frozen {
            for (name, &angle) in frozen {
                let f = at.key("frozen").key(name);
                let i = joint(name, &f, true)?;
                config.frozen[i] = Some(self.finite(&f, angle)?);
            }
        }
        if let Some(freeze) = &plant.freeze {
            let f = at.key("freeze");
            let i = joint(&freeze.joint, &f.key("joint"), false)?;
            if freeze.after_calls == 0 {
                return Err(self.err(
                    &f.key("after_calls"),
                    "expected a number of plant calls of at least 1",
                ));
            }
            config.runtime_freeze = Some(RuntimeFreeze {
                joint: i,
                after_calls: freeze.after_calls,
            });
        }
        if let Some(obstacles) = &plant.obstacles {
            for (i, o) in obstacles.iter().enumerate() {
                let oi = at.key("obstacles").index(i);
                config.obstacles.push(gdmi_arm::Obstacle {
                    center: [
                        self.finite(&oi.key("center").index(0), o.center.0)?,
                        self.finite(&oi.key("center").index(1), o.center.1)?,
                    ],
                    radius: self.positive(&oi.key("radius"), o.radius)?,
                });
            }
        }
        let g = FieldPath::root().key("goal");
        let n_links = config.links.len();
        let joints: Vec<&str> = actions.iter().map(|c| c.name.as_str()).collect();
        config.outputs = goal_names
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let output = ArmOutput::from_name(n, n_links, &joints).ok_or_else(|| {
                    self.err(
                        &g.index(i).key("name"),
                        format!(
                            "an arm has no outcome `{n}`; expected one of {}, or \
                             `<joint>_x`/`<joint>_y` for a joint named by its action",
                            ArmOutput::NAMES.join(", ")
                        ),
                    )
                })?;
                if output == ArmOutput::Clearance && config.obstacles.is_empty() {
                    return Err(self.err(
                        &g.index(i).key("name"),
                        "`clearance` measures the distance to obstacles, but the plant \
                         declares none; add `obstacles: [{center: [x, y], radius: r}]` to \
                         the plant",
                    ));
                }
                Ok(output)
            })
            .collect::<R<Vec<_>>>()?;
        let state_dim = config.links.len();
        Ok((
            PlantBinding::Arm(config.clone()),
            Arc::new(ArmFactory { config }),
            state_dim,
        ))
    }

    fn learner(&self, raw: &RawLearner) -> R<MlpConfig> {
        let at = FieldPath::root().key("learner");
        match raw.kind.unwrap_or(LearnerKind::Mlp) {
            LearnerKind::Mlp => {}
        }
        let hidden = raw.hidden.clone().unwrap_or_else(|| vec![30]);
        if let Some(i) = hidden.iter().position(|&h| h == 0) {
            return Err(self.err(
                &at.key("hidden").index(i),
                "expected a layer size of at least 1",
            ));
        }
        let act = |a: Option<RawActivation>, default| match a {
            None => default,
            Some(RawActivation::Tanh) => Activation::Tanh,
            Some(RawActivation::Sigmoid) => Activation::Sigmoid,
            Some(RawActivation::Linear) => Activation::Linear,
        };
        let init_scale = match raw.init_scale {
            Some(v) => self.positive(&at.key("init_scale"), v)?,
            None => 1.0,
        };
        Ok(MlpConfig {
            inputs: 0,
            outputs: 0,
            hidden,
            hidden_activation: act(raw.activation, Activation::Tanh),
            output_activation: act(raw.output, Activation::Linear),
            init_scale,
        })
    }

    fn goals(
        &self,
        raw: &Option<Vec<std::collections::BTreeMap<String, Num>>>,
        problem: &Problem,
    ) -> R<Vec<Vec<f64>>> {
        let at = FieldPath::root().key("goals");
        let Some(list) = raw else { return Ok(vec![]) };
        if list.is_empty() {
            return Err(self.err(
                &at,
                "the goal list is empty; give at least one goal, or leave `goals` out",
            ));
        }
        let names: Vec<&str> = problem
            .goal
            .iter()
            .map(|g| g.component.name.as_str())
            .collect();
        list.iter()
            .enumerate()
            .map(|(i, g)| {
                let gi = at.index(i);
                if let Some(extra) = g.keys().find(|k| !names.contains(&k.as_str())) {
                    return Err(self.err_key(
                        &gi.key(extra),
                        format!(
                            "`{extra}` is not a goal component; expected {}",
                            names.join(", ")
                        ),
                    ));
                }
                names
                    .iter()
                    .zip(&problem.goal)
                    .map(|(n, c)| match g.get(*n) {
                        Some(&v) => self.finite(&gi.key(n), v),
                        // A one-sided component left out keeps its declared bound.
                        None => c
                            .kind
                            .bound()
                            .ok_or_else(|| self.err(&gi, format!("missing goal component `{n}`"))),
                    })
                    .collect()
            })
            .collect()
    }

    fn evaluation(
        &self,
        raw: &RawEvaluation,
        binding: &PlantBinding,
        problem: &Problem,
    ) -> R<(usize, GoalSampler)> {
        let at = FieldPath::root().key("evaluation");
        let n = raw.goals.unwrap_or(100);
        if n == 0 {
            return Err(self.err(&at.key("goals"), "expected at least 1 evaluation goal"));
        }
        let Some(sample) = &raw.sample else {
            return Ok((n, GoalSampler::Actions));
        };
        let at = at.key("sample");
        let sampler = match sample.kind {
            SampleKind::Actions => GoalSampler::Actions,
            SampleKind::Box => GoalSampler::Box,
            SampleKind::Disk => {
                if problem.goal_dim() != 2 {
                    return Err(self.err(
                        &at.key("kind"),
                        format!(
                            "a disk needs a 2-D goal, but the goal has {} components",
                            problem.goal_dim()
                        ),
                    ));
                }
                // An arm gives the defaults: its base and its workspace.
                let arm = match binding {
                    PlantBinding::Arm(arm) => Some(arm),
                    PlantBinding::Fmu(_) | PlantBinding::Diagnosis(_) => None,
                };
                let needs = |field: &str| {
                    self.err(
                        &at,
                        format!("a disk around an FMU plant needs its `{field}`"),
                    )
                };
                let center = match (sample.center, arm) {
                    (Some(c), _) => [
                        self.finite(&at.key("center").index(0), c.0)?,
                        self.finite(&at.key("center").index(1), c.1)?,
                    ],
                    (None, Some(arm)) => arm.base,
                    (None, None) => return Err(needs("center")),
                };
                let (r_min, r_max) = match (sample.radius, arm) {
                    (Some(r), _) => {
                        let (lo, hi) = self.range(&at.key("radius"), r)?;
                        if lo < 0.0 {
                            return Err(self.err(
                                &at.key("radius").index(0),
                                "expected a radius of at least 0",
                            ));
                        }
                        (lo, hi)
                    }
                    (None, Some(arm)) => (arm.inner_radius(), arm.reach()),
                    (None, None) => return Err(needs("radius")),
                };
                GoalSampler::Disk {
                    center,
                    r_min,
                    r_max,
                }
            }
        };
        Ok((n, sampler))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ARM2: &str = "plant: {kind: arm, links: [1.0, 0.5]}\nactions:\n  - {name: q1, unit: rad, range: [-pi, pi]}\n  - {name: q2, unit: rad, range: [-pi, pi]}\ngoal:\n  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}\n";

    fn bad(text: &str) -> SpecError {
        match load_str(Path::new("bad.yaml"), text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => e,
        }
    }

    #[test]
    fn a_minimal_spec_gets_the_defaults() {
        let spec = load_str(Path::new("dir/arm2.yaml"), ARM2).unwrap();
        assert_eq!(spec.name, "arm2");
        assert_eq!(spec.problem.learner.hidden, vec![30]);
        assert_eq!(spec.problem.learner.inputs, 2);
        assert_eq!(spec.problem.learner.outputs, 2);
        assert_eq!(
            spec.method,
            gdmi_core::MethodSettings::defaults("gdmi").unwrap(),
            "the default method is the best one, with its own defaults"
        );
        assert!(spec.goals.is_empty());
        assert_eq!(spec.sampler, GoalSampler::Actions);
        assert!((spec.problem.actions.components()[0].lo + std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn semantic_errors_point_at_the_field() {
        let e = bad(&ARM2.replace(
            "range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y",
            "range: [1.5, -1.5], tolerance: 0.01}\n  - {name: y",
        ));
        assert_eq!(e.field, "goal[0].range");
        assert_eq!(e.position, Some((6, 31)));
        assert!(e.message.contains("lo < hi"), "{e}");
        let e = bad(&ARM2.replace("links: [1.0, 0.5]", "links: [1.0, 0.5, 0.2]"));
        assert_eq!(e.field, "actions");
        assert!(e.message.contains("3 links"), "{e}");
        let e = bad(&ARM2.replace("name: y", "name: z"));
        assert_eq!(e.field, "goal[1].name");
        assert!(
            e.message.contains("expected one of x, y, orientation"),
            "{e}"
        );
    }

    #[test]
    fn goals_are_read_by_component_name() {
        let spec = load_str(
            Path::new("a.yaml"),
            &format!("{ARM2}goals:\n  - {{y: 0.5, x: 1.0}}\n"),
        )
        .unwrap();
        assert_eq!(spec.goals, vec![vec![1.0, 0.5]]);
        let e = bad(&format!("{ARM2}goals:\n  - {{x: 1.0}}\n"));
        assert!(e.message.contains("missing goal component `y`"), "{e}");
        assert_eq!(e.position, Some((9, 5)));
    }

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
        let err = |name: &str| {
            spec.method_named(name)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        };
        assert!(
            err("gdmi[replay=0]").contains("no setting `replay`"),
            "{}",
            err("gdmi[replay=0]")
        );
        assert!(err("gdmi[replay_steps=0").contains("expected `name[key=value;...]`"));
        assert!(err("gdmi[replay_steps]").contains("not `key=value`"));
        assert!(err("gdmi[learned_steps=maybe]").contains("not a JSON value"));
        assert!(err("gdmi[trust=-1]").contains("greater than 0"));
        assert!(err("gdmi[replay_steps=true]").contains("setting `replay_steps`"));
        assert!(err("dls[damping_up=1]").contains("greater than 1"));
        assert!(spec.method_named("dls[damping=0.01]").is_ok());
        assert!(err("gdmi-amortized[train.nope=1]").contains("train.calls"));
        assert!(err("gdmi-amortized[train.window=0]").contains("at least 1"));
        assert!(err("gdmi[learning_rate=0]").contains("greater than 0"));
    }

    #[test]
    fn solver_settings_are_checked_against_the_chosen_method() {
        let with = |solver: &str| format!("{ARM2}solver:\n{solver}");
        let spec = load_str(
            Path::new("a.yaml"),
            &with("  method: gdmi-paper\n  settings: {learning_rate: 0.1, stuck: {absolute: 0.0, relative: 0.5}}\n"),
        )
        .unwrap();
        match &spec.method {
            gdmi_core::MethodSettings::GdmiPaper(s) => {
                assert_eq!((s.learning_rate, s.stuck.relative), (0.1, 0.5))
            }
            other => panic!("{other:?}"),
        }
        // The spec's settings serve its own method; another method takes its defaults.
        assert_eq!(
            spec.method(Some("gdmi"), &[]).unwrap(),
            gdmi_core::MethodSettings::defaults("gdmi").unwrap()
        );
        let e = bad(&with("  method: gdmi\n  settings: {jolt: 0.5}\n"));
        assert_eq!(e.field, "solver.settings.jolt");
        assert!(e.message.contains("no setting `jolt`"), "{e}");
        let e = bad(&with("  perturbation: 0.5\n"));
        assert_eq!(e.field, "solver.perturbation");
        assert!(e.message.contains("solver.settings"), "{e}");
        let e = bad(&with(
            "  method: gdmi-amortized\n  settings: {train: {window: 0}}\n",
        ));
        assert_eq!(e.field, "solver.settings.train.window");
        // --set on the command line, refused when the method has no such setting.
        let m = spec.method(None, &["patience=7".into()]).unwrap();
        assert!(matches!(m, gdmi_core::MethodSettings::GdmiPaper(s) if s.patience == 7));
        assert!(spec.method(Some("dls"), &["patience=7".into()]).is_err());
    }

    #[test]
    fn command_line_goals_are_checked() {
        let spec = load_str(Path::new("a.yaml"), ARM2).unwrap();
        assert_eq!(spec.parse_goal("1, -0.5"), Ok(vec![1.0, -0.5]));
        assert!(spec.parse_goal("1").is_err());
        assert!(spec.parse_goal("1,nan").is_err());
        assert!(spec.parse_goal("a,b").is_err());
    }
}

#[cfg(test)]
mod plant_tests {
    use super::*;

    #[test]
    fn frozen_joints_and_the_state_input_reach_the_plant_and_learner() {
        let text = "plant: {kind: arm, links: [1.0, 0.5], frozen: {q2: pi/2}, freeze: {joint: q1, after_calls: 2}}\nactions:\n  - {name: q1, range: [-pi, pi]}\n  - {name: q2, range: [-pi, pi]}\ngoal:\n  - {name: x, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, range: [-1.5, 1.5], tolerance: 0.01}\nlearner: {hidden: [8, 4], state_input: true}\n";
        let spec = load_str(Path::new("f.yaml"), text).unwrap();
        assert_eq!(
            spec.problem.learner.inputs, 4,
            "goal (2) + joint angles (2)"
        );
        assert_eq!(spec.problem.learner.hidden, vec![8, 4]);
        let mut arm = spec.problem.plant.build().unwrap();
        let mut o = [0.0; 2];
        arm.execute(&[0.0, -1.0], &mut o).unwrap();
        assert!(
            (o[0] - 1.0).abs() < 1e-12 && (o[1] - 0.5).abs() < 1e-12,
            "q2 held at pi/2: {o:?}"
        );
        arm.execute(&[0.3, 0.0], &mut o).unwrap();
        let second = o;
        arm.execute(&[-1.0, 0.0], &mut o).unwrap();
        assert_eq!(o, second, "q1 froze after two calls");
    }
}
