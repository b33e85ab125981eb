//! The FMI variable types gdmi reads and writes, and how FMPy writes their values in a
//! CSV file.
//!
//! Every numeric and Boolean value is carried as an `f64` inside gdmi (Booleans as 0 and
//! 1); an integer that an `f64` cannot hold exactly (beyond ±2^53) is an error where it is
//! read, never a rounded number.

use std::fmt;

/// A variable type of FMI 2.0 (`Real`, `Integer`, `Boolean`, `Enumeration`, `String`) or
/// FMI 3.0 (its own names). FMI 2.0's `Real` is `Float64` here and its `Integer` `Int32`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ValueKind {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    /// FMI 2.0 reads and writes enumerations as `Integer`, FMI 3.0 as `Int64`.
    Enumeration,
    String,
    Binary,
    Clock,
}

impl ValueKind {
    /// The kind of a type element (`Real`, `Float64`, ...), for the FMI version given.
    pub fn from_element(name: &str, fmi2: bool) -> Option<Self> {
        use ValueKind::*;
        Some(match (name, fmi2) {
            ("Real", true) => Float64,
            ("Integer", true) => Int32,
            ("Boolean", _) => Boolean,
            ("Enumeration", _) => Enumeration,
            ("String", _) => String,
            ("Float32", false) => Float32,
            ("Float64", false) => Float64,
            ("Int8", false) => Int8,
            ("UInt8", false) => UInt8,
            ("Int16", false) => Int16,
            ("UInt16", false) => UInt16,
            ("Int32", false) => Int32,
            ("UInt32", false) => UInt32,
            ("Int64", false) => Int64,
            ("UInt64", false) => UInt64,
            ("Binary", false) => Binary,
            ("Clock", false) => Clock,
            _ => return None,
        })
    }

    /// A number gdmi can read and set (every kind but String, Binary and Clock).
    pub fn is_numeric(self) -> bool {
        !matches!(
            self,
            ValueKind::String | ValueKind::Binary | ValueKind::Clock
        )
    }

    pub fn is_float(self) -> bool {
        matches!(self, ValueKind::Float32 | ValueKind::Float64)
    }

    /// An integer kind (enumerations included): values set must be whole numbers.
    pub fn is_integer(self) -> bool {
        self.is_numeric() && !self.is_float() && self != ValueKind::Boolean
    }

    /// The kind FMPy files a recorded value under: enumerations are read as FMI 2.0's
    /// `Integer` or FMI 3.0's `Int64`.
    pub fn recorded_as(self, fmi2: bool) -> Self {
        match (self, fmi2) {
            (ValueKind::Enumeration, true) => ValueKind::Int32,
            (ValueKind::Enumeration, false) => ValueKind::Int64,
            (k, _) => k,
        }
    }

    /// The order of FMPy's recorder: its columns come grouped by kind in this order, and
    /// in the order of the model description within a kind.
    pub fn record_order(self, fmi2: bool) -> Option<usize> {
        use ValueKind::*;
        let order: &[ValueKind] = if fmi2 {
            &[Float64, Int32, Boolean]
        } else {
            &[
                Float32, Float64, Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Boolean,
            ]
        };
        order.iter().position(|k| *k == self.recorded_as(fmi2))
    }

    /// The range of values of an integer kind, as `f64` (exact for every kind here but
    /// the 64-bit ones, whose ends are the nearest `f64`s).
    pub fn integer_range(self) -> Option<(f64, f64)> {
        use ValueKind::*;
        Some(match self {
            Int8 => (i8::MIN as f64, i8::MAX as f64),
            UInt8 => (0.0, u8::MAX as f64),
            Int16 => (i16::MIN as f64, i16::MAX as f64),
            UInt16 => (0.0, u16::MAX as f64),
            Int32 => (i32::MIN as f64, i32::MAX as f64),
            UInt32 => (0.0, u32::MAX as f64),
            Int64 | Enumeration => (-(2f64.powi(53)), 2f64.powi(53)),
            UInt64 => (0.0, 2f64.powi(53)),
            _ => return None,
        })
    }

