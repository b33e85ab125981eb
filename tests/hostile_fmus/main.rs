//! Hostile input on the FMU side (issue 16). Archives that would fill a disk or write
//! outside their folder; runs too large to hold or to wait for; defaults that would
//! loop forever; and what crashed or killed runs leave behind. Every refused case runs
//! the real `gdmi`, must end (a hang fails the test after a minute) with exit 2 and the
//! limit named on the first line of its stderr, and leaves the spec, the FMU, an earlier
//! output and the temporary folder as they were.

#[path = "../common/mod.rs"]
mod common;
mod craft;

use common::{processes_with, text};
use craft::Entry;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A folder of the test's own, with the `TMPDIR` every run gets.
struct Sandbox {
    dir: tempfile::TempDir,
    tmp: PathBuf,
}

impl Sandbox {
    fn new() -> Sandbox {
        let dir = tempfile::tempdir().unwrap();
        let tmp = dir.path().join("tmp");
        std::fs::create_dir(&tmp).unwrap();
        Sandbox { dir, tmp }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// `gdmi ARGS` in the repository root, with this sandbox's TMPDIR.
    fn gdmi(&self, args: &[&str]) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_gdmi"));
        c.args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("TMPDIR", &self.tmp)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        c
    }

    /// Everything in TMPDIR, recursively (links not followed).
    fn left(&self) -> Vec<PathBuf> {
        let mut found = vec![];
        let mut todo = vec![self.tmp.clone()];
        while let Some(d) = todo.pop() {
            for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
                if e.file_type().is_ok_and(|t| t.is_dir()) {
                    todo.push(e.path());
                }
                found.push(e.path());
            }
        }
        found
    }

    /// Copies `src` into the sandbox as `name`.
    fn copy(&self, src: &Path, name: &str) -> PathBuf {
        let to = self.path(name);
        std::fs::copy(src, &to).unwrap();
        to
    }
}

/// Runs `c` to its end; one that has not ended after a minute is killed and fails the
/// test (a run that does not end is the bug).
fn finish(mut c: Command) -> Output {
    let child = c.spawn().unwrap();
    let pid = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(Duration::from_secs(60)) {
        Ok(out) => out.unwrap(),
        Err(_) => {
            // SAFETY: a signal to our own child.
            unsafe { libc::kill(pid as libc::pid_t, libc::SIGKILL) };
            panic!("gdmi did not end within a minute: {c:?}");
        }
    }
}

/// The bytes of files, to compare after a run.
struct Snapshot(Vec<(PathBuf, Option<Vec<u8>>)>);

impl Snapshot {
    fn of(paths: &[&Path]) -> Snapshot {
        Snapshot(
            paths
                .iter()
                .map(|p| (p.to_path_buf(), std::fs::read(p).ok()))
                .collect(),
        )
    }

    fn unchanged(&self, what: &str) {
        for (p, before) in &self.0 {
            assert!(
                std::fs::read(p).ok() == *before,
                "{what}: {} was changed",
                p.display()
            );
        }
    }
}

/// `gdmi ARGS` must exit 2 with `want` on the first line of its stderr, and leave the
/// files `keep` as they were and nothing in TMPDIR. Returns that first line.
fn refused(sb: &Sandbox, args: &[&str], want: &str, keep: &[&Path]) -> String {
    let before = Snapshot::of(keep);
    let out = finish(sb.gdmi(args));
    let err = text(&out.stderr);
    let first = err.lines().next().unwrap_or_default().to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        first.contains(want),
        "{args:?}: `{want}` is not on the first line of\n{err}"
    );
    assert!(out.stdout.is_empty(), "{args:?}: {}", text(&out.stdout));
    before.unchanged(&format!("{args:?}"));
    let left = sb.left();
    assert!(left.is_empty(), "{args:?}: left in TMPDIR: {left:?}");
    first
}

fn tank() -> PathBuf {
    common::gdmi_with_fmus(&["--version"]);
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fmus/three_tank.fmu")
}

fn motor() -> PathBuf {
    common::gdmi_with_fmus(&["--version"]);
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fmus/dc_motor.fmu")
}

fn quirky() -> &'static gdmi_fmu_pack::QuirkyFmus {
    gdmi_fmu_pack::quirky_for_tests().expect("the quirky FMUs build")
}

/// A copy of the FMU `src` in the sandbox with its model description edited by
/// `edit` (which must change it).
fn edited(sb: &Sandbox, src: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let out = sb.path(name);
    gdmi_fmu_pack::repacked(src, &out, |entry, bytes| {
        if entry != "modelDescription.xml" {
            return Some((entry.to_string(), bytes));
        }
        let xml = String::from_utf8(bytes).unwrap();
        let new = edit(&xml);
        assert_ne!(new, xml, "{name}: the edit changed nothing");
        Some((entry.to_string(), new.into_bytes()))
    })
    .unwrap();
    out
}

/// The three-tank FMU's default experiment replaced by `experiment`.
fn tank_with_experiment(sb: &Sandbox, name: &str, experiment: &str) -> PathBuf {
    edited(sb, &tank(), name, |x| {
        x.replace(
            r#"<DefaultExperiment startTime="0" stopTime="1500" stepSize="10"/>"#,
            experiment,
        )
    })
}

/// A spec over the three-tank FMU at `fmu` with `plant` lines added.
fn tank_spec(sb: &Sandbox, name: &str, fmu: &Path, plant: &str) -> PathBuf {
    let spec = sb.path(name);
    std::fs::write(
        &spec,
        format!(
            "plant:\n  kind: fmu\n  path: {}\n{plant}  outcomes: {{h1: {{variable: y1}}, h2: {{variable: y2}}}}\nactions:\n  - {{name: Q1, range: [5, 35]}}\n  - {{name: Q2, range: [5, 35]}}\ngoal:\n  - {{name: h1, range: [0, 55], tolerance: 0.25}}\n  - {{name: h2, range: [0, 30], tolerance: 0.25}}\n",
            fmu.display()
        ),
    )
    .unwrap();
    spec
}

/// An earlier output that a refused run must leave as it is.
fn earlier_output(sb: &Sandbox) -> PathBuf {
    let out = sb.path("out.csv");
    std::fs::write(&out, "earlier\n").unwrap();
    out
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

mod archives;
mod leftovers;
mod sizes;

use archives::*;
use sizes::*;
