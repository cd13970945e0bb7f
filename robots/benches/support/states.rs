//! The seeded states of the benchmark (`benches/dynamics.rs`), shared by `#[path]` with the
//! examples that must draw the same ones (`examples/pinocchio_states.rs`) or draw
//! their own the same way (`examples/dh_fixtures.rs`).

use dyngen::nalgebra::SVector;
use dyngen::JointKind;

/// The benchmark ring's seed.
#[allow(dead_code)]
pub const SEED: u64 = 0x5EED_BE9C;

/// SplitMix64, the generator of the tests (`dyngen_tests::Rng`).
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// One state (q, q̇, q̈): revolute angles in [−π, π), prismatic joints in `stroke`,
    /// rates and accelerations in [−2, 2); q, then q̇, then q̈ (the order of
    /// `dyngen_tests::random_state`).
    pub fn state<const N: usize>(
        &mut self,
        kinds: &[JointKind],
        stroke: (f64, f64),
    ) -> [SVector<f64, N>; 3] {
        let q = SVector::<f64, N>::from_fn(|i, _| match kinds[i] {
            JointKind::Revolute => self.range(-std::f64::consts::PI, std::f64::consts::PI),
            JointKind::Prismatic => self.range(stroke.0, stroke.1),
        });
        let qd = SVector::<f64, N>::from_fn(|_, _| self.range(-2.0, 2.0));
        let qdd = SVector::<f64, N>::from_fn(|_, _| self.range(-2.0, 2.0));
        [q, qd, qdd]
    }
}
