//! Independent random streams from one dataset seed: each stream is named
//! by (what, which) and seeded by a SplitMix64 hash of the three, so a draw
//! depends only on the dataset seed and the index, never on thread count or
//! order of work.

use rand::SeedableRng;
use rand::rngs::StdRng;

/// The streams a recording draws from.
#[derive(Debug, Clone, Copy)]
pub enum Stream {
    /// Nuisance of an engine build: speeds, unbalance.
    Build,
    /// The tones of an engine build.
    Engine,
    /// A recording's own operating point around its build's.
    Operating,
    /// A recording's engine background (levels and realisation seeds).
    Background,
    /// A sensor channel of a build: its transducer, mount and noise density.
    Mounting(u64),
    /// The blade tip offsets of a build.
    Blades,
    /// Class of one recording.
    Class,
    /// Fault parameters of one recording.
    Fault,
    /// Fault parameters of one recording, drawn again (attempt ≥ 1) after
    /// a draw whose response grew or diverged.
    FaultRedraw(u64),
    /// A sensor channel of a build (its sensitivity).
    Sensor(u64),
    /// The noise of a sensor channel in one recording.
    Noise(u64),
    /// A tachometer of a build.
    Tach(u64),
}

/// SplitMix64 finaliser: a bijective 64-bit mix.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 64-bit seed of `stream` for `which` (a build or a recording index).
pub fn seed(dataset_seed: u64, stream: Stream, which: u64) -> u64 {
    let tag = match stream {
        Stream::Build => 1,
        Stream::Class => 2,
        Stream::Fault => 3,
        Stream::Sensor(k) => 0x1000 + k,
        Stream::Tach(k) => 0x2000 + k,
        Stream::Noise(k) => 0x3000 + k,
        Stream::FaultRedraw(k) => 0x4000 + k,
        Stream::Engine => 4,
        Stream::Operating => 5,
        Stream::Background => 6,
        Stream::Mounting(k) => 0x5000 + k,
        Stream::Blades => 7,
    };
    mix(mix(mix(dataset_seed) ^ tag) ^ which)
}

/// A generator for `stream`.
pub fn rng(dataset_seed: u64, stream: Stream, which: u64) -> StdRng {
    StdRng::seed_from_u64(seed(dataset_seed, stream, which))
}
