//! When a run starts and stops, and how often it communicates with the FMU.

use crate::description::Description;

/// Start, stop and communication step of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub start: f64,
    pub stop: f64,
    /// The communication step (FMPy's output interval).
    pub step: f64,
    pub tolerance: Option<f64>,
}

impl Experiment {
    /// FMPy's defaults for what is not given: start from the default experiment or 0,
    /// stop from it or start + 1, step from the FMU's fixed internal step, else from the
    /// default experiment, else an automatic interval; a defaulted step doubles until the
    /// run has at most 1000 steps. A default step the FMU declares that is no step (0,
    /// negative, not finite) is an error, not a loop.
    pub fn with_defaults(
        d: &Description,
        start: Option<f64>,
        stop: Option<f64>,
        step: Option<f64>,
    ) -> Result<Self, ExperimentError> {
        let de = d.default_experiment;
        let start = start.or(de.start).unwrap_or(0.0);
        let stop = stop.or(de.stop).unwrap_or(start + 1.0);
        if !(start.is_finite() && stop.is_finite() && stop > start) {
            return Err(ExperimentError::Times { start, stop });
        }
        if start.abs() > MAX_TIME || stop.abs() > MAX_TIME {
            return Err(ExperimentError::FarTimes { start, stop });
        }
        let step = match step {
            Some(h) => h,
            None => {
                let declared = match (d.fixed_internal_step, de.step) {
                    (Some(h), _) => Some(("fixedInternalStepSize", h)),
                    (None, Some(h)) => Some(("the default experiment's stepSize", h)),
                    (None, None) => None,
                };
                let mut h = match declared {
                    Some((what, h)) if !(h.is_finite() && h > 0.0) => {
                        return Err(ExperimentError::DeclaredStep { what, step: h })
                    }
                    Some((_, h)) => h,
                    None => auto_interval(stop - start),
                };
                // Doubling takes the smallest double past any finite span in fewer than
                // 2100 steps: the bound only guards the loop.
                for _ in 0..MAX_DOUBLINGS {
                    if (stop - start) / h <= 1000.0 {
                        break;
                    }
                    h *= 2.0;
                }
                h
            }
        };
        if !(step.is_finite() && step > 0.0) {
            return Err(ExperimentError::Step(step));
        }
        Ok(Experiment {
            start,
            stop,
            step,
            tolerance: de.tolerance,
        })
    }

    /// Refuses a run that is too large to hold or to wait for, before any step:
    /// more than [`MAX_STEPS`] communication steps, or more than [`MAX_VALUES`] numbers
    /// recorded (`per_row` per communication point, `time` included).
    pub fn check_size(&self, per_row: usize) -> Result<(), ExperimentError> {
        let steps = (self.stop - self.start) / self.step;
        if steps.is_nan() || steps > MAX_STEPS {
            return Err(ExperimentError::TooManySteps {
                start: self.start,
                stop: self.stop,
                step: self.step,
                steps,
            });
        }
        // Every regular point, and a last one at the stop time (an FMU that takes
        // variable steps); a point within the loop's tolerance of the stop is the last.
        let rows = (steps * (1.0 - 1e-9)).ceil() + 1.0;
        let values = rows * per_row as f64;
        if values > MAX_VALUES {
            return Err(ExperimentError::TooManyValues {
                rows,
                per_row,
                values,
            });
        }
        Ok(())
    }

    /// Refuses a communication step that is not a whole multiple of the FMU's declared
    /// fixed internal step: some FMUs silently truncate such steps.
    pub fn check_step(&self, d: &Description) -> Result<(), ExperimentError> {
        let Some(h) = d.fixed_internal_step else {
            return Ok(());
        };
        let r = self.step / h;
        if r.round() >= 1.0 && (r - r.round()).abs() <= 1e-9 * r {
            Ok(())
        } else {
            Err(ExperimentError::NotMultiple {
                internal: h,
                step: self.step,
            })
        }
    }

    /// Refuses a run that would take the FMU more than [`MAX_INTERNAL_STEPS`] of its
    /// declared fixed internal steps — or, when it declares none, of its default
    /// experiment's steps, the finest step its maker says it is run at: it would not end
    /// in any time a user waits for (the Reference FMU Roberts' default experiment, 1e8
    /// s at 1e-3 s, takes 1e11; the three-tank FMU to 1e12 s, in steps of 10 s, 1e11).
    pub fn check_effort(&self, d: &Description) -> Result<(), ExperimentError> {
        let positive = |h: Option<f64>| h.filter(|h| h.is_finite() && *h > 0.0);
        let (h, unit) = match (
            positive(d.fixed_internal_step),
            positive(d.default_experiment.step),
        ) {
            (Some(h), _) => (h, "fixed internal steps"),
            (None, Some(h)) => (h, "default-experiment steps"),
            (None, None) => return Ok(()),
        };
        let n = (self.stop - self.start) / h;
        if n > MAX_INTERNAL_STEPS {
            Err(ExperimentError::TooLong {
                start: self.start,
                stop: self.stop,
                steps: n,
                unit,
                internal: h,
            })
        } else {
            Ok(())
        }
    }

