//! A small three-tank diagnoser for the end-to-end tests: the shipped spec with a small
//! training run, so that the suite stays fast (the shipped spec trains on 9000 scenarios).

use super::{gdmi, stderr};
use std::path::{Path, PathBuf};
use std::process::Output;

/// A small diagnoser's training settings.
pub const SMALL: &[&str] = &[
    "scenarios: 400",
    "epochs: 15",
    "hidden: [32]",
    "learning_rate: 0.003",
];

/// A shipped diagnosis spec's text with the training settings of its `diagnosis:` block
/// (its `scenarios:` line) replaced by `settings`; the sensors and the rest stay.
pub fn with_settings(text: &str, settings: &[&str]) -> String {
    let line = text
        .lines()
        .find(|l| l.starts_with("  scenarios: 9000"))
        .expect("a shipped diagnosis block");
    let block: Vec<String> = settings.iter().map(|s| format!("  {s}")).collect();
    text.replacen(line, &block.join("\n"), 1)
}

/// The shipped three-tank diagnosis spec with a small diagnoser, written into `dir`.
pub fn small_tank_spec(dir: &Path) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("specs/three_tank_diagnosis.yaml")).unwrap();
    let small = with_settings(&text, SMALL);
    let path = dir.join("tank.yaml");
    std::fs::write(&path, small).unwrap();
    path
}

/// `gdmi train SPEC --out MODEL` with `flags` after.
pub fn train(spec: &Path, model: &Path, flags: &[&str]) -> Output {
    let mut args = vec![
        "train",
        spec.to_str().unwrap(),
        "--out",
        model.to_str().unwrap(),
    ];
    args.extend_from_slice(flags);
    gdmi(&args)
}

/// `gdmi diagnose SPEC --model MODEL` with `flags` after.
pub fn diagnose(spec: &Path, model: &Path, flags: &[&str]) -> Output {
    let mut args = vec![
        "diagnose",
        spec.to_str().unwrap(),
        "--model",
        model.to_str().unwrap(),
    ];
    args.extend_from_slice(flags);
    gdmi(&args)
}

/// [`small_tank_spec`] and the diagnoser trained on it (`tank.model.json` in `dir`).
pub fn small_tank(dir: &Path) -> (PathBuf, PathBuf) {
    let spec = small_tank_spec(dir);
    let model = dir.join("tank.model.json");
    let out = train(&spec, &model, &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    (spec, model)
}
