//! One worker process: spawned as the leader of its own process group with the request
//! and reply pipes on descriptors 3 and 4, its stdout and stderr kept as a log, its own
//! temporary folder; read with a deadline; killed with its whole group.

pub use crate::exit::describe_exit;
use crate::exit::exited_unreaped;
use crate::output_log::{self, OutputLog};
use crate::protocol::{self, MAX_LINE, REPLY_FD, REQUEST_FD};
use std::ffi::OsString;
use std::fs::File;
use std::io::{self, Write};
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd, RawFd};
use std::os::unix::process::CommandExt;
use std::path::PathBuf;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::{mpsc, Mutex};
use std::time::{Duration, Instant};

/// What to start.
#[derive(Debug, Clone)]
pub struct Launch {
    pub program: OsString,
    pub args: Vec<OsString>,
    pub cwd: Option<PathBuf>,
    pub env: Vec<(OsString, OsString)>,
}

/// Why reading a reply line gave none.
#[derive(Debug)]
pub enum ReadFault {
    /// Nothing within the time limit.
    Timeout,
    /// The worker closed its reply channel (it exited, most likely).
    Closed,
    /// A line longer than [`MAX_LINE`].
    TooLong,
    /// The process was asked to stop while waiting.
    Interrupted,
    Io(io::Error),
}

pub struct WorkerProcess {
    child: Child,
    requests: Option<File>,
    replies: OwnedFd,
    buffer: Vec<u8>,
    log: OutputLog,
    /// The worker's own temporary folder (its `TMPDIR`, `gdmi-worker-PID-*` of gdmi's
    /// process id), removed when it is gone; a folder whose owner was killed before it
    /// could remove it is swept by the next gdmi (gdmi-temp).
    _tmp: gdmi_temp::Dir,
    reaped: Option<ExitStatus>,
    /// When the last request was sent, and how long replies typically take (a moving
    /// average), for [`Self::read_reply`].
    sent: Option<Instant>,
    typical: Option<Duration>,
}

fn pipe() -> io::Result<(OwnedFd, OwnedFd)> {
    let mut fds = [0; 2];
    // SAFETY: pipe2 writes two descriptors into `fds`, which we then own.
    if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return Err(io::Error::last_os_error());
    }
    // SAFETY: both descriptors were just opened and are owned by nothing else.
    Ok(unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) })
}

/// Every worker is spawned from this one thread, which lives as long as the process:
/// a worker's parent-death signal (SIGKILL when gdmi dies without cleaning up) follows
/// the thread that spawned it, and rayon's or a scope's threads come and go.
fn spawn_from_launcher(command: Command) -> io::Result<Child> {
    type Job = (Command, mpsc::Sender<io::Result<Child>>);
    static LAUNCHER: Mutex<Option<mpsc::Sender<Job>>> = Mutex::new(None);
    let (tx, rx) = mpsc::channel();
    {
        let mut launcher = LAUNCHER.lock().unwrap_or_else(|e| e.into_inner());
        let sender = launcher.get_or_insert_with(|| {
            let (jobs, queue) = mpsc::channel::<Job>();
            std::thread::Builder::new()
                .name("gdmi-worker-launcher".into())
                .spawn(move || {
                    for (mut command, reply) in queue {
                        let _ = reply.send(command.spawn());
                    }
                })
                .expect("a thread starts");
            jobs
        });
        sender
            .send((command, tx))
            .map_err(|_| io::Error::other("the worker launcher is gone"))?;
    }
    rx.recv()
        .map_err(|_| io::Error::other("the worker launcher is gone"))?
}

