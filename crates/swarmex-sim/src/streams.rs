//! The independent random streams of a run, all derived from its seed: the one place randomness comes
//! from, so that a run depends only on its configuration.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The independent random streams of a run, all derived from its seed.
#[derive(Clone, Copy, Debug)]
#[repr(u64)]
pub enum Stream {
    /// Start placement; its first draw is the cluster centre.
    Start = 0,
    /// Congestion choices and the conflict order.
    Motion = 1,
    /// The strategy's own random choices.
    Strategy = 2,
    /// Which cells of the start cluster the robots take.
    Placement = 3,
}

/// Returns the random stream `stream` of the run seeded with `seed`.
pub fn rng_for(seed: u64, stream: Stream) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream as u64);
    rng
}
