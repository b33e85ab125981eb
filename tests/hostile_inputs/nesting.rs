//! Deep and large yaml is refused before parsing.

use super::*;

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
            &DIAGNOSE_TANK,
            2,
            "the limit for a YAML file",
        )
        .with("y.yaml", symptoms),
    );
    family("nesting", cases, 20);
}
