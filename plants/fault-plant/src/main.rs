//! The tests' misbehaving plant: a worker of the plant protocol (docs/plant-protocol.md)
//! that is healthy by default and fails on request, in each of the ways the protocol's
//! faults table lists.
//!
//! Healthy, it has actions `u1`, `u2` and outcomes `y1 = u1 + 0.5 u2`,
//! `y2 = u2 - 0.25 u1`. `--fault MODE` makes it fail, at one event (`--on N`) or at every
//! event from one on (`--from N`, the default `--from 1`):
//!
//! - call faults (an event is an `execute` request): `segfault` (a real SIGSEGV),
//!   `abort`, `exit0` (exit 0 without a reply), `hang` (no reply, ever), `garbage` (a
//!   reply line that is not JSON), `wrong-length` (three outcome components), `nan`
//!   (`null` as `y1`), `error` (an `error` reply), `wrong-id` (the reply's id is 1000 off);
//! - start faults (an event is a process start): `die-at-start` (exit 3 before the hello),
//!   `hang-at-start` (no hello, ever), `slow-start` (the hello after `--delay` seconds,
//!   default 2), `bad-hello` (a hello with the outcome `y1` only).
//!
//! `--count FILE` counts events over every process that shares FILE (one byte appended
//! per event), so "the 5th call of the run" survives the worker's replacement.
//! `--noise` prints lines on stdout and stderr before each reply (one of them looks like
//! a reply); `--log-line TEXT` is printed on stderr just before a call fault; `--busy US`
//! makes each call compute for that long (a busy loop), as a real plant does.

use serde_json::{json, Value};
use std::fs::{File, OpenOptions};
use std::io::{self, BufRead, BufReader, Seek, Write};
use std::os::unix::io::FromRawFd;
use std::path::PathBuf;
use std::time::Duration;

const CALL_FAULTS: &str = "segfault abort exit0 hang garbage wrong-length nan error wrong-id";
const START_FAULTS: &str = "die-at-start hang-at-start slow-start bad-hello";
const USAGE: &str = "usage: gdmi-fault-plant [--fault MODE] [--on N | --from N] [--count FILE] \
                     [--noise] [--log-line TEXT] [--delay SECONDS] [--busy MICROSECONDS]";

fn is_one_of(mode: &str, modes: &str) -> bool {
    modes.split(' ').any(|m| m == mode)
}

/// The command line.
#[derive(Debug, PartialEq)]
struct Options {
    mode: String,
    /// The first event that fails, and whether it is the only one (`--on`).
    first: u64,
    only: bool,
    count: Option<PathBuf>,
    noise: bool,
    log_line: Option<String>,
    delay: f64,
    /// Time each call computes (a busy loop), as a real plant would [µs].
    busy: u64,
}

impl Options {
    fn parse(args: impl IntoIterator<Item = String>) -> Result<Options, String> {
        let mut o = Options {
            mode: "none".into(),
            first: 1,
            only: false,
            count: None,
            noise: false,
            log_line: None,
            delay: 2.0,
            busy: 0,
        };
        let mut args = args.into_iter();
        while let Some(flag) = args.next() {
            let mut value = || args.next().ok_or(format!("{flag} needs a value"));
            match flag.as_str() {
                "--fault" => {
                    o.mode = value()?;
                    let m = o.mode.as_str();
                    if m != "none" && !is_one_of(m, CALL_FAULTS) && !is_one_of(m, START_FAULTS) {
                        return Err(format!(
                            "unknown fault `{m}`; one of none {CALL_FAULTS} {START_FAULTS}"
                        ));
                    }
                }
                "--on" | "--from" => {
                    let v = value()?;
                    o.first = v.parse().ok().filter(|&n| n >= 1).ok_or(format!(
                        "{flag} takes an event number of at least 1, found `{v}`"
                    ))?;
                    o.only = flag == "--on";
                }
                "--count" => o.count = Some(value()?.into()),
                "--noise" => o.noise = true,
                "--log-line" => o.log_line = Some(value()?),
                "--delay" => {
                    let v = value()?;
                    o.delay = v
                        .parse()
                        .ok()
                        .filter(|d: &f64| d.is_finite() && *d >= 0.0)
                        .ok_or(format!("--delay takes a number of seconds, found `{v}`"))?;
                }
                "--busy" => {
                    let v = value()?;
                    o.busy = v
                        .parse()
                        .map_err(|_| format!("--busy takes microseconds, found `{v}`"))?;
                }
                _ => return Err(format!("unknown argument `{flag}`")),
            }
        }
        Ok(o)
    }

