//! A full disk or a closed pipe on stdout is no panic.

use super::*;

#[test]
fn a_full_disk_or_a_closed_pipe_on_stdout_is_no_panic() {
    let mut cases = vec![];
    let diagnose = DIAGNOSE_TANK.join(" ");
    let commands = [
        "check arm2.yaml",
        "solve arm2.yaml",
        "solve arm2.yaml --format json",
        "evaluate arm2.yaml --goals 3",
        "compare arm2.yaml --goals 2 --methods gdmi,dls",
        "train arm2.yaml --calls 50 --out m.json",
        &diagnose,
        "fmu --help",
    ];
    for line in commands {
        let command = &common::words(line);
        let adds = if command.contains(&"train") {
            Some("m.json")
        } else {
            None
        };
        let full = case(
            format!("{} > /dev/full", command.join(" ")),
            command,
            1,
            "cannot write to standard output",
        )
        .to(Out::Full);
        let closed =
            case(format!("{} | (closed)", command.join(" ")), command, 0, "").to(Out::Closed);
        let leak = std::fs::read(root().join("specs/symptoms/three_tank_leak2.yaml")).unwrap();
        for mut c in [full, closed] {
            if let Some(a) = adds {
                c = c.adding(a);
            }
            cases.push(c.with("y.yaml", leak.clone()));
        }
    }
    family("stdout", cases, 16);
}
