//! Workers written in Python (the protocol's own example language): a healthy one is
//! bit-exact and persistent; every kind of fault is a failed call, and the next call
//! has a new worker.

use gdmi_plant::{Plant, PlantError, PlantFactory};
use gdmi_worker::{WorkerFactory, WorkerSpec};
use std::time::Duration;

/// A worker in Python: `body` runs for each request with `x` (the action) and `n` (the
/// call number of this process) and sets `y`.
const PRELUDE: &str = r#"
import json, os, sys, time, signal
req = os.fdopen(int(os.environ["GDMI_PLANT_REQUESTS"]), "r")
rep = os.fdopen(int(os.environ["GDMI_PLANT_REPLIES"]), "w")
def send(m):
    rep.write(json.dumps(m) + "\n"); rep.flush()
START
send({"protocol": 1, "name": "square", "actions": ["x"], "outcomes": ["y", "pid"], "fingerprint": "sq"})
n = 0
for line in req:
    r = json.loads(line); n += 1
    x = r["execute"][0]
    y = [x * x, os.getpid()]
BODY
    send({"id": r["id"], "outcome": y})
"#;

fn worker(start: &str, body: &str, timeout: Option<f64>) -> WorkerFactory {
    worker_with(start, body, timeout, vec![])
}

fn worker_with(
    start: &str,
    body: &str,
    timeout: Option<f64>,
    env: Vec<(std::ffi::OsString, std::ffi::OsString)>,
) -> WorkerFactory {
    let script = PRELUDE.replace("START", start).replace("BODY", body);
    WorkerFactory::new(WorkerSpec {
        program: "python3".into(),
        args: vec!["-c".into(), script.into()],
        cwd: None,
        env,
        actions: vec!["x".into()],
        outcomes: vec!["y".into(), "pid".into()],
        fingerprint: None,
        timeout: timeout.map(Duration::from_secs_f64),
        grace: Duration::ZERO,
        startup_timeout: Duration::from_secs(10),
        label: "python square".into(),
    })
}

fn call(p: &mut dyn Plant, x: f64) -> Result<[f64; 2], PlantError> {
    let mut y = [0.0; 2];
    p.execute(&[x], &mut y).map(|()| y)
}

fn failed(r: Result<[f64; 2], PlantError>) -> String {
    match r {
        Err(PlantError::Failed(m)) => m,
        other => panic!("expected a failed call, got {other:?}"),
    }
}

#[test]
fn a_healthy_worker_answers_bit_for_bit_and_stays() {
    let f = worker("", "", None);
    let mut p = f.build().unwrap();
    let x = 0.1 + 0.2;
    let a = call(p.as_mut(), x).unwrap();
    assert_eq!(a[0].to_bits(), (x * x).to_bits());
    let b = call(p.as_mut(), 3.0).unwrap();
    assert_eq!(b[0], 9.0);
    assert_eq!(a[1], b[1], "one worker serves the job's calls");
    drop(p);
    // The worker went back to the factory: the next job's plant takes it over.
    let mut q = f.build().unwrap();
    assert_eq!(call(q.as_mut(), 2.0).unwrap()[1], a[1]);
    assert_eq!(f.workers_started(), 1);
    assert_eq!(f.fingerprint(), "python square: sq");
}

#[test]
fn a_segfault_is_a_failed_call_and_the_next_call_has_a_new_worker() {
    let f = worker("", "    if n == 2:\n        print('about to crash', file=sys.stderr, flush=True); os.kill(os.getpid(), signal.SIGSEGV)", None);
    let mut p = f.build().unwrap();
    let first = call(p.as_mut(), 1.0).unwrap();
    let m = failed(call(p.as_mut(), 2.0));
    assert!(m.contains("killed by signal 11 (SIGSEGV"), "{m}");
    assert!(
        m.contains("about to crash"),
        "the tail of stderr is kept: {m}"
    );
    let again = call(p.as_mut(), 2.0).unwrap();
    assert_eq!(again[0], 4.0);
    assert_ne!(again[1], first[1], "a new worker");
    assert_eq!(f.workers_started(), 2);
}

#[test]
fn an_exit_without_reply_says_its_status() {
    let f = worker("", "    sys.exit(0)", None);
    let mut p = f.build().unwrap();
    let m = failed(call(p.as_mut(), 1.0));
    assert!(m.contains("exited with status 0"), "{m}");
}

