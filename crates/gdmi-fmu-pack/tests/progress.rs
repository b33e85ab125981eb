//! `gdmi-fmu-pack` on a terminal shows cargo's own progress while it builds (the first
//! optimised build takes minutes); piped, it prints its one line and nothing more.

use std::process::Command;

#[test]
fn cargo_progress_shows_on_a_terminal_and_not_when_piped() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_gdmi-fmu-pack");
    let out = dir.path().to_str().unwrap();
    let piped = Command::new(bin).args(["--out", out]).output().unwrap();
    assert!(
        piped.status.success(),
        "{}",
        String::from_utf8_lossy(&piped.stderr)
    );
    let said = String::from_utf8_lossy(&piped.stderr);
    assert_eq!(said.lines().count(), 1, "{said}");
    assert!(
        said.starts_with("gdmi-fmu-pack: building the FMU crates"),
        "{said}"
    );
    // `script` gives the command a terminal; what it printed there is script's stdout.
    let tty = Command::new("script")
        .args(["-qec", &format!("'{bin}' --out '{out}'"), "/dev/null"])
        .output()
        .expect("script (util-linux) runs");
    let shown = String::from_utf8_lossy(&tty.stdout);
    assert!(tty.status.success(), "{shown}");
    assert!(
        shown.starts_with("gdmi-fmu-pack: building the FMU crates"),
        "{shown}"
    );
    assert!(
        shown.contains("Finished"),
        "no cargo progress on a terminal:\n{shown}"
    );
    assert!(dir.path().join("three_tank.fmu").exists() && dir.path().join("dc_motor.fmu").exists());
}