    /// Checks that `x` can be set as a value of this kind without change.
    pub fn check_settable(self, x: f64) -> Result<(), NotSettable> {
        if !x.is_finite() {
            return Err(NotSettable::NotFinite(x));
        }
        match self {
            ValueKind::Boolean if x != 0.0 && x != 1.0 => Err(NotSettable::NotBoolean(x)),
            k if k.is_integer() => {
                let (lo, hi) = k.integer_range().expect("an integer kind");
                if x.fract() != 0.0 {
                    Err(NotSettable::NotWhole { x, kind: k })
                } else if x < lo || x > hi {
                    Err(NotSettable::OutOfRange { x, kind: k, lo, hi })
                } else {
                    Ok(())
                }
            }
            ValueKind::Float32 if (x as f32).is_infinite() => Err(NotSettable::BeyondFloat32(x)),
            _ => Ok(()),
        }
    }

    /// A value as FMPy's `write_csv` writes a scalar of this kind (`str` of the NumPy
    /// scalar): floats in Python's shortest round-trip form, integers in decimal,
    /// Booleans as `True`/`False`.
    pub fn csv_scalar(self, x: f64) -> String {
        match self.recorded_as(false) {
            ValueKind::Float64 => python_float(x),
            ValueKind::Float32 => python_float32(x as f32),
            ValueKind::Boolean => if x != 0.0 { "True" } else { "False" }.into(),
            _ => format!("{}", x as i64),
        }
    }
}

/// Why a number cannot be set as a value of a kind without change.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum NotSettable {
    #[error("{0} is not a finite number")]
    NotFinite(f64),
    #[error("{0} is not a Boolean value (0 or 1, false or true)")]
    NotBoolean(f64),
    #[error("{x} is not a whole number, as {kind} needs")]
    NotWhole { x: f64, kind: ValueKind },
    #[error("{x} is outside the range of {kind}, [{lo}, {hi}]")]
    OutOfRange {
        x: f64,
        kind: ValueKind,
        lo: f64,
        hi: f64,
    },
    #[error("{0} is beyond the range of Float32")]
    BeyondFloat32(f64),
}

impl fmt::Display for ValueKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// A number the way Python's `repr` writes a float (FMPy's CSV): shortest round-trip
/// digits, fixed notation for exponents from −4 to 15, otherwise `1.5e-05`, `2e+16`.
pub fn python_float(x: f64) -> String {
    if !x.is_finite() {
        return non_finite(x);
    }
    repr_from_scientific(&format!("{x:e}"), x == 0.0, x.is_sign_negative())
}

/// NumPy's `str` of a `float32`: Python's layout with the shortest digits that
/// round-trip in 32 bits.
pub fn python_float32(x: f32) -> String {
    if !x.is_finite() {
        return non_finite(f64::from(x));
    }
    repr_from_scientific(&format!("{x:e}"), x == 0.0, x.is_sign_negative())
}

fn non_finite(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x > 0.0 {
        "inf".into()
    } else {
        "-inf".into()
    }
}