#[test]
fn a_hang_is_cut_at_the_timeout_and_its_process_group_killed() {
    // The worker starts a child that would outlive it; the whole group goes.
    let dir = tempfile::tempdir().unwrap();
    let kid_file = dir.path().join("kid");
    let f = worker_with(
        "import subprocess\nkid = subprocess.Popen(['sleep', '300'])\nopen(os.environ['KID'], 'w').write(str(kid.pid))",
        "    if x > 1:\n        time.sleep(300)",
        Some(0.5),
        vec![("KID".into(), kid_file.clone().into())],
    );
    let mut p = f.build().unwrap();
    call(p.as_mut(), 1.0).unwrap();
    let t = std::time::Instant::now();
    let m = failed(call(p.as_mut(), 2.0));
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
    assert!(m.contains("no reply within 0.5 s"), "{m}");
    let kid = std::fs::read_to_string(&kid_file).unwrap();
    let alive =
        || std::fs::read_to_string(format!("/proc/{kid}/stat")).is_ok_and(|s| !s.contains(") Z "));
    let t = std::time::Instant::now();
    while alive() && t.elapsed() < Duration::from_secs(5) {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(!alive(), "the worker's child {kid} outlived it");
    assert_eq!(call(p.as_mut(), 0.5).unwrap()[0], 0.25);
}

#[test]
fn garbage_a_wrong_length_and_a_wrong_id_are_protocol_faults() {
    for (body, says) in [
        (
            "    rep.write('this is not json\\n'); rep.flush(); continue",
            "not a protocol reply",
        ),
        (
            "    y = [1.0]",
            "replied 1 outcome components, the plant has 2",
        ),
        ("    r['id'] += 7", "answered request 8 to request 1"),
    ] {
        let f = worker("", body, None);
        let mut p = f.build().unwrap();
        let m = failed(call(p.as_mut(), 1.0));
        assert!(m.contains(says), "{body}: {m}");
    }
}

#[test]
fn nan_and_error_replies_fail_the_call_but_keep_the_worker() {
    let f = worker(
        "",
        "    if n == 1:\n        y = [float('nan'), 0]\n    if n == 2:\n        send({'id': r['id'], 'error': 'solver diverged'}); continue",
        None,
    );
    let mut p = f.build().unwrap();
    assert!(matches!(
        call(p.as_mut(), 1.0),
        Err(PlantError::NonFinite { component: 0, .. })
    ));
    assert_eq!(failed(call(p.as_mut(), 1.0)), "solver diverged");
    assert_eq!(call(p.as_mut(), 3.0).unwrap()[0], 9.0);
    assert_eq!(f.workers_started(), 1);
}

#[test]
fn printing_on_stdout_does_not_corrupt_the_channel() {
    let f = worker(
        "print('{\"id\": 1, \"outcome\": [0, 0]}', flush=True)",
        "    print(json.dumps({'id': r['id'], 'outcome': [0, 0]}), flush=True)",
        None,
    );
    let mut p = f.build().unwrap();
    assert_eq!(call(p.as_mut(), 5.0).unwrap()[0], 25.0);
}

#[test]
fn a_plant_that_never_starts_is_given_up_after_three_workers() {
    let f = worker(
        "print('no licence', file=sys.stderr); sys.exit(3)",
        "",
        None,
    );
    let mut p = f.build().unwrap();
    for _ in 0..3 {
        let m = failed(call(p.as_mut(), 1.0));
        assert!(
            m.contains("exited with status 3") && m.contains("no licence"),
            "{m}"
        );
    }
    let m = failed(call(p.as_mut(), 1.0));
    assert!(m.contains("given up"), "{m}");
    assert_eq!(f.workers_started(), 3);
}

#[test]
fn a_wrong_hello_is_refused_with_both_lists() {
    let f = worker("", "", None);
    let mut spec = f.spec().clone();
    spec.outcomes = vec!["y".into()];
    let f = WorkerFactory::new(spec);
    let e = f.probe().unwrap_err().to_string();
    assert!(
        e.contains("outcomes are [y, pid], the spec's are [y]"),
        "{e}"
    );
}

#[test]
fn a_slow_start_past_the_startup_timeout_is_a_failed_start() {
    let f = worker("time.sleep(30)", "", None);
    let mut spec = f.spec().clone();
    spec.startup_timeout = Duration::from_millis(300);
    let f = WorkerFactory::new(spec);
    let e = f.probe().unwrap_err().to_string();
    assert!(e.contains("no hello within 0.3 s"), "{e}");
}

#[test]
fn a_crash_is_seen_even_while_a_child_of_the_worker_holds_its_reply_pipe() {
    let f = worker(
        "import subprocess",
        "    if n == 1:\n        subprocess.Popen(['sleep', '30'], pass_fds=(4,), start_new_session=False)\n        os.kill(os.getpid(), signal.SIGSEGV)",
        None,
    );
    let mut p = f.build().unwrap();
    let t = std::time::Instant::now();
    let m = failed(call(p.as_mut(), 1.0));
    assert!(m.contains("was killed by signal 11"), "{m}");
    assert!(t.elapsed() < Duration::from_secs(10), "{:?}", t.elapsed());
}
