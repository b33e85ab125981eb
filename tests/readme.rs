//! The README's commands run as pasted: every `sh` block that runs `gdmi` is run here with
//! bash, `gdmi` on PATH as `cargo install --path .` puts it (the optimised build), and
//! must exit 0 and leave `git status` as it was. The blocks that set the machine up
//! (`apt-get`, FMPy's venv) and the main job and the tests are what `.ci/run` runs, as
//! the README gives them. Every shell block of the README and of docs/ is checked to be
//! pasteable: no `[--flag …]` placeholders, outputs under `target/` (or a docs figure).

mod common;

use common::{stderr, text};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The ```sh blocks of a Markdown file, each as its text.
fn shell_blocks(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut blocks = vec![];
    let mut current: Option<String> = None;
    for line in text.lines() {
        match &mut current {
            None if line.trim_start().starts_with("```sh") => current = Some(String::new()),
            Some(block) if line.trim_start().starts_with("```") => {
                blocks.push(std::mem::take(block));
                current = None;
            }
            Some(block) => {
                block.push_str(line);
                block.push('\n');
            }
            None => {}
        }
    }
    blocks
}

/// A block's commands: continuation lines joined, comments and blank lines left out.
fn commands(block: &str) -> Vec<String> {
    let joined = block.replace("\\\n", " ");
    joined
        .lines()
        .map(|l| match l.find(" #") {
            Some(i) if !l[..i].contains('\'') => &l[..i],
            _ => l,
        })
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(String::from)
        .collect()
}

/// The flags that name a file a command writes.
const OUTPUT_FLAGS: [&str; 7] = [
    "--out",
    "--csv",
    "--plot",
    "--results",
    "--output",
    "--scenario-csv",
    "--trace",
];

/// Where an output may go when pasted in a clone: under `target/`, a temporary folder
/// (a shell variable, `/tmp`), or one of the figures docs/ shows (regenerated in place).
fn output_is_clean(value: &str) -> bool {
    let v = value.trim_matches(|c| c == '"' || c == '\'');
    v.starts_with("target/")
        || v.starts_with('$')
        || v.starts_with("/tmp/")
        || (v.starts_with("docs/") && v.ends_with(".svg"))
}

/// A word of `command` that is a path under a capitalised placeholder (`OLD/gdmi`,
/// `DIR/out.csv`): capitals, digits or `_` up to a `/`. A shell variable (`$DIR/x`) is
/// not one.
fn placeholder_path(command: &str) -> Option<&str> {
    command
        .split(|c: char| c.is_whitespace() || c == '=')
        .map(|w| w.trim_matches(|c| c == '"' || c == '\''))
        .find(|w| {
            w.split_once('/').is_some_and(|(head, _)| {
                head.starts_with(|c: char| c.is_ascii_uppercase())
                    && head
                        .chars()
                        .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
            })
        })
}

