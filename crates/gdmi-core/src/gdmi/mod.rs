//! `gdmi`: goal-directed model inversion that a user would choose — beyond the seed.
//!
//! It keeps the seed's core idea — every executed action A with outcome G′ is a true
//! inverse sample, "right had the goal been G′" — and adds what the seed's loop lacks:
//!
//! * **hindsight replay**: the learner trains on every (G′ → A) pair seen, not just the
//!   last one, for several steps per plant call (compute is cheap, calls are not);
//! * **the GDMI step as a correction**: the next action is `A + net(G) − net(G′)` — the
//!   difference the learner believes the goal difference needs — rather than `net(G)`,
//!   so a learner that is right only up to an offset still lands on the goal;
//! * **a secant model when the learner is not yet good**: a local linear model of the
//!   plant, started from finite differences and updated by Broyden's rule from every
//!   call, gives damped least-squares steps (the seed notes the learner need not be a
//!   network); a trust region accepts steps that improve and shrinks on those that do not;
//! * **restarts** when a run stalls (a local minimum, a singular configuration).
//!
//! All steps are taken in network units, where every component's range is [-1, 1].

mod search;

pub use search::GdmiRun;

use crate::method::Method;
use crate::methods::{
    at_least_one, at_most, non_negative, positive, SettingsError, Validate, MAX_MEMORY_PAIRS,
    MAX_STEPS,
};
use crate::rng::Rng;
use crate::run::{Run, Solver};
use rand::Rng as _;
use serde::{Deserialize, Serialize};

/// Settings of the `gdmi` method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GdmiSettings {
    /// SGD step size of the learner's training steps.
    pub learning_rate: f64,
    /// Training steps on replayed pairs after every plant call.
    pub replay_steps: usize,
    /// Try learner-correction steps first: `Some(true)` always, `Some(false)` never,
    /// `None` (the default) when the goal's learner comes trained (a model file, the
    /// goals before with `--keep-weights`, amortized training). From a fresh net the
    /// first correction usually fails and costs a call, which matters where finite
    /// differences are cheap (arm3, arm10); on a plant of many action components its
    /// inverse Jacobian, corrected by Broyden's rule at every step, is a secant model
    /// with no first measurements, and specs/arm20.yaml and arm50.yaml set `true`.
    pub learned_steps: Option<bool>,
    /// Initial trust radius of a step, network units.
    pub trust: f64,
    /// Finite-difference step of the secant model's measurements, network units: of
    /// each component for the first Jacobian, or along each of the `directions`.
    pub probe: f64,
    /// How the secant model is measured. 0: by finite differences in every action
    /// component (one call each), then updated by Broyden's rule from each step and
    /// measured afresh when it grows old. `k > 0`: before each secant step, along `k`
    /// directions only — the step's own and `k − 1` random ones, orthonormal — so a
    /// plant with many more action components than goal components (an arm of 50
    /// joints) pays `k` calls per step instead of one per component, and no direction
    /// of the model grows stale.
    pub directions: usize,
    /// Levenberg–Marquardt damping of the secant step.
    pub damping: f64,
    /// Restart after this many calls (plus one per action component) without a
    /// substantial improvement.
    pub patience: usize,
    /// Restart from the learner's proposal plus noise of this size (network units)
    /// rather than from a uniformly random action; `None` restarts at random (or near
    /// home, with `home`).
    pub restart_noise: Option<f64>,
    /// Start from the home posture — the centre of every action's range — plus noise of
    /// this size (network units) instead of the learner's proposal, and restart there
    /// with twice the noise (unless `restart_noise` is set). For a fresh learner on a
    /// redundant plant (an arm of many joints) a gently bent home posture is a far better
    /// start than a fresh net's random one; a trained learner's proposal is better still,
    /// so `None` (the default) starts from the proposal.
    pub home: Option<f64>,
    /// Pull each secant step toward the home posture by this fraction of the way, within
    /// the secant model's null space (the action changes that leave the outcome as it
    /// is): on a redundant plant the search then settles the spare joints near home
    /// instead of letting them drift into a curl as the model's errors accumulate. Each
    /// action's part is weighed by its `posture_weight`. 0 (the default) turns it off;
    /// specs/arm20.yaml and arm50.yaml set 0.2, with the base joint free.
    pub posture: f64,
    /// An improvement is substantial (it resets the patience) when it cuts the
    /// attempt's error to this fraction of the last substantial one.
    pub progress: f64,
    /// Learner steps must cut the error to this fraction, else the secant model takes
    /// over for the rest of the attempt.
    pub learned_cut: f64,
    /// The largest trust radius (network units); it doubles after an improving step.
    pub max_trust: f64,
    /// A trust radius below this ends the attempt: restart.
    pub min_trust: f64,
    /// The most (goal → action) pairs a goal's run keeps for replay (amortized training
    /// keeps one memory across its goals, as large as its call budget).
    pub memory: usize,
}

