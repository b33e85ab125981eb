//! `gdmi check` on malformed specs: every file of `tests/bad_specs/` must be rejected with
//! exit code 2 and a message that names the file, the place and the fault.
//!
//! Each file's first line says what is expected:
//!
//! ```text
//! # expect: LINE:COL <substring>   the error is at LINE:COL and its message holds <substring>
//! # expect: - <substring>          the error has no position in the file
//! ```

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const EXPECT: &str = "# expect: ";

fn gdmi_check(spec: &Path) -> Output {
    // Some specs bind the project's FMUs (`target/fmus/`): build them first.
    gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
    Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .arg("check")
        .arg(spec)
        .output()
        .expect("cannot run the gdmi binary")
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The files of `dir` whose name ends in `.yaml`, sorted.
fn yaml_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("cannot read a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    files
}

/// What a bad spec's first line expects.
struct Expect {
    /// 1-based line and column, or `None` for an error without a position.
    position: Option<(usize, usize)>,
    substring: String,
}

/// Parses the `# expect:` line at the head of `bytes` (the rest of the file may be
/// anything, even invalid UTF-8).
fn parse_expect(bytes: &[u8]) -> Result<Expect, String> {
    let first = bytes.split(|&b| b == b'\n').next().unwrap_or_default();
    let first = std::str::from_utf8(first)
        .map_err(|_| "the first line is not UTF-8".to_string())?
        .trim_end_matches('\r');
    let rest = first
        .strip_prefix(EXPECT)
        .ok_or_else(|| format!("the first line `{first}` does not start with `{EXPECT}`"))?;
    let (place, substring) = rest
        .split_once(' ')
        .ok_or_else(|| format!("`{first}`: expected `LINE:COL <substring>` or `- <substring>`"))?;
    let substring = substring.trim();
    if substring.is_empty() {
        return Err(format!("`{first}`: the expected substring is empty"));
    }
    let position = if place == "-" {
        None
    } else {
        let parsed = place
            .split_once(':')
            .and_then(|(l, c)| Some((l.parse().ok()?, c.parse().ok()?)));
        match parsed {
            Some((line, col)) if line > 0 && col > 0 => Some((line, col)),
            _ => {
                return Err(format!(
                    "`{first}`: `{place}` is neither `LINE:COL` nor `-`"
                ))
            }
        }
    };
    Ok(Expect {
        position,
        substring: substring.to_string(),
    })
}

/// Checks one bad spec; the error, if any, says what went wrong.
fn check_bad_spec(file: &Path) -> Result<(), String> {
    let bytes = std::fs::read(file).map_err(|e| format!("cannot read the file: {e}"))?;
    let expect = parse_expect(&bytes)?;
    let out = gdmi_check(file);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stderr = stderr.trim_end();
    let mut faults = vec![];
    if out.status.code() != Some(2) {
        faults.push(format!("{}, expected exit status 2", out.status));
    }
    let prefix = match expect.position {
        Some((line, col)) => format!("{}:{line}:{col}: ", file.display()),
        None => format!("{}: ", file.display()),
    };
    if !stderr.starts_with(&prefix) {
        faults.push(format!("stderr does not start with `{prefix}`"));
    }
    if !stderr.contains(&expect.substring) {
        faults.push(format!("stderr does not contain `{}`", expect.substring));
    }
    if faults.is_empty() {
        Ok(())
    } else {
        Err(format!("{}\n    stderr: {stderr}", faults.join("; ")))
    }
}

#[test]
fn every_bad_spec_is_rejected_with_its_place_and_message() {
    let dir = root().join("tests").join("bad_specs");
    let files = yaml_files(&dir);
    assert!(
        files.len() >= 20,
        "expected at least 20 bad specs in {}, found {}",
        dir.display(),
        files.len()
    );
    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| {
            check_bad_spec(f).err().map(|why| {
                let name = f.file_name().unwrap_or_default().to_string_lossy();
                format!("{name}: {why}")
            })
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} bad specs failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

#[test]
fn a_missing_spec_file_is_reported_as_unreadable() {
    let dir = tempfile::tempdir().expect("cannot make a temporary folder");
    let missing = dir.path().join("no-such-spec.yaml");
    assert!(!missing.exists());
    let out = gdmi_check(&missing);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    let prefix = format!("{}: ", missing.display());
    assert!(
        stderr.starts_with(&prefix),
        "stderr does not start with `{prefix}`: {stderr}"
    );
    assert!(
        stderr.contains("cannot read the spec"),
        "stderr does not say the spec cannot be read: {stderr}"
    );
}

#[test]
fn every_shipped_spec_passes_check() {
    let dir = root().join("specs");
    let files = yaml_files(&dir);
    assert!(!files.is_empty(), "no specs found in {}", dir.display());
    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let out = gdmi_check(f);
            (out.status.code() != Some(0)).then(|| {
                format!(
                    "{}: {}, stderr: {}",
                    f.display(),
                    out.status,
                    String::from_utf8_lossy(&out.stderr).trim_end()
                )
            })
        })
        .collect();
    assert!(
        failures.is_empty(),
        "shipped specs failed `gdmi check`:\n{}",
        failures.join("\n")
    );
}
