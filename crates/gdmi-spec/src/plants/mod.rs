//! The plant kinds a spec may name (`plant: {kind: ...}`), one module each, and the
//! registry below: the only list of them. A kind is its raw struct — the `plant:` fields
//! it takes, closed to all others — and its binding ([`Kind::bind`]): raw fields, checked
//! against the actions and goal, become a plant factory.
//!
//! Adding a kind: write its module (a `Deserialize` raw struct with a `kind` field and
//! `deny_unknown_fields`, implementing [`Kind`]), declare it (`mod`) and add its line to
//! `registry!` below; the compiler then knows it everywhere. A [`PlantBinding`] variant
//! is needed only if the CLI is to see more of the plant than its factory.

mod arm;
mod command;
mod dc_motor;
mod fields;
mod fmu;
mod fmu_variables;
mod linear;
mod machine;
mod outcome;
mod three_tank;

pub use command::CommandPlantInfo;
pub use fmu::{host_plants_in_process, missing_fmu_hint, FmuPlantInfo};
pub use linear::LinearPlant;
pub use machine::DiagnosisPlantInfo;

use crate::error::SpecError;
use crate::load::{Checker, R};
use crate::raw::RawEncoding;
use gdmi_arm::ArmConfig;
use gdmi_core::{Component, PlantFactory};
use serde::de::DeserializeOwned;
use serde::Deserialize;
use std::sync::Arc;

/// What the plant of a spec is, beyond the problem's plant factory (for drawing it).
#[derive(Debug, Clone)]
pub enum PlantBinding {
    Arm(ArmConfig),
    Fmu(Box<FmuPlantInfo>),
    /// A built-in diagnosis plant (three-tank, dc-motor).
    Diagnosis(Box<DiagnosisPlantInfo>),
    Linear(Box<LinearPlant>),
    Command(Box<CommandPlantInfo>),
}

impl PlantBinding {
    /// How the goal components are read off the plant's recorded signals, when they are
    /// features of a scripted run (a built-in diagnosis machine, an FMU); `None` for a
    /// plant whose outcomes are computed whole (an arm, a linear map, a command).
    pub fn trace_reading(&self) -> Option<TraceReading> {
        match self {
            PlantBinding::Diagnosis(d) => Some(TraceReading {
                start: 0.0,
                stop: d.script.stop,
                step: d.script.step,
                symptoms: d
                    .symptoms
                    .iter()
                    .map(|s| (d.signals[s.signal].clone(), s.feature))
                    .collect(),
            }),
            PlantBinding::Fmu(f) => Some(TraceReading {
                start: f.experiment.start,
                stop: f.experiment.stop,
                step: f.experiment.step,
                symptoms: f
                    .outcomes
                    .iter()
                    .map(|o| (o.variable.clone(), o.feature))
                    .collect(),
            }),
            PlantBinding::Arm(_) | PlantBinding::Linear(_) | PlantBinding::Command(_) => None,
        }
    }

    /// The arm, when the plant is one (it gives the defaults of a disk of goals).
    pub fn arm(&self) -> Option<&ArmConfig> {
        match self {
            PlantBinding::Arm(arm) => Some(arm),
            PlantBinding::Fmu(_)
            | PlantBinding::Diagnosis(_)
            | PlantBinding::Linear(_)
            | PlantBinding::Command(_) => None,
        }
    }
}

/// How a scripted plant's goal components are read off its recorded run: the time grid
/// it records on, and per goal component the signal and the feature of it.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceReading {
    /// The run's start and stop [s], and its communication step [s]: signals are
    /// recorded at `start + i·step`, and at `stop`.
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    /// Per goal component, in order: the signal's name and what is read off it.
    pub symptoms: Vec<(String, gdmi_core::features::Feature)>,
}

impl TraceReading {
    /// The first `limit` times of the run's grid (fewer when the run has fewer): `start`,
    /// then `start + n·step`, the last clipped to `stop`, as the scripted and the FMU runs
    /// take their communication steps (a time within 1e-9 of the stop is the stop).
    pub fn times(&self, limit: usize) -> Vec<f64> {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
        let mut times = vec![self.start];
        let mut n = 1.0;
        while times.len() < limit {
            let last = times[times.len() - 1];
            if last > self.stop || close(last, self.stop) {
                break;
            }
            let next = self.start + n * self.step;
            times.push(if next > self.stop && !close(next, self.stop) {
                self.stop
            } else {
                next
            });
            n += 1.0;
        }
        times
    }
}

/// The checked components a plant binds to.
pub(crate) struct Components<'a> {
    pub actions: &'a [Component],
    /// Each action's encoding as written (an FMU rounds `integer` and `boolean` ones).
    pub encodings: &'a [Option<RawEncoding>],
    pub goal_names: &'a [&'a str],
}

/// A plant bound to a spec's components.
pub(crate) struct Bound {
    pub binding: PlantBinding,
    pub factory: Arc<dyn PlantFactory>,
    /// The width of the plant's state S (0 when it reports none).
    pub state_dim: usize,
    /// The plant's workers, when it runs out of process.
    pub worker: Option<PlantWorker>,
}

