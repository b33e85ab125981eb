//! Hostile input on the FMU side (issue 16). Archives that would fill a disk or write
//! outside their folder; runs too large to hold or to wait for; defaults that would
//! loop forever; and what crashed or killed runs leave behind. Every refused case runs
//! the real `gdmi`, must end (a hang fails the test after a minute) with exit 2 and the
//! limit named on the first line of its stderr, and leaves the spec, the FMU, an earlier
//! output and the temporary folder as they were.

mod common;
#[path = "hostile_fmus/craft.rs"]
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

// ---------------------------------------------------------------------------------
// Sizes nothing bounded: runs too long to wait for or too large to hold.

#[test]
fn fmu_simulate_refuses_runs_too_large_at_the_flag_that_makes_them() {
    let sb = Sandbox::new();
    let fmu = sb.copy(&tank(), "three_tank.fmu");
    let out = earlier_output(&sb);
    let cases: [(&[&str], &str); 12] = [
        (
            &["--output-interval", "1e-300"],
            "error: --output-interval: the run from 0 to 1500 s in steps of 1e-300 s takes 1.500e303 communication steps, more than the limit of 1e7 per run",
        ),
        (
            &["--stop-time", "1e12"],
            "error: --stop-time: the run from 0 to 1e12 s takes 1.000e11 of the FMU's default-experiment steps of 10 s, more than the limit of 1e9",
        ),
        (
            &["--stop-time", "2e7", "--output-interval", "1"],
            "error: --output-interval: the run from 0 to 2e7 s in steps of 1 s takes 2.000e7 communication steps, more than the limit of 1e7",
        ),
        (
            // 10^7 steps are allowed, but not with seven columns.
            &["--stop-time", "1e7", "--output-interval", "1"],
            "error: --output-interval: the run records 10000001 rows of 7 numbers, 7.000e7 in all, more than the limit of 2.5e7 per run (200 MB)",
        ),
        (
            &["--stop-time", "1e300"],
            "error: --stop-time: the run from 0 to 1e300 s reaches past ±1e12 s, the limit on a run's times",
        ),
        (
            &["--start-time", "-1e13"],
            "error: --start-time: the run from -1e13 to 1500 s reaches past ±1e12 s",
        ),
        (
            &["--output-interval", "0"],
            "error: --output-interval: the communication step must be above 0, found 0",
        ),
        (
            &["--output-interval", "-1"],
            "error: --output-interval: the communication step must be above 0, found -1",
        ),
        (
            &["--output-interval", "nan"],
            "error: --output-interval: the communication step must be above 0, found NaN",
        ),
        (
            &["--output-interval", "inf"],
            "error: --output-interval: the communication step must be above 0, found inf",
        ),
        (
            &["--stop-time", "nan"],
            "error: --stop-time: the stop time (NaN) must be a finite time after the start time (0)",
        ),
        (
            &["--stop-time", "inf"],
            "error: --stop-time: the stop time (inf) must be a finite time after the start time (0)",
        ),
    ];
    for (flags, want) in cases {
        let mut args = vec!["fmu", "simulate", s(&fmu), "--output", s(&out)];
        args.extend_from_slice(flags);
        refused(&sb, &args, want, &[&fmu, &out]);
        // In process too: the limits hold before any child is started.
        args.push("--in-process");
        refused(&sb, &args, want, &[&fmu, &out]);
    }
}

