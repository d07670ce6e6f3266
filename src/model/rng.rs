//! The one generator behind everything that must replay.

use rand::SeedableRng;

/// ChaCha8, named explicitly so a seed means the same genome on every platform and every
/// version of this app.
pub type SeededRng = rand_chacha::ChaCha8Rng;

pub fn seeded_rng(seed: u64) -> SeededRng {
    SeededRng::seed_from_u64(seed)
}

/// An independent stream of `seed` for slot `slot` of a generation.
pub fn slot_rng(seed: u64, slot: usize) -> SeededRng {
    let mut rng = seeded_rng(seed);
    rng.set_stream(slot as u64);
    rng
}
