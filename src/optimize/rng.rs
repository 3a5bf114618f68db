//! A small seeded random generator: SplitMix64 (Steele, Lea and Flood,
//! "Fast splittable pseudorandom number generators", 2014) for uniform
//! numbers and Box–Muller for normal ones. Ten lines of our own instead of
//! `rand`: the optimiser's samples must be the same on every platform and
//! every release, which a pinned algorithm guarantees and a dependency's
//! "StdRng may change" does not.

/// SplitMix64's increment (the golden ratio in 64 bits).
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// A deterministic stream of random numbers from a seed.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    /// Box–Muller makes normals in pairs: the second waits here.
    spare: Option<f64>,
}

impl Rng {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        mix(self.state)
    }

    /// Uniform in (0, 1): 53 random bits, never 0 (Box–Muller takes its log).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let radius = (-2.0 * u.ln()).sqrt();
        let angle = std::f64::consts::TAU * v;
        self.spare = Some(radius * angle.sin());
        radius * angle.cos()
    }
}

/// SplitMix64's output function, a bijection of u64 that scatters nearby
/// inputs: also how a run's seed is derived from the user's seed and the
/// run's number ([`stream_seed`]).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of stream `index` of `seed`: restarts and integer values each
/// get their own, so a restart run alone (a shard) draws what it draws in
/// the whole optimisation.
pub fn stream_seed(seed: u64, index: u64) -> u64 {
    mix(mix(seed) ^ index.wrapping_mul(GOLDEN))
}
