//! gdmi-core: the Goal Directed Model Inversion algorithm and its vocabulary.
//!
//! A [`Plant`] maps an action to an outcome and can only be run forward. A [`Problem`]
//! names the plant's action and goal components with their [`Encoding`]s, the learner
//! and the feasible set. A [`Method`] (the seed's loop [`GdmiPaper`], and the
//! [`baselines`] it is compared against) solves goals on it, counting every plant call
//! and reporting each one to an [`Observer`]. Nothing here reads files, parses YAML or
//! prints.

pub mod amortized;
pub mod baselines;
pub mod codec;
pub mod compare;
pub mod encoding;
pub mod evaluate;
pub mod experiment;
pub mod gdmi;
pub mod gdmi_paper;
pub mod goal;
pub mod learner;
pub mod method;
pub mod methods;
pub mod mlp;
pub mod numerics;
pub mod problem;
pub mod projector;
pub mod rng;
pub mod run;
pub mod sampler;
pub mod stats;
#[cfg(test)]
pub(crate) mod test_support;
pub mod trace;

/// The plant vocabulary, from gdmi-plant (the physics crates depend on it alone).
pub use gdmi_plant::{features, plant, script, script_plant, status};

pub use baselines::{Direct, DirectSettings, Dls, DlsSettings, Indirect, IndirectSettings};
pub use codec::Codec;
pub use compare::{train_and_solve, train_method, MethodRun};
pub use encoding::{Component, Encoding};
pub use evaluate::{evaluate, evaluate_items, EvaluationSummary};
pub use gdmi::{Gdmi, GdmiSettings};
pub use gdmi_paper::{GdmiPaper, PaperSettings, StuckThreshold};
pub use learner::InverseModel;
pub use method::{Extras, GoalOutcome, GoalResult, Method, TrainContext, TrainingReport};
pub use methods::{MethodSettings, SettingsError};
pub use mlp::{Activation, Mlp, MlpConfig};
pub use plant::{Plant, PlantError, PlantFactory};
pub use problem::{GoalComponent, GoalKind, Problem};
pub use projector::{LinearConstraint, ProjectionError, Projector};
pub use run::{CountedPlant, Ended, Run, Setup, Solver};
pub use sampler::GoalSampler;
pub use stats::Distribution;
pub use trace::{CallKind, CallRecord, NoObserver, Observer, Trace};
