//! `gdmi fmu simulate` without `--in-process`: the run in a child process, so that a
//! crash, an abort, an `exit` or a hang inside the FMU is reported and not gdmi's end.

use crate::cli::FmuSimulateArgs;
use crate::output::{emit, write_atomic};
use std::process::ExitCode;

/// `gdmi fmu simulate` again, `--in-process`, in a child process of its own group and
/// with a temporary folder of its own: the CSV it writes when its run finished is passed
/// on; a crash, an abort, an `exit` inside the FMU or a run past `--timeout` is reported
/// (exit 1), the child's group killed and its folder removed.
///
/// The child links to the folder `fmu` is unpacked in rather than unpacking it again.
pub fn simulate(args: &FmuSimulateArgs, fmu: &gdmi_fmu::Fmu) -> anyhow::Result<ExitCode> {
    use std::os::unix::process::CommandExt;
    let tmp = gdmi_temp::Dir::new("simulate")?;
    let result = tmp.path().join("result.csv");
    let child_tmp = tmp.path().join("tmp");
    std::fs::create_dir(&child_tmp)?;
    let mut command = std::process::Command::new(std::env::current_exe()?);
    command
        .args(std::env::args_os().skip(1))
        .arg("--in-process")
        .arg("--result-file")
        .arg(&result)
        .env("TMPDIR", &child_tmp)
        .envs(fmu.shared_env())
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .process_group(0);
    #[cfg(target_os = "linux")]
    {
        let parent = std::process::id() as libc::pid_t;
        // SAFETY: only async-signal-safe calls between fork and exec.
        unsafe {
            command.pre_exec(move || {
                // Killed with gdmi, however gdmi ends (a SIGKILL too); if gdmi is
                // already gone, no one waits for this run.
                libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                if libc::getppid() != parent {
                    libc::_exit(1);
                }
                Ok(())
            });
        }
    }
    let mut child = command.spawn()?;
    let deadline = args
        .timeout
        .and_then(|t| std::time::Instant::now().checked_add(std::time::Duration::from_secs_f64(t)));
    let group = -(child.id() as libc::pid_t);
    let status = loop {
        // Peek without reaping, so that the group stays the child's until it is killed.
        let exited = gdmi_worker::exited_unreaped(child.id()).is_some();
        let stop = gdmi_core::status::interrupted()
            || deadline.is_some_and(|d| std::time::Instant::now() >= d);
        if exited || stop {
            // Whatever the child left in its group (an FMU's own helpers) goes with it.
            // SAFETY: the group of our child, not yet reaped.
            unsafe { libc::kill(group, libc::SIGKILL) };
            let status = child.wait()?;
            if exited {
                break status;
            }
            if gdmi_core::status::interrupted() {
                return Ok(ExitCode::from(130));
            }
            eprintln!(
                "error: the simulation of {} did not finish within {} s (--timeout); it was stopped",
                args.fmu.display(),
                args.timeout.unwrap_or_default()
            );
            return Ok(ExitCode::from(1));
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    match status.code() {
        Some(0) => match std::fs::read(&result) {
            Ok(csv) => {
                match &args.output {
                    Some(path) => write_atomic(path, &csv)?,
                    None => emit(&String::from_utf8_lossy(&csv))?,
                }
                Ok(ExitCode::SUCCESS)
            }
            Err(_) => {
                eprintln!(
                    "error: the simulation of {} failed: the process that ran the FMU exited with status 0 before the run finished (the FMU ended the process)",
                    args.fmu.display()
                );
                Ok(ExitCode::from(1))
            }
        },
        // The child said what went wrong itself (exit 1 or 2).
        Some(code @ (1 | 2)) => Ok(ExitCode::from(code as u8)),
        _ => {
            eprintln!(
                "error: the simulation of {} failed: the process that ran the FMU {}",
                args.fmu.display(),
                gdmi_worker::describe_exit(status)
            );
            Ok(ExitCode::from(1))
        }
    }
}
