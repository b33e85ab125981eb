//! The `gdmi` command line. Each command parses its arguments, calls one library
//! function, and renders the result as text or JSON; nothing here decides how a goal is
//! solved.
//!
//! Exit codes: 0 success; 1 the run worked but a goal was not reached; 2 bad input
//! (a malformed spec, a bad flag, an unreadable or unwritable file).

/// gdmi's own standard output, kept apart from whatever an FMU prints (see
/// [`output::guard_stdout`]); shadows `std::println!` in every module of this crate.
macro_rules! println {
    () => { $crate::output::print_stdout("\n") };
    ($($arg:tt)*) => { $crate::output::print_stdout(&format!("{}\n", format_args!($($arg)*))) };
}

mod cli;
mod compare;
mod csv;
mod diagnose;
mod diagnosis_eval;
mod evaluate;
mod experiment;
mod fmu;
mod fmu_isolated;
mod goal_error;
mod library_probe;
mod merge;
mod output;
mod paths;
mod plot;
mod progress;
mod resolve;
mod shard;
mod signals;
mod solve;
mod success_plot;
mod traces;
mod train;

use clap::Parser;
use std::process::ExitCode;

pub use cli::Cli;

/// Runs the command line and maps its outcome to an exit code.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage(&e),
    };
    if let cli::Command::Worker(args) = &cli.command {
        return match (&args.spec, &args.probe_library) {
            (_, Some(library)) => probe_library(library),
            (Some(spec), None) => worker(spec),
            (None, None) => ExitCode::from(2), // clap requires one
        };
    }
    if let Ok(exe) = std::env::current_exe() {
        gdmi_worker::set_host(exe);
    }
    gdmi_fmu::set_library_probe(|library| {
        library_probe::run(library).map_err(|e| gdmi_fmu::BinaryError(e.to_string()))
    });
    // What killed runs left in the temporary folder (unpacked FMUs, workers' folders)
    // goes now: only folders of gdmi's naming whose owner is gone (gdmi-temp).
    gdmi_temp::sweep(&std::env::temp_dir());
    signals::install();
    output::guard_stdout();
    let code = match run(cli) {
        Ok(code) => code,
        Err(e) => {
            // Messages quote file names, keys and values as the user wrote them: their
            // control characters are escaped, never sent to the terminal.
            let printable = gdmi_spec::yaml::printable;
            match e.downcast_ref::<resolve::AsIs>() {
                Some(message) => eprintln!("{}", printable(&message.to_string())),
                None => eprintln!("error: {}", printable(&format!("{e:#}"))),
            }
            // A plant that fails on every draw of the goals, or on every training call,
            // is the plant's failure.
            let plant = e.chain().any(|c| {
                c.downcast_ref::<NothingLearned>().is_some()
                    || matches!(
                        c.downcast_ref::<gdmi_core::sampler::SampleError>(),
                        Some(gdmi_core::sampler::SampleError::PlantKeepsFailing { .. })
                    )
            });
            // A report that could not be written is no bad input: 1, as below.
            let code = if output::stdout_failure().is_some() {
                1
            } else if plant {
                3
            } else {
                2
            };
            ExitCode::from(code)
        }
    };
    let code = match output::stdout_failure() {
        Some(e) if code == ExitCode::SUCCESS => {
            eprintln!("error: cannot write to standard output: {e}");
            ExitCode::from(1)
        }
        _ => code,
    };
    let failed = gdmi_core::status::failed_calls() + gdmi_core::status::failed_draws();
    if gdmi_core::status::interrupted() {
        eprintln!("gdmi: interrupted; what finished is reported above");
        ExitCode::from(130)
    } else if failed > 0 && (code == ExitCode::SUCCESS || code == ExitCode::from(1)) {
        eprintln!(
            "gdmi: {failed} plant call{} failed (goals and scenarios they ended are reported as plant_failed; failed training calls were skipped; failed draws of goals were drawn again)",
            if failed == 1 { "" } else { "s" }
        );
        ExitCode::from(3)
    } else {
        code
    }
}