    /// Whether the fault (if any) happens at event `n`.
    fn fires(&self, n: u64) -> bool {
        n == self.first || (n > self.first && !self.only)
    }
}

/// Numbers events from 1: within the process, or over every process sharing a file.
struct Counter {
    file: Option<File>,
    seen: u64,
}

impl Counter {
    fn new(path: Option<&PathBuf>) -> io::Result<Counter> {
        let file = match path {
            Some(p) => Some(OpenOptions::new().create(true).append(true).open(p)?),
            None => None,
        };
        Ok(Counter { file, seen: 0 })
    }

    /// Counts one event and returns its number.
    fn next(&mut self) -> io::Result<u64> {
        self.seen = match &mut self.file {
            // An O_APPEND write moves this handle's offset to the end of its own byte in
            // the same step: the offset is the event's number even when other processes
            // append at the same time.
            Some(f) => {
                f.write_all(b".")?;
                f.stream_position()?
            }
            None => self.seen + 1,
        };
        Ok(self.seen)
    }
}

fn die(message: &str, code: i32) -> ! {
    eprintln!("gdmi-fault-plant: {message}");
    std::process::exit(code)
}

fn hang() -> ! {
    loop {
        std::thread::sleep(Duration::from_secs(3600));
    }
}

fn channel(var: &str, default: i32) -> File {
    let fd = std::env::var(var).ok().and_then(|v| v.parse().ok());
    // SAFETY: the protocol gives the worker this descriptor; nothing else owns it.
    unsafe { File::from_raw_fd(fd.unwrap_or(default)) }
}

fn write_line(out: &mut File, line: &str) {
    if let Err(e) = out.write_all(line.as_bytes()).and_then(|()| out.flush()) {
        die(&format!("cannot write on the reply channel: {e}"), 1);
    }
}

fn send(out: &mut File, message: Value) {
    write_line(out, &format!("{message}\n"));
}

/// The healthy plant's outcome, or why the request is not one.
fn outcome(request: &Value) -> Result<[f64; 2], String> {
    let action = request["execute"].as_array();
    match action.map(|a| a.iter().map(Value::as_f64).collect::<Option<Vec<f64>>>()) {
        Some(Some(u)) if u.len() == 2 => Ok([u[0] + 0.5 * u[1], u[1] - 0.25 * u[0]]),
        _ => Err(format!(
            "expected `execute` with 2 numbers (u1, u2), found {}",
            request["execute"]
        )),
    }
}

