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
    // Edits of the text of one model file: (case, what is replaced, by what, the refusal).
    let other_format = format!("a file of format \"gdmi-modle\"{reads}");
    let version_3 = format!("a `gdmi-model` file of version 3{reads}");
    let (ap_text, deep) = (
        format!("\"{ap}\""),
        "[".repeat(100_000) + &"]".repeat(100_000),
    );
    let deep_key = format!("{{\"deep\": {deep},");
    let unbalanced = format!("\"params\": [{}", "[".repeat(300));
    let arm_edits: [(&str, &str, &str, &str); 20] = [
        (
            "another format",
            "\"gdmi-model\"",
            "\"gdmi-modle\"",
            &other_format,
        ),
        ("version 3", "\"version\": 2", "\"version\": 3", &version_3),
        (
            "version as text",
            "\"version\": 2",
            "\"version\": \"2\"",
            "of version \"2\"",
        ),
        (
            "version -2",
            "\"version\": 2",
            "\"version\": -2",
            "of version -2",
        ),
        (
            "no version",
            "\"version\": 2,",
            "",
            "without a `version` field",
        ),
        ("1e400 as a parameter", &ap, "1e400", "number out of range"),
        (
            "a seed of 31 digits",
            "\"seed\": ",
            "\"seed\": 1000000000000000000000000000000, \"x\": ",
            not_a_model,
        ),
        (
            "a negative count",
            "\"plant_calls\": ",
            "\"plant_calls\": -5, \"x\": ",
            "invalid value: integer `-5`",
        ),
        ("a parameter as text", &ap, &ap_text, "invalid type: string"),
        ("NaN as a parameter", &ap, "NaN", not_a_model),
        (
            "params twice",
            "{",
            "{\n  \"params\": [],",
            "duplicate field `params`",
        ),
        (
            "format twice",
            "{",
            "{\n  \"format\": \"gdmi-model\",",
            "duplicate field `format`",
        ),
        (
            "the fingerprint's hash twice",
            "\"hash\": ",
            "\"hash\": \"0\", \"hash\": ",
            "duplicate field `hash`",
        ),
        (
            "an unknown key",
            "{",
            "{\n  \"comment\": \"edited\",",
            "unknown field `comment`",
        ),
        (
            "an unknown key in the training",
            "\"goals\": ",
            "\"goal_list\": [], \"goals\": ",
            "unknown field `goal_list`",
        ),
        (
            "a checksum in capitals",
            "\"sha256:",
            "\"SHA256:",
            "`checksum`: expected `sha256:` and 64 lowercase hexadecimal digits",
        ),
        (
            "a checksum of null",
            "\"checksum\": \"",
            "\"checksum\": null, \"y\": \"",
            "unknown field `y`",
        ),
        (
            "a parameter nested 100 000 deep",
            &ap,
            &deep,
            "invalid type: sequence, expected f64",
        ),
        (
            "an unknown key nested 100 000 deep",
            "{",
            &deep_key,
            "unknown field `deep`",
        ),
        (
            "unbalanced nesting",
            "\"params\": [",
            &unbalanced,
            not_a_model,
        ),
    ];
    let own_sum = std::str::from_utf8(&tank[find(tank, "\"sha256:")..][..73]).unwrap();
    let arm_sum = std::str::from_utf8(&arm[find(arm, "\"sha256:")..][..73]).unwrap();
    let tank_edits: [(&str, &str, &str, &str); 10] = [
        (
            "a format that is a number",
            "\"gdmi-model\"",
            "7",
            "a file of format 7",
        ),
        (
            "version 2.0",
            "\"version\": 2",
            "\"version\": 2.0",
            "of version 2.0",
        ),
        (
            "-1e400 as a diagnoser's parameter",
            &tp,
            "-1e400",
            "number out of range",
        ),
        (
            "1e400 as the threshold",
            "\"threshold\": ",
            "\"threshold\": 1e400, \"x\": ",
            "number out of range",
        ),
        (
            "Infinity as a scale",
            "\"input_scale\": [",
            "\"input_scale\": [Infinity, ",
            not_a_model,
        ),
        (
            "a diagnoser's threshold twice",
            "\"threshold\": ",
            "\"threshold\": 1.0, \"threshold\": ",
            "duplicate field `threshold`",
        ),
        (
            "an unknown key in the net",
            "\"inputs\": ",
            "\"bias\": 0, \"inputs\": ",
            "unknown field `bias`",
        ),
        (
            "an unknown key in the noise",
            "\"std\": ",
            "\"mean\": [], \"std\": ",
            "unknown field `mean`",
        ),
        (
            "a checksum cut short",
            "\"sha256:",
            "\"sha256:0\", \"x\": \"",
            "not a gdmi model file: unknown field `x`",
        ),
        (
            "another model's checksum",
            own_sum,
            arm_sum,
            "checksum mismatch",
        ),
    ];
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
    for (kind, model, edits) in [(g, arm, &arm_edits[..]), (dk, tank, &tank_edits[..])] {
        cases.extend(
            edits.iter().map(|&(name, from, to, says)| {
                refused(name, kind, replaced(model, from, to), says)
            }),
        );
    }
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
