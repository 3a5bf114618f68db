//! FNV-1a, 64 bits (Fowler, Noll and Vo; IETF draft-eastlake-fnv): a
//! small, deterministic hash of bytes, the same on every platform. It seals
//! the rows a shard wrote (a merge refuses rows changed since) and gives a
//! stable file name to a name with no ASCII letter or digit. It is a check
//! against accidents (a truncated, swapped or edited file), not against
//! someone forging a file.

/// FNV-1a's 64-bit offset basis.
const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
/// FNV's 64-bit prime, 2^40 + 2^8 + 0xb3.
const PRIME: u64 = 0x0000_0100_0000_01b3;

/// The FNV-1a 64-bit hash of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(OFFSET_BASIS, |hash, &byte| {
        (hash ^ u64::from(byte)).wrapping_mul(PRIME)
    })
}

/// [`fnv1a64`] as 16 lower-case hexadecimal digits, the form written into
/// manifests (JSON numbers lose digits above 2^53 in many readers).
pub fn fnv1a64_hex(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a64(bytes))
}
