//! What a worker prints on stdout and stderr: read by a thread per stream as it comes,
//! the last [`LOG_TAIL`] bytes kept (in the order they arrived) for the message of a
//! failed call.

use std::collections::VecDeque;
use std::io::{self, Read};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// How much of a worker's output is kept.
pub const LOG_TAIL: usize = 4096;

#[derive(Default)]
struct Log {
    tail: VecDeque<u8>,
    /// Streams still open.
    open: usize,
}

/// The kept end of a worker's output, shared with the threads that read it.
#[derive(Default, Clone)]
pub struct OutputLog(Arc<(Mutex<Log>, Condvar)>);

impl OutputLog {
    /// Starts a reader thread for each stream.
    pub fn keep(&self, streams: Vec<Box<dyn Read + Send>>) -> io::Result<()> {
        self.0 .0.lock().unwrap_or_else(|e| e.into_inner()).open = streams.len();
        for stream in streams {
            let log = self.clone();
            std::thread::Builder::new()
                .name("gdmi-worker-log".into())
                .spawn(move || log.read(stream))?;
        }
        Ok(())
    }

    fn read(&self, mut stream: Box<dyn Read + Send>) {
        let mut chunk = [0u8; 4096];
        loop {
            match stream.read(&mut chunk) {
                Ok(0) | Err(_) => break,
                Ok(n) => {
                    let mut l = self.0 .0.lock().unwrap_or_else(|e| e.into_inner());
                    l.tail.extend(&chunk[..n]);
                    let excess = l.tail.len().saturating_sub(LOG_TAIL);
                    l.tail.drain(..excess);
                }
            }
        }
        let mut l = self.0 .0.lock().unwrap_or_else(|e| e.into_inner());
        l.open -= 1;
        self.0 .1.notify_all();
    }

    /// The kept text, once every stream has closed or after `wait`.
    pub fn tail(&self, wait: Duration) -> String {
        let (lock, closed) = &*self.0;
        let guard = lock.lock().unwrap_or_else(|e| e.into_inner());
        let (log, _) = closed
            .wait_timeout_while(guard, wait, |l| l.open > 0)
            .unwrap_or_else(|e| e.into_inner());
        let bytes: Vec<u8> = log.tail.iter().copied().collect();
        String::from_utf8_lossy(&bytes).trim_end().to_string()
    }
}