fn main() {
    let options = Options::parse(std::env::args().skip(1))
        .unwrap_or_else(|e| die(&format!("{e}\n{USAGE}"), 2));
    let mut counter = Counter::new(options.count.as_ref())
        .unwrap_or_else(|e| die(&format!("cannot open the count file: {e}"), 2));
    let mut event = || {
        counter
            .next()
            .unwrap_or_else(|e| die(&format!("cannot count an event: {e}"), 1))
    };
    let mode = options.mode.as_str();
    let requests = BufReader::new(channel("GDMI_PLANT_REQUESTS", 3));
    let mut replies = channel("GDMI_PLANT_REPLIES", 4);

    let mut outcomes = vec!["y1", "y2"];
    if is_one_of(mode, START_FAULTS) && options.fires(event()) {
        match mode {
            "die-at-start" => {
                eprintln!("cannot start: injected");
                std::process::exit(3);
            }
            "hang-at-start" => hang(),
            "slow-start" => std::thread::sleep(Duration::from_secs_f64(options.delay)),
            _ => outcomes.truncate(1), // bad-hello
        }
    }
    let hello = json!({
        "protocol": 1,
        "name": "fault plant",
        "actions": ["u1", "u2"],
        "outcomes": outcomes,
        "fingerprint": "gdmi-fault-plant y1=u1+0.5*u2 y2=u2-0.25*u1",
    });
    send(&mut replies, hello);

    for line in requests.lines() {
        let line = line.unwrap_or_else(|e| die(&format!("cannot read a request: {e}"), 1));
        if line.trim().is_empty() {
            continue;
        }
        let request: Value = serde_json::from_str(&line).unwrap_or(Value::Null);
        let id = request["id"].clone();
        let y = outcome(&request);
        let start = std::time::Instant::now();
        while start.elapsed() < Duration::from_micros(options.busy) {
            std::hint::spin_loop();
        }
        if options.noise {
            println!("fault-plant noise on stdout before reply {id}");
            println!(r#"{{"id": 1, "outcome": [0, 0]}}"#);
            eprintln!("fault-plant noise on stderr before reply {id}");
            eprintln!("warning: this line is only noise");
        }
        let fault = is_one_of(mode, CALL_FAULTS).then(&mut event);
        let Some(n) = fault.filter(|&n| options.fires(n)) else {
            let reply = match y {
                Ok(y) => json!({"id": id, "outcome": y}),
                Err(e) => json!({"id": id, "error": e}),
            };
            send(&mut replies, reply);
            continue;
        };
        match &options.log_line {
            Some(text) => eprintln!("{text}"),
            None => eprintln!("fault-plant: injecting {mode} at event {n}"),
        }
        let [y1, y2] = y.unwrap_or([0.0, 0.0]);
        match mode {
            // SAFETY: none, on purpose: the crash is the point.
            "segfault" => unsafe { std::ptr::write_volatile(std::ptr::null_mut::<u8>(), 1) },
            "abort" => std::process::abort(),
            "exit0" => std::process::exit(0),
            "hang" => hang(),
            "garbage" => write_line(&mut replies, "this is not json\n"),
            "wrong-length" => send(&mut replies, json!({"id": id, "outcome": [y1, y2, 0.0]})),
            "nan" => send(&mut replies, json!({"id": id, "outcome": [null, y2]})),
            "error" => send(&mut replies, json!({"id": id, "error": "injected error"})),
            "wrong-id" => {
                let wrong = id.as_i64().map_or(json!(1000), |i| json!(i + 1000));
                send(&mut replies, json!({"id": wrong, "outcome": [y1, y2]}));
            }
            _ => unreachable!("{mode} is not a call fault"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Options, String> {
        Options::parse(args.iter().map(|a| a.to_string()))
    }

    #[test]
    fn arguments() {
        let o = parse(&[]).unwrap();
        assert_eq!(
            (o.mode.as_str(), o.first, o.only, o.delay),
            ("none", 1, false, 2.0)
        );
        let o = parse(&["--fault", "abort", "--on", "3", "--count", "c", "--noise"]).unwrap();
        assert_eq!(
            (o.mode.as_str(), o.first, o.only, o.noise),
            ("abort", 3, true, true)
        );
        assert_eq!(o.count, Some(PathBuf::from("c")));
        assert_eq!((o.fires(2), o.fires(3), o.fires(4)), (false, true, false));
        let o = parse(&["--fault", "hang", "--from", "2", "--log-line", "x"]).unwrap();
        assert_eq!((o.fires(1), o.fires(2), o.fires(9)), (false, true, true));
        assert_eq!(o.log_line.as_deref(), Some("x"));
        assert_eq!(
            parse(&["--fault", "slow-start", "--delay", "0.5"])
                .unwrap()
                .delay,
            0.5
        );
        for bad in [
            &["--bogus"][..],
            &["--fault", "melt"],
            &["--on", "0"],
            &["--from"],
        ] {
            assert!(parse(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn events_are_counted_across_processes_sharing_a_file() {
        let path = std::env::temp_dir().join(format!("fault-plant-count-{}", std::process::id()));
        let _ = std::fs::remove_file(&path);
        let (mut a, mut b) = (
            Counter::new(Some(&path)).unwrap(),
            Counter::new(Some(&path)).unwrap(),
        );
        let numbers = [a.next(), b.next(), b.next(), a.next()].map(Result::unwrap);
        std::fs::remove_file(&path).unwrap();
        assert_eq!(numbers, [1, 2, 3, 4]);
        let mut local = Counter::new(None).unwrap();
        assert_eq!([local.next().unwrap(), local.next().unwrap()], [1, 2]);
    }

    #[test]
    fn healthy_outcome() {
        assert_eq!(
            outcome(&json!({"id": 1, "execute": [0.5, 0.2]})),
            Ok([0.5 + 0.5 * 0.2, 0.2 - 0.25 * 0.5])
        );
        assert!(outcome(&json!({"id": 1, "execute": [0.5]})).is_err());
        assert!(outcome(&json!({"id": 1, "execute": [0.5, "x"]})).is_err());
    }
}
