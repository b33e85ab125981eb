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
        let at = tank.find("\ndiagnosis:").unwrap();
        let tank_spec = format!(
            "{}\ndiagnosis: {{scenarios: 40, epochs: 2, hidden: [6]}}\n",
            &tank[..at]
        );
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
const NOT_COUNTS: [&str; 5] = ["-1", "1.5", "abc", "1e-3", "0x10"];

#[test]
fn sizes_past_their_limits_are_refused_at_the_door() {
    let mut cases = vec![];
    // Every count flag, each value: past its limit (the limit named), or not a count.
    let flags: [(&str, &[&str], &str); 12] = [
        (
            "--goals",
            &["evaluate", "arm2.yaml"],
            "goals: more than the limit",
        ),
        (
            "--goals",
            &["compare", "arm2.yaml"],
            "goals: more than the limit",
        ),
        (
            "--max-calls",
            &["solve", "arm2.yaml"],
            "plant calls per goal: more than the limit",
        ),
        (
            "--jobs",
            &["evaluate", "arm2.yaml"],
            "worker threads: more than the limit",
        ),
        (
            "--calls",
            &["train", "arm2.yaml", "--out", "m.json"],
            "training calls: more than the limit",
        ),
        (
            "--training-calls",
            &["compare", "arm2.yaml"],
            "training calls: more than the limit",
        ),
        (
            "--training-calls",
            &["evaluate", "arm2.yaml"],
            "training calls: more than the limit",
        ),
        (
            "--scenarios",
            &["evaluate", "tank.yaml", "--model", "tank.json"],
            "scenarios: more than the limit",
        ),
        (
            "--refine-calls",
            &["diagnose", "tank.yaml", "--model", "tank.json"],
            "refine calls: more than the limit",
        ),
        (
            "--trials",
            &["experiment", "hidden", "arm2.yaml"],
            "trials: more than the limit",
        ),
        (
            "--hidden",
            &["experiment", "hidden", "arm2.yaml"],
            "hidden units: more than the limit",
        ),
        (
            "--stall-window",
            &["experiment", "aba", "arm2.yaml"],
            "plant calls: more than the limit",
        ),
    ];
    for (flag, command, says) in flags {
        for value in TOO_BIG {
            let mut args = command.to_vec();
            args.extend([flag, value]);
            cases.push(case(
                format!("{} {flag} {value}", command[0]),
                &args,
                2,
                says,
            ));
        }
        for value in NOT_COUNTS {
            let mut args = command.to_vec();
            let joined = format!("{flag}={value}");
            args.push(&joined);
            cases.push(case(
                format!("{} {flag} {value}", command[0]),
                &args,
                2,
                &format!("invalid value '{value}'"),
            ));
        }
    }
    // Within the count limit, but what training would keep does not fit in memory.
    cases.push(case(
        "train --calls 1e8 (memory)",
        &["train", "arm2.yaml", "--calls", "1e8", "--out", "m.json"],
        2,
        "would keep about",
    ));
    cases.push(case(
        "compare --training-calls 5e7 (memory)",
        &["compare", "arm2.yaml", "--training-calls", "5e7"],
        2,
        "would keep about",
    ));
    cases.push(case(
        "experiment --hidden 5000000 (weights)",
        &["experiment", "hidden", "arm2.yaml", "--hidden", "5,5000000"],
        2,
        "weights",
    ));
    // Spec fields.
    let arm = spec_text("arm2.yaml");
    let fields: [(&str, &str, &str, &str); 6] = [
        (
            "evaluation.goals",
            "  goals: 200",
            "  goals: 100000000000",
            "evaluation.goals: 100 000 000 000 goals: more than the limit",
        ),
        (
            "learner.hidden",
            "hidden: [30]",
            "hidden: [1000000000]",
            "learner.hidden: a net of layers",
        ),
        (
            "learner.hidden deep",
            "hidden: [30]",
            "hidden: [4000, 4000, 4000]",
            "more than the limit of 10 000 000",
        ),
        (
            "solver.max_calls",
            "max_calls: 2000",
            "max_calls: 18446744073709551615",
            "solver.max_calls: 18 446 744 073 709 551 615 plant calls per goal",
        ),
        (
            "solver.max_calls 1e11",
            "max_calls: 2000",
            "max_calls: 1e11",
            "solver.max_calls: invalid type",
        ),
        (
            "hidden overflow",
            "hidden: [30]",
            "hidden: [18446744073709551615, 18446744073709551615]",
            "learner.hidden: a net of layers",
        ),
    ];
    for (name, from, to, says) in fields {
        let spec = edit(&arm, from, to);
        cases.push(case(name, &["check", "s.yaml"], 2, says).with("s.yaml", spec));
    }
    let tank = &shared().tank_spec;
    let diagnosis: [(&str, &str); 7] = [
        ("scenarios: 40", "scenarios: 100000000000"),
        ("epochs: 2", "epochs: 100000000000"),
        ("scenarios: 40", "scenarios: 40, batch: 100000000000"),
        ("scenarios: 40", "scenarios: 40, candidates: 100000000000"),
        ("scenarios: 40", "scenarios: 40, refine_calls: 100000000000"),
        ("hidden: [6]", "hidden: [1000000000]"),
        ("hidden: [6]", "hidden: [100000, 100000]"),
    ];
    for (from, to) in diagnosis {
        let spec = edit(tank, from, to);
        let says = if to.contains("hidden") {
            "diagnosis.hidden: a net of layers"
        } else {
            "more than the limit"
        };
        cases.push(
            case(format!("diagnosis {to}"), &["check", "s.yaml"], 2, says).with("s.yaml", spec),
        );
    }
    // Method settings that ask for unbounded work per call, or are no setting at all.
    let settings: [(&str, &str, &str); 8] = [
        (
            "gdmi",
            "replay_steps=1000000000000",
            "setting `replay_steps`: 1000000000000 is more than the limit",
        ),
        (
            "gdmi",
            "memory=18446744073709551615",
            "setting `memory`: 18446744073709551615 is more than the limit",
        ),
        (
            "gdmi-amortized",
            "train.replay_steps=1000000000",
            "setting `train.replay_steps`",
        ),
        (
            "gdmi-amortized",
            "train.calls=5",
            "the training budget is the command's --training-calls",
        ),
        ("direct", "epochs=1000000000", "setting `epochs`"),
        (
            "indirect",
            "inner_steps=1000000000",
            "setting `inner_steps`",
        ),
        (
            "indirect",
            "forward_epochs=1000000000",
            "setting `forward_epochs`",
        ),
        (
            "gdmi",
            "replay_steps=1e12",
            "setting `replay_steps`: invalid type",
        ),
    ];
    for (method, set, says) in settings {
        for command in ["solve", "evaluate"] {
            cases.push(case(
                format!("{command} --method {method} --set {set}"),
                &[command, "arm2.yaml", "--method", method, "--set", set],
                2,
                says,
            ));
        }
    }
    family("sizes", cases, 100);
}

