//! The messages of the plant protocol, version 1 (`docs/plant-protocol.md`).

use serde::{Deserialize, Serialize};

/// The protocol version this crate speaks.
pub const PROTOCOL_VERSION: u32 = 1;
/// The descriptor a worker reads requests from, and writes replies to.
pub const REQUEST_FD: i32 = 3;
pub const REPLY_FD: i32 = 4;
/// The environment that tells a worker so.
pub const ENV_PROTOCOL: &str = "GDMI_PLANT_PROTOCOL";
pub const ENV_REQUESTS: &str = "GDMI_PLANT_REQUESTS";
pub const ENV_REPLIES: &str = "GDMI_PLANT_REPLIES";
/// The longest reply line read (a garbled worker could write forever).
pub const MAX_LINE: usize = 16 << 20;

/// The worker's first line: who it is and what it takes and gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hello {
    pub protocol: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub actions: Vec<String>,
    pub outcomes: Vec<String>,
    /// Everything that makes the plant behave as it does, as text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fingerprint: Option<String>,
    /// A longer description, for `gdmi check`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// A request line, as gdmi writes it: `{"id": N, "execute": [..]}`. Non-finite values
/// are written `null` (serde_json's rule), finite ones so that they read back exactly.
pub fn execute_line(id: u64, action: &[f64]) -> String {
    #[derive(Serialize)]
    struct Execute<'a> {
        id: u64,
        execute: &'a [f64],
    }
    let mut line = serde_json::to_string(&Execute {
        id,
        execute: action,
    })
    .expect("numbers serialise");
    line.push('\n');
    line
}

/// One outcome component as it travels: a number, `null` (not a number), or the string
/// `"NaN"`, `"Infinity"` or `"-Infinity"` to say which value that is not finite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    Number(f64),
    Named(NonFinite),
    Null(()),
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum NonFinite {
    NaN,
    Infinity,
    #[serde(rename = "-Infinity")]
    MinusInfinity,
}

impl Value {
    pub fn of(x: f64) -> Value {
        if x.is_finite() {
            Value::Number(x)
        } else if x.is_nan() {
            Value::Named(NonFinite::NaN)
        } else if x > 0.0 {
            Value::Named(NonFinite::Infinity)
        } else {
            Value::Named(NonFinite::MinusInfinity)
        }
    }

    pub fn value(self) -> f64 {
        match self {
            Value::Number(x) => x,
            Value::Named(NonFinite::Infinity) => f64::INFINITY,
            Value::Named(NonFinite::MinusInfinity) => f64::NEG_INFINITY,
            Value::Named(NonFinite::NaN) | Value::Null(()) => f64::NAN,
        }
    }
}

/// A reply as read: an outcome or an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reply {
    pub id: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outcome: Option<Vec<Value>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// With `error`: the call ran past this time limit [s] (the FMU host's own limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timeout: Option<f64>,
}

/// A request as a worker reads it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Request {
    pub id: u64,
    pub execute: Vec<Option<f64>>,
}

/// Reads one JSON line as `T`; Python's `NaN`, `Infinity` and `-Infinity` tokens (not
/// JSON, but what `json.dumps` writes) are read as `null`.
pub fn parse<T: for<'de> Deserialize<'de>>(line: &str) -> Result<T, serde_json::Error> {
    match serde_json::from_str(line) {
        Ok(v) => Ok(v),
        Err(e) => match without_non_finite_tokens(line) {
            Some(fixed) => serde_json::from_str(&fixed).map_err(|_| e),
            None => Err(e),
        },
    }
}

/// `line` with the tokens `NaN`, `Infinity`, `-Infinity` outside strings made `null`;
/// `None` when it has none.
fn without_non_finite_tokens(line: &str) -> Option<String> {
    let mut out = String::with_capacity(line.len());
    let mut in_string = false;
    let mut escaped = false;
    let mut changed = false;
    let mut rest = line;
    while let Some(c) = rest.chars().next() {
        if in_string {
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => in_string = false,
                _ => {}
            }
        } else if c == '"' {
            in_string = true;
        } else if let Some(token) = ["-Infinity", "Infinity", "NaN"]
            .into_iter()
            .find(|t| rest.starts_with(t))
        {
            out.push_str("null");
            rest = &rest[token.len()..];
            changed = true;
            continue;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    changed.then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_travel_bit_for_bit() {
        let xs = [0.1, 1.0 / 3.0, -2.5e-300, 1.7976931348623157e308, 5e-324];
        let line = execute_line(7, &xs);
        let r: Request = parse(&line).unwrap();
        assert_eq!(r.id, 7);
        for (x, y) in xs.iter().zip(&r.execute) {
            assert_eq!(x.to_bits(), y.unwrap().to_bits());
        }
    }

    #[test]
    fn non_finite_values_are_null_either_way() {
        let line = execute_line(1, &[f64::NAN, 1.0]);
        assert_eq!(line, "{\"id\":1,\"execute\":[null,1.0]}\n");
        let r: Reply =
            parse(r#"{"id": 2, "outcome": [NaN, -Infinity, 3], "error": null}"#).unwrap();
        let got: Vec<f64> = r.outcome.unwrap().into_iter().map(Value::value).collect();
        assert!(got[0].is_nan() && got[1].is_nan() && got[2] == 3.0);
        // Named, a value that is not finite keeps its sign.
        let r: Reply =
            parse(r#"{"id": 2, "outcome": ["-Infinity", "Infinity", "NaN", null]}"#).unwrap();
        let got: Vec<f64> = r.outcome.unwrap().into_iter().map(Value::value).collect();
        assert_eq!(&got[..2], &[f64::NEG_INFINITY, f64::INFINITY]);
        assert!(got[2].is_nan() && got[3].is_nan());
        let line = serde_json::to_string(&[Value::of(f64::NEG_INFINITY), Value::of(2.5)]).unwrap();
        assert_eq!(line, r#"["-Infinity",2.5]"#);
        // Inside a string the words stay.
        let r: Reply = parse(r#"{"id": 3, "error": "NaN in x, Infinity \"NaN\""}"#).unwrap();
        assert_eq!(r.error.as_deref(), Some("NaN in x, Infinity \"NaN\""));
        assert!(parse::<Reply>("NaNa").is_err());
    }

    #[test]
    fn a_hello_needs_its_names() {
        let h: Hello =
            parse(r#"{"protocol": 1, "actions": ["a"], "outcomes": ["y"], "extra": 5}"#).unwrap();
        assert_eq!(h.actions, ["a"]);
        assert_eq!(h.name, None);
        assert!(parse::<Hello>(r#"{"protocol": 1, "actions": ["a"]}"#).is_err());
    }
}
