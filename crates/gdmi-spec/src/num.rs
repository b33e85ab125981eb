//! Numbers in specs: plain YAML numbers, or multiples of π written as users write them
//! (`pi`, `-pi/2`, `0.5*pi`, `2pi`), since joint ranges are usually fractions of π.

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::fmt;

/// A number read from a spec.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NumVisitor)
    }
}

struct NumVisitor;

impl Visitor<'_> for NumVisitor {
    type Value = Num;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a number, or a multiple of pi such as -pi/2")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Num, E> {
        Ok(Num(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Num, E> {
        Ok(Num(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Num, E> {
        Ok(Num(v as f64))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Num, E> {
        if let Ok(x) = v.trim().parse::<f64>() {
            // YAML reads a decimal past f64 (`1e400`) as a string: say what it is.
            if x.is_infinite() && !v.to_ascii_lowercase().contains("inf") {
                return Err(E::custom(format!(
                    "`{v}` is too large for a number: the largest is about {:.1e}",
                    f64::MAX
                )));
            }
        }
        parse_pi(v)
            .map(Num)
            .ok_or_else(|| E::invalid_value(de::Unexpected::Str(v), &self))
    }
}

/// Parses `[sign][k][*]pi[/d]`.
fn parse_pi(s: &str) -> Option<f64> {
    let t: String = s.chars().filter(|c| !c.is_whitespace()).collect();
    let (sign, t) = match t.strip_prefix('-') {
        Some(rest) => (-1.0, rest),
        None => (1.0, t.strip_prefix('+').unwrap_or(&t)),
    };
    let at = t.find("pi")?;
    let (k, rest) = (&t[..at], &t[at + 2..]);
    let k = k.strip_suffix('*').unwrap_or(k);
    let k: f64 = if k.is_empty() { 1.0 } else { k.parse().ok()? };
    let d: f64 = match rest.strip_prefix('/') {
        Some(d) => d.parse().ok()?,
        None if rest.is_empty() => 1.0,
        None => return None,
    };
    Some(sign * k * std::f64::consts::PI / d)
}

/// Two numbers written `[a, b]`: a range `[lo, hi]`, a point `[x, y]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair(pub Num, pub Num);

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(PairVisitor)
    }
}

struct PairVisitor;

impl<'de> Visitor<'de> for PairVisitor {
    type Value = Pair;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of two numbers, [lo, hi] or [x, y]")
    }

    fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Pair, A::Error> {
        let a: Num = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(0, &self))?;
        let b: Num = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(1, &self))?;
        let mut n = 2;
        while seq.next_element::<de::IgnoredAny>()?.is_some() {
            n += 1;
        }
        if n > 2 {
            return Err(de::Error::invalid_length(n, &self));
        }
        Ok(Pair(a, b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn multiples_of_pi() {
        assert_eq!(parse_pi("pi"), Some(PI));
        assert_eq!(parse_pi("-pi"), Some(-PI));
        assert_eq!(parse_pi("-pi/2"), Some(-PI / 2.0));
        assert_eq!(parse_pi("0.5*pi"), Some(0.5 * PI));
        assert_eq!(parse_pi("2pi"), Some(2.0 * PI));
        assert_eq!(parse_pi("3 * pi / 4"), Some(3.0 * PI / 4.0));
        assert_eq!(parse_pi("pie"), None);
        assert_eq!(parse_pi("x*pi"), None);
        assert_eq!(parse_pi("1.5"), None);
    }
}
