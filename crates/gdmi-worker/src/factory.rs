//! Plants over workers: [`WorkerFactory`] keeps the workers of a run (one per job,
//! started at that job's first call, handed back when the job's plant is done), and a
//! [`WorkerPlant`] makes one plant call a request and a reply, turning every fault of
//! the worker into a failed call and a new worker.

use crate::child::{describe_exit, Launch, ReadFault, WorkerProcess};
use crate::protocol::{self, Hello, Reply, PROTOCOL_VERSION};
use gdmi_plant::{plant::check_finite, Plant, PlantError, PlantFactory};
use std::ffi::OsString;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

/// How long a worker has to exit after its requests are closed, before it is killed.
const GRACE: Duration = Duration::from_secs(1);
/// How long the log of a dead worker is waited for (its output may still be in flight).
const LOG_WAIT: Duration = Duration::from_millis(300);
/// Workers in a row that fail before their first reply, after which the plant is given
/// up for the run.
const START_FAILURES: usize = 3;

/// What a worker is: the command, what its hello must say, its time limits.
#[derive(Debug, Clone)]
pub struct WorkerSpec {
    /// The program; empty for gdmi's own plant host (`gdmi worker`, see
    /// [`crate::host`]), found when a worker starts.
    pub program: OsString,
    pub args: Vec<OsString>,
    /// Its working folder (default: gdmi's).
    pub cwd: Option<PathBuf>,
    /// Added to gdmi's environment.
    pub env: Vec<(OsString, OsString)>,
    /// The action and outcome names the hello must give, in order.
    pub actions: Vec<String>,
    pub outcomes: Vec<String>,
    /// The fingerprint the hello must give (an FMU host serves exactly the spec's plant).
    pub fingerprint: Option<String>,
    /// Limit of one call (none: wait as long as it takes).
    pub timeout: Option<Duration>,
    /// Limit of the start, up to the hello.
    pub startup_timeout: Duration,
    /// What the plant is, for messages (the command line, an FMU's name).
    pub label: String,
}

/// Why a worker could not be started, or said the wrong hello.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StartFault {
    #[error("cannot start `{program}`: {message}")]
    Spawn { program: String, message: String },
    #[error("the worker {how} before its hello{}", log_suffix(.log))]
    Died { how: String, log: String },
    #[error("the worker said no hello within {seconds} s (startup_timeout){}", log_suffix(.log))]
    Timeout { seconds: f64, log: String },
    #[error("the worker's hello is not a protocol hello ({message}): {line:?}")]
    Garbled { message: String, line: String },
    #[error("the worker speaks protocol version {0}; gdmi speaks version {PROTOCOL_VERSION}")]
    Version(u32),
    #[error("the worker's {what} are [{}], the spec's are [{}]", .got.join(", "), .expected.join(", "))]
    Names {
        what: &'static str,
        got: Vec<String>,
        expected: Vec<String>,
    },
    #[error("the worker serves another plant (its fingerprint is {got:?}, the spec's {expected:?}): did the spec or the model file change during the run?")]
    Fingerprint { got: String, expected: String },
    #[error("the run was asked to stop")]
    Interrupted,
}

fn log_suffix(log: &str) -> String {
    if log.is_empty() {
        "; it printed nothing".to_string()
    } else {
        format!("; the end of its output:\n{log}")
    }
}

/// A live worker and what it said.
struct Worker {
    process: WorkerProcess,
    next_id: u64,
    /// Whether it has answered a request (a worker that never did counts as a failed
    /// start).
    answered: bool,
}

struct Shared {
    spec: WorkerSpec,
    idle: Mutex<Vec<Worker>>,
    hello: OnceLock<Hello>,
    /// Workers in a row that failed before their first reply.
    failed_starts: AtomicUsize,
    /// Why the plant was given up, once it was.
    given_up: Mutex<Option<String>>,
    /// Workers started over the run (for the tests and the closing report).
    started: AtomicUsize,
}

/// Makes plants over workers of one [`WorkerSpec`], and owns those workers: dropping
/// the factory ends them all.
pub struct WorkerFactory {
    shared: Arc<Shared>,
}

