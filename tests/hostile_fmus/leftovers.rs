//! Workers link to the one unpacked fmu and a crash leaves nothing.

use super::*;

#[test]
fn workers_link_to_the_one_unpacked_fmu_and_a_crash_leaves_nothing() {
    let sb = Sandbox::new();
    let fmu = sb.copy(&quirky().clean, "decay.fmu");
    let spec = decay_spec(&sb, &fmu);
    // The first rollout hangs (1 s, then its worker is killed), the fifth segfaults.
    let mut c = sb.gdmi(&["evaluate", "--jobs", "2", "--format", "json", s(&spec)]);
    c.env("GDMI_QUIRKY_FAULT_COUNT", sb.path("rollouts"))
        .env("GDMI_QUIRKY_FAULT", "hang")
        .env("GDMI_QUIRKY_FAULT_ON", "1");
    let child = c.spawn().unwrap();
    let mut seen = (0, 0);
    wait_for("a worker that links to the unpacked FMU", || {
        let now = unpacks(&sb);
        seen = (seen.0.max(now.0), seen.1.max(now.1));
        now.1 >= 1
    });
    // From now on no worker can unpack the archive: every one that starts links.
    std::fs::write(&fmu, "not an archive any more").unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(seen.0, 1, "gdmi unpacked the FMU once, {seen:?}");
    let err = text(&out.stderr);
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}: {err}"));
    let failed: Vec<&serde_json::Value> = v["results"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["status"] == "plant_failed")
        .collect();
    assert_eq!(
        failed.len(),
        1,
        "only the hung rollout failed: {failed:?}\n{err}"
    );
    assert!(
        failed[0]["message"]
            .as_str()
            .unwrap()
            .contains("no reply within 1 s"),
        "{failed:?}"
    );
    let left = sb.left();
    assert!(left.is_empty(), "left in TMPDIR: {left:?}");
    assert!(processes_with(s(&spec)).is_empty());
}

#[test]
fn a_segfault_in_a_worker_or_in_fmu_simulate_leaves_no_unpacked_fmu() {
    let sb = Sandbox::new();
    let fmu = sb.copy(&quirky().clean, "decay.fmu");
    let spec = decay_spec(&sb, &fmu);
    let mut c = sb.gdmi(&["evaluate", "--jobs", "2", "--format", "json", s(&spec)]);
    c.env("GDMI_QUIRKY_FAULT_COUNT", sb.path("rollouts"))
        .env("GDMI_QUIRKY_FAULT", "segfault")
        .env("GDMI_QUIRKY_FAULT_ON", "5");
    let out = finish(c);
    assert_eq!(out.status.code(), Some(3), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("SIGSEGV"));
    let left = sb.left();
    assert!(left.is_empty(), "left in TMPDIR: {left:?}");
    let mut c = sb.gdmi(&["fmu", "simulate", s(&fmu)]);
    c.env("GDMI_QUIRKY_FAULT", "segfault");
    let out = finish(c);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("SIGSEGV"),
        "{}",
        text(&out.stderr)
    );
    let left = sb.left();
    assert!(left.is_empty(), "left in TMPDIR: {left:?}");
}

/// `fmu simulate` of the quirky FMU at `fmu`, hanging in its first step, started; back
/// once its child links to the FMU its parent unpacked.
fn hanging_simulate(sb: &Sandbox, fmu: &Path) -> std::process::Child {
    let mut c = sb.gdmi(&["fmu", "simulate", s(fmu)]);
    c.env("GDMI_QUIRKY_FAULT", "hang");
    let child = c.spawn().unwrap();
    wait_for("the child of fmu simulate", || unpacks(sb) == (1, 1));
    child
}

#[test]
fn a_killed_run_leaves_folders_that_the_next_run_sweeps_and_a_live_one_keeps_its_own() {
    let sb = Sandbox::new();
    let fmu = sb.copy(&quirky().clean, "decay.fmu");
    let mut live = hanging_simulate(&sb, &fmu);
    // Another run sweeps nothing of a live one.
    let info = finish(sb.gdmi(&["fmu", "info", s(&tank())]));
    assert_eq!(info.status.code(), Some(0));
    assert_eq!(unpacks(&sb), (1, 1), "the live run's folders are kept");
    // Killed outright: gdmi cannot clean up, and its child dies with it.
    // SAFETY: a signal to our own child.
    unsafe { libc::kill(live.id() as libc::pid_t, libc::SIGKILL) };
    live.wait().unwrap();
    wait_for("the child to die with its parent", || {
        processes_with(s(&fmu)).is_empty()
    });
    let left = sb.left();
    assert!(
        left.iter().any(|p| p
            .file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("gdmi-simulate-")),
        "a SIGKILL leaves its folders: {left:?}"
    );
    let info = finish(sb.gdmi(&["fmu", "info", s(&tank())]));
    assert_eq!(info.status.code(), Some(0));
    let left = sb.left();
    assert!(left.is_empty(), "the next run swept: {left:?}");
    // A folder of another naming, or of a live process, is never touched.
    let other = sb.tmp.join("gdmi-fmuAbC123");
    let ours_alive = sb
        .tmp
        .join(format!("gdmi-fmu-{}-AbC123", std::process::id()));
    for d in [&other, &ours_alive] {
        std::fs::create_dir(d).unwrap();
    }
    let info = finish(sb.gdmi(&["fmu", "info", s(&tank())]));
    assert_eq!(info.status.code(), Some(0));
    assert!(other.is_dir() && ours_alive.is_dir());
}

#[test]
fn stopping_fmu_simulate_removes_its_folders() {
    let sb = Sandbox::new();
    let fmu = sb.copy(&quirky().clean, "decay.fmu");
    let live = hanging_simulate(&sb, &fmu);
    // SAFETY: a signal to our own child.
    unsafe { libc::kill(live.id() as libc::pid_t, libc::SIGTERM) };
    let out = live.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", text(&out.stderr));
    let left = sb.left();
    assert!(left.is_empty(), "left in TMPDIR: {left:?}");
    assert!(processes_with(s(&fmu)).is_empty());
}

/// The id of a process that has exited and been reaped.
fn dead_pid() -> u32 {
    let mut child = Command::new("true").spawn().unwrap();
    let pid = child.id();
    child.wait().unwrap();
    pid
}

#[test]
fn a_stale_temporary_output_is_swept_and_a_live_ones_kept() {
    let sb = Sandbox::new();
    let out = sb.path("out.csv");
    let mut sleeper = Command::new("sleep").arg("60").spawn().unwrap();
    let stale = sb.path(&format!(".out.csv.{}.tmp", dead_pid()));
    let live = sb.path(&format!(".out.csv.{}.tmp", sleeper.id()));
    let other = sb.path(&format!(".other.csv.{}.tmp", dead_pid()));
    for p in [&stale, &live, &other] {
        std::fs::write(p, "half a file").unwrap();
    }
    let run = finish(sb.gdmi(&["fmu", "simulate", s(&tank()), "--output", s(&out)]));
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    assert!(std::fs::read_to_string(&out)
        .unwrap()
        .starts_with("\"time\""));
    assert!(!stale.exists(), "the dead run's temporary file is swept");
    assert!(live.exists(), "a live process's is kept");
    assert!(other.exists(), "another target's is kept");
    sleeper.kill().unwrap();
    sleeper.wait().unwrap();
}