impl WorkerProcess {
    pub fn spawn(launch: &Launch) -> io::Result<WorkerProcess> {
        let (request_read, request_write) = pipe()?;
        let (reply_read, reply_write) = pipe()?;
        let tmp = gdmi_temp::Dir::new("worker")?;
        let mut command = Command::new(&launch.program);
        command
            .args(&launch.args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .env(
                protocol::ENV_PROTOCOL,
                protocol::PROTOCOL_VERSION.to_string(),
            )
            .env(protocol::ENV_REQUESTS, REQUEST_FD.to_string())
            .env(protocol::ENV_REPLIES, REPLY_FD.to_string())
            .env("TMPDIR", tmp.path())
            .envs(launch.env.iter().map(|(k, v)| (k, v)))
            .process_group(0);
        if let Some(cwd) = &launch.cwd {
            command.current_dir(cwd);
        }
        let (r, w) = (request_read.as_raw_fd(), reply_write.as_raw_fd());
        let parent = std::process::id() as libc::pid_t;
        // SAFETY: only async-signal-safe calls between fork and exec.
        unsafe {
            command.pre_exec(move || {
                // Out of the way of 3 and 4 first, in case either pipe end is one of them.
                let r2 = libc::fcntl(r, libc::F_DUPFD_CLOEXEC, 10);
                let w2 = libc::fcntl(w, libc::F_DUPFD_CLOEXEC, 10);
                if r2 < 0
                    || w2 < 0
                    || libc::dup2(r2, REQUEST_FD) < 0
                    || libc::dup2(w2, REPLY_FD) < 0
                {
                    return Err(io::Error::last_os_error());
                }
                #[cfg(target_os = "linux")]
                {
                    libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                    // gdmi died before the signal was asked for: no one will read us.
                    if libc::getppid() != parent {
                        libc::_exit(1);
                    }
                }
                Ok(())
            });
        }
        let mut child = spawn_from_launcher(command)?;
        drop((request_read, reply_write));
        let out = child.stdout.take().map(OwnedFd::from);
        let err = child.stderr.take().map(OwnedFd::from);
        let log = match OutputLog::new([out, err].into_iter().flatten().collect()) {
            Ok(log) => log,
            Err(e) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(e);
            }
        };
        Ok(WorkerProcess {
            child,
            requests: Some(File::from(request_write)),
            replies: reply_read,
            buffer: Vec::new(),
            log,
            _tmp: tmp,
            reaped: None,
            sent: None,
            typical: None,
        })
    }

    /// Writes one request line. A worker that is gone shows as a broken pipe.
    pub fn send(&mut self, line: &str) -> io::Result<()> {
        self.sent = Some(Instant::now());
        match &mut self.requests {
            Some(f) => f.write_all(line.as_bytes()),
            None => Err(io::ErrorKind::BrokenPipe.into()),
        }
    }

    /// The reply to the request just sent (see [`Self::read_line`]). When `watch` (the
    /// machine has a core to spare), most of the typical reply time is slept and its
    /// end watched without sleeping, at most [`WATCH`] on either side: a thread that
    /// sleeps in `poll` until the reply comes is woken tens of microseconds late on a
    /// virtual machine.
    pub fn read_reply(
        &mut self,
        deadline: Option<Instant>,
        watch: bool,
    ) -> Result<String, ReadFault> {
        if let (true, Some(sent), Some(typical)) = (watch, self.sent, self.typical) {
            let fd = self.replies.as_raw_fd();
            let wake = sent + typical.saturating_sub(WATCH);
            let now = Instant::now();
            let ready = self.buffer.contains(&b'\n')
                || (now < wake && readable(fd, wake - now).map_err(ReadFault::Io)?);
            if !ready {
                let end = Instant::now() + 2 * WATCH;
                while Instant::now() < end
                    && !readable(fd, Duration::ZERO).map_err(ReadFault::Io)?
                {
                    std::hint::spin_loop();
                }
            }
        }
        let line = self.read_line(deadline)?;
        if let Some(sent) = self.sent {
            let took = sent.elapsed();
            self.typical = Some(self.typical.map_or(took, |t| (t * 4 + took) / 5));
        }
        Ok(line)
    }