impl WorkerFactory {
    pub fn new(spec: WorkerSpec) -> Self {
        WorkerFactory {
            shared: Arc::new(Shared {
                spec,
                idle: Mutex::new(vec![]),
                hello: OnceLock::new(),
                failed_starts: AtomicUsize::new(0),
                given_up: Mutex::new(None),
                started: AtomicUsize::new(0),
            }),
        }
    }

    pub fn spec(&self) -> &WorkerSpec {
        &self.shared.spec
    }

    /// Starts a worker and reads its hello, as `gdmi check` does; the worker is kept
    /// for the run's first job.
    pub fn probe(&self) -> Result<Hello, StartFault> {
        if let Some(h) = self.shared.hello.get() {
            return Ok(h.clone());
        }
        let w = self.shared.start().inspect_err(|e| {
            self.shared
                .failed_start(&format!("{}: {e}", self.shared.spec.label))
        })?;
        self.shared.give_back(w);
        Ok(self.shared.hello.get().expect("set by start").clone())
    }

    /// The hello of the first worker that said one, if one has.
    pub fn hello(&self) -> Option<&Hello> {
        self.shared.hello.get()
    }

    /// Workers started so far.
    pub fn workers_started(&self) -> usize {
        self.shared.started.load(Ordering::Relaxed)
    }
}

impl Drop for WorkerFactory {
    fn drop(&mut self) {
        let mut idle =
            std::mem::take(&mut *self.shared.idle.lock().unwrap_or_else(|e| e.into_inner()));
        end_all(&mut idle);
    }
}

/// Ends workers together: all are told at once, then each has what is left of the grace.
fn end_all(workers: &mut [Worker]) {
    for w in workers.iter_mut() {
        w.process.close_requests();
    }
    let end = Instant::now() + GRACE;
    for w in workers.iter_mut() {
        let left = end.saturating_duration_since(Instant::now());
        w.process.shut_down(left);
    }
}

impl Shared {
    fn launch(&self) -> Result<Launch, StartFault> {
        let program = if self.spec.program.is_empty() {
            crate::host().ok_or_else(|| StartFault::Spawn {
                program: "gdmi worker".into(),
                message: "no plant host is known: the gdmi binary registers itself; a program that uses gdmi as a library calls gdmi_worker::set_host or sets GDMI_WORKER_HOST, or its spec says `isolation: none`".into(),
            })?.into_os_string()
        } else {
            self.spec.program.clone()
        };
        Ok(Launch {
            program,
            args: self.spec.args.clone(),
            cwd: self.spec.cwd.clone(),
            env: self.spec.env.clone(),
        })
    }

    /// A new worker that said the right hello.
    fn start(&self) -> Result<Worker, StartFault> {
        self.started.fetch_add(1, Ordering::Relaxed);
        let launch = self.launch()?;
        let mut process = WorkerProcess::spawn(&launch).map_err(|e| StartFault::Spawn {
            program: launch.program.to_string_lossy().into_owned(),
            message: e.to_string(),
        })?;
        let deadline = Instant::now() + self.spec.startup_timeout;
        let line = match process.read_line(Some(deadline)) {
            Ok(line) => line,
            Err(fault) => {
                return Err(match fault {
                    ReadFault::Timeout => {
                        process.kill();
                        StartFault::Timeout {
                            seconds: self.spec.startup_timeout.as_secs_f64(),
                            log: process.log_tail(LOG_WAIT),
                        }
                    }
                    ReadFault::Interrupted => StartFault::Interrupted,
                    other => {
                        let how = ended(&mut process, &other);
                        StartFault::Died {
                            how,
                            log: process.log_tail(LOG_WAIT),
                        }
                    }
                })
            }
        };
        let hello: Hello = protocol::parse(&line).map_err(|e| StartFault::Garbled {
            message: e.to_string(),
            line: shortened(&line),
        })?;
        self.check(&hello)?;
        let _ = self.hello.set(hello);
        Ok(Worker {
            process,
            next_id: 1,
            answered: false,
        })
    }

    fn check(&self, hello: &Hello) -> Result<(), StartFault> {
        if hello.protocol != PROTOCOL_VERSION {
            return Err(StartFault::Version(hello.protocol));
        }
        for (what, got, expected) in [
            ("actions", &hello.actions, &self.spec.actions),
            ("outcomes", &hello.outcomes, &self.spec.outcomes),
        ] {
            if got != expected {
                return Err(StartFault::Names {
                    what,
                    got: got.clone(),
                    expected: expected.clone(),
                });
            }
        }
        if let Some(expected) = &self.spec.fingerprint {
            let got = hello.fingerprint.clone().unwrap_or_default();
            if &got != expected {
                return Err(StartFault::Fingerprint {
                    got,
                    expected: expected.clone(),
                });
            }
        }
        Ok(())
    }

