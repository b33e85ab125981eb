//! Bit flips at seeded places are refused.

use super::*;

#[test]
fn bit_flips_at_seeded_places_are_refused() {
    let t = trained();
    let mut cases = vec![];
    let mut rng = Stream(16);
    let mut benign = 0;
    for (kind, bytes, n) in [(Kind::Goal, &t.arm, 16), (Kind::Diagnosis, &t.tank, 14)] {
        for _ in 0..n {
            let mut flipped = bytes.clone();
            let at = rng.below(flipped.len());
            let bit = rng.below(8);
            flipped[at] ^= 1 << bit;
            let name = format!("bit {bit} of byte {at}");
            // A flip that leaves every value as it was (`e` to `E` in an exponent) is
            // no change of content; every other one is refused.
            if values(&flipped).is_some() && values(&flipped) == values(bytes) {
                benign += 1;
                cases.push(accepted(&name, kind, flipped));
                continue;
            }
            cases.push(Case {
                name,
                kind,
                bytes: flipped,
                code: 2,
                says: ANY_REFUSAL.iter().map(|s| s.to_string()).collect(),
            });
        }
    }
    assert!(benign <= 2, "{benign} of the flips changed no value");
    check(cases, "flip", 30);
}

/// Each of the `picks` digits of the value after `key` (counted from its start, up to
/// `end`) changed to the next digit.
pub(crate) fn digit_edits(
    bytes: &[u8],
    key: &str,
    end: u8,
    picks: &[usize],
) -> Vec<(String, Vec<u8>)> {
    let start = find(bytes, key) + key.len();
    let end = start + bytes[start..].iter().position(|&b| b == end).unwrap();
    let digits: Vec<usize> = (start..end)
        .filter(|&i| bytes[i].is_ascii_digit())
        .collect();
    picks
        .iter()
        .map(|&p| {
            let at = digits[p % digits.len()];
            let mut b = bytes.to_vec();
            b[at] = b'0' + (b[at] - b'0' + 1) % 10;
            (format!("digit at byte {at}"), b)
        })
        .collect()
}

pub(crate) fn find(bytes: &[u8], what: &str) -> usize {
    bytes
        .windows(what.len())
        .position(|w| w == what.as_bytes())
        .unwrap_or_else(|| panic!("`{what}` is not in the model file"))
}
