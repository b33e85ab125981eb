//! What the end-to-end tests share: running the `gdmi` binary and reading what it wrote.
// Each test binary uses some of these, none all.
#![allow(dead_code)]

pub mod csv;
pub mod diagnosis;
pub mod reference;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `gdmi` binary with `args` in the repository root (where `specs/` is).
pub fn gdmi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("gdmi runs")
}

/// A command line's words, as a shell splits one without quotes: `"solve specs/arm3.yaml
/// --goals 3"` is four words.
pub fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// [`gdmi`], after building the project's FMUs (`target/fmus/`) that `args` may name.
pub fn gdmi_with_fmus(args: &[&str]) -> Output {
    gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
    gdmi(args)
}

/// The run's standard output as JSON, whatever its exit code.
pub fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}):\n{}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// [`json`] of a run that must have exited 0.
pub fn json_ok(out: &Output) -> Value {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    json(out)
}

/// [`json_ok`] without the run's `wall_seconds`: what must be the same run to run.
pub fn timeless(out: &Output) -> Value {
    let mut v = json_ok(out);
    v.as_object_mut()
        .expect("a JSON object")
        .remove("wall_seconds");
    v
}

/// [`timeless`] of `gdmi evaluate` with `args` on `jobs` jobs, run by `run` ([`gdmi`] or
/// [`gdmi_with_fmus`]).
pub fn evaluate_on_jobs(run: fn(&[&str]) -> Output, args: &[&str], jobs: &str) -> Value {
    let mut all = vec!["evaluate"];
    all.extend_from_slice(args);
    all.extend(["--jobs", jobs, "--format", "json"]);
    timeless(&run(&all))
}

/// Output bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The run's standard error as text.
pub fn stderr(out: &Output) -> String {
    text(&out.stderr)
}

/// The path of a shipped spec, relative to the repository root.
pub fn spec(name: &str) -> String {
    Path::new("specs").join(name).to_string_lossy().into_owned()
}

/// The Python that has FMPy: `GDMI_FMPY_PYTHON`, else `.venv-fmpy/bin/python` in the
/// checkout (the README's venv, outside `target/` so that `cargo clean` keeps it).
/// The FMPy cross-checks fail without it; they are never skipped.
pub fn fmpy_python() -> PathBuf {
    if let Some(p) = std::env::var_os("GDMI_FMPY_PYTHON") {
        return PathBuf::from(p);
    }
    let local = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv-fmpy/bin/python");
    assert!(
        local.exists(),
        "FMPy is needed: set GDMI_FMPY_PYTHON to a Python that has it, or run\n  \
         python3 -m venv .venv-fmpy && .venv-fmpy/bin/pip install fmpy"
    );
    local
}

/// A Reference FMU by its path under the corpus, e.g. `fmi2/VanDerPol.fmu`.
pub fn reference(name: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/fmus/reference")
        .join(name);
    assert!(
        path.exists(),
        "{} is missing: the Reference FMUs belong in ../shared/fmus/reference/ beside the clone",
        path.display()
    );
    path
}

/// The tests' misbehaving plant worker (`plants/fault-plant`), built with cargo beside
/// the FMUs the tests build.
pub fn fault_plant() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let root = Path::new(env!("CARGO_MANIFEST_DIR"));
            let target = root.join("target/fmu-build");
            let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
            let out = Command::new(cargo)
                .current_dir(root)
                .args(["build", "--quiet", "-p", "gdmi-fault-plant", "--target-dir"])
                .arg(&target)
                .output()
                .expect("cargo runs");
            assert!(out.status.success(), "{}", text(&out.stderr));
            target.join("debug/gdmi-fault-plant")
        })
        .clone()
}

/// A spec over the fault plant with `flags`; goals from the goal box, so that drawing
/// them needs no plant call.
pub fn fault_plant_spec(dir: &Path, flags: &[&str]) -> PathBuf {
    // Limits wide enough for a loaded machine, except those a test is about.
    let hangs = flags.contains(&"hang");
    let start_hangs = flags.contains(&"hang-at-start");
    let mut command = vec![fault_plant().display().to_string()];
    command.extend(flags.iter().map(|s| s.to_string()));
    command.extend(["--count".into(), dir.join("events").display().to_string()]);
    let path = dir.join("faulty.yaml");
    std::fs::write(
        &path,
        format!(
            "plant:\n  kind: command\n  command: {}\n  timeout: {}\n  startup_timeout: {}\nactions:\n  - {{name: u1, range: [-1, 1]}}\n  - {{name: u2, range: [-1, 1]}}\ngoal:\n  - {{name: y1, range: [-1, 1], tolerance: 0.01}}\n  - {{name: y2, range: [-1, 1], tolerance: 0.01}}\nsolver:\n  method: dls\n  max_calls: 40\n  seed: 3\nevaluation:\n  goals: 20\n  sample: {{kind: box}}\n",
            serde_json::to_string(&command).unwrap(),
            if hangs { 1 } else { 20 },
            if start_hangs { 2 } else { 30 },
        ),
    )
    .unwrap();
    path
}

/// The rows of a CSV text (RFC 4180: quoted fields may hold commas, quotes and line
/// breaks), the header first.
pub fn csv_rows(text: &str) -> Vec<Vec<String>> {
    let (mut rows, mut row, mut field) = (Vec::new(), Vec::new(), String::new());
    let (mut quoted, mut chars) = (false, text.chars().peekable());
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') => quoted = true,
            (false, ',') => row.push(std::mem::take(&mut field)),
            (false, '\n') => {
                row.push(std::mem::take(&mut field));
                rows.push(std::mem::take(&mut row));
            }
            (false, c) => field.push(c),
        }
    }
    assert!(!quoted, "a quoted CSV field is not closed");
    if !field.is_empty() || !row.is_empty() {
        row.push(field);
        rows.push(row);
    }
    rows
}

/// The processes whose command line mentions `needle` (none must outlive a run).
pub fn processes_with(needle: &str) -> Vec<String> {
    let mut found = vec![];
    for entry in std::fs::read_dir("/proc").into_iter().flatten().flatten() {
        let Ok(cmdline) = std::fs::read(entry.path().join("cmdline")) else {
            continue;
        };
        let cmdline = String::from_utf8_lossy(&cmdline).replace('\0', " ");
        let zombie =
            std::fs::read_to_string(entry.path().join("stat")).is_ok_and(|s| s.contains(") Z "));
        if cmdline.contains(needle) && !zombie {
            found.push(format!(
                "{}: {cmdline}",
                entry.file_name().to_string_lossy()
            ));
        }
    }
    found
}

/// What a run gave: its exit code, its JSON and its standard error.
pub struct Run {
    pub code: Option<i32>,
    pub out: Value,
    pub stderr: String,
}

/// `out` of a run whose workers mention `needle` in their command line and that ran with
/// `TMPDIR=tmp`; no worker and no temporary file may outlive it (`what` names the case).
pub fn nothing_left(what: &str, out: &Output, needle: &str, tmp: &Path) -> Run {
    let left = processes_with(needle);
    assert!(
        left.is_empty(),
        "{what}: workers outlived the run: {left:?}"
    );
    let files: Vec<_> = std::fs::read_dir(tmp)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    assert!(files.is_empty(), "{what}: left behind in TMPDIR: {files:?}");
    Run {
        code: out.status.code(),
        out: json(out),
        stderr: stderr(out),
    }
}
