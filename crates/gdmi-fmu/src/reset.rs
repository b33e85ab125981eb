//! Whether an FMU's reset can be trusted. Some FMUs return OK from `fmi2Reset` and stay
//! stuck: every later rollout on the instance is garbage, and every call says OK. So a
//! reset is tried once, when a plant is opened: a run on a fresh instance, a reset, the
//! same run again; the two must agree bit for bit, else every rollout gets a new
//! instance.

use crate::import::Fmu;
use crate::simulate::{ResetPolicy, Runner, Setup, Trace};
use crate::FmiVersion;
use std::sync::Arc;

/// What a spec asks of resets (`plant.reset`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ResetMode {
    /// Reuse one instance per worker when a reset is seen to work, else a new one per
    /// rollout.
    #[default]
    Auto,
    /// Reuse, unchecked (unless the FMU forbids a second instance or has no reset).
    Reuse,
    /// A new instance for every rollout.
    Fresh,
}

/// The policy chosen, and why, in words `gdmi check` prints.
#[derive(Debug, Clone, PartialEq)]
pub struct ResetCheck {
    pub policy: ResetPolicy,
    pub reason: String,
}

impl ResetCheck {
    /// `reset: reuse (...)` / `reset: fresh (...)`.
    pub fn summary(&self) -> String {
        let p = match self.policy {
            ResetPolicy::Reuse => "reuse",
            ResetPolicy::Fresh => "fresh",
        };
        format!("reset: {p} ({})", self.reason)
    }
}

fn first_difference(a: &Trace, b: &Trace, names: &[&str]) -> Option<String> {
    if a.time.len() != b.time.len() {
        return Some(format!(
            "the first run recorded {} points, the second {}",
            a.time.len(),
            b.time.len()
        ));
    }
    for (i, (t, u)) in a.time.iter().zip(&b.time).enumerate() {
        if t.to_bits() != u.to_bits() {
            return Some(format!("point {i} was at t = {t}, then at t = {u}"));
        }
    }
    for (c, (x, y)) in a.columns.iter().zip(&b.columns).enumerate() {
        if let Some(k) = x
            .iter()
            .zip(y)
            .position(|(p, q)| p.to_bits() != q.to_bits())
        {
            let width = (x.len() / a.time.len().max(1)).max(1);
            let name = names.get(c).copied().unwrap_or("?");
            return Some(format!(
                "`{name}` at t = {} was {}, then {}",
                a.time[k / width],
                x[k],
                y[k]
            ));
        }
    }
    None
}

/// The FMI function that resets an instance of `fmu`.
pub(crate) fn reset_function(fmu: &Fmu) -> &'static str {
    match fmu.description.fmi_version {
        FmiVersion::V2 => "fmi2Reset",
        FmiVersion::V3 => "fmi3Reset",
    }
}

/// Why every run of `fmu` must have a new instance whatever a spec asks, if it must:
/// the FMU allows only one instance per process, or its library cannot reset.
pub(crate) fn forced_fresh(fmu: &Fmu) -> Option<String> {
    if fmu.description.once_per_process {
        return Some(
            "the FMU can be instantiated only once per process: a new instance for every rollout, one rollout at a time".into(),
        );
    }
    let reset = reset_function(fmu);
    (!fmu.has_function(reset))
        .then(|| format!("the library has no {reset}: a new instance for every rollout"))
}

/// Chooses the reset policy for `fmu` under `mode`; with `Auto`, runs `setup` twice
/// around a reset (two plant runs that no count sees: they are part of opening it).
pub fn choose(fmu: &Arc<Fmu>, mode: ResetMode, setup: &Setup) -> ResetCheck {
    let reset = reset_function(fmu);
    let fresh = |reason: String| ResetCheck {
        policy: ResetPolicy::Fresh,
        reason,
    };
    if let Some(reason) = forced_fresh(fmu) {
        return fresh(reason);
    }
    match mode {
        ResetMode::Fresh => fresh("as the spec asks: a new instance for every rollout".into()),
        ResetMode::Reuse => ResetCheck {
            policy: ResetPolicy::Reuse,
            reason: format!(
                "as the spec asks: one instance per worker, {reset} between rollouts, not checked"
            ),
        },
        ResetMode::Auto => {
            let mut runner = Runner::with_policy(fmu.clone(), ResetPolicy::Reuse);
            let first = match runner.run_setup(setup) {
                Ok(t) => t,
                Err(e) => {
                    return fresh(format!(
                        "the reset could not be checked, the first check run failed ({e}): a new instance for every rollout"
                    ))
                }
            };
            let second = match runner.run_setup(setup) {
                Ok(t) => t,
                Err(e) => {
                    return fresh(format!(
                        "the run after {reset} failed ({e}): a new instance for every rollout"
                    ))
                }
            };
            match first_difference(&first, &second, &setup.recording.names()) {
                Some(diff) => fresh(format!(
                    "{reset} returned OK, but the run after it differed from the first ({diff}): a new instance for every rollout"
                )),
                None => ResetCheck {
                    policy: ResetPolicy::Reuse,
                    reason: format!(
                        "checked: a run after {reset} repeats a run on a fresh instance bit for bit"
                    ),
                },
            }
        }
    }
}
