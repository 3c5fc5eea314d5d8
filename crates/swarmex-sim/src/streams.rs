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
    /// Random failures (SPEC 12): one stream per robot, see [`failure_draw`].
    Failure = 4,
    /// Which links fail in a step (`comm_loss`, SPEC 11): one draw per pair in range, in order.
    LinkLoss = 5,
    /// Which beams return nothing (`beam_dropout`, SPEC 13): one draw per beam cast, in order.
    BeamDropout = 6,
}

/// Returns the random stream `stream` of the run seeded with `seed`.
pub fn rng_for(seed: u64, stream: Stream) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream as u64);
    rng
}

/// Returns robot `robot`'s failure draw for step `step` of the run seeded with `seed`: uniform in [0, 1).
/// Each robot has its own stream and each step its own place in it, so a draw depends only on the seed,
/// the robot and the step: the same seed fails the same robots at the same steps whatever the team's
/// size and whatever happened before.
pub fn failure_draw(seed: u64, robot: usize, step: u64) -> f64 {
    use rand::RngCore;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream((Stream::Failure as u64) << 32 | robot as u64);
    rng.set_word_pos(u128::from(step) * 2);
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}
