//! Independent seeds derived from one user seed, so every phase of a command is reproducible.

/// Streams of randomness a command draws from, each seeded from the user seed and its number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Stream {
    /// Uniform draws for the free-rate baseline.
    Uniform = 1,
    /// The large rejection sample the model is compared with.
    Reference = 2,
    /// The independent rejection sample of the model's size (the noise floor).
    Floor = 3,
    /// Anything a plot draws besides the model's samples.
    Plot = 4,
    /// The training data set.
    Data = 5,
    /// Initialisation, pairing and batches of training.
    Train = 6,
    /// Finding the mixture components (k-means seeding).
    Components = 7,
    /// The fresh samples a solver choice is measured on.
    Choice = 8,
    /// The held-out data a margin choice is measured on.
    Margin = 9,
    /// The configurations `armflow goals` takes tool goals from.
    Goals = 10,
    /// The configurations whose tool goals calibrate a goal-conditioned model's quantisation.
    Calibration = 11,
    /// The labelled configurations a collision screen is trained on.
    ScreenData = 12,
    /// The fresh labelled configurations a screen is judged and its threshold chosen on.
    ScreenCheck = 13,
    /// The starts of a reflow's coupling.
    Reflow = 14,
}

/// `SplitMix64`'s finaliser: a bijection that scatters nearby inputs.
const fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of `stream` for user seed `seed` (never equal to `seed` itself in practice).
pub const fn derive(seed: u64, stream: Stream) -> u64 {
    mix(seed ^ mix(0x9e37_79b9_7f4a_7c15u64.wrapping_mul(stream as u64)))
}