/// `--help`, `--version` or a usage error, said as clap says it; a help text that
/// cannot be written (a full disk) is an error too, a closed pipe ends quietly.
fn usage(e: &clap::Error) -> ExitCode {
    use std::io::Write;
    if e.use_stderr() {
        let _ = e.print();
        return ExitCode::from(2);
    }
    let mut out = std::io::stdout().lock();
    match write!(out, "{}", e.render()).and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(w) if w.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(w) => {
            eprintln!("error: cannot write to standard output: {w}");
            ExitCode::from(1)
        }
    }
}

/// Training in which every plant call failed: the model would hold nothing learned, and
/// is not written (a good file at its path stays). Exit 3, as for failed plant calls.
#[derive(Debug)]
pub(crate) struct NothingLearned(pub String);

impl std::fmt::Display for NothingLearned {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NothingLearned {}

/// A model trained until Ctrl-C is not the model asked for: it is not written (an older
/// file at `out` stays as it was).
pub(crate) fn refuse_if_interrupted(out: &std::path::Path) -> anyhow::Result<()> {
    if gdmi_core::status::interrupted() {
        anyhow::bail!(
            "interrupted: training did not finish, so {} was not written",
            out.display()
        );
    }
    Ok(())
}

/// `gdmi worker --spec SPEC`: the plant host. Loads the spec's plant in this process
/// and serves it over the plant protocol until gdmi closes the requests.
/// `gdmi worker --probe-library LIB`: loads the library (its initialisers run) and exits
/// 0; a crash or a hang in them is this process's, seen by the one that asked.
fn probe_library(library: &std::path::Path) -> ExitCode {
    // SAFETY: loading runs the library's initialisers, which is what is being tried;
    // nothing of it is called.
    match unsafe { libloading::Library::new(library) } {
        Ok(_) => {
            // The word that it loaded: an initialiser that calls exit(0) says nothing.
            println!("{}", library_probe::LOADED);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("gdmi worker: cannot load {}: {e}", library.display());
            ExitCode::from(2)
        }
    }
}

fn worker(spec: &std::path::Path) -> ExitCode {
    gdmi_spec::host_plants_in_process();
    let served = gdmi_spec::load(spec)
        .map_err(|e| e.to_string())
        .and_then(|spec| {
            let factory = &spec.problem.plant;
            let mut plant = factory.build().map_err(|e| e.to_string())?;
            let hello = gdmi_worker::Hello {
                protocol: gdmi_worker::PROTOCOL_VERSION,
                name: Some(spec.name.clone()),
                actions: spec
                    .problem
                    .actions
                    .components()
                    .iter()
                    .map(|a| a.name.clone())
                    .collect(),
                outcomes: spec
                    .problem
                    .goal
                    .iter()
                    .map(|g| g.component.name.clone())
                    .collect(),
                fingerprint: Some(factory.fingerprint()),
                description: Some(factory.describe()),
            };
            gdmi_worker::serve(&hello, plant.as_mut()).map_err(|e| e.to_string())
        });
    match served {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gdmi worker: {e}");
            ExitCode::from(2)
        }
    }
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    let (mut inputs, outputs) = paths::files(&cli.command);
    // The files the spec names (its FMU, its input file) are inputs too.
    let named: Vec<_> = inputs
        .iter()
        .filter(|n| matches!(n.flag, "SPEC" | "--spec"))
        .flat_map(|n| gdmi_spec::files_named_by(n.path))
        .collect();
    inputs.extend(
        named
            .iter()
            .map(|(field, path)| paths::Named { flag: field, path }),
    );
    paths::check(&inputs, &outputs)?;
    match cli.command {
        cli::Command::Check(args) => check(&args.spec),
        cli::Command::Solve(args) => solve::run(args),
        cli::Command::Evaluate(args) => evaluate::run(args),
        cli::Command::Train(args) => train::run(args),
        cli::Command::Compare(args) => compare::run(args),
        cli::Command::Merge(args) => merge::run(args),
        cli::Command::Simulate(args) => diagnose::simulate(args),
        cli::Command::Experiment(command) => experiment::run(command),
        cli::Command::Diagnose(args) => diagnose::run(args),
        cli::Command::Fmu(cli::FmuCommand::Info(args)) => fmu::info(args),
        cli::Command::Fmu(cli::FmuCommand::Simulate(args)) => fmu::simulate(args),
        cli::Command::Worker(_) => Ok(ExitCode::from(2)), // served by `main`
    }
}