#[test]
fn check_refuses_runs_too_large_at_the_field_that_makes_them() {
    let sb = Sandbox::new();
    let fmu = sb.copy(&tank(), "three_tank.fmu");
    let cases = [
        (
            "  stop_time: 100\n  step: 1e-9\n",
            "5:9: plant.step: the run from 0 to 100 s in steps of 1e-9 s takes 1.000e11 communication steps, more than the limit of 1e7 per run",
        ),
        (
            "  stop_time: 1e12\n",
            "4:14: plant.stop_time: the run from 0 to 1e12 s takes 1.000e11 of the FMU's default-experiment steps of 10 s, more than the limit of 1e9",
        ),
        (
            "  stop_time: 2e7\n  step: 1\n",
            "5:9: plant.step: the run from 0 to 2e7 s in steps of 1 s takes 2.000e7 communication steps",
        ),
        (
            // 9·10^6 steps, but three numbers a row (time, y1, y2).
            "  stop_time: 9e6\n  step: 1\n",
            "5:9: plant.step: the run records 9000001 rows of 3 numbers, 2.700e7 in all, more than the limit of 2.5e7 per run",
        ),
        (
            "  stop_time: 1e300\n",
            "4:14: plant.stop_time: the run from 0 to 1e300 s reaches past ±1e12 s",
        ),
        (
            "  start_time: -1e13\n",
            "4:15: plant.start_time: the run from -1e13 to 1500 s reaches past ±1e12 s",
        ),
        (
            "  step: 0\n",
            "4:9: plant.step: expected a number greater than 0, found 0",
        ),
        (
            "  step: -1\n",
            "4:9: plant.step: expected a number greater than 0, found -1",
        ),
        ("  step: .nan\n", "4:9: plant.step: expected a finite number"),
        ("  step: .inf\n", "4:9: plant.step: expected a finite number"),
    ];
    for (i, (plant, want)) in cases.into_iter().enumerate() {
        let spec = tank_spec(&sb, &format!("case{i}.yaml"), &fmu, plant);
        let first = refused(&sb, &["check", s(&spec)], want, &[&fmu, &spec]);
        assert!(
            first.starts_with(&format!("{}:", spec.display())),
            "{first}"
        );
    }
}

#[test]
fn a_default_stop_time_of_1e300_is_refused_at_the_fmu() {
    let sb = Sandbox::new();
    let out = earlier_output(&sb);
    // With its step of 10 s, and with no step at all (no unit to measure the run by).
    for (name, experiment) in [
        (
            "far.fmu",
            r#"<DefaultExperiment startTime="0" stopTime="1e300" stepSize="10"/>"#,
        ),
        (
            "far_stepless.fmu",
            r#"<DefaultExperiment startTime="0" stopTime="1e300"/>"#,
        ),
    ] {
        let fmu = tank_with_experiment(&sb, name, experiment);
        let want = "the run from 0 to 1e300 s reaches past ±1e12 s, the limit on a run's times";
        let first = refused(
            &sb,
            &["fmu", "simulate", s(&fmu), "--output", s(&out)],
            want,
            &[&fmu, &out],
        );
        assert!(
            first.starts_with(&format!("error: {}:", fmu.display())),
            "{first}"
        );
        let spec = tank_spec(&sb, "far.yaml", &fmu, "");
        let first = refused(&sb, &["check", s(&spec)], want, &[&fmu, &spec]);
        assert!(first.contains("plant.path: "), "{first}");
    }
    // A default experiment of 1e11 s in steps of 10 s: within the times, past the effort.
    let fmu = tank_with_experiment(
        &sb,
        "long.fmu",
        r#"<DefaultExperiment startTime="0" stopTime="1e11" stepSize="10"/>"#,
    );
    refused(
        &sb,
        &["fmu", "simulate", s(&fmu), "--output", s(&out)],
        "takes 1.000e10 of the FMU's default-experiment steps of 10 s, more than the limit of 1e9",
        &[&fmu, &out],
    );
}

// ---------------------------------------------------------------------------------
// Endless loops: a defaulted step that is no step.