    /// The next reply line, waiting until `deadline` at most (forever without one).
    pub fn read_line(&mut self, deadline: Option<Instant>) -> Result<String, ReadFault> {
        let mut scanned = 0;
        loop {
            if let Some(end) = self.buffer[scanned..].iter().position(|&b| b == b'\n') {
                let line: Vec<u8> = self.buffer.drain(..=scanned + end).collect();
                return Ok(String::from_utf8_lossy(&line[..line.len() - 1]).into_owned());
            }
            scanned = self.buffer.len();
            if scanned > MAX_LINE {
                return Err(ReadFault::TooLong);
            }
            // Wake at least every 100 ms to see whether the run was asked to stop.
            let slice = Duration::from_millis(100);
            let wait = match deadline {
                Some(d) => {
                    let now = Instant::now();
                    if now >= d {
                        return Err(ReadFault::Timeout);
                    }
                    (d - now).min(slice)
                }
                None => slice,
            };
            if gdmi_plant::status::interrupted() {
                return Err(ReadFault::Interrupted);
            }
            // The reply channel first, then the worker's stdout and stderr (its log).
            let mut fds = [libc::pollfd {
                fd: self.replies.as_raw_fd(),
                events: libc::POLLIN,
                revents: 0,
            }; 3];
            let mut n = 1;
            for fd in self.log.fds() {
                fds[n].fd = fd;
                n += 1;
            }
            output_log::poll(&mut fds[..n], wait).map_err(ReadFault::Io)?;
            if fds[1..n].iter().any(|p| p.revents != 0) {
                self.log.pump();
            }
            if fds[0].revents == 0 {
                // A child of the worker may hold the reply pipe open after the worker
                // itself died: the worker's end is the end of its replies.
                if self.peek_exit().is_some() {
                    return Err(ReadFault::Closed);
                }
                continue;
            }
            let mut chunk = [0u8; 8192];
            // SAFETY: reads into a local buffer of the stated length.
            let n = unsafe {
                libc::read(
                    self.replies.as_raw_fd(),
                    chunk.as_mut_ptr().cast(),
                    chunk.len(),
                )
            };
            match n {
                0 => return Err(ReadFault::Closed),
                n if n < 0 => {
                    let e = io::Error::last_os_error();
                    if e.kind() != io::ErrorKind::Interrupted {
                        return Err(ReadFault::Io(e));
                    }
                }
                n => self.buffer.extend_from_slice(&chunk[..n as usize]),
            }
        }
    }

    /// The worker's exit status if it has exited, without reaping it: until it is
    /// reaped its process group cannot be another's, so [`Self::kill`] stays safe.
    fn peek_exit(&self) -> Option<ExitStatus> {
        if let Some(s) = self.reaped {
            return Some(s);
        }
        exited_unreaped(self.child.id())
    }

    /// The exit status, if the worker has exited by itself within `wait`.
    pub fn exited_within(&mut self, wait: Duration) -> Option<ExitStatus> {
        let end = Instant::now() + wait;
        loop {
            if let Some(s) = self.peek_exit() {
                return Some(s);
            }
            if Instant::now() >= end {
                return None;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// Kills the worker's whole process group (once) and reaps the worker.
    pub fn kill(&mut self) {
        self.requests = None;
        if self.reaped.is_some() {
            return;
        }
        let pgid = self.child.id() as libc::pid_t;
        // SAFETY: a signal to the group the worker leads (it was started with
        // process_group(0)); it is not reaped yet, so the group is still its own.
        unsafe {
            libc::kill(-pgid, libc::SIGKILL);
        }
        self.reaped = self.child.wait().ok();
    }

    /// The end of what the worker printed, once its output has closed (or after
    /// `wait`), as text.
    pub fn log_tail(&mut self, wait: Duration) -> String {
        self.log.tail(wait)
    }

    /// What the worker printed since this was last asked (see [`OutputLog::take_call`]):
    /// right after a reply, that call's log.
    pub fn take_call_log(&mut self) -> Option<String> {
        self.log.take_call()
    }

    /// Whether the worker wrote more than was read (a second reply line).
    pub fn has_unread(&self) -> bool {
        !self.buffer.is_empty()
    }

    /// Closes the requests: a worker reads end-of-file and should exit.
    pub fn close_requests(&mut self) {
        self.requests = None;
    }

    /// Ends a healthy worker: closes its requests (it should exit at end-of-file),
    /// waits up to `grace`, then kills its group.
    pub fn shut_down(&mut self, grace: Duration) {
        self.requests = None;
        let _ = self.exited_within(grace);
        self.kill();
    }
}

impl Drop for WorkerProcess {
    fn drop(&mut self) {
        self.kill();
    }
}

/// How long the end of a typical reply time is watched without sleeping, either side.
const WATCH: Duration = Duration::from_micros(150);

/// Whether `fd` has data (or end-of-file) within `wait` (at once, with zero).
fn readable(fd: RawFd, wait: Duration) -> io::Result<bool> {
    let mut p = [libc::pollfd {
        fd,
        events: libc::POLLIN,
        revents: 0,
    }];
    Ok(output_log::poll(&mut p, wait)? > 0)
}