#[test]
fn deep_and_large_yaml_is_refused_before_parsing() {
    let mut cases = vec![];
    let nested = |open: &str, close: &str, n: usize| {
        format!("plant: {}1{}\n", open.repeat(n), close.repeat(n))
    };
    for n in [33, 100, 1000, 100_000] {
        cases.push(
            case(
                format!("{n} nested flow maps"),
                &["check", "s.yaml"],
                2,
                "nest more than 32 deep",
            )
            .with("s.yaml", nested("{a: ", "}", n)),
        );
        cases.push(
            case(
                format!("{n} nested flow lists"),
                &["check", "s.yaml"],
                2,
                "nest more than 32 deep",
            )
            .with("s.yaml", nested("[", "]", n)),
        );
        let mut block = String::from("plant:\n");
        for i in 1..=n.min(2000) {
            block.push_str(&" ".repeat(i));
            block.push_str("a:\n");
        }
        cases.push(
            case(
                format!("{n} nested block maps"),
                &["check", "s.yaml"],
                2,
                "nest more than 32 deep",
            )
            .with("s.yaml", block),
        );
        let dashes = format!("plant:\n  {}1\n", "- ".repeat(n.min(100_000)));
        cases.push(
            case(
                format!("{n} nested block lists"),
                &["check", "s.yaml"],
                2,
                "nest more than 32 deep",
            )
            .with("s.yaml", dashes),
        );
    }
    // 32 levels are within the limit: the spec is then refused for what it says.
    cases.push(
        case(
            "32 nested maps",
            &["check", "s.yaml"],
            2,
            "s.yaml:1:8: plant: missing field `kind`",
        )
        .with("s.yaml", nested("{a: ", "}", 31)),
    );
    // Brackets in quoted strings and comments are no nesting.
    let quoted = edit(
        &spec_text("arm2.yaml"),
        "name: arm2",
        &format!("name: \"{}\" # {}", "[".repeat(100), "{".repeat(100)),
    );
    cases.push(
        case("brackets in a quoted name", &["check", "s.yaml"], 0, "").with("s.yaml", quoted),
    );
    for mib in [5, 50] {
        let big = format!("name: x\ndescription: \"{}\"\n", "a".repeat(mib << 20));
        cases.push(
            case(
                format!("a {mib} MiB spec"),
                &["check", "s.yaml"],
                2,
                "the limit for a YAML file",
            )
            .with("s.yaml", big),
        );
    }
    let many = (0..300_000)
        .map(|i| format!("k{i}: 1\n"))
        .collect::<String>();
    cases.push(
        case(
            "300 000 keys (read in linear time)",
            &["check", "s.yaml"],
            2,
            "unknown field `k0`",
        )
        .with("s.yaml", many),
    );
    let symptoms = format!("{}: 1\n", "y".repeat(5 << 20));
    cases.push(
        case(
            "a 5 MiB symptoms file",
            &[
                "diagnose",
                "tank.yaml",
                "--model",
                "tank.json",
                "--symptoms",
                "y.yaml",
            ],
            2,
            "the limit for a YAML file",
        )
        .with("y.yaml", symptoms),
    );
    family("nesting", cases, 20);
}