    /// Number of communication steps of a run (saturating; see [`Self::check_size`]).
    pub fn steps(&self) -> usize {
        ((self.stop - self.start) / self.step * (1.0 + 1e-9)).ceil() as usize
    }
}

/// Why an experiment cannot be run, or should not be.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ExperimentError {
    #[error("the stop time ({}) must be a finite time after the start time ({})", short(*.stop), short(*.start))]
    Times { start: f64, stop: f64 },
    #[error("the run from {} to {} s reaches past ±{max:e} s, the limit on a run's times (there a double holds time to 0.1 ms at best)", short(*.start), short(*.stop), max = MAX_TIME)]
    FarTimes { start: f64, stop: f64 },
    #[error("the communication step must be above 0, found {}", short(*.0))]
    Step(f64),
    #[error("the FMU declares {what} = {}, which is no step to run at (it must be above 0 and finite); give the communication step", short(*.step))]
    DeclaredStep { what: &'static str, step: f64 },
    #[error("the FMU steps internally by {internal} s; a communication step of {step} s is not a multiple of it (some FMUs silently truncate such steps)")]
    NotMultiple { internal: f64, step: f64 },
    #[error("the run from {} to {} s takes {steps:.3e} of the FMU's {unit} of {} s, more than the limit of {max:e}; it would not end: give a shorter stop time", short(*.start), short(*.stop), short(*.internal), max = MAX_INTERNAL_STEPS)]
    TooLong {
        start: f64,
        stop: f64,
        steps: f64,
        unit: &'static str,
        internal: f64,
    },
    #[error("the run from {} to {} s in steps of {} s takes {steps:.3e} communication steps, more than the limit of {max:e} per run; give a longer step or a shorter run", short(*.start), short(*.stop), short(*.step), max = MAX_STEPS)]
    TooManySteps {
        start: f64,
        stop: f64,
        step: f64,
        steps: f64,
    },
    #[error("the run records {rows} rows of {per_row} numbers, {values:.3e} in all, more than the limit of {max:e} per run ({mb} MB); give a longer step, a shorter run or fewer variables", max = MAX_VALUES, mb = MAX_VALUES * 8.0 / 1e6)]
    TooManyValues {
        rows: f64,
        per_row: usize,
        values: f64,
    },
}

/// Callers that report messages as text (a spec's field errors) take it as one.
impl From<ExperimentError> for String {
    fn from(e: ExperimentError) -> Self {
        e.to_string()
    }
}

/// The most fixed internal steps of the FMU a run may take (see
/// [`Experiment::check_effort`]).
pub const MAX_INTERNAL_STEPS: f64 = 1e9;

/// The latest (and earliest) time a run may reach, in seconds (some 31,700 years): there
/// a double resolves 0.1 ms, and no co-simulation of a machine runs longer. It bounds an
/// FMU whose default experiment stops at 1e300 s and that declares no step.
pub const MAX_TIME: f64 = 1e12;

/// The most communication steps of one run: each is a `doStep` and a read of every
/// recorded variable, a microsecond at the very least and tens of them for most FMUs,
/// so 10⁷ steps take from seconds to minutes.
pub const MAX_STEPS: f64 = 1e7;

/// The most numbers one run records (`time` and every recorded variable, at every
/// communication point): 2.5·10⁷ doubles are 200 MB, and at most 625 MB as CSV (25
/// characters a number), which `fmu simulate` holds before it writes.
pub const MAX_VALUES: f64 = 2.5e7;

/// A time or a step as messages give it: `1e-300`, not three hundred zeros.
fn short(x: f64) -> String {
    if x == 0.0 || (1e-4..1e7).contains(&x.abs()) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// More doublings of a default step than take the smallest double past any span.
const MAX_DOUBLINGS: usize = 2200;

/// FMPy's `auto_interval`: a round interval giving 500 to 1000 points.
fn auto_interval(t: f64) -> f64 {
    let h = 10f64.powf(t.log10().round_ties_even() - 3.0);
    let n = t / h;
    if n >= 2500.0 {
        h * 5.0
    } else if n >= 2000.0 {
        h * 4.0
    } else if n >= 1000.0 {
        h * 2.0
    } else if n <= 200.0 {
        h / 5.0
    } else if n <= 250.0 {
        h / 4.0
    } else if n <= 500.0 {
        h / 2.0
    } else {
        h
    }
}

#[cfg(test)]
#[path = "experiment_tests.rs"]
mod tests;
