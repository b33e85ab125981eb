//! End-to-end: hostile input beyond the model files (`tests/hostile_models.rs`) and the
//! FMUs (`tests/hostile_fmus.rs`). A generated corpus, one test per family of issue 16:
//! sizes, nesting, text that is not what it seems, nonsense, output paths, stdout. Each
//! case runs the real `gdmi` binary in a folder of its own and asserts
//! - the exit code,
//! - what the first line of stderr says (a substring), and that stderr holds no raw
//!   control character and no panic,
//! - that every file in the folder (the spec, a model, symptoms, an earlier output) is
//!   byte for byte what it was, and that no file was added,
//! - that the run ended within a bound (a case that hangs fails, it does not hang CI).

#[path = "../common/mod.rs"]
mod common;

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Where a case's stdout goes.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Out {
    Captured,
    /// `/dev/full`: every write fails with ENOSPC.
    Full,
    /// A pipe whose reader is gone: every write fails with EPIPE.
    Closed,
}

/// One command line and what gdmi must do with it.
struct Case {
    name: String,
    /// Files of the case's folder (relative name, contents), besides the shared ones.
    files: Vec<(String, Vec<u8>)>,
    args: Vec<String>,
    stdout: Out,
    code: i32,
    /// What the first line of stderr must hold; empty: stderr must be empty.
    says: String,
    /// Files the run may add (an output it was asked for).
    adds: Vec<String>,
    /// Hard links made before the run: (file, another name of it).
    links: Vec<(String, String)>,
}

fn case(name: impl Into<String>, args: &[&str], code: i32, says: &str) -> Case {
    Case {
        name: name.into(),
        files: vec![],
        args: args.iter().map(|s| s.to_string()).collect(),
        stdout: Out::Captured,
        code,
        says: says.into(),
        adds: vec![],
        links: vec![],
    }
}

impl Case {
    fn with(mut self, file: &str, bytes: impl Into<Vec<u8>>) -> Case {
        self.files.push((file.into(), bytes.into()));
        self
    }
    fn to(mut self, out: Out) -> Case {
        self.stdout = out;
        self
    }
    fn adding(mut self, file: &str) -> Case {
        self.adds.push(file.into());
        self
    }
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn spec_text(name: &str) -> String {
    std::fs::read_to_string(root().join("specs").join(name)).unwrap()
}

/// A model of specs/arm2.yaml and a diagnoser of a small three-tank spec, trained once.
struct Shared {
    arm_model: Vec<u8>,
    tank_spec: String,
    tank_model: Vec<u8>,
}

fn shared() -> &'static Shared {
    static SHARED: OnceLock<Shared> = OnceLock::new();
    SHARED.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("arm2.yaml"), spec_text("arm2.yaml")).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
            .current_dir(dir.path())
            .args(["train", "arm2.yaml", "--calls", "300", "--out", "arm.json"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
        let tank = spec_text("three_tank_diagnosis.yaml");
        let tank_spec =
            common::diagnosis::with_settings(&tank, &["scenarios: 40", "epochs: 2", "hidden: [6]"]);
        std::fs::write(dir.path().join("tank.yaml"), &tank_spec).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
            .current_dir(dir.path())
            .args(["train", "tank.yaml", "--out", "tank.json"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
        Shared {
            arm_model: std::fs::read(dir.path().join("arm.json")).unwrap(),
            tank_spec,
            tank_model: std::fs::read(dir.path().join("tank.json")).unwrap(),
        }
    })
}

/// Every file under `dir`, by relative name.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in std::fs::read_dir(&d).unwrap().flatten() {
            let path = entry.path();
            let kind = entry.file_type().unwrap();
            if kind.is_dir() {
                todo.push(path);
            } else if kind.is_file() {
                let rel = path.strip_prefix(dir).unwrap().to_path_buf();
                files.insert(rel, std::fs::read(&path).unwrap());
            }
        }
    }
    files
}

