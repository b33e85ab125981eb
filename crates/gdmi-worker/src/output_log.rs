//! What a worker prints on stdout and stderr, read by the thread that waits for its
//! replies: both streams are polled with the reply channel, and drained once more when a
//! reply has come, so everything the worker printed before it replied is that call's log.
//! The last [`LOG_TAIL`] bytes of the whole output are kept too, for the message of a
//! failed call or start.

use std::collections::VecDeque;
use std::io;
use std::os::fd::{AsRawFd, OwnedFd, RawFd};
use std::time::{Duration, Instant};

/// How much of a worker's output is kept, overall and per call.
pub const LOG_TAIL: usize = 4096;

/// A worker's stdout and stderr, read without blocking.
pub struct OutputLog {
    /// The streams still open.
    streams: Vec<OwnedFd>,
    /// The end of everything printed, in the order it was read.
    tail: VecDeque<u8>,
    /// What was printed since the last [`Self::take_call`]: its end, and how many bytes
    /// before that end were not kept.
    call: VecDeque<u8>,
    call_dropped: usize,
}

fn keep_end(buffer: &mut VecDeque<u8>, bytes: &[u8]) -> usize {
    buffer.extend(bytes);
    let excess = buffer.len().saturating_sub(LOG_TAIL);
    buffer.drain(..excess);
    excess
}

fn text(bytes: &VecDeque<u8>) -> String {
    let bytes: Vec<u8> = bytes.iter().copied().collect();
    String::from_utf8_lossy(&bytes).trim_end().to_string()
}

impl OutputLog {
    /// Reads `streams` from now on (they are made non-blocking).
    pub fn new(streams: Vec<OwnedFd>) -> io::Result<Self> {
        for s in &streams {
            let fd = s.as_raw_fd();
            // SAFETY: fcntl on a descriptor we own, adding O_NONBLOCK to its flags.
            let ok = unsafe {
                let flags = libc::fcntl(fd, libc::F_GETFL);
                flags >= 0 && libc::fcntl(fd, libc::F_SETFL, flags | libc::O_NONBLOCK) >= 0
            };
            if !ok {
                return Err(io::Error::last_os_error());
            }
        }
        Ok(OutputLog {
            streams,
            tail: VecDeque::new(),
            call: VecDeque::new(),
            call_dropped: 0,
        })
    }

    /// The open streams, to poll them.
    pub fn fds(&self) -> impl Iterator<Item = RawFd> + '_ {
        self.streams.iter().map(|s| s.as_raw_fd())
    }

    /// Reads whatever the streams hold now; a stream at its end (or failing) is closed.
    pub fn pump(&mut self) {
        let mut chunk = [0u8; 8192];
        let mut i = 0;
        while i < self.streams.len() {
            let fd = self.streams[i].as_raw_fd();
            let open = loop {
                // SAFETY: reads into a local buffer of the stated length.
                let n = unsafe { libc::read(fd, chunk.as_mut_ptr().cast(), chunk.len()) };
                match n {
                    0 => break false,
                    n if n < 0 => match io::Error::last_os_error().kind() {
                        io::ErrorKind::WouldBlock => break true,
                        io::ErrorKind::Interrupted => continue,
                        _ => break false,
                    },
                    n => {
                        let bytes = &chunk[..n as usize];
                        keep_end(&mut self.tail, bytes);
                        self.call_dropped += keep_end(&mut self.call, bytes);
                    }
                }
            };
            if open {
                i += 1;
            } else {
                self.streams.swap_remove(i);
            }
        }
    }

    /// What was printed since the last time this was asked (`None` when nothing was):
    /// read after a reply, the call's log.
    pub fn take_call(&mut self) -> Option<String> {
        self.pump();
        if self.call.is_empty() {
            return None;
        }
        let mut log = text(&self.call);
        if self.call_dropped > 0 {
            log.insert_str(
                0,
                &format!("[… {} earlier bytes not kept]\n", self.call_dropped),
            );
        }
        self.call.clear();
        self.call_dropped = 0;
        Some(log)
    }

    /// The end of everything printed, once both streams have closed or after `wait`.
    pub fn tail(&mut self, wait: Duration) -> String {
        let end = Instant::now() + wait;
        loop {
            self.pump();
            let now = Instant::now();
            if self.streams.is_empty() || now >= end {
                break;
            }
            let mut fds: Vec<libc::pollfd> = self
                .fds()
                .map(|fd| libc::pollfd {
                    fd,
                    events: libc::POLLIN,
                    revents: 0,
                })
                .collect();
            if poll(&mut fds, end - now).is_err() {
                break;
            }
        }
        text(&self.tail)
    }
}

/// Waits until one of `fds` is ready or `wait` has passed; the number ready (0 at the
/// time limit or when a signal came).
pub fn poll(fds: &mut [libc::pollfd], wait: Duration) -> io::Result<usize> {
    let timeout = libc::timespec {
        tv_sec: wait.as_secs().min(i32::MAX as u64) as libc::time_t,
        tv_nsec: wait.subsec_nanos() as libc::c_long,
    };
    // SAFETY: valid pollfds of the stated count and a valid timespec; no signal mask.
    let n = unsafe {
        libc::ppoll(
            fds.as_mut_ptr(),
            fds.len() as libc::nfds_t,
            &timeout,
            std::ptr::null(),
        )
    };
    if n < 0 {
        let e = io::Error::last_os_error();
        return if e.kind() == io::ErrorKind::Interrupted {
            Ok(0)
        } else {
            Err(e)
        };
    }
    Ok(n as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;
    use std::os::fd::FromRawFd;

    fn pipe() -> (OwnedFd, std::fs::File) {
        let mut fds = [0; 2];
        // SAFETY: pipe writes two descriptors, which we then own.
        assert_eq!(unsafe { libc::pipe(fds.as_mut_ptr()) }, 0);
        // SAFETY: both were just opened.
        unsafe {
            (
                OwnedFd::from_raw_fd(fds[0]),
                std::fs::File::from_raw_fd(fds[1]),
            )
        }
    }

    #[test]
    fn each_call_gets_what_was_printed_since_the_last_and_the_tail_keeps_all() {
        let (out, mut out_w) = pipe();
        let (err, mut err_w) = pipe();
        let mut log = OutputLog::new(vec![out, err]).unwrap();
        assert_eq!(log.take_call(), None);
        writeln!(out_w, "one on stdout").unwrap();
        writeln!(err_w, "one on stderr").unwrap();
        let first = log.take_call().unwrap();
        assert!(first.contains("one on stdout") && first.contains("one on stderr"));
        writeln!(out_w, "two").unwrap();
        assert_eq!(log.take_call().as_deref(), Some("two"));
        assert_eq!(log.take_call(), None);
        drop((out_w, err_w));
        let tail = log.tail(Duration::from_secs(5));
        assert!(
            tail.contains("one on stdout") && tail.ends_with("two"),
            "{tail}"
        );
        assert!(
            log.streams.is_empty(),
            "both streams were read to their end"
        );
    }

    #[test]
    fn a_long_call_log_keeps_its_end_and_says_how_much_is_gone() {
        let (out, mut out_w) = pipe();
        let mut log = OutputLog::new(vec![out]).unwrap();
        let line = "x".repeat(99) + "\n";
        for _ in 0..100 {
            out_w.write_all(line.as_bytes()).unwrap();
        }
        let got = log.take_call().unwrap();
        assert!(
            got.starts_with("[… 5904 earlier bytes not kept]\n"),
            "{}",
            &got[..60]
        );
        assert!(got.len() < LOG_TAIL + 100);
    }
}
