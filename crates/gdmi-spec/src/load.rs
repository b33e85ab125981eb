//! From the spec as written to a ready problem: every check, in one pass. Each part of
//! the spec is checked in its own file (components, plants, constraints, learner, solver,
//! goals, evaluation, diagnosis); this one reads the file and puts the parts together.

use crate::error::{FieldPath, SpecError};
use crate::num::{Num, Pair};
use crate::plants::{Bound, Components, PlantBinding, RawPlant};
use crate::raw::{RawEncoding, RawSpec};
use crate::yaml::{self, Locator};
use gdmi_core::{GoalSampler, MethodSettings, Problem};
use std::path::{Path, PathBuf};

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
    /// The plant's workers, when it runs out of process (`kind: command`, an isolated
    /// FMU).
    pub worker: Option<crate::plants::PlantWorker>,
}

impl Spec {
    /// Starts the plant's first worker and checks its hello against the spec, as
    /// `gdmi check` does (the worker is then kept for the run). A plant in process has
    /// nothing to start.
    ///
    /// The error says whether the spec is at fault ([`PlantStartError::mismatch`]: the
    /// worker serves other names, another protocol or another plant) or the plant is
    /// (it crashed, hung, or could not be run: a run may still go on, each call then
    /// trying a new worker).
    pub fn start_plant(&self) -> Result<Option<gdmi_worker::Hello>, PlantStartError> {
        let Some(w) = &self.worker else {
            return Ok(None);
        };
        w.factory.probe().map(Some).map_err(|e| PlantStartError {
            mismatch: matches!(
                e,
                gdmi_worker::StartFault::Names { .. }
                    | gdmi_worker::StartFault::Version(_)
                    | gdmi_worker::StartFault::Fingerprint { .. }
            ),
            error: SpecError {
                message: e.to_string(),
                ..w.at.clone()
            },
        })
    }
}

/// Why a spec's plant did not start (see [`Spec::start_plant`]).
#[derive(Debug, Clone)]
pub struct PlantStartError {
    pub error: SpecError,
    /// The worker does not serve the spec's plant: the spec (or the worker) is wrong.
    pub mismatch: bool,
}

/// Reads and checks the spec at `path`.
pub fn load(path: &Path) -> Result<Spec, SpecError> {
    let error = |(position, message)| SpecError {
        file: path.to_path_buf(),
        position,
        field: String::new(),
        message,
    };
    let text = crate::yaml::read_file(path, "spec").map_err(error)?;
    load_str(path, &text)
}

/// Checks the spec `text`, read from `path` (relative paths inside it resolve against
/// the spec's folder).
pub fn load_str(path: &Path, text: &str) -> Result<Spec, SpecError> {
    let (raw, locator): (RawSpec, Locator) = yaml::read(path, text)?;
    let plant = raw.plant.kind.read(path, text)?;
    Checker {
        file: path,
        locator: &locator,
    }
    .spec(raw, plant)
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

    pub(crate) fn non_negative(&self, at: &FieldPath, v: Num) -> R<f64> {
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
        if lo < hi && (hi - lo).is_finite() {
            Ok((lo, hi))
        } else if lo < hi {
            Err(self.err(
                at,
                format!(
                    "the range [{lo:e}, {hi:e}] is wider than a number can hold (about 1.8e308)"
                ),
            ))
        } else {
            Err(self.err(
                at,
                format!("expected [lo, hi] with lo < hi, found [{lo}, {hi}]"),
            ))
        }
    }

    fn spec(&self, raw: RawSpec, plant: RawPlant) -> R<Spec> {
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
            .map(|(i, c)| {
                let mut a = self.component(&at.index(i), &c.name, &c.unit, c.range, c.encoding)?;
                a.healthy = self.healthy(&at.index(i), c, &a, raw.diagnosis.is_some())?;
                if let Some(w) = c.posture_weight {
                    a.posture_weight = self.non_negative(&at.index(i).key("posture_weight"), w)?;
                }
                Ok(a)
            })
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
        if !raw.plant.kind.rounded_actions() {
            if let Some(i) = raw.actions.iter().position(|a| rounded(a.encoding)) {
                return Err(self.err(
                    &root.key("actions").index(i).key("encoding"),
                    "encodings `integer` and `boolean` set an FMU's Integer and Boolean variables; this plant has none",
                ));
            }
        }

        // The plant, checked against the components.
        let encodings: Vec<_> = raw.actions.iter().map(|a| a.encoding).collect();
        let Bound {
            binding,
            factory,
            state_dim,
            worker,
        } = plant.bind(
            self,
            &Components {
                actions: &actions,
                encodings: &encodings,
                goal_names: &goal_names,
            },
        )?;

        let constraints = self.constraints(&raw.constraints, &actions)?;
        let learner = self.learner(&raw.learner)?;
        if raw.learner.state_input == Some(true) && state_dim == 0 {
            return Err(self.err(
                &FieldPath::root().key("learner").key("state_input"),
                "the plant reports no state (only an arm does, its joint angles), so there is nothing to feed the net: leave `state_input` out",
            ));
        }
        let crate::solver::Solver {
            method,
            max_calls,
            seed,
        } = self.solver(&raw.solver)?;
        self.posture_weights_read(&raw, &method)?;
        let problem = Problem::new(
            factory,
            actions,
            goal,
            learner,
            raw.learner.state_input.unwrap_or(false),
            state_dim,
        )
        .constrained(constraints);
        let l = &problem.learner;
        let layers: Vec<usize> = std::iter::once(l.inputs)
            .chain(l.hidden.iter().copied())
            .chain(std::iter::once(l.outputs))
            .collect();
        crate::limits::net_size(&layers)
            .map_err(|e| self.err(&FieldPath::root().key("learner").key("hidden"), e))?;
        let goals = self.goals(&raw.goals, &problem)?;
        let noise: Vec<Option<Num>> = raw.goal.iter().map(|g| g.noise).collect();
        let diagnosis = self.diagnosis(
            raw.diagnosis.as_ref(),
            &noise,
            &problem.goal,
            problem.actions.dim(),
            binding.trace_reading().as_ref(),
        )?;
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
            worker,
        })
    }
}

#[cfg(test)]
#[path = "load_tests.rs"]
mod tests;
