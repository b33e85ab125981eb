//! Seeds: every random choice of a run derives from the run's seed, never from the clock,
//! and never from which worker thread happened to run it.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The generator used throughout; fast, portable and reproducible from a `u64`.
pub type Rng = ChaCha8Rng;

/// A generator for stream `stream` of run `seed`: goal `i` of an evaluation uses
/// `stream(seed, i)` whichever thread runs it, so results do not depend on `--jobs`.
pub fn stream(seed: u64, stream: u64) -> Rng {
    Rng::seed_from_u64(mix(seed ^ mix(stream.wrapping_add(0x9E37_79B9_7F4A_7C15))))
}

/// SplitMix64's finaliser: nearby inputs give unrelated outputs.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng as _;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: u64 = stream(7, 0).gen();
        let b: u64 = stream(7, 0).gen();
        let c: u64 = stream(7, 1).gen();
        let d: u64 = stream(8, 0).gen();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_ne!(a, d);
    }
}
