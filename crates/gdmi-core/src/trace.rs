//! What a run reports about each plant call: observers see every call as it happens.

use serde::Serialize;

/// Where the executed action came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CallKind {
    /// The learner's proposal for the goal (projected).
    Proposed,
    /// A* — the proposal perturbed because the learner was stuck (A ≈ A′ while G′ ≠ G).
    Perturbed,
    /// A larger perturbation after `patience` calls without a better error.
    Jolt,
    /// A step of a local model of the plant (gdmi's secant model, a least-squares step).
    Step,
    /// The start of a fresh attempt after a run stalled (gdmi's restarts).
    Restart,
    /// A call made to learn about the plant rather than to reach this goal (training
    /// samples of the baselines, finite-difference probes).
    Probe,
}

impl CallKind {
    pub fn as_str(self) -> &'static str {
        match self {
            CallKind::Proposed => "proposed",
            CallKind::Perturbed => "perturbed",
            CallKind::Jolt => "jolt",
            CallKind::Step => "step",
            CallKind::Restart => "restart",
            CallKind::Probe => "probe",
        }
    }
}

/// One plant call, as the observer sees it. Slices are in physical units.
#[derive(Debug, Clone, Copy)]
pub struct CallRecord<'a> {
    /// 1-based count of plant calls for this goal, this one included.
    pub call: usize,
    pub kind: CallKind,
    pub goal: &'a [f64],
    pub action: &'a [f64],
    /// The outcome G′; `None` when the call failed.
    pub outcome: Option<&'a [f64]>,
    /// Distance from the outcome to the goal (NaN when the call failed).
    pub error: f64,
    /// Why the call failed; `None` when it did not.
    pub failure: Option<&'a gdmi_plant::PlantError>,
    /// What the plant printed or logged during the call ([`gdmi_plant::Plant::take_log`]).
    pub log: Option<&'a str>,
}

/// Sees a run as it goes (argmin's observer idea): traces, progress bars and plots are
/// observers, so the loop itself never prints.
pub trait Observer {
    /// A goal's run begins (physical units; not called for training phases).
    fn on_start(&mut self, _goal: &[f64]) {}
    /// One plant call, as it happens.
    fn on_call(&mut self, _record: &CallRecord<'_>) {}
    /// A goal's run ended with `result`.
    fn on_finish(&mut self, _result: &crate::method::GoalResult) {}
}

/// Observes nothing.
pub struct NoObserver;
impl Observer for NoObserver {}

/// An owned copy of one call, kept by [`Trace`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TraceRow {
    pub call: usize,
    pub kind: CallKind,
    pub goal: Vec<f64>,
    pub action: Vec<f64>,
    pub outcome: Option<Vec<f64>>,
    pub error: f64,
    pub failure: Option<String>,
    pub log: Option<String>,
}

/// Keeps every call of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Trace {
    pub rows: Vec<TraceRow>,
}

impl Observer for Trace {
    fn on_call(&mut self, r: &CallRecord<'_>) {
        self.rows.push(TraceRow {
            call: r.call,
            kind: r.kind,
            goal: r.goal.to_vec(),
            action: r.action.to_vec(),
            outcome: r.outcome.map(<[f64]>::to_vec),
            error: r.error,
            failure: r.failure.map(|e| e.to_string()),
            log: r.log.map(str::to_string),
        });
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn on_start(&mut self, goal: &[f64]) {
        (**self).on_start(goal)
    }
    fn on_call(&mut self, r: &CallRecord<'_>) {
        (**self).on_call(r)
    }
    fn on_finish(&mut self, result: &crate::method::GoalResult) {
        (**self).on_finish(result)
    }
}
