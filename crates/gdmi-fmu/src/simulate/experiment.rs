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
    /// run has at most 1000 steps.
    pub fn with_defaults(
        d: &Description,
        start: Option<f64>,
        stop: Option<f64>,
        step: Option<f64>,
    ) -> Result<Self, ExperimentError> {
        let de = d.default_experiment;
        let start = start.or(de.start).unwrap_or(0.0);
        let stop = stop.or(de.stop).unwrap_or(start + 1.0);
        let step = match step {
            Some(h) => h,
            None => {
                let mut h = d
                    .fixed_internal_step
                    .or(de.step)
                    .unwrap_or_else(|| auto_interval(stop - start));
                while (stop - start) / h > 1000.0 {
                    h *= 2.0;
                }
                h
            }
        };
        if !(start.is_finite() && stop.is_finite() && stop > start) {
            return Err(ExperimentError::Times { start, stop });
        }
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
    /// declared fixed internal steps: it would not end in any time a user waits for
    /// (the Reference FMU Roberts' default experiment, 1e8 s at 1e-3 s, takes 1e11).
    pub fn check_effort(&self, d: &Description) -> Result<(), ExperimentError> {
        let Some(h) = d.fixed_internal_step.filter(|h| *h > 0.0) else {
            return Ok(());
        };
        let n = (self.stop - self.start) / h;
        if n > MAX_INTERNAL_STEPS {
            Err(ExperimentError::TooLong {
                start: self.start,
                stop: self.stop,
                steps: n,
                internal: h,
            })
        } else {
            Ok(())
        }
    }

    /// Number of communication steps of a run.
    pub fn steps(&self) -> usize {
        ((self.stop - self.start) / self.step * (1.0 + 1e-9)).ceil() as usize
    }
}

/// Why an experiment cannot be run, or should not be.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ExperimentError {
    #[error("the stop time ({stop}) must be a finite time after the start time ({start})")]
    Times { start: f64, stop: f64 },
    #[error("the communication step must be above 0, found {0}")]
    Step(f64),
    #[error("the FMU steps internally by {internal} s; a communication step of {step} s is not a multiple of it (some FMUs silently truncate such steps)")]
    NotMultiple { internal: f64, step: f64 },
    #[error("the run from {start} to {stop} s takes {steps:.3e} of the FMU's fixed internal steps of {internal} s (more than {max:e}); it would not end: give a shorter stop time", max = MAX_INTERNAL_STEPS)]
    TooLong {
        start: f64,
        stop: f64,
        steps: f64,
        internal: f64,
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
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_fmpy() {
        let mut d = crate::Description::parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
<DefaultExperiment stopTime="5000" stepSize="1"/></fmiModelDescription>"#,
        )
        .unwrap();
        let e = Experiment::with_defaults(&d, None, None, None).unwrap();
        assert_eq!((e.start, e.stop), (0.0, 5000.0));
        assert_eq!(e.step, 8.0, "1 doubled until at most 1000 steps");
        assert_eq!(
            Experiment::with_defaults(&d, None, None, Some(0.5))
                .unwrap()
                .step,
            0.5
        );
        d.fixed_internal_step = Some(0.25);
        let e = Experiment::with_defaults(&d, None, Some(10.0), None).unwrap();
        assert_eq!(e.step, 0.25);
        assert!(e.check_step(&d).is_ok());
        let e = Experiment::with_defaults(&d, None, Some(10.0), Some(0.75)).unwrap();
        assert!(e.check_step(&d).is_ok());
        let e = Experiment::with_defaults(&d, None, Some(10.0), Some(0.3)).unwrap();
        assert!(e
            .check_step(&d)
            .unwrap_err()
            .to_string()
            .contains("not a multiple"));
        let e = Experiment::with_defaults(&d, None, Some(10.0), Some(0.1)).unwrap();
        assert!(e.check_step(&d).is_err(), "a step below the internal step");
        d.fixed_internal_step = None;
        d.default_experiment = Default::default();
        let e = Experiment::with_defaults(&d, Some(2.0), None, None).unwrap();
        assert_eq!((e.start, e.stop, e.step), (2.0, 3.0, 0.002));
        assert!(Experiment::with_defaults(&d, Some(2.0), Some(1.0), None).is_err());
        // FMPy's auto_interval: 1 s → 0.002, 1500 s → 2, 5000 s → 5.
        assert_eq!(auto_interval(1.0), 0.002);
        assert_eq!(auto_interval(1500.0), 2.0);
        assert_eq!(auto_interval(5000.0), 5.0);
        assert!(Experiment::with_defaults(&d, None, None, Some(0.0)).is_err());
        assert_eq!(
            Experiment::with_defaults(&d, None, Some(1.0), Some(0.3))
                .unwrap()
                .steps(),
            4
        );
    }
}
