//! A reproducible stream of test inputs, shared by the unit tests that draw random ones.

use glam::Vec3;

/// A linear congruential generator (Knuth's MMIX constants), read from its high bits: the same
/// stream on every machine, so a failing case can be run again.
pub struct Rng(pub u64);

impl Rng {
    /// The next value in [0, 1).
    pub fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    /// A vector with each component uniform in [lo, hi).
    pub fn vec(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next()) * (hi - lo) + Vec3::splat(lo)
    }
}