#[test]
fn a_declared_step_of_zero_ends_at_once_with_exit_2() {
    let sb = Sandbox::new();
    let out = earlier_output(&sb);
    for (name, step, shown) in [
        ("zero.fmu", "0", "0"),
        ("negative.fmu", "-1", "-1"),
        ("nan.fmu", "nan", "NaN"),
    ] {
        let fmu = tank_with_experiment(
            &sb,
            name,
            &format!(r#"<DefaultExperiment startTime="0" stopTime="1500" stepSize="{step}"/>"#),
        );
        let want = format!(
            "the FMU declares the default experiment's stepSize = {shown}, which is no step to run at"
        );
        let first = refused(
            &sb,
            &["fmu", "simulate", s(&fmu), "--output", s(&out)],
            &want,
            &[&fmu, &out],
        );
        assert!(first.ends_with("with --output-interval"), "{first}");
        // The stop time given, the step is still the FMU's fault.
        let spec = tank_spec(&sb, "zero.yaml", &fmu, "  stop_time: 100\n");
        let first = refused(&sb, &["check", s(&spec)], &want, &[&fmu, &spec]);
        assert!(first.contains(":3:9: plant.path: "), "{first}");
        assert!(
            first.ends_with("give the communication step as `step`"),
            "{first}"
        );
        // Given a step, the FMU runs.
        let ok = finish(sb.gdmi(&["fmu", "simulate", s(&fmu), "--output-interval", "100"]));
        assert_eq!(ok.status.code(), Some(0), "{}", text(&ok.stderr));
        assert_eq!(text(&ok.stdout).lines().count(), 17);
    }
    // FMI 3.0's fixed internal step of 0.
    let fmu = edited(&sb, &motor(), "fixed_zero.fmu", |x| {
        x.replace(
            r#"<CoSimulation modelIdentifier="dc_motor""#,
            r#"<CoSimulation modelIdentifier="dc_motor" fixedInternalStepSize="0""#,
        )
    });
    refused(
        &sb,
        &["fmu", "simulate", s(&fmu), "--output", s(&out)],
        "the FMU declares fixedInternalStepSize = 0, which is no step to run at",
        &[&fmu, &out],
    );
}

#[test]
fn a_span_too_short_for_any_step_ends_at_once() {
    let sb = Sandbox::new();
    let out = earlier_output(&sb);
    // No declared step: FMPy's automatic interval of 5e-324 s is 0, which doubles
    // forever without a bound.
    let fmu = tank_with_experiment(
        &sb,
        "stepless.fmu",
        r#"<DefaultExperiment startTime="0" stopTime="1500"/>"#,
    );
    refused(
        &sb,
        &[
            "fmu",
            "simulate",
            s(&fmu),
            "--stop-time",
            "5e-324",
            "--output",
            s(&out),
        ],
        &format!(
            "error: {}: the communication step must be above 0, found 0",
            fmu.display()
        ),
        &[&fmu, &out],
    );
}

// ---------------------------------------------------------------------------------
// Archives: bombs, floods, escapes.

/// The three-tank FMU's own entries, and `extra` after them.
fn tank_archive(sb: &Sandbox, name: &str, extra: Vec<Entry>) -> PathBuf {
    let mut entries = craft::entries_of(&tank());
    entries.extend(extra);
    let path = sb.path(name);
    craft::write(&path, &entries);
    path
}

/// `fmu info`, `fmu simulate` and `check` on the archive `fmu` all refuse it with
/// `want`.
fn every_command_refuses(sb: &Sandbox, fmu: &Path, want: &str) -> usize {
    let out = earlier_output(sb);
    refused(sb, &["fmu", "info", s(fmu)], want, &[fmu]);
    refused(
        sb,
        &["fmu", "simulate", s(fmu), "--output", s(&out)],
        want,
        &[fmu, &out],
    );
    let spec = tank_spec(sb, "archive.yaml", fmu, "");
    let first = refused(sb, &["check", s(&spec)], want, &[fmu, &spec]);
    assert!(first.contains("plant.path: "), "{first}");
    3
}

#[test]
fn the_crafted_archives_are_what_they_say() {
    // The writer's deflated zeros and CRCs, read back by the zip crate.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("zeros.zip");
    craft::write(
        &path,
        &[Entry::zeros("z", 1000), Entry::stored("a", b"abc")],
    );
    let mut z = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let mut bytes = vec![];
    std::io::Read::read_to_end(&mut z.by_name("z").unwrap(), &mut bytes).unwrap();
    assert_eq!(bytes.len(), 258_001);
    assert!(bytes.iter().all(|&b| b == 0));
    assert_eq!(craft::crc32_of_zeros(258_001), craft::crc32(&bytes));
    assert_eq!(craft::crc32(b"abc"), 0x3524_41C2);
}

#[test]
fn a_zip_bomb_is_refused_before_anything_is_unpacked() {
    let sb = Sandbox::new();
    // 2.17 GB of zeros in 13.6 MB; index and data tell the truth.
    let zeros = Entry::zeros("resources/zeros.bin", 8_400_000);
    let total = zeros.size
        + craft::entries_of(&tank())
            .iter()
            .map(|e| e.size)
            .sum::<u64>();
    let bomb = tank_archive(&sb, "bomb.fmu", vec![zeros]);
    assert!(std::fs::metadata(&bomb).unwrap().len() < 20_000_000);
    every_command_refuses(
        &sb,
        &bomb,
        &format!("the archive's index says it unpacks to {total} bytes, more than the limit of 1 GiB (1073741824 bytes) an FMU may unpack to"),
    );
}

#[test]
fn an_entry_that_holds_more_than_its_index_says_is_refused() {
    let sb = Sandbox::new();
    // 26 MB of zeros declared as 1000 bytes.
    let mut liar = Entry::zeros("resources/table.bin", 100_000);
    liar.size = 1000;
    let fmu = tank_archive(&sb, "liar.fmu", vec![liar]);
    every_command_refuses(
        &sb,
        &fmu,
        "entry `resources/table.bin` holds more than the 1000 bytes the archive's index declares for it",
    );
}

#[test]
fn a_flood_of_entries_is_refused() {
    let sb = Sandbox::new();
    let path = sb.path("flood.fmu");
    {
        let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored);
        for i in 0..65_536 {
            z.start_file(format!("resources/{i}"), options).unwrap();
        }
        z.finish().unwrap();
    }
    every_command_refuses(
        &sb,
        &path,
        "the archive has 65536 entries, more than the limit of 65535 on an FMU",
    );
}