fn markdown_files() -> Vec<PathBuf> {
    let mut files = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

#[test]
fn every_shell_block_of_the_readme_and_docs_pastes_as_it_is() {
    let mut checked = 0;
    for file in markdown_files() {
        for block in shell_blocks(&file) {
            for command in commands(&block) {
                checked += 1;
                let at = format!("{}: `{command}`", file.display());
                assert!(
                    !command.contains("[-") && !command.contains('…'),
                    "{at}: a placeholder, not a command"
                );
                if let Some(word) = placeholder_path(&command) {
                    panic!("{at}: `{word}` is a placeholder path, not one that exists");
                }
                let words: Vec<&str> = command.split_whitespace().collect();
                for pair in words.windows(2) {
                    if OUTPUT_FLAGS.contains(&pair[0]) {
                        assert!(
                            output_is_clean(pair[1]),
                            "{at}: {} {} writes into the clone (give target/...)",
                            pair[0],
                            pair[1]
                        );
                    }
                }
            }
        }
    }
    assert!(
        checked > 50,
        "only {checked} commands found: the parser lost the blocks"
    );
}

/// The lint catches what it is for, and lets real paths and variables through.
#[test]
fn placeholder_paths_are_caught() {
    for placeholder in [
        "tools/per-call-instructions.sh --method gdmi OLD/gdmi NEW/gdmi",
        "gdmi evaluate specs/arm3.yaml --csv=DIR/out.csv",
        "gdmi train SPEC_DIR/arm3.yaml --out 'OUT/m.json'",
    ] {
        assert!(placeholder_path(placeholder).is_some(), "{placeholder}");
    }
    for real in [
        "tools/per-call-instructions.sh target/gdmi-before target/release/gdmi",
        "gdmi evaluate specs/arm3.yaml --csv \"$dir/out.csv\" --out /tmp/Out/m.json",
        "OMP_NUM_THREADS=1 gdmi solve specs/arm3.yaml",
        "cp README.md target/",
    ] {
        assert_eq!(placeholder_path(real), None, "{real}");
    }
}

/// `gdmi` built as `cargo install --path .` builds it (the release profile, in this
/// workspace's target/), its folder to go first on PATH.
fn release_gdmi() -> PathBuf {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(root())
        .args(["build", "--release", "--locked", "--quiet", "--bin", "gdmi"])
        .output()
        .expect("cargo runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let bin = root().join("target/release");
    assert!(bin.join("gdmi").exists());
    bin
}

fn git_status() -> String {
    let out = Command::new("git")
        .current_dir(root())
        .args(["status", "--porcelain", "--untracked-files=all"])
        .output()
        .expect("git runs (the tests run in a clone)");
    assert!(out.status.success(), "{}", text(&out.stderr));
    text(&out.stdout)
}

#[test]
fn the_readme_gdmi_blocks_run_as_pasted_and_leave_the_clone_clean() {
    let blocks: Vec<String> = shell_blocks(&root().join("README.md"))
        .into_iter()
        .filter(|b| commands(b).iter().any(|c| c.starts_with("gdmi ")))
        .collect();
    assert!(
        blocks.len() >= 3,
        "{} README blocks run gdmi: the parser lost some",
        blocks.len()
    );
    let bin = release_gdmi();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    // The shard example resumes its files: those of an earlier, other run would be
    // refused, as they should.
    for i in 0..4 {
        let _ = std::fs::remove_file(root().join(format!("target/part-{i}.jsonl")));
    }
    let before = git_status();
    for block in &blocks {
        let out = Command::new("bash")
            .current_dir(root())
            .env("PATH", &path)
            .args(["-euo", "pipefail", "-c", block])
            .output()
            .expect("bash runs");
        assert_eq!(
            out.status.code(),
            Some(0),
            "this README block failed:\n{block}\n{}",
            stderr(&out)
        );
    }
    assert_eq!(
        git_status(),
        before,
        "the README's commands changed the clone"
    );
}

/// A set-up command with what does not change what it does left out: `sudo` (CI may run
/// as root), `--quiet`, `--locked`, a noninteractive apt and the output thrown away.
fn normalized(command: &str) -> String {
    command
        .split_whitespace()
        .filter(|w| {
            !["sudo", "$sudo", "--quiet", "--locked", ">/dev/null"].contains(w)
                && *w != "DEBIAN_FRONTEND=noninteractive"
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// `.ci/run` follows the README's set-up as written: its prerequisite line (the same
/// packages), FMPy's venv, `cargo install --path .` and then a `gdmi` command from PATH,
/// and the main job; so the README cannot drift from what CI proves.
#[test]
fn ci_runs_the_readme_set_up_as_written() {
    let readme: Vec<String> = shell_blocks(&root().join("README.md"))
        .iter()
        .flat_map(|b| commands(b))
        .collect();
    let ci_text = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    let ci: Vec<String> = commands(&ci_text).iter().map(|c| normalized(c)).collect();
    let find = |start: &str| {
        readme
            .iter()
            .find(|c| c.starts_with(start))
            .unwrap_or_else(|| panic!("the README has no `{start}…` command"))
            .clone()
    };
    let steps = [
        find("sudo apt-get update && sudo apt-get install -y "),
        find("python3 -m venv "),
        find("cargo install --path ."),
        find("cargo run --release -- evaluate "),
    ];
    for step in &steps {
        let want = normalized(step);
        // As the whole command, or at its end (the apt line runs only when something
        // is missing, after its `sudo` is chosen).
        assert!(
            ci.iter().any(|c| c.ends_with(&want)),
            ".ci/run does not run the README's `{step}` (as `{want}`)"
        );
    }
    let install = ci
        .iter()
        .position(|c| c == &normalized(&steps[2]))
        .expect(".ci/run runs `cargo install --path .`");
    assert!(
        ci[install..].iter().any(|c| c.starts_with("gdmi ")),
        ".ci/run runs no `gdmi` command from PATH after `cargo install --path .`"
    );
    // The packages are the README's, no more and no fewer.
    let packages = |c: &str| -> Vec<String> {
        c.split("install -y ")
            .nth(1)
            .map(|rest| rest.split_whitespace().map(String::from).collect())
            .unwrap_or_default()
    };
    let ci_apt = ci
        .iter()
        .find(|c| c.contains("apt-get update && apt-get install -y "))
        .expect(".ci/run installs the prerequisites");
    assert_eq!(packages(ci_apt), packages(&normalized(&steps[0])));
}
