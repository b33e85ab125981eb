//! One job's plant over a worker: a plant call is a request and a reply; every fault of
//! the worker is a failed call, and the worker is replaced.

use crate::child::ReadFault;
use crate::factory::{
    ended, log_suffix, shortened, Shared, StartFault, Worker, WorkerSpec, LOG_WAIT,
};
use crate::protocol::{self, Reply};
use gdmi_plant::{plant::check_finite, Plant, PlantError};
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Instant;

/// One job's plant: its worker, started at the first call and handed back at the end.
pub struct WorkerPlant {
    pub(crate) shared: Arc<Shared>,
    pub(crate) worker: Option<Worker>,
    /// What the worker printed during the last call.
    pub(crate) log: Option<String>,
}

impl Drop for WorkerPlant {
    fn drop(&mut self) {
        if let Some(w) = self.worker.take() {
            self.shared.give_back(w);
        }
    }
}

/// A fault of the worker: it is replaced.
struct Fault(String);

impl WorkerPlant {
    fn worker(&mut self) -> Result<&mut Worker, PlantError> {
        if self.worker.is_none() {
            if let Some(reason) = &*self
                .shared
                .given_up
                .lock()
                .unwrap_or_else(|e| e.into_inner())
            {
                return Err(PlantError::Failed(reason.clone()));
            }
            let w = match self.shared.take() {
                Some(w) => w,
                None => self.shared.start().map_err(|e| {
                    if e == StartFault::Interrupted {
                        return PlantError::Interrupted;
                    }
                    let reason = format!("{}: {e}", self.shared.spec.label);
                    self.shared.failed_start(&reason);
                    PlantError::Failed(reason)
                })?,
            };
            self.worker = Some(w);
        }
        Ok(self.worker.as_mut().expect("set above"))
    }

    /// One request and its reply; `Err(Ok(e))` a call the worker failed itself,
    /// `Err(Err(fault))` a worker to replace.
    fn call(
        w: &mut Worker,
        spec: &WorkerSpec,
        action: &[f64],
        outcome: &mut [f64],
    ) -> Result<(), Result<PlantError, Fault>> {
        let id = w.next_id;
        w.next_id += 1;
        // A limit past what a clock can hold is no limit.
        let deadline = spec
            .timeout
            .and_then(|t| Instant::now().checked_add(t.saturating_add(spec.grace)));
        let sent = w.process.send(&protocol::execute_line(id, action));
        let line = match sent
            .map_err(|_| ReadFault::Closed)
            .and_then(|()| w.process.read_reply(deadline, spare_core()))
        {
            Ok(line) => line,
            Err(ReadFault::Interrupted) => {
                // The reply is still to come: this worker cannot serve another call.
                w.process.kill();
                return Err(Err(Fault("interrupted".into())));
            }
            Err(ReadFault::Timeout) => {
                w.process.kill();
                let seconds = spec.timeout.map_or(0.0, |t| t.as_secs_f64());
                let waited = if spec.grace.is_zero() {
                    String::new()
                } else {
                    format!(
                        ", waited {} s",
                        (spec.timeout.unwrap_or_default() + spec.grace).as_secs_f64()
                    )
                };
                return Err(Err(Fault(format!(
                    "no reply within {seconds} s (timeout{waited}); the worker was killed{}",
                    log_suffix(&w.process.log_tail(LOG_WAIT))
                ))));
            }
            Err(other) => {
                let how = ended(&mut w.process, &other);
                return Err(Err(Fault(format!(
                    "the worker {how} during the call{}",
                    log_suffix(&w.process.log_tail(LOG_WAIT))
                ))));
            }
        };
        let garbled = |why: String| Err(Err(Fault(format!("{why}: {:?}", shortened(&line)))));
        let reply: Reply = match protocol::parse(&line) {
            Ok(r) => r,
            Err(e) => return garbled(format!("the worker's reply is not a protocol reply ({e})")),
        };
        if w.process.has_unread() {
            return garbled("the worker wrote more than one reply to one request".into());
        }
        if reply.id != id {
            return garbled(format!(
                "the worker answered request {} to request {id}",
                reply.id
            ));
        }
        match (reply.outcome, reply.error) {
            (_, Some(message)) => Err(Ok(match reply.timeout {
                Some(seconds) => PlantError::Timeout { seconds },
                None => PlantError::Failed(message),
            })),
            (Some(values), None) if values.len() == outcome.len() => {
                for (o, v) in outcome.iter_mut().zip(values) {
                    *o = v.value();
                }
                Ok(())
            }
            (Some(values), None) => garbled(format!(
                "the worker replied {} outcome components, the plant has {}",
                values.len(),
                outcome.len()
            )),
            (None, None) => garbled("the worker's reply has neither `outcome` nor `error`".into()),
        }
    }
}

impl Plant for WorkerPlant {
    fn action_dim(&self) -> usize {
        self.shared.spec.actions.len()
    }

    fn outcome_dim(&self) -> usize {
        self.shared.spec.outcomes.len()
    }

    fn execute(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError> {
        if gdmi_plant::status::interrupted() {
            return Err(PlantError::Interrupted);
        }
        self.log = None;
        let result = self.run(action, outcome);
        if gdmi_plant::status::interrupted() && result.is_err() {
            return Err(PlantError::Interrupted);
        }
        result
    }

    fn take_log(&mut self) -> Option<String> {
        self.log.take()
    }
}

impl WorkerPlant {
    fn run(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError> {
        let shared = self.shared.clone();
        let w = self.worker()?;
        let called = Self::call(w, &shared.spec, action, outcome);
        self.log = w.process.take_call_log();
        match called {
            Ok(()) => {
                let w = self.worker.as_mut().expect("in use");
                w.answered = true;
                shared.failed_starts.store(0, Ordering::SeqCst);
                check_finite(outcome)
            }
            Err(Ok(e)) => {
                let w = self.worker.as_mut().expect("in use");
                w.answered = true;
                shared.failed_starts.store(0, Ordering::SeqCst);
                Err(e)
            }
            Err(Err(Fault(reason))) => {
                let w = self.worker.take().expect("in use");
                let reason = format!("{}: {reason}", shared.spec.label);
                if !w.answered {
                    shared.failed_start(&reason);
                }
                drop(w);
                Err(PlantError::Failed(reason))
            }
        }
    }
}

/// Whether this run leaves a core idle (fewer jobs than cores): then a job may watch
/// for its worker's reply without sleeping, and it comes without a wake-up's delay.
fn spare_core() -> bool {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    let cores = *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    rayon::current_num_threads() < cores
}
