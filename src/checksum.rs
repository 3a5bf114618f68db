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
    Fnv1a64::default().update(bytes).finish()
}

/// FNV-1a over bytes that come in pieces: a writer whose output is hashed,
/// not kept (a run's whole `trajectory.csv`, without the file).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv1a64(u64);

impl Default for Fnv1a64 {
    fn default() -> Self {
        Self(OFFSET_BASIS)
    }
}

impl Fnv1a64 {
    /// The hash with `bytes` added.
    pub fn update(self, bytes: &[u8]) -> Self {
        Self(bytes.iter().fold(self.0, |hash, &byte| {
            (hash ^ u64::from(byte)).wrapping_mul(PRIME)
        }))
    }

    /// The hash of everything added so far.
    pub fn finish(self) -> u64 {
        self.0
    }
}

impl std::io::Write for Fnv1a64 {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        *self = self.update(bytes);
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// [`fnv1a64`] as 16 lower-case hexadecimal digits, the form written into
/// manifests (JSON numbers lose digits above 2^53 in many readers).
pub fn fnv1a64_hex(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a64(bytes))
}
