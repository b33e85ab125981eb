//! `docs/spec.md` against the loader: the reference cannot drift from what a spec may say.
//!
//! Each table of the reference follows a marker that names its block
//! (`<!-- fields: plant(arm) -->`, `<!-- settings: gdmi -->`). For every block, a small
//! valid spec that has it is loaded once as it is, then with one field no block takes
//! (`zz_undocumented: 1`) put into the block. The loader refuses that field with the
//! list of those the block takes (serde's ``unknown field `zz_undocumented`, expected one
//! of `a`, `b` `` or a method's ``has no setting `zz_undocumented`; its settings are a,
//! b``), and that list must be the table's, no more and no fewer.

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

/// Every block the reference must document, by its marker.
const BLOCKS: [&str; 26] = [
    "fields: top",
    "fields: actions[]",
    "fields: goal[]",
    "fields: learner",
    "fields: solver",
    "fields: evaluation",
    "fields: evaluation.sample",
    "fields: constraints[]",
    "fields: diagnosis",
    "fields: diagnosis.sensors.SIGNAL",
    "fields: plant(arm)",
    "fields: plant(arm).obstacles[]",
    "fields: plant(arm).freeze",
    "fields: plant(fmu)",
    "fields: plant(three-tank)",
    "fields: plant(dc-motor)",
    "fields: plant(linear)",
    "fields: plant(command)",
    "fields: plant.outcomes.NAME",
    "settings: gdmi",
    "settings: gdmi-paper",
    "settings: gdmi-amortized",
    "settings: dls",
    "settings: lm",
    "settings: direct",
    "settings: indirect",
];

mod cases;

use cases::{cases, Case, EXTRA, MARK};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The reference's tables: per marker, the field names of the table that follows it.
fn documented() -> BTreeMap<String, BTreeSet<String>> {
    let path = root().join("docs/spec.md");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let lines: Vec<&str> = text.lines().collect();
    let mut tables = BTreeMap::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(marker) = line
            .trim()
            .strip_prefix("<!-- ")
            .and_then(|m| m.strip_suffix(" -->"))
            .filter(|m| m.starts_with("fields: ") || m.starts_with("settings: "))
        else {
            continue;
        };
        let place = |n: usize| format!("docs/spec.md:{}: `{marker}`", n + 1);
        let mut rows = lines[i + 1..]
            .iter()
            .enumerate()
            .skip_while(|(_, l)| l.trim().is_empty())
            .take_while(|(_, l)| l.trim_start().starts_with('|'))
            .map(|(k, l)| (i + 1 + k, *l));
        let (header, separator) = (rows.next(), rows.next());
        assert!(
            header.is_some() && separator.is_some_and(|(_, l)| l.contains("---")),
            "{}: expected a table (a header and its separator) right after the marker",
            place(i)
        );
        let mut fields = BTreeSet::new();
        for (n, row) in rows {
            let first = row.trim().trim_start_matches('|').split('|').next();
            let name = first
                .map(str::trim)
                .and_then(|c| c.strip_prefix('`'))
                .and_then(|c| c.strip_suffix('`'))
                .filter(|c| !c.is_empty() && !c.contains('`'))
                .unwrap_or_else(|| {
                    panic!(
                        "{}: the first column must be one field name in backticks, found {row:?}",
                        place(n)
                    )
                });
            assert!(
                fields.insert(name.to_string()),
                "{}: `{name}` is listed twice",
                place(n)
            );
        }
        assert!(!fields.is_empty(), "{}: the table has no rows", place(i));
        assert!(
            tables.insert(marker.to_string(), fields).is_none(),
            "{}: the marker appears twice",
            place(i)
        );
    }
    tables
}

/// The spec `text` loaded from a file in the repository (it is never written).
fn load(text: &str) -> Result<gdmi_spec::Spec, gdmi_spec::SpecError> {
    gdmi_spec::load_str(&root().join("tests/spec_reference.yaml"), text)
}

/// `spec` without its mark, and with the extra field at it.
fn versions(spec: &str) -> (String, String) {
    let at = spec
        .find(MARK)
        .expect("a case marks where the extra field goes");
    let alone = spec[at + 1..].starts_with('\n');
    let insert = if alone {
        format!("{EXTRA}: 1")
    } else {
        format!("{EXTRA}: 1, ")
    };
    let base = spec.replacen(MARK, "", 1);
    let probe = spec.replacen(MARK, &insert, 1);
    (base, probe)
}

/// The fields the loader lists when it refuses [`EXTRA`] in `block`.
fn accepted(block: &str, message: &str) -> Result<BTreeSet<String>, String> {
    if let Some(method) = block.strip_prefix("settings: ") {
        let rest = message
            .strip_prefix(&format!("method `{method}` has no setting `"))
            .and_then(|r| r.split_once("`; its settings are "))
            .filter(|(key, _)| key.ends_with(EXTRA))
            .ok_or_else(|| format!("not the message of an unknown setting: {message}"))?;
        return Ok(rest.1.split(", ").map(|k| k.trim().to_string()).collect());
    }
    let rest = message
        .strip_prefix(&format!("unknown field `{EXTRA}`, expected "))
        .ok_or_else(|| format!("not the message of an unknown field: {message}"))?;
    // `a`, `b` or `one of `a`, `b``: every name is between backticks.
    let names: BTreeSet<String> = rest
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    if names.is_empty() {
        return Err(format!("no field names in: {message}"));
    }
    Ok(names)
}

