//! The parsers of numeric flag values: counts within their limits, seeds, times.

/// Why a flag's value was refused: clap prints it after the flag's name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FlagValueError(pub String);

impl std::fmt::Display for FlagValueError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for FlagValueError {}

impl From<String> for FlagValueError {
    fn from(message: String) -> Self {
        FlagValueError(message)
    }
}

/// A count flag from `min` to `max` (`what` names it in the message), refused by clap
/// before anything runs: digits, or a whole number in scientific notation (`1e6`).
/// The limits are [`gdmi_spec::limits`].
pub(super) fn count(
    min: usize,
    max: usize,
    what: &'static str,
) -> impl Fn(&str) -> Result<usize, FlagValueError> + Clone + Send + Sync + 'static {
    move |s: &str| {
        let n = match parse_whole(s)?.map(usize::try_from) {
            Some(Ok(n)) => n,
            // Past what a number holds: the message quotes what was typed.
            _ => {
                return Err(format!(
                    "`{}` {what}: more than the limit of {} (docs/limits.md)",
                    s.trim(),
                    gdmi_spec::limits::grouped(max as u64)
                )
                .into())
            }
        };
        if n < min {
            return Err(format!("expected at least {min}").into());
        }
        gdmi_spec::limits::at_most(n, max, what).map_err(|e| FlagValueError(String::from(e)))
    }
}

/// What a whole-number flag takes, for its messages.
const WHOLE: &str = "expected a whole number (digits, or `1e6`)";

/// A whole number, as digits or in scientific notation (`1e6`, `2.5e3`); `None` past
/// `u64::MAX`.
fn parse_whole(s: &str) -> Result<Option<u64>, FlagValueError> {
    let t = s.trim();
    if !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()) {
        return Ok(t.parse::<u64>().ok());
    }
    if !t.contains(['e', 'E']) || t.starts_with(['-', '+']) {
        return Err(format!("{WHOLE}, found `{s}`").into());
    }
    match t.parse::<f64>() {
        // 2^64 is the first double past u64::MAX.
        Ok(x) if x.is_finite() && x >= 0.0 && x.fract() == 0.0 => {
            Ok((x < u64::MAX as f64).then_some(x as u64))
        }
        Ok(x) if x == f64::INFINITY => Ok(None),
        _ => Err(format!("{WHOLE}, found `{s}`").into()),
    }
}

/// A count as [`parse_whole`] reads it; past `usize::MAX` it saturates (and is then
/// past every limit).
#[cfg(test)]
fn parse_count(s: &str) -> Result<usize, FlagValueError> {
    Ok(parse_whole(s)?
        .and_then(|n| usize::try_from(n).ok())
        .unwrap_or(usize::MAX))
}

/// `--seed`: a whole number from 0 to `u64::MAX`, as [`parse_whole`] reads it.
pub(super) fn seed(s: &str) -> Result<u64, FlagValueError> {
    let most = gdmi_spec::limits::grouped(u64::MAX);
    match parse_whole(s) {
        Ok(Some(n)) => Ok(n),
        Ok(None) => Err(format!("`{}` is more than the largest seed, {most}", s.trim()).into()),
        Err(_) => Err(format!(
            "expected a seed, a whole number from 0 to {most} (digits, or `1e6`), found `{s}`"
        )
        .into()),
    }
}

/// A time flag in seconds: any number (`10`, `-1.5`, `2e3`); whether it makes a run is
/// checked with the other times.
pub(crate) fn seconds(s: &str) -> Result<f64, FlagValueError> {
    s.trim().parse().map_err(|_| {
        FlagValueError(format!(
            "expected a time in seconds (a number: `10`, `1.5`, `2e3`), found `{s}`"
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::{count, parse_count, seconds, seed};

    #[test]
    fn counts_are_digits_or_whole_numbers_in_scientific_notation() {
        assert_eq!(parse_count("42"), Ok(42));
        assert_eq!(parse_count("1e6"), Ok(1_000_000));
        assert_eq!(parse_count("2.5E3"), Ok(2500));
        assert_eq!(parse_count("99999999999999999999999"), Ok(usize::MAX));
        assert_eq!(parse_count("1e400"), Ok(usize::MAX));
        for bad in [
            "", "1.5", "-3", "-1e3", "+1e3", "1e-3", "0x10", "nan", "inf", "1 000",
        ] {
            assert!(parse_count(bad).is_err(), "{bad:?} was taken as a count");
        }
    }

    #[test]
    fn a_count_past_its_limit_names_the_limit() {
        let goals = count(1, 1_000_000, "goals");
        assert_eq!(goals("1000000"), Ok(1_000_000));
        assert_eq!(goals("0").unwrap_err().to_string(), "expected at least 1");
        let e = goals("1e11").unwrap_err().to_string();
        assert_eq!(
            e,
            "100 000 000 000 goals: more than the limit of 1 000 000 (docs/limits.md)"
        );
        // Past what a number holds, the message quotes what was typed.
        for typed in ["1e30", "99999999999999999999999"] {
            assert_eq!(
                goals(typed).unwrap_err().to_string(),
                format!("`{typed}` goals: more than the limit of 1 000 000 (docs/limits.md)")
            );
        }
    }

    #[test]
    fn seeds_and_times_say_what_they_expected() {
        assert_eq!(seed("7"), Ok(7));
        assert_eq!(seed("1e3"), Ok(1000));
        assert_eq!(seed("18446744073709551615"), Ok(u64::MAX));
        let most = "18 446 744 073 709 551 615";
        assert_eq!(
            seed("abc").unwrap_err().to_string(),
            format!(
                "expected a seed, a whole number from 0 to {most} (digits, or `1e6`), found `abc`"
            )
        );
        assert!(seed("-1").unwrap_err().0.ends_with("found `-1`"));
        assert_eq!(
            seed("18446744073709551616").unwrap_err().to_string(),
            format!("`18446744073709551616` is more than the largest seed, {most}")
        );
        assert_eq!(seconds("-1.5"), Ok(-1.5));
        assert_eq!(seconds("2e3"), Ok(2000.0));
        assert!(
            seconds("nan").unwrap().is_nan(),
            "NaN is refused with the other times"
        );
        assert_eq!(
            seconds("abc").unwrap_err().to_string(),
            "expected a time in seconds (a number: `10`, `1.5`, `2e3`), found `abc`"
        );
    }
}
