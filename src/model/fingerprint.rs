//! The one hash behind both encodings' fingerprints.

/// FNV-1a over `bytes`: the same on every platform and version, unlike `std`'s hasher.
pub fn fnv1a(bytes: impl IntoIterator<Item = u8>) -> u64 {
    bytes.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}
