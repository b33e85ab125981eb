//! Broken foreign and malformed files are refused and layout is no change.

use super::*;

#[test]
fn broken_foreign_and_malformed_files_are_refused_and_layout_is_no_change() {
    let t = trained();
    let (arm, tank) = (&t.arm, &t.tank);
    let g = Kind::Goal;
    let dk = Kind::Diagnosis;
    let not_a_model = "not a gdmi model file";
    let reads = "; this gdmi reads `gdmi-model` version 2";
    let half = |b: &Vec<u8>| b[..b.len() / 2].to_vec();
    let first_param = |b: &[u8]| {
        let at = find(b, "\"params\": [\n") + "\"params\": [\n".len();
        let text = String::from_utf8(b[at..].to_vec()).unwrap();
        let end = text.find([',', '\n']).unwrap();
        text[..end].trim().to_string()
    };
    let (ap, tp) = (first_param(arm), first_param(tank));
    let mut cases = vec![
        refused("cut in half", g, half(arm), not_a_model),
        refused("a diagnoser cut in half", dk, half(tank), not_a_model),
        refused(
            "the last byte cut off",
            g,
            arm[..arm.len() - 1].to_vec(),
            not_a_model,
        ),
        refused("one byte left", g, arm[..1].to_vec(), not_a_model),
        refused(
            "the checksum left out",
            g,
            without_checksum(arm),
            "no `checksum` field",
        ),
        refused(
            "a diagnoser's checksum left out",
            dk,
            without_checksum(tank),
            "no `checksum` field",
        ),
        refused("empty", g, vec![], "an empty file, not a gdmi model file"),
        refused(
            "white space only",
            dk,
            b"\n  \t\n".to_vec(),
            "an empty file",
        ),
        refused("not JSON", g, b"hello, model\n".to_vec(), not_a_model),
        refused("a spec given as the model", g, read(ARM), not_a_model),
        refused(
            "a JSON array",
            g,
            b"[1, 2, 3]\n".to_vec(),
            "1:1: not a gdmi model file: expected a JSON object",
        ),
        refused("JSON null", dk, b"null".to_vec(), "expected a JSON object"),
        refused(
            "a JSON string",
            g,
            b"  \"gdmi-model\"".to_vec(),
            "1:3: not a gdmi model file: expected a JSON object",
        ),
        refused(
            "an empty object",
            g,
            b"{}".to_vec(),
            &format!("a JSON file without a `format` field{reads}"),
        ),
        refused(
            "another format",
            g,
            replaced(arm, "\"gdmi-model\"", "\"gdmi-modle\""),
            &format!("a file of format \"gdmi-modle\"{reads}"),
        ),
        refused(
            "a format that is a number",
            dk,
            replaced(tank, "\"gdmi-model\"", "7"),
            "a file of format 7",
        ),
        refused(
            "version 1, as gdmi wrote it",
            g,
            replaced(&without_checksum(arm), "\"version\": 2", "\"version\": 1"),
            "a `gdmi-model` file of version 1, written before model files had a checksum",
        ),
        refused(
            "a diagnoser of version 1",
            dk,
            replaced(&without_checksum(tank), "\"version\": 2", "\"version\": 1"),
            "train the model again",
        ),
        refused(
            "version 3",
            g,
            replaced(arm, "\"version\": 2", "\"version\": 3"),
            &format!("a `gdmi-model` file of version 3{reads}"),
        ),
        refused(
            "version as text",
            g,
            replaced(arm, "\"version\": 2", "\"version\": \"2\""),
            "of version \"2\"",
        ),
        refused(
            "version 2.0",
            dk,
            replaced(tank, "\"version\": 2", "\"version\": 2.0"),
            "of version 2.0",
        ),
        refused(
            "version -2",
            g,
            replaced(arm, "\"version\": 2", "\"version\": -2"),
            "of version -2",
        ),
        refused(
            "no version",
            g,
            replaced(arm, "\"version\": 2,", ""),
            "without a `version` field",
        ),
        refused(
            "1e400 as a parameter",
            g,
            replaced(arm, &ap, "1e400"),
            "number out of range",
        ),
        refused(
            "-1e400 as a diagnoser's parameter",
            dk,
            replaced(tank, &tp, "-1e400"),
            "number out of range",
        ),
        refused(
            "1e400 as the threshold",
            dk,
            replaced(tank, "\"threshold\": ", "\"threshold\": 1e400, \"x\": "),
            "number out of range",
        ),
        refused(
            "a seed of 31 digits",
            g,
            replaced(
                arm,
                "\"seed\": ",
                "\"seed\": 1000000000000000000000000000000, \"x\": ",
            ),
            not_a_model,
        ),
        refused(
            "a negative count",
            g,
            replaced(arm, "\"plant_calls\": ", "\"plant_calls\": -5, \"x\": "),
            "invalid value: integer `-5`",
        ),
        refused(
            "a parameter as text",
            g,
            replaced(arm, &ap, &format!("\"{ap}\"")),
            "invalid type: string",
        ),
        refused(
            "NaN as a parameter",
            g,
            replaced(arm, &ap, "NaN"),
            not_a_model,
        ),
        refused(
            "Infinity as a scale",
            dk,
            replaced(tank, "\"input_scale\": [", "\"input_scale\": [Infinity, "),
            not_a_model,
        ),
        refused(
            "params twice",
            g,
            replaced(arm, "{", "{\n  \"params\": [],"),
            "duplicate field `params`",
        ),
        refused(
            "format twice",
            g,
            replaced(arm, "{", "{\n  \"format\": \"gdmi-model\","),
            "duplicate field `format`",
        ),
        refused(
            "the fingerprint's hash twice",
            g,
            replaced(arm, "\"hash\": ", "\"hash\": \"0\", \"hash\": "),
            "duplicate field `hash`",
        ),
        refused(
            "a diagnoser's threshold twice",
            dk,
            replaced(
                tank,
                "\"threshold\": ",
                "\"threshold\": 1.0, \"threshold\": ",
            ),
            "duplicate field `threshold`",
        ),
        refused(
            "an unknown key",
            g,
            replaced(arm, "{", "{\n  \"comment\": \"edited\","),
            "unknown field `comment`",
        ),
        refused(
            "an unknown key in the net",
            dk,
            replaced(tank, "\"inputs\": ", "\"bias\": 0, \"inputs\": "),
            "unknown field `bias`",
        ),
        refused(
            "an unknown key in the noise",
            dk,
            replaced(tank, "\"std\": ", "\"mean\": [], \"std\": "),
            "unknown field `mean`",
        ),
        refused(
            "an unknown key in the training",
            g,
            replaced(arm, "\"goals\": ", "\"goal_list\": [], \"goals\": "),
            "unknown field `goal_list`",
        ),
        refused(
            "a checksum in capitals",
            g,
            replaced(arm, "\"sha256:", "\"SHA256:"),
            "`checksum`: expected `sha256:` and 64 lowercase hexadecimal digits",
        ),
        refused(
            "a checksum cut short",
            dk,
            replaced(tank, "\"sha256:", "\"sha256:0\", \"x\": \""),
            "not a gdmi model file: unknown field `x`",
        ),
        refused(
            "a checksum of null",
            g,
            replaced(arm, "\"checksum\": \"", "\"checksum\": null, \"y\": \""),
            "unknown field `y`",
        ),
        refused(
            "another model's checksum",
            dk,
            {
                let sum = &arm[find(arm, "\"sha256:")..][..73];
                let own = &tank[find(tank, "\"sha256:")..][..73];
                replaced(
                    tank,
                    std::str::from_utf8(own).unwrap(),
                    std::str::from_utf8(sum).unwrap(),
                )
            },
            "checksum mismatch",
        ),
        refused(
            "a parameter nested 100 000 deep",
            g,
            replaced(
                arm,
                &ap,
                &format!("{}{}", "[".repeat(100_000), "]".repeat(100_000)),
            ),
            "invalid type: sequence, expected f64",
        ),
        refused(
            "an unknown key nested 100 000 deep",
            g,
            replaced(
                arm,
                "{",
                &format!(
                    "{{\"deep\": {}{},",
                    "[".repeat(100_000),
                    "]".repeat(100_000)
                ),
            ),
            "unknown field `deep`",
        ),
        refused(
            "unbalanced nesting",
            g,
            replaced(
                arm,
                "\"params\": [",
                &format!("\"params\": [{}", "[".repeat(300)),
            ),
            not_a_model,
        ),
        refused(
            "a byte that is not UTF-8",
            g,
            {
                let mut b = arm.clone();
                let at = find(&b, "\"arm2\"") + 1;
                b[at] = 0xFF;
                b
            },
            "not a gdmi model file: not UTF-8 text",
        ),
        refused(
            "a NUL byte first",
            dk,
            [b"\0".as_slice(), tank].concat(),
            not_a_model,
        ),
        refused(
            "UTF-16",
            g,
            {
                let mut b = vec![0xFF, 0xFE];
                b.extend(arm.iter().flat_map(|&c| [c, 0]));
                b
            },
            "1:1: not a gdmi model file: not UTF-8 text",
        ),
        refused(
            "two byte order marks",
            g,
            [b"\xEF\xBB\xBF\xEF\xBB\xBF".as_slice(), arm].concat(),
            not_a_model,
        ),
        refused(
            "trailing text",
            g,
            [arm.as_slice(), b"\n-- edited\n"].concat(),
            "trailing characters",
        ),
        refused(
            "the file twice",
            dk,
            [tank.as_slice(), tank].concat(),
            "trailing characters",
        ),
    ];
    // Layout is no change of content.
    let bom = |b: &Vec<u8>| [b"\xEF\xBB\xBF".as_slice(), b].concat();
    cases.push(accepted("a byte order mark", g, bom(arm)));
    cases.push(accepted(
        "a diagnoser with a byte order mark",
        dk,
        bom(tank),
    ));
    let crlf = |b: &Vec<u8>| {
        String::from_utf8(b.clone())
            .unwrap()
            .replace('\n', "\r\n")
            .into_bytes()
    };
    cases.push(accepted("CRLF line ends", g, crlf(arm)));
    let compact =
        |b: &Vec<u8>| serde_json::to_vec(&serde_json::from_slice::<Value>(b).unwrap()).unwrap();
    cases.push(accepted("compact, keys sorted", dk, compact(tank)));
    check(cases, "file", 50);
}