/// What one case finds wrong, if anything.
fn check(case: &Case, documented: &BTreeSet<String>) -> Option<String> {
    let (base, probe) = versions(&case.spec);
    match (load(&base), case.base_error) {
        (Ok(_), None) => {}
        (Err(e), Some(field)) if e.field == field => {}
        (Ok(_), Some(field)) => {
            return Some(format!(
                "the probe's spec loads, but was to fail at `{field}`:\n{base}"
            ))
        }
        (Err(e), _) => return Some(format!("the probe's spec itself is refused: {e}\n{base}")),
    }
    let e = match load(&probe) {
        Ok(_) => return Some(format!("`{EXTRA}` was accepted:\n{probe}")),
        Err(e) => e,
    };
    if e.field != case.at {
        return Some(format!(
            "the error is at `{}`, not at `{}`: {e}\n{probe}",
            e.field, case.at
        ));
    }
    let accepted = match accepted(case.block, &e.message) {
        Ok(a) => a,
        Err(why) => return Some(why),
    };
    if &accepted == documented {
        return None;
    }
    let list = |s: Vec<&String>| {
        s.iter()
            .map(|f| format!("`{f}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = vec![];
    let undocumented: Vec<_> = accepted.difference(documented).collect();
    if !undocumented.is_empty() {
        out.push(format!(
            "accepted but not documented: {}",
            list(undocumented)
        ));
    }
    let unknown: Vec<_> = documented.difference(&accepted).collect();
    if !unknown.is_empty() {
        out.push(format!("documented but not accepted: {}", list(unknown)));
    }
    Some(out.join("; "))
}

#[test]
fn every_block_has_its_section() {
    let tables = documented();
    let missing: Vec<&str> = BLOCKS
        .iter()
        .copied()
        .filter(|b| !tables.contains_key(*b))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/spec.md has no table for: {}",
        missing.join(", ")
    );
    let unknown: Vec<&String> = tables
        .keys()
        .filter(|m| !BLOCKS.contains(&m.as_str()))
        .collect();
    assert!(
        unknown.is_empty(),
        "docs/spec.md has markers no probe checks (add the block to BLOCKS and a case): {unknown:?}"
    );
    let cases = cases();
    let unprobed: Vec<&str> = BLOCKS
        .iter()
        .copied()
        .filter(|b| !cases.iter().any(|c| c.block == *b))
        .collect();
    assert!(unprobed.is_empty(), "blocks without a probe: {unprobed:?}");
}

#[test]
fn every_table_lists_exactly_the_fields_the_loader_takes() {
    let tables = documented();
    let mut faults = vec![];
    for case in cases() {
        assert!(BLOCKS.contains(&case.block), "`{}`", case.block);
        let Some(documented) = tables.get(case.block) else {
            faults.push(format!("`{}`: no table in docs/spec.md", case.block));
            continue;
        };
        if let Some(fault) = check(&case, documented) {
            faults.push(format!("`{}`: {fault}", case.block));
        }
    }
    assert!(
        faults.is_empty(),
        "docs/spec.md and the loader disagree:\n{}",
        faults.join("\n")
    );
}

/// The probes do what they say: a table that lists a field too many, or one too few, is
/// caught, and the extra field lands where each case says.
#[test]
fn a_drifted_table_is_caught() {
    let cases = cases();
    let arm = cases
        .iter()
        .find(|c| c.block == "fields: plant(arm)")
        .expect("the arm's case");
    let mut fields: BTreeSet<String> = ["kind", "links", "base", "frozen", "freeze", "obstacles"]
        .map(String::from)
        .into();
    assert_eq!(check(arm, &fields), None);
    fields.remove("frozen");
    fields.insert("joints".to_string());
    let fault = check(arm, &fields).expect("a drifted table is a fault");
    assert!(
        fault.contains("accepted but not documented: `frozen`")
            && fault.contains("documented but not accepted: `joints`"),
        "{fault}"
    );
    let (base, probe) = versions("a: {@b: 1}\n@\nc: 2\n");
    assert_eq!(base, "a: {b: 1}\n@\nc: 2\n");
    assert_eq!(probe, format!("a: {{{EXTRA}: 1, b: 1}}\n@\nc: 2\n"));
}

/// The ```yaml blocks of `file` (relative to the repository), each with the line it
/// starts on.
fn yaml_blocks(file: &str) -> Vec<(usize, String)> {
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    let mut blocks = vec![];
    let mut current: Option<(usize, String)> = None;
    for (n, line) in text.lines().enumerate() {
        match &mut current {
            None if line.trim_start() == "```yaml" => current = Some((n + 2, String::new())),
            Some(_) if line.trim_start().starts_with("```") => blocks.extend(current.take()),
            Some((_, block)) => {
                block.push_str(line);
                block.push('\n');
            }
            None => {}
        }
    }
    blocks
}

/// The examples that are whole specs (a plant, actions and a goal) load as they are
/// shown: the README's short one and docs/spec.md's; the others are parts of one, each
/// under its block's table.
#[test]
fn the_whole_spec_examples_load() {
    let mut whole = 0;
    for file in ["README.md", "docs/spec.md"] {
        let blocks = yaml_blocks(file);
        assert!(!blocks.is_empty(), "{file} has no YAML examples");
        for (line, block) in blocks {
            let top = |key: &str| block.lines().any(|l| l.starts_with(&format!("{key}:")));
            if !(top("plant") && top("actions") && top("goal")) {
                continue;
            }
            whole += 1;
            // As a spec in specs/, where the examples' relative paths point from.
            gdmi_spec::load_str(&root().join("specs/example.yaml"), &block).unwrap_or_else(|e| {
                panic!("{file}:{line}: the example does not load: {e}\n{block}")
            });
        }
    }
    assert!(whole >= 3, "only {whole} whole-spec examples found");
}
