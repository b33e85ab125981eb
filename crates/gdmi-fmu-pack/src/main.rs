//! `cargo run -p gdmi-fmu-pack -- [--out DIR] [--release]`: builds the project's FMUs.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut out = gdmi_fmu_pack::workspace_root().join("target").join("fmus");
    let mut release = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => match args.next() {
                Some(d) => out = PathBuf::from(d),
                None => return usage("--out needs a folder"),
            },
            "--release" => release = true,
            "-h" | "--help" => {
                println!("usage: gdmi-fmu-pack [--out DIR] [--release]\n\nBuilds the project's FMUs (three_tank.fmu: FMI 2.0, dc_motor.fmu: FMI 3.0)\ninto DIR (default: target/fmus).");
                return ExitCode::SUCCESS;
            }
            other => return usage(&format!("unknown argument `{other}`")),
        }
    }
    match gdmi_fmu_pack::pack_all(&out, release) {
        Ok(paths) => {
            for p in paths {
                println!("{}", p.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn usage(message: &str) -> ExitCode {
    eprintln!("error: {message}\nusage: gdmi-fmu-pack [--out DIR] [--release]");
    ExitCode::from(2)
}