    fn give_back(&self, w: Worker) {
        self.idle.lock().unwrap_or_else(|e| e.into_inner()).push(w);
    }

    fn take(&self) -> Option<Worker> {
        self.idle.lock().unwrap_or_else(|e| e.into_inner()).pop()
    }

    /// Notes a worker that failed before its first reply; after [`START_FAILURES`] in a
    /// row the plant is given up.
    fn failed_start(&self, reason: &str) {
        if self.failed_starts.fetch_add(1, Ordering::SeqCst) + 1 >= START_FAILURES {
            let mut given_up = self.given_up.lock().unwrap_or_else(|e| e.into_inner());
            given_up.get_or_insert_with(|| {
                format!(
                    "{START_FAILURES} workers in a row failed before their first reply; the plant is given up for this run. The last: {reason}"
                )
            });
        }
    }
}

/// How a worker that stopped answering ended: its exit status when it exited by
/// itself, else what was seen (it is killed either way).
fn ended(process: &mut WorkerProcess, fault: &ReadFault) -> String {
    let status = process.exited_within(Duration::from_millis(200));
    process.kill();
    match (status, fault) {
        (Some(s), _) => describe_exit(s),
        (None, ReadFault::Closed) => "closed its reply channel".to_string(),
        (None, ReadFault::TooLong) => format!(
            "wrote a reply line longer than {} MiB",
            protocol::MAX_LINE >> 20
        ),
        (None, ReadFault::Io(e)) => format!("could not be read ({e})"),
        (None, ReadFault::Timeout | ReadFault::Interrupted) => "stopped".to_string(),
    }
}

fn shortened(line: &str) -> String {
    const MAX: usize = 200;
    if line.len() <= MAX {
        line.to_string()
    } else {
        let mut end = MAX;
        while !line.is_char_boundary(end) {
            end -= 1;
        }
        format!("{}…", &line[..end])
    }
}

impl PlantFactory for WorkerFactory {
    fn describe(&self) -> String {
        match self.shared.hello.get() {
            Some(Hello {
                description: Some(d),
                ..
            }) => d.clone(),
            Some(Hello { name: Some(n), .. }) => format!("{n} ({})", self.shared.spec.label),
            _ => self.shared.spec.label.clone(),
        }
    }

    /// The worker's own fingerprint when it gives one (a worker is started for it),
    /// else the command line.
    fn fingerprint(&self) -> String {
        if let Some(f) = &self.shared.spec.fingerprint {
            return f.clone();
        }
        match self.probe().ok().and_then(|h| h.fingerprint) {
            Some(f) => format!("{}: {f}", self.shared.spec.label),
            None => self.shared.spec.label.clone(),
        }
    }

    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(WorkerPlant {
            shared: self.shared.clone(),
            worker: None,
        }))
    }
}

/// One job's plant: its worker, started at the first call and handed back at the end.
pub struct WorkerPlant {
    shared: Arc<Shared>,
    worker: Option<Worker>,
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
        let deadline = spec.timeout.map(|t| Instant::now() + t);
        let sent = w.process.send(&protocol::execute_line(id, action));
        let line = match sent
            .map_err(|_| ReadFault::Closed)
            .and_then(|()| w.process.read_line(deadline))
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
                return Err(Err(Fault(format!(
                    "no reply within {seconds} s (timeout); the worker was killed{}",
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
                    *o = v.unwrap_or(f64::NAN);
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
        let result = self.run(action, outcome);
        if gdmi_plant::status::interrupted() && result.is_err() {
            return Err(PlantError::Interrupted);
        }
        result
    }
}

impl WorkerPlant {
    fn run(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError> {
        let shared = self.shared.clone();
        let w = self.worker()?;
        match Self::call(w, &shared.spec, action, outcome) {
            Ok(()) => {
                w.answered = true;
                shared.failed_starts.store(0, Ordering::SeqCst);
                check_finite(outcome)
            }
            Err(Ok(e)) => {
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
