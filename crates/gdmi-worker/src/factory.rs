//! The workers of a run: [`WorkerFactory`] starts them (reading and checking each one's
//! hello), keeps the idle ones (one per job, started at that job's first call, handed
//! back when the job's plant is done), gives the plant up after repeated failed starts,
//! and ends them all when it is dropped. The plant calls are in `plant.rs`.

use crate::child::{describe_exit, Launch, ReadFault, WorkerProcess};
use crate::protocol::{self, Hello, PROTOCOL_VERSION};
use gdmi_plant::{Plant, PlantError, PlantFactory};
use std::ffi::OsString;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

/// How long a worker has to exit after its requests are closed, before it is killed.
const GRACE: Duration = Duration::from_secs(1);
/// How long the log of a dead worker is waited for (its output may still be in flight).
pub(crate) const LOG_WAIT: Duration = Duration::from_millis(300);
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
    /// How much longer than `timeout` to wait before the worker is killed: a host
    /// that keeps the limit itself (the FMU host, between steps) answers first.
    pub grace: Duration,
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
    #[error("the worker serves another plant (its fingerprint is {got:?}, the expected one {expected:?}): did the spec or the plant's files change during the run?")]
    Fingerprint { got: String, expected: String },
    #[error("the run was asked to stop")]
    Interrupted,
}

pub(crate) fn log_suffix(log: &str) -> String {
    if log.is_empty() {
        "; it printed nothing".to_string()
    } else {
        format!("; the end of its output:\n{log}")
    }
}

/// A live worker and what it said.
pub(crate) struct Worker {
    pub(crate) process: WorkerProcess,
    pub(crate) next_id: u64,
    /// Whether it has answered a request (a worker that never did counts as a failed
    /// start).
    pub(crate) answered: bool,
}

pub(crate) struct Shared {
    pub(crate) spec: WorkerSpec,
    pub(crate) idle: Mutex<Vec<Worker>>,
    pub(crate) hello: OnceLock<Hello>,
    /// Workers in a row that failed before their first reply.
    pub(crate) failed_starts: AtomicUsize,
    /// Why the plant was given up, once it was.
    pub(crate) given_up: Mutex<Option<String>>,
    /// Workers started over the run (for the tests and the closing report).
    pub(crate) started: AtomicUsize,
    /// What the workers read and the factory's maker keeps for them (an FMU unpacked
    /// once for all): dropped after every worker is gone.
    _held: Option<Arc<dyn std::any::Any + Send + Sync>>,
}

/// Makes plants over workers of one [`WorkerSpec`], and owns those workers: dropping
/// the factory ends them all.
pub struct WorkerFactory {
    shared: Arc<Shared>,
}

impl WorkerFactory {
    pub fn new(spec: WorkerSpec) -> Self {
        WorkerFactory::build(spec, None)
    }

    /// A factory that keeps `held` as long as a worker may start or run: files the
    /// workers read that its maker owns (the folder an FMU is unpacked in, which each
    /// worker links to instead of unpacking the FMU again).
    pub fn holding(spec: WorkerSpec, held: Arc<dyn std::any::Any + Send + Sync>) -> Self {
        WorkerFactory::build(spec, Some(held))
    }

    fn build(spec: WorkerSpec, held: Option<Arc<dyn std::any::Any + Send + Sync>>) -> Self {
        WorkerFactory {
            shared: Arc::new(Shared {
                spec,
                idle: Mutex::new(vec![]),
                hello: OnceLock::new(),
                failed_starts: AtomicUsize::new(0),
                given_up: Mutex::new(None),
                started: AtomicUsize::new(0),
                _held: held,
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
    pub(crate) fn start(&self) -> Result<Worker, StartFault> {
        self.started.fetch_add(1, Ordering::Relaxed);
        let launch = self.launch()?;
        let mut process = WorkerProcess::spawn(&launch).map_err(|e| StartFault::Spawn {
            program: launch.program.to_string_lossy().into_owned(),
            message: e.to_string(),
        })?;
        let deadline = Instant::now().checked_add(self.spec.startup_timeout);
        let line = match process.read_line(deadline) {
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
        // What it printed while it started is in the log's tail, not in a call's log.
        let _ = process.take_call_log();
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
        // A replacement worker serves the plant the first one did.
        if let Some(first) = self.hello.get() {
            if first.fingerprint != hello.fingerprint {
                return Err(StartFault::Fingerprint {
                    got: hello.fingerprint.clone().unwrap_or_default(),
                    expected: first.fingerprint.clone().unwrap_or_default(),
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

    pub(crate) fn give_back(&self, w: Worker) {
        self.idle.lock().unwrap_or_else(|e| e.into_inner()).push(w);
    }

    pub(crate) fn take(&self) -> Option<Worker> {
        self.idle.lock().unwrap_or_else(|e| e.into_inner()).pop()
    }

    /// Notes a worker that failed before its first reply; after [`START_FAILURES`] in a
    /// row the plant is given up.
    pub(crate) fn failed_start(&self, reason: &str) {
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
pub(crate) fn ended(process: &mut WorkerProcess, fault: &ReadFault) -> String {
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

pub(crate) fn shortened(line: &str) -> String {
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
            }) => format!("{d}; run in a worker process"),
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
        Ok(Box::new(crate::plant::WorkerPlant {
            shared: self.shared.clone(),
            worker: None,
            log: None,
        }))
    }
}
