//! A load profile: a table of (time, factor) read from CSV, linear between its rows.

use std::fmt;

/// Piecewise-linear factor over time, constant before the first row and after the last.
/// Two rows at one time make a step.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadProfile {
    rows: Vec<(f64, f64)>,
}

/// Why a profile table was refused: the line (1-based) and what was wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileError {
    pub line: usize,
    pub message: String,
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for ProfileError {}

impl LoadProfile {
    /// A factor of 1 at all times.
    pub fn constant() -> Self {
        LoadProfile {
            rows: vec![(0.0, 1.0)],
        }
    }

    /// Reads `time,factor` rows; a first line that is not numbers is a header, lines
    /// starting with `#` and blank lines are skipped. Times must not decrease.
    pub fn parse(text: &str) -> Result<Self, ProfileError> {
        let mut rows: Vec<(f64, f64)> = Vec::new();
        let mut header_allowed = true;
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let err = |message: String| ProfileError {
                line: n + 1,
                message,
            };
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let numbers: Result<Vec<f64>, _> = cells.iter().map(|c| c.parse::<f64>()).collect();
            let numbers = match numbers {
                Ok(v) => v,
                Err(_) if header_allowed => {
                    header_allowed = false;
                    continue;
                }
                Err(_) => return Err(err(format!("expected two numbers, found `{line}`"))),
            };
            header_allowed = false;
            let [t, f] = numbers[..] else {
                return Err(err(format!(
                    "expected two columns (time, factor), found {}",
                    numbers.len()
                )));
            };
            if !t.is_finite() || !f.is_finite() {
                return Err(err("expected finite numbers".into()));
            }
            if rows.last().is_some_and(|&(last, _)| t < last) {
                return Err(err(format!("time {t} is before the row above it")));
            }
            rows.push((t, f));
        }
        if rows.is_empty() {
            return Err(ProfileError {
                line: 0,
                message: "the table has no rows".into(),
            });
        }
        Ok(LoadProfile { rows })
    }

    /// The factor at time `t`. At a step (two rows at one time) the later row holds.
    /// Inlined: the motor's right-hand side reads it four times per integrator step.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        let rows = &self.rows;
        let after = rows.partition_point(|&(time, _)| time <= t);
        if after == 0 {
            return rows[0].1;
        }
        if after == rows.len() {
            return rows[after - 1].1;
        }
        let (t0, f0) = rows[after - 1];
        let (t1, f1) = rows[after];
        f0 + (f1 - f0) * (t - t0) / (t1 - t0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_steps_and_holds_the_ends() {
        let p =
            LoadProfile::parse("# a ramp then a step\ntime,factor\n0,0\n1,1\n2,1\n2,3\n").unwrap();
        assert_eq!(p.at(-1.0), 0.0);
        assert_eq!(p.at(0.25), 0.25);
        assert_eq!(p.at(1.5), 1.0);
        assert_eq!(p.at(2.0), 3.0);
        assert_eq!(p.at(9.0), 3.0);
        assert_eq!(LoadProfile::constant().at(5.0), 1.0);
    }

    #[test]
    fn malformed_tables_are_refused_with_their_line() {
        let e = LoadProfile::parse("0,1\n1,x\n").unwrap_err();
        assert_eq!(e.line, 2);
        assert_eq!(LoadProfile::parse("0,1\n1\n").unwrap_err().line, 2);
        assert_eq!(LoadProfile::parse("1,1\n0,1\n").unwrap_err().line, 2);
        assert!(LoadProfile::parse("time,factor\n").is_err());
    }
}
