//! The sizes gdmi accepts: every count a user gives (a flag or a spec field) is refused
//! past its limit at the door, with the limit named, before anything is allocated or
//! run. The table, with the reasons, is `docs/limits.md`.
//!
//! The limits are far above any run that ends in a working day on a real simulator
//! (a million goals at one plant call each is already eleven days at 1 s per call), and
//! low enough that what a run keeps in memory stays a few GiB on a 24 GiB machine.

/// Goals per run: `--goals`, `evaluation.goals`, an experiment's `--trials`.
pub const MAX_GOALS: usize = 1_000_000;
/// Fault scenarios per run: `--scenarios`, `diagnosis.scenarios`.
pub const MAX_SCENARIOS: usize = 1_000_000;
/// Plant calls one goal or one diagnosis may spend: `--max-calls`, `solver.max_calls`,
/// `--refine-calls`, `diagnosis.refine_calls`, `--at-call`, `--stall-window`.
pub const MAX_CALLS_PER_GOAL: usize = 10_000_000;
/// A training budget: `gdmi train --calls`, `--training-calls` (the method settings'
/// limit, gdmi-core's). What the training keeps per call is bounded too, by
/// [`MAX_MEMORY`].
pub use gdmi_core::methods::MAX_TRAINING_CALLS;
/// Worker threads: `--jobs` (and never more than the work items).
pub const MAX_JOBS: usize = 1024;
/// A learner's weights and biases (`learner.hidden`, `diagnosis.hidden`, `--hidden`):
/// 80 MB of parameters, several times that while training.
pub const MAX_PARAMETERS: usize = 10_000_000;
/// Passes over a diagnoser's training scenarios (`diagnosis.epochs`), as over a method's
/// training set (gdmi-core's limit).
pub use gdmi_core::methods::MAX_EPOCHS;
/// Candidates a diagnosis ranks and refines (`diagnosis.candidates`).
pub const MAX_CANDIDATES: usize = 10_000;
/// What a run may plan to keep in memory (estimated before it allocates).
pub const MAX_MEMORY: u64 = 8 << 30;

/// The weights and biases of a fully connected net with these layer sizes (saturating).
pub fn parameters(layers: &[usize]) -> usize {
    layers
        .windows(2)
        .map(|w| w[0].saturating_add(1).saturating_mul(w[1]))
        .fold(0usize, usize::saturating_add)
}

/// `n` written for people: `1000000` as `1 000 000`.
pub fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && matches!((digits.len() - i) % 3, 0) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// Bytes written for people: `8589934592` as `8.0 GiB`.
pub fn bytes(n: u64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut x = n as f64;
    let mut unit = 0;
    while x >= 1024.0 && unit + 1 < UNITS.len() {
        x /= 1024.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{n} B")
    } else {
        format!("{x:.1} {}", UNITS[unit])
    }
}

/// A size past one of the limits: what it is, how large, and the limit (docs/limits.md).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct OverLimit(pub String);

impl From<OverLimit> for String {
    fn from(e: OverLimit) -> String {
        e.0
    }
}

/// `Err` with the limit named when `n` is past `max`: "N what: more than the limit of M".
pub fn at_most(n: usize, max: usize, what: &str) -> Result<usize, OverLimit> {
    if n <= max {
        Ok(n)
    } else {
        Err(OverLimit(format!(
            "{} {what}: more than the limit of {} (docs/limits.md)",
            grouped(n as u64),
            grouped(max as u64)
        )))
    }
}

/// `Err` when a net with `layers` has more than [`MAX_PARAMETERS`] weights.
pub fn net_size(layers: &[usize]) -> Result<(), OverLimit> {
    let n = parameters(layers);
    if n <= MAX_PARAMETERS {
        return Ok(());
    }
    Err(OverLimit(format!(
        "a net of layers {layers:?} has {} weights ({} each copy), more than the limit of {} (docs/limits.md)",
        grouped(n as u64),
        bytes((n as u64).saturating_mul(8)),
        grouped(MAX_PARAMETERS as u64)
    )))
}

/// `Err` when `items` of `bytes_each` would be more than [`MAX_MEMORY`].
pub fn memory(items: usize, bytes_each: u64, what: &str) -> Result<(), OverLimit> {
    let total = (items as u64).saturating_mul(bytes_each);
    if total <= MAX_MEMORY {
        return Ok(());
    }
    Err(OverLimit(format!(
        "{} {what} would keep about {} in memory ({} each), more than the limit of {} (docs/limits.md)",
        grouped(items as u64),
        bytes(total),
        bytes(bytes_each),
        bytes(MAX_MEMORY)
    )))
}

/// Refuses a training budget whose kept samples would not fit [`MAX_MEMORY`], estimated
/// before anything is allocated: amortized training keeps every call's pair (goal code →
/// action code) for replay, a learned baseline every call's action, outcome and state.
pub fn training_memory(problem: &gdmi_core::Problem, calls: usize) -> Result<(), OverLimit> {
    let p = problem;
    let floats = p.learner.inputs + p.learner.outputs + p.actions.dim() + p.goal_dim();
    // Three vectors per call, each with its header and the allocator's share.
    let each = 3 * 48 + 8 * floats as u64;
    memory(calls, each, "training calls")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_count_weights_and_biases() {
        // 2 → 4 → 3: 3·4 + 5·3.
        assert_eq!(parameters(&[2, 4, 3]), 27);
        assert_eq!(parameters(&[2, usize::MAX, 3]), usize::MAX);
        assert!(net_size(&[2, 30, 3]).is_ok());
        let e = net_size(&[2, 1_000_000_000, 3]).unwrap_err().0;
        assert!(e.contains("6 000 000 003 weights"), "{e}");
        assert!(e.contains("more than the limit of 10 000 000"), "{e}");
    }

    #[test]
    fn numbers_are_written_for_people() {
        assert_eq!(grouped(0), "0");
        assert_eq!(grouped(999), "999");
        assert_eq!(grouped(1000), "1 000");
        assert_eq!(grouped(100_000_000_000), "100 000 000 000");
        assert_eq!(bytes(512), "512 B");
        assert_eq!(bytes(MAX_MEMORY), "8.0 GiB");
        assert!(at_most(MAX_GOALS, MAX_GOALS, "goals").is_ok());
        let e = at_most(MAX_GOALS + 1, MAX_GOALS, "goals").unwrap_err().0;
        assert_eq!(
            e,
            "1 000 001 goals: more than the limit of 1 000 000 (docs/limits.md)"
        );
        assert!(memory(10, 100, "calls").is_ok());
        let e = memory(100_000_000, 200, "training calls").unwrap_err().0;
        assert!(e.contains("about 18.6 GiB"), "{e}");
    }
}
