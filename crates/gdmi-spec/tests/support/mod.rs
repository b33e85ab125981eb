//! What the property tests of gdmi-spec share: a fixed-seed configuration and changes
//! to a file's bytes.

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::RngSeed;

/// `cases` cases from a fixed seed (the same cases every run), no files of failures.
pub fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(16),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A change to a file's bytes.
#[derive(Debug, Clone)]
pub enum Mutation {
    /// Each byte at these places replaced.
    Replace(Vec<(Index, u8)>),
    /// One bit flipped.
    Flip(Index, u8),
    /// Cut off at a place.
    Truncate(Index),
    /// Bytes put in at a place.
    Insert(Index, Vec<u8>),
    /// A run of bytes left out.
    Delete(Index, usize),
}

pub fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        prop::collection::vec((any::<Index>(), any::<u8>()), 1..6).prop_map(Mutation::Replace),
        (any::<Index>(), 0u8..8).prop_map(|(i, b)| Mutation::Flip(i, b)),
        any::<Index>().prop_map(Mutation::Truncate),
        (any::<Index>(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(i, b)| Mutation::Insert(i, b)),
        (any::<Index>(), 1usize..40).prop_map(|(i, n)| Mutation::Delete(i, n)),
    ]
}

pub fn apply(bytes: &[u8], m: &Mutation) -> Vec<u8> {
    let mut out = bytes.to_vec();
    match m {
        Mutation::Replace(changes) => {
            for (i, b) in changes {
                let i = i.index(out.len());
                out[i] = *b;
            }
        }
        Mutation::Flip(i, bit) => {
            let i = i.index(out.len());
            out[i] ^= 1 << bit;
        }
        Mutation::Truncate(i) => out.truncate(i.index(out.len())),
        Mutation::Insert(i, b) => {
            let i = i.index(out.len() + 1);
            out.splice(i..i, b.iter().copied());
        }
        Mutation::Delete(i, n) => {
            let i = i.index(out.len());
            let end = (i + n).min(out.len());
            out.drain(i..end);
        }
    }
    out
}
