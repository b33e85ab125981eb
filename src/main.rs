//! The `gdmi` binary: everything lives in `gdmi-cli`; this file only hands over.

fn main() -> std::process::ExitCode {
    gdmi_cli::main()
}
