//! Text that is not what it seems gets a clear message.

use super::*;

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