impl Default for GdmiSettings {
    fn default() -> Self {
        GdmiSettings {
            learning_rate: 0.05,
            replay_steps: 4,
            learned_steps: None,
            trust: 0.5,
            probe: 0.02,
            directions: 0,
            damping: 1e-3,
            patience: 10,
            restart_noise: None,
            home: None,
            posture: 0.0,
            progress: 0.7,
            learned_cut: 0.7,
            max_trust: 2.0,
            min_trust: 1e-6,
            memory: 4096,
        }
    }
}

impl Validate for GdmiSettings {
    fn validate(&self) -> Result<(), SettingsError> {
        at_most("replay_steps", self.replay_steps, MAX_STEPS)?;
        at_most("memory", self.memory, MAX_MEMORY_PAIRS)?;
        at_most("directions", self.directions, MAX_STEPS)?;
        positive("learning_rate", self.learning_rate)?;
        positive("trust", self.trust)?;
        positive("probe", self.probe)?;
        positive("damping", self.damping)?;
        if let Some(noise) = self.restart_noise {
            non_negative("restart_noise", noise)?;
        }
        if let Some(noise) = self.home {
            non_negative("home", noise)?;
        }
        if !(0.0..=1.0).contains(&self.posture) {
            return Err(SettingsError::new(
                "posture",
                format!(
                    "setting `posture`: expected a fraction within [0, 1], found {}",
                    self.posture
                ),
            ));
        }
        fraction("progress", self.progress)?;
        fraction("learned_cut", self.learned_cut)?;
        positive("max_trust", self.max_trust)?;
        positive("min_trust", self.min_trust)?;
        if self.min_trust >= self.max_trust.min(self.trust) {
            return Err(SettingsError::new(
                "min_trust",
                format!(
                    "setting `min_trust`: expected less than `trust` and `max_trust`, found {}",
                    self.min_trust
                ),
            ));
        }
        at_least_one("memory", self.memory)
    }
}

/// `key` must lie in (0, 1].
fn fraction(key: &str, v: f64) -> Result<(), SettingsError> {
    if v > 0.0 && v <= 1.0 {
        Ok(())
    } else {
        Err(SettingsError::new(
            key,
            format!("setting `{key}`: expected a fraction in (0, 1], found {v}"),
        ))
    }
}

/// The `gdmi` method.
#[derive(Debug, Clone, Default)]
pub struct Gdmi {
    pub settings: GdmiSettings,
}

/// Pairs the learner has seen: network input (goal code) → target (action code).
#[derive(Debug, Clone, Default)]
pub struct Memory {
    pub inputs: Vec<Vec<f64>>,
    pub targets: Vec<Vec<f64>>,
    /// The most pairs kept; older ones are overwritten at random.
    pub capacity: usize,
}

impl Memory {
    pub fn with_capacity(capacity: usize) -> Self {
        Memory {
            inputs: vec![],
            targets: vec![],
            capacity,
        }
    }

    /// Stores a pair; once full, it replaces one chosen at random.
    pub fn push(&mut self, input: &[f64], target: &[f64], rng: &mut Rng) {
        if self.inputs.len() < self.capacity.max(1) {
            self.inputs.push(input.to_vec());
            self.targets.push(target.to_vec());
        } else {
            let i = rng.gen_range(0..self.inputs.len());
            self.inputs[i] = input.to_vec();
            self.targets[i] = target.to_vec();
        }
    }

    pub fn len(&self) -> usize {
        self.inputs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }
}

impl Method for Gdmi {
    fn name(&self) -> &str {
        "gdmi"
    }

    fn start<'m>(&'m self, run: &mut Run<'_>) -> Box<dyn Solver + 'm> {
        let memory = Memory::with_capacity(self.settings.memory);
        Box::new(GdmiRun::new(&self.settings, run, memory))
    }
}

#[cfg(test)]
mod tests;