#[test]
fn text_that_is_not_what_it_seems_gets_a_clear_message() {
    let mut cases = vec![];
    let bom = |s: &str| [b"\xef\xbb\xbf".as_slice(), s.as_bytes()].concat();
    // A byte-order mark opens a valid file: it is valid still.
    for name in [
        "arm2.yaml",
        "arm3.yaml",
        "linear.yaml",
        "arm3-obstacle.yaml",
        "three_tank_diagnosis.yaml",
    ] {
        cases.push(
            case(format!("BOM + {name}"), &["check", "s.yaml"], 0, "")
                .with("s.yaml", bom(&spec_text(name))),
        );
        // So do Windows line ends.
        cases.push(
            case(format!("CRLF {name}"), &["check", "s.yaml"], 0, "")
                .with("s.yaml", spec_text(name).replace('\n', "\r\n")),
        );
    }
    // A BOM'd symptoms file, YAML or CSV (a spreadsheet's export).
    let leak =
        std::fs::read_to_string(root().join("specs/symptoms/three_tank_leak2.yaml")).unwrap();
    let diagnose = [
        "diagnose",
        "tank.yaml",
        "--model",
        "tank.json",
        "--symptoms",
    ];
    fn with<'a>(diagnose: &[&'a str], file: &'a str) -> Vec<&'a str> {
        let mut a = diagnose.to_vec();
        a.push(file);
        a
    }
    let with = |file: &'static str| with(&diagnose, file);
    cases.push(case("BOM'd symptoms YAML", &with("y.yaml"), 0, "").with("y.yaml", bom(&leak)));
    let pairs: Vec<(String, String)> = leak
        .lines()
        .filter(|l| !l.starts_with('#') && l.contains(':'))
        .map(|l| {
            let (k, v) = l.split_once(':').unwrap();
            (k.trim().to_string(), v.trim().to_string())
        })
        .collect();
    let header = pairs.iter().map(|p| p.0.clone()).collect::<Vec<_>>();
    let values = pairs.iter().map(|p| p.1.clone()).collect::<Vec<_>>();
    let csv = format!("{}\n{}\n", header.join(","), values.join(","));
    cases.push(case("BOM'd symptoms CSV", &with("y.csv"), 0, "").with("y.csv", bom(&csv)));
    let semi = format!(
        "{}\n{}\n",
        header.join(";"),
        values.join(";").replace('.', ",")
    );
    cases
        .push(case("';'-separated CSV", &with("y.csv"), 2, "separated by `;`").with("y.csv", semi));
    let tabs = format!("{}\n{}\n", header.join("\t"), values.join("\t"));
    cases.push(
        case("tab-separated CSV", &with("y.csv"), 2, "separated by tabs").with("y.csv", tabs),
    );
    // Control characters in the spec text, raw: refused at their place, shown escaped.
    let arm = spec_text("arm2.yaml");
    for (ch, shown) in [
        ('\u{1b}', "\\u{1b}"),
        ('\u{0}', "\\u{0}"),
        ('\u{7}', "\\u{7}"),
        ('\u{8}', "\\u{8}"),
        ('\u{7f}', "\\u{7f}"),
        ('\u{9b}', "\\u{9b}"),
        ('\u{c}', "\\u{c}"),
    ] {
        for (field, from) in [
            ("name", "name: arm2"),
            ("a key", "  kind: arm"),
            ("a comment", "# Two links"),
        ] {
            let to = format!("{from}{ch}[2J");
            cases.push(
                case(
                    format!("raw {shown} in {field}"),
                    &["check", "s.yaml"],
                    2,
                    &format!("the character {shown} is not allowed"),
                )
                .with("s.yaml", edit(&arm, from, &to)),
            );
        }
    }
    // Escape codes written as YAML escapes are valid text: printed escaped in messages.
    for (key, shown) in [
        ("\\e[2J", "\\u{1b}[2J"),
        ("\\x1b]0;pwned\\a", "\\u{1b}]0;pwned\\u{7}"),
        ("\\u202Eevil", "\\u{202e}evil"),
    ] {
        cases.push(
            case(
                format!("escaped {key} in an unknown key"),
                &["check", "s.yaml"],
                2,
                &format!("unknown field `{shown}`"),
            )
            .with(
                "s.yaml",
                edit(&arm, "learner:\n", &format!("\"{key}\": 1\nlearner:\n")),
            ),
        );
        cases.push(
            case(
                format!("escaped {key} in a plant kind"),
                &["check", "s.yaml"],
                2,
                shown,
            )
            .with(
                "s.yaml",
                edit(&arm, "kind: arm", &format!("kind: \"{key}\"")),
            ),
        );
        cases.push(
            case(
                format!("escaped {key} in a goal"),
                &["solve", "arm2.yaml", "--goal"],
                2,
                shown,
            )
            .args_push(
                &key.replace("\\e", "\u{1b}")
                    .replace("\\x1b", "\u{1b}")
                    .replace("\\a", "\u{7}")
                    .replace("\\u202E", "\u{202e}"),
            ),
        );
    }
    // Numbers past a double, in every kind of numeric field.
    for (from, field) in [
        ("tolerance: 0.017}", "goal[0].tolerance"),
        ("range: [-1.7, 1.7]", "goal[0].range[0]"),
        ("links: [1.0, 0.7]", "plant.links[0]"),
    ] {
        for big in ["1e400", "-1e400", "1E999", "123456789e999"] {
            let to = from
                .replacen("0.017", big, 1)
                .replacen("-1.7", big, 1)
                .replacen("1.0", big, 1);
            cases.push(
                case(
                    format!("{big} in {field}"),
                    &["check", "s.yaml"],
                    2,
                    "is too large for a number",
                )
                .with("s.yaml", edit(&arm, from, &to)),
            );
        }
    }
    // A tab after a colon: YAML 1.2 allows it; the reader does not, and says so.
    cases.push(
        case(
            "a tab after a colon",
            &["check", "s.yaml"],
            2,
            "a tab follows a `:` on this line",
        )
        .with("s.yaml", edit(&arm, "  seed: 1", "  seed:\t1")),
    );
    cases.push(
        case(
            "a tab indenting",
            &["check", "s.yaml"],
            2,
            "YAML indents with spaces only",
        )
        .with("s.yaml", edit(&arm, "  seed: 1", "\tseed: 1")),
    );
    // Not UTF-8: the place of the first bad byte.
    let mut latin1 = arm.clone().into_bytes();
    let at = arm.find("planar").unwrap();
    latin1[at] = 0xe9;
    cases.push(
        case(
            "a Latin-1 byte",
            &["check", "s.yaml"],
            2,
            "is not UTF-8 text",
        )
        .with("s.yaml", latin1),
    );
    let utf16: Vec<u8> = [0xff, 0xfe]
        .into_iter()
        .chain(arm.encode_utf16().flat_map(u16::to_le_bytes))
        .collect();
    cases.push(case("UTF-16", &["check", "s.yaml"], 2, "is not UTF-8 text").with("s.yaml", utf16));
    family("text", cases, 60);
}