/// A plant that runs in worker processes, and the place of the spec that names it.
#[derive(Clone)]
pub struct PlantWorker {
    pub factory: Arc<gdmi_worker::WorkerFactory>,
    /// Where a worker that cannot start or says the wrong hello is the spec's fault
    /// (the message is filled in).
    pub at: SpecError,
}

/// One plant kind: the `plant:` fields it takes, and how they bind.
pub(crate) trait Kind: DeserializeOwned {
    /// Whether actions may be coded `integer` or `boolean` (an FMU's discrete variables).
    const ROUNDED_ACTIONS: bool = false;

    /// Checks the fields against the components and builds the plant.
    fn bind(self, c: &Checker, parts: &Components) -> R<Bound>;
}

/// The `plant:` subtree read as the raw struct of one kind (the rest of the spec is read
/// elsewhere): serde keeps the line, column and field of its errors.
#[derive(Deserialize)]
struct PlantOnly<K> {
    plant: K,
}

/// The kinds: variant, name in specs, raw struct. Everything that goes over all kinds
/// is generated from this list, so no `match` over kinds can forget one.
macro_rules! registry {
    ($($variant:ident => $name:literal, $raw:ty;)*) => {
        /// A plant kind, as `plant.kind` names it.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
        pub(crate) enum PlantKind {
            $(#[serde(rename = $name)] $variant,)*
        }

        /// A kind's `plant:` fields as written.
        pub(crate) enum RawPlant {
            $($variant($raw),)*
        }

        impl PlantKind {
            pub(crate) const ALL: &'static [PlantKind] = &[$(PlantKind::$variant),*];

            /// The name specs give the kind.
            pub(crate) fn name(self) -> &'static str {
                match self {
                    $(PlantKind::$variant => $name,)*
                }
            }

            /// The fields the kind takes, `kind` among them.
            fn fields(self) -> &'static [&'static str] {
                match self {
                    $(PlantKind::$variant => fields::of::<$raw>(),)*
                }
            }

            pub(crate) fn rounded_actions(self) -> bool {
                match self {
                    $(PlantKind::$variant => <$raw as Kind>::ROUNDED_ACTIONS,)*
                }
            }

            /// Reads the spec's `plant:` subtree as this kind's fields.
            pub(crate) fn read(self, file: &std::path::Path, text: &str) -> Result<RawPlant, SpecError> {
                match self {
                    $(PlantKind::$variant => read::<$raw>(self, file, text).map(RawPlant::$variant),)*
                }
            }
        }

        impl RawPlant {
            pub(crate) fn bind(self, c: &Checker, parts: &Components) -> R<Bound> {
                match self {
                    $(RawPlant::$variant(raw) => raw.bind(c, parts),)*
                }
            }
        }
    };
}

registry! {
    Arm => "arm", arm::RawArm;
    Fmu => "fmu", fmu::RawFmu;
    ThreeTank => "three-tank", three_tank::RawThreeTank;
    DcMotor => "dc-motor", dc_motor::RawDcMotor;
    Linear => "linear", linear::RawLinear;
    Command => "command", command::RawCommand;
}

/// Reads the `plant:` subtree as `K`; a field `K` does not take but another kind does is
/// said to be that kind's.
fn read<K: Kind>(kind: PlantKind, file: &std::path::Path, text: &str) -> Result<K, SpecError> {
    crate::yaml::read_again::<PlantOnly<K>>(file, text)
        .map(|p| p.plant)
        .map_err(|mut e| {
            if let Some((name, note)) = foreign_field(kind, &e) {
                e.field = format!("plant.{name}");
                e.message.push_str(&note);
            }
            e
        })
}

/// The field and ` (`links` is a field of `kind: arm`, not of `kind: fmu`)` when `e` is
/// serde's unknown field of the plant and the field belongs to other kinds.
fn foreign_field(kind: PlantKind, e: &SpecError) -> Option<(String, String)> {
    if e.field != "plant" {
        return None;
    }
    let name = e
        .message
        .strip_prefix("unknown field `")?
        .split('`')
        .next()?;
    let owners: Vec<String> = PlantKind::ALL
        .iter()
        .filter(|k| **k != kind && k.fields().contains(&name))
        .map(|k| format!("`kind: {}`", k.name()))
        .collect();
    (!owners.is_empty()).then(|| {
        let note = format!(
            " (`{name}` is a field of {}, not of `kind: {}`)",
            owners.join(", "),
            kind.name()
        );
        (name.to_string(), note)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_its_own_fields_and_kind() {
        for k in PlantKind::ALL {
            assert!(k.fields().contains(&"kind"), "{}", k.name());
            assert!(k.fields().len() > 1, "{}", k.name());
        }
        assert!(PlantKind::Arm.fields().contains(&"links"));
        assert!(!PlantKind::Fmu.fields().contains(&"links"));
        assert!(PlantKind::Linear.fields().contains(&"matrix"));
    }
}
