//! Properties of the spec loader on hostile text: whatever the bytes, it never panics,
//! and a refusal names the file, a place inside it (or none), and holds no raw control
//! character; nesting is refused exactly past its limit; counts exactly past theirs.

use gdmi_spec::limits::{MAX_CALLS_PER_GOAL, MAX_GOALS};
use gdmi_spec::yaml::MAX_DEPTH;
use gdmi_spec::{load, load_str, SpecError};
use proptest::prelude::*;
use std::path::Path;
use support::{apply, config, mutation};

mod support;

/// The bundled specs whose plants are built in (an FMU spec would open its FMU).
const SPECS: [&str; 6] = [
    "arm2.yaml",
    "arm3.yaml",
    "arm3-obstacle.yaml",
    "linear.yaml",
    "three_tank_diagnosis.yaml",
    "dc_motor_diagnosis.yaml",
];

fn bundled(i: usize) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs");
    std::fs::read_to_string(root.join(SPECS[i % SPECS.len()])).unwrap()
}

/// What every refusal must be: about `file`, at a place the text has, printable.
fn well_formed(e: &SpecError, file: &Path, text: &[u8]) -> Result<(), TestCaseError> {
    let shown = e.to_string();
    prop_assert!(shown.starts_with(&file.display().to_string()), "{shown}");
    prop_assert!(
        !shown.chars().any(|c| c.is_control() && c != '\n'),
        "a raw control character: {shown:?}"
    );
    if let Some((line, col)) = e.position {
        let lines = text.split(|&b| b == b'\n').count();
        prop_assert!(
            line >= 1 && line <= lines + 1,
            "line {line} of {lines}: {shown}"
        );
        prop_assert!(col >= 1, "{shown}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(300))]

    /// Bytes of a bundled spec changed at random: loaded or refused, never a panic.
    #[test]
    fn a_changed_spec_is_loaded_or_refused_clearly(i in 0usize..SPECS.len(), m in mutation()) {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("s.yaml");
        let bytes = apply(bundled(i).as_bytes(), &m);
        std::fs::write(&file, &bytes).unwrap();
        if let Err(e) = load(&file) {
            well_formed(&e, &file, &bytes)?;
        }
    }

    /// Any text at all: refused clearly (a spec needs a plant), never a panic.
    #[test]
    fn any_text_is_refused_clearly(text in "\\PC{0,200}|[\\x00-\\x7f]{0,200}") {
        let file = Path::new("any.yaml");
        let Err(e) = load_str(file, &text) else {
            return Err(TestCaseError::fail(format!("{text:?} was loaded as a spec")));
        };
        well_formed(&e, file, text.as_bytes())?;
    }

    /// Flow or block nesting: refused for its depth exactly when it is past the limit.
    #[test]
    fn nesting_is_refused_exactly_past_its_limit(depth in 1usize..80, flow in any::<bool>()) {
        let text = if flow {
            format!("plant: {}1{}\n", "[".repeat(depth), "]".repeat(depth))
        } else {
            let mut t = String::from("plant:\n");
            for i in 1..=depth {
                t.push_str(&format!("{}a{i}:\n", " ".repeat(i)));
            }
            t
        };
        let Err(e) = load_str(Path::new("deep.yaml"), &text) else {
            return Err(TestCaseError::fail("a spec of nothing but nesting was loaded"));
        };
        // `plant:` itself is a level: the text nests `depth` + 1 deep.
        let nested = e.message.contains("nest more than");
        prop_assert_eq!(nested, depth + 1 > MAX_DEPTH, "depth {}: {}", depth, e);
    }

    /// `evaluation.goals` and `solver.max_calls`: accepted exactly up to their limits.
    #[test]
    fn counts_are_accepted_exactly_up_to_their_limits(
        goals in prop_oneof![1u64..=MAX_GOALS as u64 + 10, any::<u64>()],
        calls in prop_oneof![1u64..=MAX_CALLS_PER_GOAL as u64 + 10, any::<u64>()],
    ) {
        let text = bundled(0)
            .replacen("  goals: 200", &format!("  goals: {goals}"), 1)
            .replacen("max_calls: 2000", &format!("max_calls: {calls}"), 1);
        let loaded = load_str(Path::new("c.yaml"), &text);
        let fits = goals <= MAX_GOALS as u64 && calls <= MAX_CALLS_PER_GOAL as u64;
        match loaded {
            Ok(spec) => {
                prop_assert!(fits, "goals {goals}, max_calls {calls} were accepted");
                prop_assert_eq!(spec.evaluation_goals as u64, goals);
                prop_assert_eq!(spec.max_calls as u64, calls);
            }
            Err(e) => {
                prop_assert!(!fits, "goals {goals}, max_calls {calls}: {e}");
                prop_assert!(e.message.contains("more than the limit"), "{e}");
            }
        }
    }
}
