//! What the end-to-end tests share: running the `gdmi` binary and reading what it wrote.
// Each test binary uses some of these, none all.
#![allow(dead_code)]

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

/// Runs the `gdmi` binary with `args` in the repository root (where `specs/` is).
pub fn gdmi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("gdmi runs")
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