impl Case {
    fn args_push(mut self, arg: &str) -> Case {
        self.args.push(arg.into());
        self
    }
}

#[test]
fn nonsense_is_refused_not_run() {
    let mut cases = vec![];
    let arm = spec_text("arm2.yaml");
    let check = |name: String, spec: String, says: &str| {
        case(name, &["check", "s.yaml"], 2, says).with("s.yaml", spec)
    };
    // Fields one kind of sample reads, given to another.
    for kind in ["box", "actions"] {
        for (field, value) in [("radius", "[0.3, 1.7]"), ("center", "[0, 0]")] {
            let spec = edit(
                &arm,
                "sample: {kind: disk, radius: [0.3, 1.7]}",
                &format!("sample: {{kind: {kind}, {field}: {value}}}"),
            );
            cases.push(check(
                format!("{field} on a {kind} sample"),
                spec,
                &format!("`{field}` is read by `kind: disk` only"),
            ));
        }
    }
    // Ranges wider than a double holds.
    for (from, to) in [
        (
            "range: [-pi, pi], encoding: sincos}",
            "range: [-1e308, 1e308]}",
        ),
        (
            "range: [-pi, pi], encoding: sincos}",
            "range: [-1.7e308, 1e308]}",
        ),
        ("range: [-1.7, 1.7]", "range: [-1e308, 1e308]"),
        (
            "range: [-1.7, 1.7]",
            "range: [-1.7976931348623157e308, 1.7976931348623157e308]",
        ),
    ] {
        cases.push(check(
            to.to_string(),
            edit(&arm, from, to),
            "is wider than a number can hold",
        ));
    }
    // An arm whose distances overflow when squared.
    for links in ["[1e308, 1e308]", "[1e200, 1]", "[1e151, 1e151]"] {
        cases.push(check(
            format!("links {links}"),
            edit(&arm, "links: [1.0, 0.7]", &format!("links: {links}")),
            "where a squared distance overflows",
        ));
    }
    // Symptoms no sensor of the machine reads: in a file, and in the spec.
    let diagnose = [
        "diagnose",
        "tank.yaml",
        "--model",
        "tank.json",
        "--symptoms",
        "y.yaml",
    ];
    let leak =
        std::fs::read_to_string(root().join("specs/symptoms/three_tank_leak2.yaml")).unwrap();
    for value in [
        "1e308",
        "-1e308",
        "1e30",
        "20000",
        "-1.7976931348623157e308",
    ] {
        let symptoms = edit(&leak, "y1_empty: 0.94", &format!("y1_empty: {value}"));
        cases.push(
            case(
                format!("symptom {value}"),
                &diagnose,
                2,
                "far outside the symptom's range",
            )
            .with("y.yaml", symptoms),
        );
    }
    for value in [".nan", ".inf", "-.inf", "1e400"] {
        let symptoms = edit(&leak, "y1_empty: 0.94", &format!("y1_empty: {value}"));
        cases.push(
            case(format!("symptom {value}"), &diagnose, 2, "y1_empty").with("y.yaml", symptoms),
        );
    }
    let tank = &shared().tank_spec;
    let in_spec = edit(
        tank,
        "diagnosis: {scenarios: 40",
        "diagnosis: {symptoms: {odd: {y1_empty: 1e308, y2_empty: 0, y3_empty: 0, y1_q1: 0, y2_q1: 0, y3_q1: 0, y1_q2: 0, y2_q2: 0, y3_q2: 0}}, scenarios: 40",
    );
    cases.push(check(
        "a spec's symptom 1e308".into(),
        in_spec,
        "far outside the symptom's range",
    ));
    family("nonsense", cases, 20);
}