#[test]
fn entries_that_leave_the_folder_are_refused() {
    let sb = Sandbox::new();
    let outside = sb.path("abs.txt");
    let cases = [
        (
            Entry::stored("../escape.txt", b"x"),
            "entry `../escape.txt` would be written outside the folder the FMU is unpacked into",
        ),
        (
            Entry::stored("resources/../../escape.txt", b"x"),
            "entry `resources/../../escape.txt` would be written outside",
        ),
        (
            Entry::stored(s(&outside), b"x"),
            "would be written outside the folder the FMU is unpacked into (an absolute path, or `..`)",
        ),
        (
            Entry::symlink("resources/passwd", "/etc/passwd"),
            "entry `resources/passwd` is a symbolic link; gdmi does not unpack links out of an FMU",
        ),
        (
            Entry::symlink("resources/up", "../.."),
            "entry `resources/up` is a symbolic link",
        ),
    ];
    for (i, (entry, want)) in cases.into_iter().enumerate() {
        let fmu = tank_archive(&sb, &format!("escape{i}.fmu"), vec![entry]);
        every_command_refuses(&sb, &fmu, want);
        for gone in [
            sb.path("escape.txt"),
            outside.clone(),
            sb.dir.path().join("../escape.txt"),
        ] {
            assert!(!gone.exists(), "{}", gone.display());
        }
    }
}

#[test]
fn an_fmu_file_over_the_limit_is_refused_unread() {
    let sb = Sandbox::new();
    // Sparse: costs nothing on disk.
    let big = sb.path("big.fmu");
    std::fs::File::create(&big)
        .unwrap()
        .set_len((1 << 30) + 1)
        .unwrap();
    refused(
        &sb,
        &["fmu", "info", s(&big)],
        "the file has 1073741825 bytes, more than the limit of 1 GiB (1073741824 bytes) on an FMU",
        &[],
    );
}

// ---------------------------------------------------------------------------------
// Leftovers: crashes, kills, and the sweep of what they left.

/// What is in TMPDIR now: unpacked FMUs (a regular `modelDescription.xml`) and folders
/// that link to one.
fn unpacks(sb: &Sandbox) -> (usize, usize) {
    let mut real = 0;
    let mut linked = 0;
    for p in sb.left() {
        if p.file_name().is_some_and(|n| n == "modelDescription.xml") {
            match std::fs::symlink_metadata(&p) {
                Ok(m) if m.file_type().is_symlink() => linked += 1,
                Ok(_) => real += 1,
                Err(_) => {}
            }
        }
    }
    (real, linked)
}

/// Waits (a minute at most) until `ready` holds.
fn wait_for(what: &str, mut ready: impl FnMut() -> bool) {
    let end = Instant::now() + Duration::from_secs(60);
    while !ready() {
        assert!(Instant::now() < end, "waited a minute for {what}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The decay-rate spec of the quirky FMU at `fmu`, evaluated on 20 goals.
fn decay_spec(sb: &Sandbox, fmu: &Path) -> PathBuf {
    let spec = sb.path("decay.yaml");
    std::fs::write(
        &spec,
        format!(
            "plant:\n  kind: fmu\n  path: {}\n  timeout: 1\n  reset: fresh\nactions:\n  - {{name: k, range: [0.1, 3]}}\ngoal:\n  - {{name: x, range: [0, 1], tolerance: 0.0001}}\nsolver: {{method: dls, max_calls: 30, seed: 2}}\nevaluation: {{goals: 20, sample: {{kind: box}}}}\n",
            fmu.display()
        ),
    )
    .unwrap();
    spec
}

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
