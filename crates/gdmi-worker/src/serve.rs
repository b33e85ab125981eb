//! The worker's side of the protocol, for a plant that lives in Rust: the FMU host
//! `gdmi worker` serves the spec's own plant with it.

use crate::protocol::{self, Hello, Reply, Request, REPLY_FD, REQUEST_FD};
use gdmi_plant::{Plant, PlantError};
use std::fs::File;
use std::io::{self, BufRead, BufReader, Write};
use std::os::fd::FromRawFd;

/// Says `hello`, then answers every request with `plant` until the requests end.
///
/// The descriptors are the protocol's (3 and 4, or what `GDMI_PLANT_REQUESTS` and
/// `GDMI_PLANT_REPLIES` name); they are taken over by this call.
pub fn serve(hello: &Hello, plant: &mut dyn Plant) -> io::Result<()> {
    let fd = |var: &str, default: i32| -> io::Result<i32> {
        match std::env::var(var) {
            Ok(v) => v
                .parse()
                .map_err(|_| io::Error::other(format!("{var}={v:?} is not a descriptor"))),
            Err(_) => Ok(default),
        }
    };
    let (input, output) = (
        fd(protocol::ENV_REQUESTS, REQUEST_FD)?,
        fd(protocol::ENV_REPLIES, REPLY_FD)?,
    );
    for d in [input, output] {
        // SAFETY: F_GETFD only asks whether the descriptor is open.
        if unsafe { libc::fcntl(d, libc::F_GETFD) } < 0 {
            return Err(io::Error::other(format!(
                "descriptor {d} is not open: `gdmi worker` is started by gdmi itself, which gives it the protocol's descriptors (docs/plant-protocol.md)"
            )));
        }
    }
    // SAFETY: the descriptors are open (checked above) and this call owns them from here.
    let (requests, mut replies) = unsafe { (File::from_raw_fd(input), File::from_raw_fd(output)) };
    write_line(&mut replies, hello)?;
    let mut outcome = vec![0.0; plant.outcome_dim()];
    for line in BufReader::new(requests).lines() {
        let line = line?;
        let request: Request = match protocol::parse(&line) {
            Ok(r) => r,
            Err(e) => {
                return Err(io::Error::other(format!("not a request ({e}): {line:?}")));
            }
        };
        let action: Vec<f64> = request
            .execute
            .iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect();
        let reply = if action.len() != plant.action_dim() {
            Reply {
                id: request.id,
                outcome: None,
                error: Some(format!(
                    "the plant takes {} actions, the request has {}",
                    plant.action_dim(),
                    action.len()
                )),
                timeout: None,
            }
        } else {
            match plant.execute(&action, &mut outcome) {
                // A non-finite outcome travels as it is ("Infinity", "NaN"): gdmi's
                // own check says so, in the words it uses in process.
                Ok(()) | Err(PlantError::NonFinite { .. }) => Reply {
                    id: request.id,
                    outcome: Some(outcome.iter().map(|&v| protocol::Value::of(v)).collect()),
                    error: None,
                    timeout: None,
                },
                Err(e) => Reply {
                    id: request.id,
                    outcome: None,
                    timeout: match e {
                        PlantError::Timeout { seconds } => Some(seconds),
                        _ => None,
                    },
                    error: Some(match e {
                        PlantError::Failed(m) => m,
                        other => other.to_string(),
                    }),
                },
            }
        };
        // What the plant logged (an FMU's messages) is the call's log on gdmi's side.
        if let Some(log) = plant.take_log() {
            eprintln!("{log}");
        }
        write_line(&mut replies, &reply)?;
    }
    Ok(())
}

/// One message as one line.
fn write_line(out: &mut File, message: &impl serde::Serialize) -> io::Result<()> {
    let mut line = serde_json::to_string(message).expect("messages serialise");
    line.push('\n');
    out.write_all(line.as_bytes())
}
