//! Test helpers shared by the workspace's test suites (a dev-dependency only).
//!
//! - [`alloc`]: a global allocator that counts what each thread holds, so a fuzz test can
//!   assert that a loader never allocates beyond its limit;
//! - [`Lcg`]: a small seeded generator, so a fuzz series is the same on every run.

pub mod alloc;

/// A 64-bit linear congruential generator (Knuth's MMIX constants): deterministic cases.
#[derive(Debug, Clone)]
pub struct Lcg(pub u64);

impl Lcg {
    /// The next 31 random bits.
    pub fn next_bits(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0 >> 33
    }

    /// A number in `0..n` (`0` when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_bits() % n.max(1) as u64) as usize
    }
}
