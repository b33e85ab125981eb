//! `cargo run --release -p gdmi-fmu-pack -- [--out DIR] [--debug]`: builds the project's
//! FMUs, optimised unless `--debug` (an FMU is a plant: its speed is the run's).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut out = gdmi_fmu_pack::workspace_root().join("target").join("fmus");
    let mut release = true;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => match args.next() {
                Some(d) => out = PathBuf::from(d),
                None => return usage("--out needs a folder"),
            },
            // The default; kept so that older command lines still work.
            "--release" => release = true,
            "--debug" => release = false,
            "-h" | "--help" => {
                println!("usage: gdmi-fmu-pack [--out DIR] [--debug]\n\nBuilds the project's FMUs (three_tank.fmu: FMI 2.0, dc_motor.fmu: FMI 3.0)\ninto DIR (default: target/fmus), optimised unless --debug.");
                return ExitCode::SUCCESS;
            }
            other => return usage(&format!("unknown argument `{other}`")),
        }
    }
    // Say what takes the time (minutes on a first build); on a terminal, cargo's own
    // progress follows, and a piped run stays quiet.
    eprintln!(
        "gdmi-fmu-pack: building the FMU crates ({}; a few minutes the first time), then packing into {}",
        if release { "optimised" } else { "debug" },
        out.display()
    );
    let progress = if std::io::stderr().is_terminal() {
        gdmi_fmu_pack::Progress::Shown
    } else {
        gdmi_fmu_pack::Progress::Quiet
    };
    match gdmi_fmu_pack::pack_all_showing(&out, release, progress) {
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
    eprintln!("error: {message}\nusage: gdmi-fmu-pack [--out DIR] [--debug]");
    ExitCode::from(2)
}
