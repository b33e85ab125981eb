//! gdmi-worker: plants out of gdmi's process.
//!
//! A *worker* is a child process that speaks the plant protocol of
//! `docs/plant-protocol.md`: a hello with its names, then one `execute` request and one
//! reply per plant call, as JSON lines on descriptors 3 and 4, apart from whatever it
//! prints. [`WorkerFactory`] makes [`Plant`](gdmi_plant::Plant)s over such workers: each
//! job gets its own, started at its first call; a crash, a hang or a garbled reply is a
//! failed plant call, the worker is killed with its process group and the next call
//! starts a new one. [`serve`] is the other side, for a plant that lives in Rust (the
//! FMU host `gdmi worker`).

mod child;
mod exit;
mod factory;
mod output_log;
mod plant;
pub mod protocol;
mod serve;

pub use exit::{describe_exit, exited_unreaped};
pub use factory::{StartFault, WorkerFactory, WorkerSpec};
pub use plant::WorkerPlant;
pub use protocol::{Hello, PROTOCOL_VERSION};
pub use serve::serve;

use std::path::PathBuf;
use std::sync::OnceLock;

static HOST: OnceLock<PathBuf> = OnceLock::new();

/// Registers the program that hosts in-process plants behind the protocol (`gdmi
/// worker`): the `gdmi` binary registers itself at start. `GDMI_WORKER_HOST` in the
/// environment takes precedence.
pub fn set_host(program: PathBuf) {
    let _ = HOST.set(program);
}

/// The program that hosts plants (`gdmi worker`), if one is known.
pub fn host() -> Option<PathBuf> {
    std::env::var_os("GDMI_WORKER_HOST")
        .map(PathBuf::from)
        .or_else(|| HOST.get().cloned())
}