#[test]
fn outputs_never_destroy_inputs_or_earlier_outputs() {
    let mut cases = vec![];
    let fmu_spec = edit(
        &spec_text("three_tank_levels.yaml"),
        "path: ../target/fmus/three_tank.fmu",
        "path: plant.fmu",
    );
    let fmu_bytes = b"not really an FMU, but a file the spec names".to_vec();
    // (command, output flag): each pointed at an input, a folder, a missing folder.
    let commands: [(&[&str], &str); 9] = [
        (&["solve", "arm2.yaml"], "--trace"),
        (&["solve", "arm2.yaml"], "--plot"),
        (&["evaluate", "arm2.yaml", "--goals", "2"], "--csv"),
        (&["train", "arm2.yaml", "--calls", "50"], "--out"),
        (
            &["train", "arm2.yaml", "--calls", "50", "--out", "new.json"],
            "--plot",
        ),
        (&["compare", "arm2.yaml", "--goals", "2"], "--csv"),
        (&["compare", "arm2.yaml", "--goals", "2"], "--plot"),
        (
            &["experiment", "hidden", "arm2.yaml", "--trials", "2"],
            "--plot",
        ),
        (
            &[
                "evaluate",
                "tank.yaml",
                "--model",
                "tank.json",
                "--scenarios",
                "2",
            ],
            "--scenario-csv",
        ),
    ];
    for (command, flag) in commands {
        let spec = command[command.iter().position(|a| a.ends_with(".yaml")).unwrap()];
        let mut targets = vec![(spec.to_string(), "is the spec this command reads")];
        if command.contains(&"--model") {
            targets.push(("tank.json".into(), "is the file this command reads"));
        }
        targets.push((".".into(), "is a folder"));
        targets.push((
            "nowhere/out.csv".into(),
            "the folder nowhere does not exist",
        ));
        for (target, says) in targets {
            let mut args = command.to_vec();
            args.extend([flag, &target]);
            cases.push(case(
                format!("{} {flag} {target}", command[0]),
                &args,
                2,
                &format!("{flag} {target}: {says}"),
            ));
        }
    }
    // The same file twice, and a model as a trace.
    cases.push(case(
        "--csv and --plot the same",
        &[
            "compare",
            "arm2.yaml",
            "--goals",
            "2",
            "--csv",
            "o",
            "--plot",
            "o",
        ],
        2,
        "--csv o: is also the --plot file",
    ));
    cases.push(case(
        "--trace over the model",
        &[
            "solve",
            "arm2.yaml",
            "--model",
            "arm.json",
            "--trace",
            "arm.json",
        ],
        2,
        "--trace arm.json: is the file this command reads",
    ));
    cases.push(
        case(
            "--trace over another name of the spec",
            &["solve", "arm2.yaml", "--trace", "link.yaml"],
            2,
            "is the spec this command reads",
        )
        .hard_link("arm2.yaml", "link.yaml"),
    );
    // The files the spec names: its FMU, its input file.
    for flag in ["--trace", "--plot"] {
        cases.push(
            case(
                format!("solve {flag} over the spec's FMU"),
                &["solve", "f.yaml", flag, "plant.fmu"],
                2,
                &format!("{flag} plant.fmu: is the spec's `plant.path`"),
            )
            .with("f.yaml", fmu_spec.clone())
            .with("plant.fmu", fmu_bytes.clone()),
        );
    }
    cases.push(
        case(
            "solve --trace over the spec's input file",
            &["solve", "f.yaml", "--trace", "in.csv"],
            2,
            "--trace in.csv: is the spec's `plant.input_file`",
        )
        .with(
            "f.yaml",
            edit(
                &fmu_spec,
                "path: plant.fmu",
                "path: plant.fmu\n  input_file: in.csv",
            ),
        )
        .with("plant.fmu", fmu_bytes.clone())
        .with("in.csv", "time,x\n0,1\n"),
    );
    // A good run writes its output, and only it.
    cases.push(
        case(
            "a good --trace",
            &["solve", "arm2.yaml", "--trace", "t.csv"],
            0,
            "",
        )
        .adding("t.csv"),
    );
    family("outputs", cases, 35);
}