/// `gdmi check SPEC`: load and validate; the spec's own message on failure.
fn check(path: &std::path::Path) -> anyhow::Result<ExitCode> {
    // A plant that runs out of process is started, and its hello read.
    let spec = resolve::load_spec_strict(path)?;
    if let gdmi_spec::PlantBinding::Fmu(info) = &spec.plant {
        for w in &info.warnings {
            eprintln!("warning: {}: modelDescription.xml {w}", info.path.display());
        }
    }
    println!(
        "{}: ok — {} ({} actions, {} goal components, {} goals)",
        path.display(),
        spec.problem.plant.describe(),
        spec.problem.action_dim(),
        spec.problem.goal_dim(),
        spec.goals.len()
    );
    // What the sensors make of each symptom's noise, which the spec does not spell out.
    if let Some(d) = &spec.diagnosis {
        let names = spec.goal_names();
        for s in &d.noise.sensors {
            let read: Vec<String> = s
                .reads
                .iter()
                .map(|r| {
                    format!(
                        "{} {}",
                        names[r.symptom],
                        significant(d.noise.std[r.symptom])
                    )
                })
                .collect();
            println!(
                "  sensor {} ({} per sample): {}",
                s.signal,
                s.noise,
                read.join(", ")
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `x` to four significant digits.
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}

/// The method a command runs, and what its goals start from.
pub(crate) struct Chosen {
    pub name: String,
    pub method: Box<dyn gdmi_core::Method>,
    /// Learner parameters every goal starts from (a model's, or the training phase's).
    pub start: Option<Vec<f64>>,
    /// The method's training phase, when it ran one here.
    pub training: Option<gdmi_core::TrainingReport>,
}

impl Chosen {
    /// Plant calls of the training phase run here (0 without one, or with a model).
    pub fn training_calls(&self) -> usize {
        self.training.map_or(0, |t| t.plant_calls)
    }
}

/// Picks the method and readies its learner: with a model (`--model`), the default
/// method is `gdmi` and goals start from the model's learner; otherwise a method with a
/// training phase (`direct`, `indirect`, `gdmi-amortized`) spends up to
/// `--training-calls` on it first.
pub(crate) fn choose_method(
    spec: &gdmi_spec::Spec,
    flags: &cli::MethodFlags,
    start: &cli::StartFlags,
    seed: u64,
) -> anyhow::Result<Chosen> {
    let (method, sets) = (flags.method.as_deref(), &flags.sets);
    let training_calls = start.training_calls;
    resolve::training_budget(spec, training_calls, "--training-calls")?;
    let model = match start.model.as_deref() {
        Some(path) => Some(gdmi_spec::Model::load(path, spec).map_err(anyhow::Error::msg)?),
        None => None,
    };
    // A model was trained by gdmi's amortized training: its goals run gdmi.
    let method = method.or(model.as_ref().map(|_| "gdmi"));
    let settings = spec.method(method, sets).map_err(anyhow::Error::msg)?;
    let name = method.unwrap_or(settings.name()).to_string();
    let mut m = settings.build(&spec.sampler);
    let (start, training) = match model {
        Some(model) => (Some(model.params), None),
        None => {
            let (training, start) =
                gdmi_core::compare::train_method(&spec.problem, m.as_mut(), seed, training_calls)
                    .map_err(|e| anyhow::anyhow!("the plant failed before training: {e}"))?;
            (start, training)
        }
    };
    Ok(Chosen {
        name,
        method: m,
        start,
        training,
    })
}