/// Runs `c`; `Err` says how it failed.
fn run(c: &Case) -> Result<(), String> {
    let dir = tempfile::tempdir().unwrap();
    let s = shared();
    std::fs::write(dir.path().join("arm2.yaml"), spec_text("arm2.yaml")).unwrap();
    std::fs::write(dir.path().join("arm.json"), &s.arm_model).unwrap();
    std::fs::write(dir.path().join("tank.yaml"), &s.tank_spec).unwrap();
    std::fs::write(dir.path().join("tank.json"), &s.tank_model).unwrap();
    std::fs::write(dir.path().join("earlier.csv"), "an earlier output\n").unwrap();
    for (name, bytes) in &c.files {
        let path = dir.path().join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, bytes).unwrap();
    }
    for (file, link) in &c.links {
        std::fs::hard_link(dir.path().join(file), dir.path().join(link)).unwrap();
    }
    let before = snapshot(dir.path());
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_gdmi"));
    cmd.current_dir(dir.path())
        .args(&c.args)
        .env("TMPDIR", dir.path())
        .stdin(Stdio::null())
        .stderr(Stdio::piped());
    let mut reader = None;
    match c.stdout {
        Out::Captured => {
            cmd.stdout(Stdio::piped());
        }
        Out::Full => {
            cmd.stdout(
                std::fs::OpenOptions::new()
                    .write(true)
                    .open("/dev/full")
                    .unwrap(),
            );
        }
        Out::Closed => {
            let (r, w) = std::io::pipe().unwrap();
            cmd.stdout(w);
            reader = Some(r);
        }
    }
    let mut child = cmd.spawn().unwrap();
    drop(cmd); // the parent's copy of a pipe's write end
    drop(reader.take()); // no one reads: the first write gets EPIPE
    let mut stderr = child.stderr.take().unwrap();
    let mut stdout = child.stdout.take();
    let deadline = Instant::now() + Duration::from_secs(60);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            return Err("still running after 60 s".into());
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut err = String::new();
    let _ = stderr.read_to_string(&mut err);
    if let Some(out) = stdout.as_mut() {
        let _ = out.read_to_end(&mut vec![]);
    }
    let first = err.lines().next().unwrap_or_default();
    let mut problems = vec![];
    if status.code() != Some(c.code) {
        problems.push(format!("exit {:?}, expected {}", status.code(), c.code));
    }
    if c.says.is_empty() {
        if !err.is_empty() {
            problems.push("stderr is not empty".into());
        }
    } else if !first.contains(&c.says) {
        problems.push(format!("the first line does not say `{}`", c.says));
    }
    if err.contains("panicked") {
        problems.push("a panic".into());
    }
    if err.chars().any(|ch| ch.is_control() && ch != '\n') {
        problems.push("a raw control character in stderr".into());
    }
    let mut after = snapshot(dir.path());
    for added in &c.adds {
        after.remove(Path::new(added));
    }
    if before != after {
        let changed: Vec<_> = before
            .keys()
            .chain(after.keys())
            .filter(|k| before.get(*k) != after.get(*k))
            .map(|k| k.display().to_string())
            .collect();
        problems.push(format!("files changed or added: {changed:?}"));
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!("{}\n    stderr: {err}", problems.join("; ")))
    }
}

/// Runs every case of a family; fails with the list of those that went wrong.
fn family(name: &str, cases: Vec<Case>, at_least: usize) {
    assert!(
        cases.len() >= at_least,
        "{name}: {} cases, expected at least {at_least}",
        cases.len()
    );
    println!("{name}: {} cases", cases.len());
    let failed: Vec<String> = cases
        .iter()
        .filter_map(|c| run(c).err().map(|e| format!("  {}: {e}", c.name)))
        .collect();
    assert!(
        failed.is_empty(),
        "{name}: {} of {} cases failed:\n{}",
        failed.len(),
        cases.len(),
        failed.join("\n")
    );
}

/// `spec` with the first `from` replaced by `to` (which must be there).
fn edit(spec: &str, from: &str, to: &str) -> String {
    assert!(spec.contains(from), "`{from}` is not in the spec");
    spec.replacen(from, to, 1)
}

const TOO_BIG: [&str; 4] = [
    "100000000000",
    "1e11",
    "18446744073709551615",
    "99999999999999999999999",
];
/// `gdmi diagnose` of the shared three-tank spec, model and symptom file.
const DIAGNOSE_TANK: [&str; 6] = [
    "diagnose",
    "tank.yaml",
    "--model",
    "tank.json",
    "--symptoms",
    "y.yaml",
];
const NOT_COUNTS: [&str; 5] = ["-1", "1.5", "abc", "1e-3", "0x10"];

mod nesting;
mod nonsense;
mod outputs;
mod sizes;
mod stdout;
mod text;