impl Case {
    /// Makes `link` another name of the case's `file` before the run.
    fn hard_link(mut self, file: &str, link: &str) -> Case {
        self.links.push((file.into(), link.into()));
        self
    }
}

#[test]
fn a_full_disk_or_a_closed_pipe_on_stdout_is_no_panic() {
    let mut cases = vec![];
    let commands: [&[&str]; 8] = [
        &["check", "arm2.yaml"],
        &["solve", "arm2.yaml"],
        &["solve", "arm2.yaml", "--format", "json"],
        &["evaluate", "arm2.yaml", "--goals", "3"],
        &[
            "compare",
            "arm2.yaml",
            "--goals",
            "2",
            "--methods",
            "gdmi,dls",
        ],
        &["train", "arm2.yaml", "--calls", "50", "--out", "m.json"],
        &[
            "diagnose",
            "tank.yaml",
            "--model",
            "tank.json",
            "--symptoms",
            "y.yaml",
        ],
        &["fmu", "--help"],
    ];
    for command in commands {
        let adds = if command.contains(&"train") {
            Some("m.json")
        } else {
            None
        };
        let full = case(
            format!("{} > /dev/full", command.join(" ")),
            command,
            1,
            "cannot write to standard output",
        )
        .to(Out::Full);
        let closed =
            case(format!("{} | (closed)", command.join(" ")), command, 0, "").to(Out::Closed);
        let leak = std::fs::read(root().join("specs/symptoms/three_tank_leak2.yaml")).unwrap();
        for mut c in [full, closed] {
            if let Some(a) = adds {
                c = c.adding(a);
            }
            cases.push(c.with("y.yaml", leak.clone()));
        }
    }
    family("stdout", cases, 16);
}