fn repr_from_scientific(sci: &str, zero: bool, negative: bool) -> String {
    if zero {
        return if negative {
            "-0.0".into()
        } else {
            "0.0".into()
        };
    }
    let (mantissa, exp) = sci.split_once('e').unwrap_or((sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let (sign, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => ("-", m),
        None => ("", mantissa),
    };
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    if (-4..16).contains(&exp) {
        let point = exp + 1;
        let text = if point <= 0 {
            format!("0.{}{digits}", "0".repeat((-point) as usize))
        } else if point as usize >= digits.len() {
            format!("{digits}{}.0", "0".repeat(point as usize - digits.len()))
        } else {
            format!(
                "{}.{}",
                &digits[..point as usize],
                &digits[point as usize..]
            )
        };
        format!("{sign}{text}")
    } else {
        let rest = if digits.len() > 1 {
            format!(".{}", &digits[1..])
        } else {
            String::new()
        };
        let esign = if exp < 0 { '-' } else { '+' };
        format!("{sign}{}{rest}e{esign}{:02}", &digits[..1], exp.abs())
    }
}

/// C's `%.{precision}g` (what FMPy writes for each element of an array variable).
pub fn format_g(x: f64, precision: usize) -> String {
    if !x.is_finite() {
        return non_finite(x);
    }
    let p = precision.max(1);
    if x == 0.0 {
        return if x.is_sign_negative() { "-0" } else { "0" }.into();
    }
    let sci = format!("{:.*e}", p - 1, x);
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let strip = |s: &str| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    if exp < -4 || exp >= p as i32 {
        let esign = if exp < 0 { '-' } else { '+' };
        format!("{}e{esign}{:02}", strip(mantissa), exp.abs())
    } else {
        let decimals = (p as i32 - 1 - exp).max(0) as usize;
        strip(&format!("{x:.decimals$}"))
    }
}

/// The arm of FMI 3.0 integer kind `$kind` if it is one of up to 32 bits: `$each!($i, f,
/// type)` with that kind's setter (`set`) or getter (`get`) and Rust type; any other kind:
/// `$other`. Where it is used, [`ValueKind`] is in scope.
macro_rules! fmi3_ints {
    ($dir:ident $kind:expr, $each:ident!($i:ident), _ => $other:expr) => {
        match $kind {
            ValueKind::Int8 => fmi3_ints!(@$dir $each $i set_int8 get_int8 i8),
            ValueKind::UInt8 => fmi3_ints!(@$dir $each $i set_uint8 get_uint8 u8),
            ValueKind::Int16 => fmi3_ints!(@$dir $each $i set_int16 get_int16 i16),
            ValueKind::UInt16 => fmi3_ints!(@$dir $each $i set_uint16 get_uint16 u16),
            ValueKind::Int32 => fmi3_ints!(@$dir $each $i set_int32 get_int32 i32),
            ValueKind::UInt32 => fmi3_ints!(@$dir $each $i set_uint32 get_uint32 u32),
            _ => $other,
        }
    };
    (@set $each:ident $i:ident $set:ident $get:ident $t:ty) => {
        $each!($i, $set, $t)
    };
    (@get $each:ident $i:ident $set:ident $get:ident $t:ty) => {
        $each!($i, $get, $t)
    };
}
pub(crate) use fmi3_ints;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_written_as_python_writes_them() {
        for (x, want) in [
            (0.0, "0.0"),
            (1500.0, "1500.0"),
            (0.1, "0.1"),
            (-2.5, "-2.5"),
            (1e-5, "1e-05"),
            (0.0001, "0.0001"),
            (1.5e-7, "1.5e-07"),
            (1e16, "1e+16"),
            (123456789012345.6, "123456789012345.6"),
            (26.472015689_f64, "26.472015689"),
            (2.5e20, "2.5e+20"),
        ] {
            assert_eq!(python_float(x), want, "{x:e}");
        }
        assert_eq!(python_float32(0.1), "0.1");
        assert_eq!(python_float32(1.0 / 3.0), "0.33333334");
        assert_eq!(python_float32(3e-6), "3e-06");
    }

    #[test]
    fn percent_g_is_c_s() {
        for (x, want) in [
            (0.1, "0.1"),
            (1.0 / 3.0, "0.3333333333333333"),
            (1e-5, "1e-05"),
            (123.0, "123"),
            (1e20, "1e+20"),
            (-2.5, "-2.5"),
            (0.0, "0"),
            (1234567890123456.0, "1234567890123456"),
            (12345678901234567.0, "1.234567890123457e+16"),
        ] {
            assert_eq!(format_g(x, 16), want, "{x:e}");
        }
    }

    #[test]
    fn kinds_follow_the_standard_and_fmpy() {
        assert_eq!(
            ValueKind::from_element("Real", true),
            Some(ValueKind::Float64)
        );
        assert_eq!(
            ValueKind::from_element("Integer", true),
            Some(ValueKind::Int32)
        );
        assert_eq!(ValueKind::from_element("Integer", false), None);
        assert_eq!(ValueKind::from_element("Real", false), None);
        assert!(ValueKind::Enumeration.is_integer());
        assert!(!ValueKind::Boolean.is_integer());
        assert!(!ValueKind::String.is_numeric());
        assert_eq!(
            ValueKind::Enumeration.record_order(true),
            ValueKind::Int32.record_order(true)
        );
        assert_eq!(
            ValueKind::Enumeration.record_order(false),
            ValueKind::Int64.record_order(false)
        );
        assert!(ValueKind::Float32.record_order(false) < ValueKind::Float64.record_order(false));
        assert_eq!(ValueKind::String.record_order(false), None);
        assert!(ValueKind::UInt8.check_settable(255.0).is_ok());
        assert!(ValueKind::UInt8.check_settable(256.0).is_err());
        assert!(ValueKind::Int32.check_settable(1.5).is_err());
        assert!(ValueKind::Boolean.check_settable(0.5).is_err());
        assert!(ValueKind::Float32.check_settable(1e300).is_err());
        assert_eq!(ValueKind::Boolean.csv_scalar(1.0), "True");
        assert_eq!(ValueKind::Int64.csv_scalar(-3.0), "-3");
        assert_eq!(ValueKind::Float32.csv_scalar(0.1f32 as f64), "0.1");
    }
}
