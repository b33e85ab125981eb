//! End-to-end: how the `gdmi` binary talks to its user — bad flags and goals exit 2 and
//! say why, and text output names the spec's components.

mod common;

use common::{gdmi, spec, words};

#[test]
fn bad_flags_and_goals_exit_2() {
    let cases = [
        "solve specs/arm3.yaml --goal 1,2,3",
        "solve specs/arm3.yaml --method newton",
        "evaluate specs/arm3.yaml --goals 0",
        "solve specs/arm3.yaml --trace /no/such/dir/t.csv",
        // Flags that do not go together, refused by clap before the spec is read.
        "evaluate specs/arm3.yaml --scenario-csv rows.csv",
        "evaluate specs/arm3.yaml --refine-calls 5",
        "evaluate specs/three_tank_diagnosis.yaml --scenarios 5 --max-calls 9",
        // A method setting where no method runs would be silently unused.
        "evaluate specs/three_tank_diagnosis.yaml --scenarios 5 --set trust=0.1",
    ];
    for line in cases {
        let args = &words(line);
        let out = gdmi(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty(), "{args:?} says why");
    }
    let out = gdmi(&["solve", "specs/arm3.yaml", "--method", "newton"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("gdmi-paper"));
    // A number flag says what it expected, in words, and quotes what was typed.
    let worded: [(&[&str], &str); 6] = [
        (
            &["evaluate", "specs/arm3.yaml", "--seed", "abc"],
            "expected a seed, a whole number from 0 to 18 446 744 073 709 551 615 (digits, or `1e6`), found `abc`",
        ),
        (
            &["solve", "specs/arm3.yaml", "--seed", "1e30"],
            "`1e30` is more than the largest seed",
        ),
        (
            &["evaluate", "specs/arm3.yaml", "--goals", "1e30"],
            "`1e30` goals: more than the limit of 1 000 000",
        ),
        (
            &["fmu", "simulate", "target/fmus/three_tank.fmu", "--stop-time", "abc"],
            "expected a time in seconds (a number: `10`, `1.5`, `2e3`), found `abc`",
        ),
        (
            &["fmu", "simulate", "target/fmus/three_tank.fmu", "--start-time", "1s"],
            "found `1s`",
        ),
        (
            &["solve", "specs/arm3.yaml", "--method", "gdmi", "--set", "replay_steps=-1"],
            "setting `replay_steps`: invalid value: integer `-1`, expected a whole number of at least 0",
        ),
    ];
    for (args, says) in worded {
        let out = gdmi(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        for rust in [
            "invalid digit",
            "invalid float literal",
            "usize",
            "18446744073709551615",
        ] {
            assert!(!err.contains(rust), "{args:?} speaks Rust: {err}");
        }
    }
}

#[test]
fn text_output_names_the_components() {
    let out = gdmi(&["solve", &spec("arm2.yaml")]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("q1=") && text.contains("x=") && text.contains("2 of 2 goals reached"),
        "{text}"
    );
    let out = gdmi(&["evaluate", &spec("arm2.yaml"), "--goals", "10"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("success rate"));
}

/// Each experiment's `--help` speaks of itself only: `frozen` has no hidden widths,
/// `aba` and `hidden` no jammed joints, and each says what one of its trials is.
#[test]
fn each_experiment_help_speaks_of_itself() {
    let help = |name: &str| {
        let out = gdmi(&["experiment", name, "--help"]);
        assert_eq!(out.status.code(), Some(0));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let trials = |text: &str| {
        text.lines()
            .find(|l| l.trim_start().starts_with("--trials"))
            .unwrap_or_else(|| panic!("no --trials in\n{text}"))
            .to_string()
    };
    let (aba, frozen, hidden) = (help("aba"), help("frozen"), help("hidden"));
    for word in ["hidden", "width", "A→B→A"] {
        assert!(
            !frozen.contains(word),
            "frozen --help speaks of `{word}`:\n{frozen}"
        );
    }
    for (name, text) in [("aba", &aba), ("hidden", &hidden)] {
        for word in ["frozen", "jam"] {
            assert!(
                !text.contains(word),
                "{name} --help speaks of `{word}`:\n{text}"
            );
        }
    }
    assert!(trials(&aba).contains("per hidden-layer width"), "{aba}");
    assert!(trials(&frozen).contains("goals"), "{frozen}");
    assert!(trials(&hidden).contains("random goals"), "{hidden}");
}
